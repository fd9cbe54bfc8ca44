#include "core/map_update.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/covariance_intersection.h"
#include "core/depth_uncertainty.h"
#include "core/error.h"
#include "core/gain_walk.h"

namespace vantage {

namespace {

constexpr int kKeyBias = 1 << 20;

std::uint64_t packKey(const Eigen::Vector3i& k) {
  return (static_cast<std::uint64_t>(k.x() + kKeyBias) << 42) |
         (static_cast<std::uint64_t>(k.y() + kKeyBias) << 21) |
         static_cast<std::uint64_t>(k.z() + kKeyBias);
}
Eigen::Vector3i unpackKey(std::uint64_t p) {
  const std::uint64_t m = (1u << 21) - 1;
  return {static_cast<int>((p >> 42) & m) - kKeyBias, static_cast<int>((p >> 21) & m) - kKeyBias,
          static_cast<int>(p & m) - kKeyBias};
}

// End points are handled within 2^18 voxels of the sensor (26 km at 0.1 m), so that every key of
// a frame fits the 21-bit packing above and int arithmetic. A point farther than that is moved
// along its ray to half that distance: beyond any max range the update accepts, so it stays a
// max-range ray in the same direction, as OctoMap's insertPointCloud with maxrange treats it.
double safeRadiusM(double voxel_size_m) { return std::ldexp(voxel_size_m, 18); }

Eigen::Vector3d pullIn(const Eigen::Vector3d& origin, const Eigen::Vector3d& p, double radius_m) {
  const Eigen::Vector3d d = p - origin;
  const double r2 = d.squaredNorm();
  if (r2 <= 0.25 * radius_m * radius_m) return p;  // well within: no square root (the same result)
  const double r = std::sqrt(r2);
  return r > radius_m ? Eigen::Vector3d(origin + d * (0.5 * radius_m / r)) : p;
}

void requireFiniteValue(const char* what, double v) {
  if (!std::isfinite(v)) throw InputError(std::string("depth frame: ") + what + " = " + formatValue(v) +
                                          ": must be a finite number");
}

}  // namespace

MapUpdater::MapUpdater(const MapOptions& map, const CameraOptions& camera)
    : map_(map), camera_(camera) {
  map_.validate();
  camera_.validate();
  focal_px_ = camera_.modelFocalPx();
  depth_model_ = DepthModel(camera_.sigma_img_px, focal_px_, map_.sigma_max_sq_m2);
  hit_log_odds_ = logit(map_.prob_hit);
  miss_log_odds_ = logit(map_.prob_miss);
  clamp_min_ = logit(map_.clamp_min);
  clamp_max_ = logit(map_.clamp_max);
}

void MapUpdater::integrate(VoxelGrid& grid, const DepthFrame& frame) {
  if (frame.width <= 0 || frame.height <= 0)
    throw InputError("depth frame: size " + std::to_string(frame.width) + " x " +
                     std::to_string(frame.height) + ": both must be > 0");
  const std::size_t n = static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height);
  if (frame.depth_m.size() != n)
    throw InputError("depth frame: " + std::to_string(frame.depth_m.size()) + " depth values for " +
                     std::to_string(frame.width) + " x " + std::to_string(frame.height) + " pixels");
  requireFiniteValue("fx_px", frame.fx_px);
  requireFiniteValue("fy_px", frame.fy_px);
  requireFiniteValue("cx_px", frame.cx_px);
  requireFiniteValue("cy_px", frame.cy_px);
  if (!(frame.fx_px > 0) || !(frame.fy_px > 0))
    throw InputError("depth frame: focal lengths " + formatValue(frame.fx_px) + ", " +
                     formatValue(frame.fy_px) + " px: must be > 0");
  if (!frame.T_world_camera.matrix().allFinite())
    throw InputError("depth frame: T_world_camera must be finite");
  if (!(frame.max_range_m > 0) || !std::isfinite(frame.max_range_m))
    throw InputError("depth frame: max_range_m = " + formatValue(frame.max_range_m) + ": must be > 0");

  const Eigen::Matrix3d R = frame.T_world_camera.linear();
  const Eigen::Vector3d t = frame.T_world_camera.translation();
  const double safe = safeRadiusM(grid.voxelSize());
  points_.clear();
  points_.reserve(n);
  for (int row = 0; row < frame.height; ++row) {
    const double y = (row + 0.5 - frame.cy_px) / frame.fy_px;
    for (int col = 0; col < frame.width; ++col) {
      const float z = frame.depth_m[static_cast<std::size_t>(row) * frame.width + col];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;
      const double x = (col + 0.5 - frame.cx_px) / frame.fx_px;
      points_.push_back(pullIn(t, R * Eigen::Vector3d(x * z, y * z, z) + t, safe).cast<float>());
    }
  }
  integratePoints(grid, t, frame.max_range_m);
  countNoReturns(grid, frame);
}

void MapUpdater::countNoReturns(VoxelGrid& grid, const DepthFrame& frame) {
  // After integratePoints, every voxel this frame updated is known, so none of the unknown voxels
  // met here carries this frame's free stamp yet: the stamp marks the ones already counted.
  const std::uint32_t stamp = frame_stamp_;
  const double range_m = std::min(frame.max_range_m, 0.25 * safeRadiusM(grid.voxelSize()));
  const double s = grid.voxelSize();
  const int step_x = std::max(1, static_cast<int>(std::floor(frame.fx_px * s / range_m)));
  const int step_y = std::max(1, static_cast<int>(std::floor(frame.fy_px * s / range_m)));
  const Eigen::Matrix3d R = frame.T_world_camera.linear();
  const detail::DdaFrame f(grid);
  const Eigen::Vector3f o = f.toFrame(frame.T_world_camera.translation());
  const Eigen::Vector3i dims = grid.dims();
  const std::uint8_t* state = grid.stateArray().data();
  // The grid's box in the DDA frame, one voxel wider on every side: a ray whose segment lies
  // beyond it on some axis cannot reach a voxel of the grid (the walk keeps within rounding of
  // its segment), so it is not walked: the same voxels counted, without the steps of the rays
  // that pass the box (docs/performance.md).
  const Eigen::Array3f lo =
      (f.key_offset.cast<double>() * s - Eigen::Vector3d::Constant(s)).cast<float>().array();
  const Eigen::Array3f hi =
      lo + ((dims.cast<double>() + Eigen::Vector3d::Constant(2.0)) * s).cast<float>().array();
  for (int row = step_y / 2; row < frame.height; row += step_y) {
    const double y = (row + 0.5 - frame.cy_px) / frame.fy_px;
    for (int col = step_x / 2; col < frame.width; col += step_x) {
      const float z = frame.depth_m[static_cast<std::size_t>(row) * frame.width + col];
      if (z > 0.0f && std::isfinite(z)) continue;  // a return
      ++stats_.no_return_rays;
      const double x = (col + 0.5 - frame.cx_px) / frame.fx_px;
      const Eigen::Vector3f dir = (R * Eigen::Vector3d(x, y, 1.0).normalized()).cast<float>();
      const Eigen::Vector3f end = o + dir * static_cast<float>(range_m);
      if ((o.array().max(end.array()) < lo).any() || (o.array().min(end.array()) > hi).any())
        continue;
      bool entered = false;
      detail::walkOctoRay(f, o, end, [&](int kx, int ky, int kz) {
        const int ix = kx - f.key_offset.x(), iy = ky - f.key_offset.y(), iz = kz - f.key_offset.z();
        if (ix < 0 || iy < 0 || iz < 0 || ix >= dims.x() || iy >= dims.y() || iz >= dims.z())
          return !entered;  // before the box, go on; after it, stop
        entered = true;
        const std::int64_t i = grid.index(ix, iy, iz);
        const auto st = static_cast<VoxelState>(state[i]);
        if (st == VoxelState::Occupied) return false;  // the map holds a surface here: stop
        if (st == VoxelState::Unknown && free_stamp_[i] != stamp) {
          free_stamp_[i] = stamp;
          grid.addNoReturnFrame(i);
          ++stats_.no_return_voxels;
        }
        return true;
      });
    }
  }
}

void MapUpdater::integrate(VoxelGrid& grid, const PointCloudFrame& cloud) {
  if (!cloud.origin_m.allFinite())
    throw InputError("point cloud: origin_m = " + formatValue(cloud.origin_m) + ": must be finite");
  if (!(cloud.max_range_m > 0) || !std::isfinite(cloud.max_range_m))
    throw InputError("point cloud: max_range_m = " + formatValue(cloud.max_range_m) + ": must be > 0");
  const double safe = safeRadiusM(grid.voxelSize());
  points_.clear();
  points_.reserve(cloud.points_m.size());
  for (const auto& p : cloud.points_m)
    if (p.allFinite()) points_.push_back(pullIn(cloud.origin_m, p.cast<double>(), safe).cast<float>());
  integratePoints(grid, cloud.origin_m, cloud.max_range_m);
}

void MapUpdater::integratePoints(VoxelGrid& grid, const Eigen::Vector3d& origin_m, double max_range_m) {
  stats_ = IntegrationStats{};
  const double safe = safeRadiusM(grid.voxelSize());
  const Box& box = grid.box();
  const double from_box = (origin_m - origin_m.cwiseMax(box.min_m).cwiseMin(box.max_m)).norm();
  if (from_box > 0.25 * safe)
    throw InputError("sensor origin " + formatValue(origin_m) + " is " + formatValue(from_box) +
                     " m from the map's box: more than 2^16 voxels (" + formatValue(0.25 * safe) +
                     " m) cannot be integrated (wrong pose or wrong map?)");
  max_range_m = std::min(max_range_m, 0.25 * safe);  // the moved far points stay beyond it
  const std::size_t nvox = static_cast<std::size_t>(grid.size());
  if (endpoint_stamp_.size() != nvox) {
    endpoint_stamp_.assign(nvox, 0);
    endpoint_pos_.assign(nvox, 0);
    free_stamp_.assign(nvox, 0);
    occupied_stamp_.assign(nvox, 0);
    frame_stamp_ = 0;
  }
  if (++frame_stamp_ == 0) {
    std::fill(endpoint_stamp_.begin(), endpoint_stamp_.end(), 0);
    std::fill(free_stamp_.begin(), free_stamp_.end(), 0);
    std::fill(occupied_stamp_.begin(), occupied_stamp_.end(), 0);
    frame_stamp_ = 1;
  }
  const std::uint32_t stamp = frame_stamp_;
  const detail::DdaFrame f(grid);
  const Eigen::Vector3i dims = grid.dims();
  auto gridIndex = [&](int kx, int ky, int kz) -> std::int64_t {
    const int ix = kx - f.key_offset.x(), iy = ky - f.key_offset.y(), iz = kz - f.key_offset.z();
    if (ix < 0 || iy < 0 || iz < 0 || ix >= dims.x() || iy >= dims.y() || iz >= dims.z()) return -1;
    return grid.index(ix, iy, iz);
  };

  // 1. Discretise end points (OcTree::computeDiscreteUpdate), keeping first-seen order.
  endpoint_keys_.clear();
  endpoint_sum_.clear();
  endpoint_count_.clear();
  outside_keys_.clear();
  for (const auto& p : points_) {
    const Eigen::Vector3f q = f.aligned ? p : f.toFrame(p.cast<double>());
    const Eigen::Vector3i k(f.keyOf(q.x()), f.keyOf(q.y()), f.keyOf(q.z()));
    const std::int64_t i = gridIndex(k.x(), k.y(), k.z());
    if (i >= 0) {
      if (endpoint_stamp_[i] == stamp) {
        const auto e = static_cast<std::size_t>(endpoint_pos_[i]);
        endpoint_sum_[e] += p;
        ++endpoint_count_[e];
        continue;
      }
      endpoint_stamp_[i] = stamp;
      endpoint_pos_[i] = static_cast<std::int32_t>(endpoint_keys_.size());
      endpoint_keys_.push_back(k);
      endpoint_sum_.push_back(p);
      endpoint_count_.push_back(1);
    } else {
      outside_keys_.push_back(packKey(k));
    }
  }
  // The distinct ones, in first-seen order, through an open-addressing set (most of a frame's
  // points beyond the box fall on a few hundred voxels; sorting them cost more than their rays).
  int bits = 4;
  while ((std::size_t{1} << bits) < 2 * outside_keys_.size()) ++bits;
  const std::size_t slots = std::size_t{1} << bits;
  outside_set_.assign(slots, kNoKey);
  const int shift = 64 - bits;
  for (std::uint64_t p : outside_keys_) {
    std::size_t h = static_cast<std::size_t>((p * 0x9E3779B97F4A7C15ull) >> shift);
    while (outside_set_[h] != kNoKey && outside_set_[h] != p) h = (h + 1) & (slots - 1);
    if (outside_set_[h] == p) continue;
    outside_set_[h] = p;
    endpoint_keys_.push_back(unpackKey(p));
  }
  stats_.endpoints = static_cast<std::int64_t>(endpoint_keys_.size());

  // 2. Rays (OcTree::computeUpdate without a bounding box).
  free_list_.clear();
  occupied_list_.clear();
  const Eigen::Vector3f o = f.toFrame(origin_m);
  auto markFree = [&](int kx, int ky, int kz) {
    const std::int64_t i = gridIndex(kx, ky, kz);
    if (i >= 0 && free_stamp_[i] != stamp) {
      free_stamp_[i] = stamp;
      free_list_.push_back(i);
    }
    return true;
  };
  // The surface rule (MapOptions::protect_surface): a ray carves an occupied voxel that holds a
  // surface estimate only when it passes within s/4 of the voxel's centre (and, with
  // core_at_surface_point and the voxel confirmed, of its surface point; confirmed: the latch of
  // spaced_misses, without it at the upper clamp) and ends more than protect_distance from it.
  const bool protect = map_.protect_surface;
  const bool at_point = map_.core_at_surface_point;
  const bool spaced = protect && map_.spaced_misses;
  const Eigen::Vector3f to_frame = f.shift_m.cast<float>();  // world -> frame
  const float core_sq = static_cast<float>(0.0625 * f.res * f.res);  // (s / 4)^2
  const float far_sq = static_cast<float>(map_.protectDistanceM() * map_.protectDistanceM());
  Eigen::Vector3f ray_end = o, ray_dir = Eigen::Vector3f::Zero();
  bool ray_has_end = false;
  auto carves = [&](std::int64_t i, int kx, int ky, int kz) {
    const std::int32_t slot = grid.slot(i);
    if (slot < 0 || grid.state(i) != VoxelState::Occupied) return true;
    const Eigen::Vector3f v(static_cast<float>(f.keyToCoord(kx)), static_cast<float>(f.keyToCoord(ky)),
                            static_cast<float>(f.keyToCoord(kz)));
    const Eigen::Vector3f ov = v - o;
    const float along = ov.dot(ray_dir);
    if ((ov - along * ray_dir).squaredNorm() >= core_sq) return false;  // clips an edge or corner
    const bool confirmed = spaced ? grid.surfaceConfirmed(slot) : grid.logOdds(i) >= clamp_max_;
    if (at_point && confirmed) {  // ... and where it was seen (NaN: not)
      const Eigen::Vector3f op = grid.surfacePoint(slot) - to_frame - o;
      if (!((op - op.dot(ray_dir) * ray_dir).squaredNorm() < core_sq)) return false;
    }
    return !ray_has_end || (ray_end - v).squaredNorm() > far_sq;         // the same surface, grazed
  };
  auto markFreeProtected = [&](int kx, int ky, int kz) {
    const std::int64_t i = gridIndex(kx, ky, kz);
    if (i >= 0 && free_stamp_[i] != stamp) {
      if (!carves(i, kx, ky, kz)) {
        ++stats_.protected_misses;
        return true;
      }
      free_stamp_[i] = stamp;
      free_list_.push_back(i);
    }
    return true;
  };
  auto walk = [&](const Eigen::Vector3f& end, bool has_end) {
    if (!protect) return detail::walkOctoRay(f, o, end, markFree);
    ray_end = end;
    ray_has_end = has_end;
    ray_dir = end - o;
    const float len = ray_dir.norm();
    if (len > 0) ray_dir /= len;
    return detail::walkOctoRay(f, o, end, markFreeProtected);
  };
  for (const auto& k : endpoint_keys_) {
    const Eigen::Vector3f c(static_cast<float>(f.keyToCoord(k.x())), static_cast<float>(f.keyToCoord(k.y())),
                            static_cast<float>(f.keyToCoord(k.z())));
    const Eigen::Vector3f d = c - o;
    const double range = std::sqrt(static_cast<double>(d.x() * d.x() + d.y() * d.y() + d.z() * d.z()));
    if (range <= max_range_m) {
      walk(c, true);
      const std::int64_t i = gridIndex(k.x(), k.y(), k.z());
      if (i >= 0 && occupied_stamp_[i] != stamp) {
        occupied_stamp_[i] = stamp;
        occupied_list_.push_back(i);
      }
    } else {
      Eigen::Vector3f dir = d;
      if (range > 0) dir /= static_cast<float>(range);
      const Eigen::Vector3f new_end = o + dir * static_cast<float>(max_range_m);
      walk(new_end, false);
    }
  }

  // 3. Log-odds updates, each voxel once; occupied wins over free. With spaced_misses a confirmed
  // voxel takes a miss only from a camera at least s from the one of its last applied miss (a
  // NaN camera, none yet, compares false). A voxel that is no longer occupied is not confirmed
  // and has no last miss.
  const Eigen::Vector3f camera = origin_m.cast<float>();
  const auto spacing_sq = static_cast<float>(f.res * f.res);
  for (std::int64_t i : free_list_) {
    if (occupied_stamp_[i] == stamp) continue;
    float l = grid.logOdds(i);
    if (grid.state(i) != VoxelState::Unknown && l <= clamp_min_) continue;
    const std::int32_t s = grid.state(i) == VoxelState::Occupied ? grid.slot(i) : -1;
    if (spaced && s >= 0 && grid.surfaceConfirmed(s)) {
      if ((grid.lastMissCamera(s) - camera).squaredNorm() < spacing_sq) {
        ++stats_.spaced_misses;
        continue;
      }
      grid.setLastMissCamera(s, camera);
    }
    l += miss_log_odds_;
    if (l < clamp_min_) l = clamp_min_;
    if (l > clamp_max_) l = clamp_max_;
    grid.setLogOdds(i, l);
    if (s >= 0 && grid.state(i) != VoxelState::Occupied) grid.clearSurfaceConfirmed(s);
    ++stats_.free_updates;
  }
  for (std::int64_t i : occupied_list_) {
    float l = grid.logOdds(i);
    if (!(grid.state(i) != VoxelState::Unknown && l >= clamp_max_)) {
      l += hit_log_odds_;
      if (l < clamp_min_) l = clamp_min_;
      if (l > clamp_max_) l = clamp_max_;
      grid.setLogOdds(i, l);
    }
    ++stats_.occupied_updates;
  }

  // 4. Surface estimates of the voxels hit and occupied, and where in them the hits lay.
  for (std::int64_t i : occupied_list_)
    if (grid.state(i) == VoxelState::Occupied) {
      updateSurface(grid, i, origin_m);
      const auto e = static_cast<std::size_t>(endpoint_pos_[i]);
      grid.setSurfacePoint(grid.slot(i), endpoint_sum_[e] / static_cast<float>(endpoint_count_[e]));
      if (grid.logOdds(i) >= clamp_max_) grid.setSurfaceConfirmed(grid.slot(i));
    }
}

void MapUpdater::updateSurface(VoxelGrid& grid, std::int64_t i, const Eigen::Vector3d& c_k) {
  const std::int32_t s = grid.ensureSlot(i);
  const Eigen::Vector3d x = grid.center(i);
  const int nv = grid.numViews(s);
  infos_.clear();
  infos_.push_back(grid.information(s));
  if (nv == 0) {
    infos_.push_back(singleViewInformation(x, c_k, depth_model_));
  } else {
    for (int k = 0; k < nv; ++k)
      infos_.push_back(pairInformation(x, grid.view(s, k).cast<double>(), c_k, depth_model_));
  }
  const CiResult r = fuseCovarianceIntersectionInfo(infos_);
  grid.setCovariance(s, r.covariance);
  ++stats_.surface_updates;
  if (r.refined) ++stats_.ci_refined;
  if (nv < grid.maxViews()) {
    const Eigen::Vector3f c = c_k.cast<float>();
    bool far = true;
    for (int k = 0; k < nv && far; ++k)
      far = (grid.view(s, k) - c).cast<double>().norm() >= grid.voxelSize();
    if (far && grid.addView(s, c)) ++stats_.views_stored;
  }
}

}  // namespace vantage
