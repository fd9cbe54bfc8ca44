#pragma once
// Internal: the voxel walk shared by the map update, the dense gain engine and the OctoMap
// reference. It reproduces octomap::OcTreeBaseImpl::computeRayKeys (Amanatides-Woo) with the same
// float/double arithmetic, so that the dense grid and an OcTree visit the very same voxels.
// Keys are "world keys" floor(coordinate / s) in a frame given by DdaFrame.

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
  int keyOf(float c) const { return static_cast<int>(std::floor(res_factor * static_cast<double>(c))); }
  double keyToCoord(int k) const { return (static_cast<double>(k) + 0.5) * res; }
  Eigen::Vector3f toFrame(const Eigen::Vector3d& p) const { return (p - shift_m).cast<float>(); }
  // World-frame centre of a world key (same arithmetic as OcTree::keyToCoord, plus the shift).
  Eigen::Vector3d centerOfKey(int kx, int ky, int kz) const {
    return Eigen::Vector3d(keyToCoord(kx), keyToCoord(ky), keyToCoord(kz)) + shift_m;
  }
};

// Visits the keys that computeRayKeys(origin, end) returns, in order; visit(kx, ky, kz) returns
// false to stop. Returns false when stopped by the visitor.
template <class Visit>
inline bool walkOctoRay(const DdaFrame& f, const Eigen::Vector3f& origin, const Eigen::Vector3f& end,
                        Visit&& visit) {
  int key[3] = {f.keyOf(origin.x()), f.keyOf(origin.y()), f.keyOf(origin.z())};
  const int key_end[3] = {f.keyOf(end.x()), f.keyOf(end.y()), f.keyOf(end.z())};
  if (key[0] == key_end[0] && key[1] == key_end[1] && key[2] == key_end[2]) return true;
  if (!visit(key[0], key[1], key[2])) return false;
  float dir[3] = {end.x() - origin.x(), end.y() - origin.y(), end.z() - origin.z()};
  const float length = static_cast<float>(
      std::sqrt(static_cast<double>(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2])));
  int step[3];
  double t_max[3], t_delta[3];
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
  const double len = static_cast<double>(length);
  for (;;) {
    int dim;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    key[dim] += step[dim];
    t_max[dim] += t_delta[dim];
    if (key[0] == key_end[0] && key[1] == key_end[1] && key[2] == key_end[2]) return true;
    const double dist = std::min(std::min(t_max[0], t_max[1]), t_max[2]);
    if (dist > len) return true;
    if (!visit(key[0], key[1], key[2])) return false;
  }
}

// walkOctoRay with free-space skipping: visit returns < 0 to stop, 0 to go on, or D >= 2 when the
// current voxel's Chebyshev distance to the nearest non-free voxel is D voxels: every voxel the
// ray meets within (D - 1) s of the current voxel's entry point is free, so the walk resumes at
// that distance (key and t_max recomputed there). Without skips the voxel sequence is exactly
// computeRayKeys'; after a skip it can differ only at exact ties between t_max values.
template <class Visit>
inline void walkOctoRaySkipping(const DdaFrame& f, const Eigen::Vector3f& origin, const Eigen::Vector3f& end,
                                Visit&& visit) {
  int key[3] = {f.keyOf(origin.x()), f.keyOf(origin.y()), f.keyOf(origin.z())};
  const int key_end[3] = {f.keyOf(end.x()), f.keyOf(end.y()), f.keyOf(end.z())};
  if (key[0] == key_end[0] && key[1] == key_end[1] && key[2] == key_end[2]) return;
  float dir[3] = {end.x() - origin.x(), end.y() - origin.y(), end.z() - origin.z()};
  const float length = static_cast<float>(
      std::sqrt(static_cast<double>(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2])));
  int step[3];
  double t_max[3], t_delta[3];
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
  const double len = static_cast<double>(length);
  double t_enter = 0.0;
  int code = visit(key[0], key[1], key[2]);
  for (;;) {
    if (code < 0) return;
    if (code >= 2) {
      const double t_new = t_enter + (code - 1) * f.res;
      if (t_new >= len) return;
      for (int i = 0; i < 3; ++i) {
        const double q = static_cast<double>(origin[i]) + static_cast<double>(dir[i]) * t_new;
        key[i] = static_cast<int>(std::floor(f.res_factor * q));
        if (step[i] != 0) {
          const double border = (key[i] + (step[i] > 0 ? 1.0 : 0.0)) * f.res;
          t_max[i] = (border - static_cast<double>(origin[i])) / static_cast<double>(dir[i]);
          if (t_max[i] < t_new) t_max[i] = t_new;
        }
      }
      if (key[0] == key_end[0] && key[1] == key_end[1] && key[2] == key_end[2]) return;
      t_enter = t_new;
      code = visit(key[0], key[1], key[2]);
      continue;
    }
    int dim;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    key[dim] += step[dim];
    t_enter = t_max[dim];
    t_max[dim] += t_delta[dim];
    if (key[0] == key_end[0] && key[1] == key_end[1] && key[2] == key_end[2]) return;
    const double dist = std::min(std::min(t_max[0], t_max[1]), t_max[2]);
    if (dist > len) return;
    code = visit(key[0], key[1], key[2]);
  }
}

}  // namespace vantage::detail
