#pragma once
// Internal: the voxel walk shared by the map update, the dense gain engine and the OctoMap
// reference. It reproduces octomap::OcTreeBaseImpl::computeRayKeys (Amanatides-Woo) with the same
// float/double arithmetic, so that the dense grid and an OcTree visit the very same voxels.
// Keys are "world keys" floor(coordinate / s) in a frame given by DdaFrame.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "core/voxel_grid.h"

namespace vantage::detail {

// Maps world points to the DDA frame and world keys to grid keys. When the grid's min corner is a
// multiple of s, the DDA runs in world coordinates (identical to an OcTree of resolution s);
// otherwise it runs relative to the min corner.
struct DdaFrame {
  Eigen::Vector3d shift_m = Eigen::Vector3d::Zero();  // subtracted from world points
  Eigen::Vector3i key_offset = Eigen::Vector3i::Zero();  // grid key = world key - key_offset
  double res = 0.5;
  double res_factor = 2.0;
  bool aligned = false;

  explicit DdaFrame(const VoxelGrid& g) : res(g.voxelSize()), res_factor(1.0 / g.voxelSize()) {
    const Eigen::Vector3d q = g.origin() / res;
    const Eigen::Vector3d r = q.array().round();
    aligned = ((q - r).cwiseAbs().maxCoeff() < 1e-9) && r.cwiseAbs().maxCoeff() < 30000;
    if (aligned) {
      key_offset = r.cast<int>();
    } else {
      shift_m = g.origin();
    }
  }
  // floor(c / s) as OcTree::coordToKey computes it, with a floor for values in int range (without
  // SSE4.1, std::floor on a double is a long sequence that also serves larger values).
  // Saturates at +-2^30 (NaN to +2^30) instead of an undefined conversion.
  int keyOf(float c) const {
    double x = res_factor * static_cast<double>(c);
    if (!(std::fabs(x) < 1073741824.0)) x = x < 0 ? -1073741824.0 : 1073741824.0;
    const int k = static_cast<int>(x);
    return k - static_cast<int>(x < static_cast<double>(k));
  }
  double keyToCoord(int k) const { return (static_cast<double>(k) + 0.5) * res; }
  Eigen::Vector3f toFrame(const Eigen::Vector3d& p) const { return (p - shift_m).cast<float>(); }
  // World-frame centre of a world key (same arithmetic as OcTree::keyToCoord, plus the shift).
  Eigen::Vector3d centerOfKey(int kx, int ky, int kz) const {
    return Eigen::Vector3d(keyToCoord(kx), keyToCoord(ky), keyToCoord(kz)) + shift_m;
  }
};

// One ray of computeRayKeys: its set-up, then one voxel per next(). Ties go the way
// computeRayKeys sends them (y over x, z over both).
struct DdaRay {
  int key[3], key_end[3], step[3];
  double t_max[3], t_delta[3], len;

  // Returns false when origin and end share a voxel (computeRayKeys returns no key).
  bool init(const DdaFrame& f, const Eigen::Vector3f& origin, const Eigen::Vector3f& end) {
    key[0] = f.keyOf(origin.x());
    key[1] = f.keyOf(origin.y());
    key[2] = f.keyOf(origin.z());
    key_end[0] = f.keyOf(end.x());
    key_end[1] = f.keyOf(end.y());
    key_end[2] = f.keyOf(end.z());
    if (atEnd()) return false;
    float dir[3];  // normalised below, in float as computeRayKeys does
    dir[0] = end.x() - origin.x();
    dir[1] = end.y() - origin.y();
    dir[2] = end.z() - origin.z();
    const float length = static_cast<float>(
        std::sqrt(static_cast<double>(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2])));
    for (int i = 0; i < 3; ++i) {
      dir[i] /= length;
      step[i] = dir[i] > 0.0f ? 1 : (dir[i] < 0.0f ? -1 : 0);
      if (step[i] != 0) {
        double border = f.keyToCoord(key[i]);
        border += static_cast<float>(step[i] * f.res * 0.5);
        t_max[i] = (border - static_cast<double>(origin[i])) / static_cast<double>(dir[i]);
        t_delta[i] = f.res / static_cast<double>(std::fabs(dir[i]));
      } else {
        t_max[i] = std::numeric_limits<double>::max();
        t_delta[i] = std::numeric_limits<double>::max();
      }
    }
    len = static_cast<double>(length);
    return true;
  }
  bool atEnd() const { return key[0] == key_end[0] && key[1] == key_end[1] && key[2] == key_end[2]; }
  // Steps to the next voxel; returns its axis, or -1 when the ray is over. The axis is applied
  // through masks, never as an array index, so the state can live in registers (as fast as the
  // branchy form of computeRayKeys here, measured: docs/performance.md).
  int next() {
    const double t0 = t_max[0], t1 = t_max[1], t2 = t_max[2];
    const bool x_first = t0 < t1;                  // computeRayKeys: x if t0 < t1, else y ...
    const double t01 = x_first ? t0 : t1;
    const bool z = !(t01 < t2);                    // ... unless z's border is not farther
    const int m0 = static_cast<int>(!z && x_first), m1 = static_cast<int>(!z && !x_first),
              m2 = static_cast<int>(z);
    key[0] += step[0] & -m0;
    key[1] += step[1] & -m1;
    key[2] += step[2] & -m2;
    const double n0 = t0 + t_delta[0], n1 = t1 + t_delta[1], n2 = t2 + t_delta[2];
    t_max[0] = m0 ? n0 : t0;  // only the chosen axis moves
    t_max[1] = m1 ? n1 : t1;
    t_max[2] = m2 ? n2 : t2;
    if (atEnd()) return -1;
    const double dist = std::min(std::min(t_max[0], t_max[1]), t_max[2]);
    return dist > len ? -1 : m1 + 2 * m2;
  }
};

// Visits the keys that computeRayKeys(origin, end) returns, in order; visit(kx, ky, kz) returns
// false to stop. Returns false when stopped by the visitor.
template <class Visit>
inline bool walkOctoRay(const DdaFrame& f, const Eigen::Vector3f& origin, const Eigen::Vector3f& end,
                        Visit&& visit) {
  DdaRay r;
  if (!r.init(f, origin, end)) return true;
  if (!visit(r.key[0], r.key[1], r.key[2])) return false;
  while (r.next() >= 0)
    if (!visit(r.key[0], r.key[1], r.key[2])) return false;
  return true;
}

// The walk of walkOctoRay restricted to a dense grid of n[0] x n[1] x n[2] voxels whose key 0 is
// world key `offset`, with free-space skipping. `free_distance` is the ray's octant field
// (GainScratch::octantDistance): free_distance[i] is 0 for a non-free voxel and otherwise the
// edge D (voxels) of the largest free cube that has voxel i at its corner and extends in the
// ray's direction of travel on every axis ("free" as the field defines it: with a no-return
// threshold, expected-empty unknown voxels count as free). Free voxels are passed over without a call, and from a
// voxel with D >= 2 the walk jumps over that cube in one step: a ray that moves away from a wall
// or the ground is not held back by it. The walk starts where the ray enters the grid and
// stops where it leaves it. The voxel sequence is computeRayKeys' with the free voxels of the
// jumps left out, except where a jump's face count and the step-by-step sums of t_delta round
// differently at a tie between two axes.
//
// Use: setGrid() once, then per ray startUnit() and step() with the field of octant() until step()
// returns false. step() calls non_free(i, key) for each non-free voxel (i its linear index, key its
// world key; false stops the ray) and counts in `steps` the voxels met inside the grid (a jump
// counts one).
struct SkippingWalk {
  DdaRay r;
  std::int64_t i = 0;
  std::int64_t stride[3] = {1, 1, 1}, index_step[3] = {0, 0, 0};
  double faces_per_m[3] = {0, 0, 0};  // 1 / t_delta
  int offset[3] = {0, 0, 0}, n[3] = {0, 0, 0};

  bool inside() const {
    return (static_cast<unsigned>(r.key[0] - offset[0]) < static_cast<unsigned>(n[0])) &
           (static_cast<unsigned>(r.key[1] - offset[1]) < static_cast<unsigned>(n[1])) &
           (static_cast<unsigned>(r.key[2] - offset[2]) < static_cast<unsigned>(n[2]));
  }
  // The ray's octant of directions, as GainScratch::octantDistance numbers them.
  int octant() const { return (r.step[0] < 0 ? 1 : 0) | (r.step[1] < 0 ? 2 : 0) | (r.step[2] < 0 ? 4 : 0); }
  std::int64_t indexOf() const {
    return (r.key[0] - offset[0]) + stride[1] * (r.key[1] - offset[1]) + stride[2] * (r.key[2] - offset[2]);
  }
  void setGrid(const int grid_offset[3], const int grid_n[3]) {
    for (int a = 0; a < 3; ++a) {
      offset[a] = grid_offset[a];
      n[a] = grid_n[a];
    }
    stride[1] = n[0];
    stride[2] = static_cast<std::int64_t>(n[0]) * n[1];
  }
  // Starts the ray o + t dir, t in [t_from, len], dir a unit vector and inv its reciprocals (any
  // value where dir is 0); false when it never reaches a voxel of the grid. The walk starts at the
  // voxel of the point at t_from: o_key, the key of o, when t_from is 0; otherwise that voxel
  // clamped into the grid, for a t_from where the ray enters it. The ray parameter is the distance
  // from o, so a frame's rays share o and its key, and a ray costs no division but its
  // reciprocals. The voxels met are computeRayKeys'(o, o + len dir) ones inside the grid, up to
  // rounding at ties (this walk normalises no vector).
  bool startUnit(const DdaFrame& f, const Eigen::Vector3f& o, const int o_key[3], const Eigen::Vector3f& dir,
                 const double inv[3], double t_from, double len) {
    const Eigen::Vector3f end = o + dir * static_cast<float>(len);
    r.key_end[0] = f.keyOf(end.x());
    r.key_end[1] = f.keyOf(end.y());
    r.key_end[2] = f.keyOf(end.z());
    if (t_from > 0.0) {
      const Eigen::Vector3f p = o + dir * static_cast<float>(t_from);
      for (int a = 0; a < 3; ++a) r.key[a] = std::clamp(f.keyOf(p[a]), offset[a], offset[a] + n[a] - 1);
    } else {
      for (int a = 0; a < 3; ++a) r.key[a] = o_key[a];
    }
    if (r.atEnd()) return false;
    for (int a = 0; a < 3; ++a) {
      r.step[a] = dir[a] > 0.0f ? 1 : (dir[a] < 0.0f ? -1 : 0);
      if (r.step[a] != 0) {
        const double border = f.keyToCoord(r.key[a]) + r.step[a] * 0.5 * f.res;
        r.t_max[a] = (border - static_cast<double>(o[a])) * inv[a];
        r.t_delta[a] = f.res * std::fabs(inv[a]);
      } else {
        r.t_max[a] = std::numeric_limits<double>::max();
        r.t_delta[a] = std::numeric_limits<double>::max();
      }
      index_step[a] = r.step[a] * stride[a];
      faces_per_m[a] = std::fabs(static_cast<double>(dir[a])) * f.res_factor;
    }
    r.len = len;
    while (!inside())  // not yet in the grid (o on the grid's far faces)
      if (r.next() < 0) return false;
    i = indexOf();
    return true;
  }
  // Handles the current voxel and moves on; false when the ray is over (stopped, left the grid,
  // or reached its end).
  template <class NonFree>
  bool step(const std::uint8_t* free_distance, std::int64_t& steps, NonFree&& non_free) {
    ++steps;
    const int d = free_distance[i];
    if (d == 0) {
      if (!non_free(i, static_cast<const int*>(r.key))) return false;
    } else if (d >= 2) {
      // The voxels up to d - 1 ahead of this one on every axis are free, and the ray only moves
      // ahead: jump to the voxel it enters when it leaves that cube, crossing its (d - 1)-th face
      // ahead along some axis a* (the DDA's own tie rule picks a*). The faces of the other axes
      // crossed strictly before are counted, so that the jump lands where the step-by-step walk
      // would.
      const double reach = d - 1;
      const double e0 = r.t_max[0] + reach * r.t_delta[0], e1 = r.t_max[1] + reach * r.t_delta[1],
                   e2 = r.t_max[2] + reach * r.t_delta[2];
      const int a_star = (e0 < e1 ? e0 : e1) < e2 ? (e0 < e1 ? 0 : 1) : 2;
      const double t_exit = a_star == 0 ? e0 : (a_star == 1 ? e1 : e2);
      if (t_exit >= r.len) return false;  // the ray ends inside the free block
      for (int a = 0; a < 3; ++a) {  // an axis that does not move has t_delta = DBL_MAX, no faces
        // ceil(x), 0 for no face ahead (truncation is towards 0); within 1e-9 of a whole number
        // x counts as that number: a tie between two axes.
        const double x = (t_exit - r.t_max[a]) * faces_per_m[a];
        int c = std::max(0, static_cast<int>(x + (1.0 - 1e-9)));
        c = a == a_star ? d : c;
        r.key[a] += r.step[a] * c;
        r.t_max[a] += c * r.t_delta[a];
      }
      if (r.atEnd() || std::min(std::min(r.t_max[0], r.t_max[1]), r.t_max[2]) > r.len || !inside()) return false;
      i = indexOf();
      return true;
    }
    return advance();
  }
  // Moves to the next voxel without skipping; false when the ray is over or left the grid.
  bool advance() {
    const int dim = r.next();
    if (dim < 0 || !inside()) return false;
    i += index_step[dim];
    return true;
  }
};

}  // namespace vantage::detail
