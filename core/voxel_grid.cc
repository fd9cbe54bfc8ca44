#include "core/voxel_grid.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/rank_one_ci.h"

namespace vantage {

double physicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

VoxelGrid::VoxelGrid(const Box& box, const MapOptions& options, GridAlignment alignment)
    : box_(box), options_(options), voxel_size_m_(options.voxel_size_m), origin_(box.min_m),
      alignment_(alignment != GridAlignment::FromOptions ? alignment
                 : options.octomap_lattice                ? GridAlignment::OctoMapLattice
                                                          : GridAlignment::BoxCorner) {
  options_.octomap_lattice = alignment_ == GridAlignment::OctoMapLattice;
  if (!box.min_m.allFinite() || !box.max_m.allFinite())
    throw InputError("map box must be finite, got " + formatValue(box.min_m) + " .. " +
                     formatValue(box.max_m));
  if (!(voxel_size_m_ > 0)) throw InputError("map voxel size must be > 0");
  const Eigen::Vector3d extent = box.size();
  for (int a = 0; a < 3; ++a) {
    if (!(extent[a] >= voxel_size_m_)) {
      const char* axis = a == 0 ? "x" : a == 1 ? "y" : "z";
      throw InputError(std::string("map box is ") + formatValue(extent[a]) + " m along " + axis +
                       ": it must be at least one voxel (" + formatValue(voxel_size_m_) + " m)");
    }
  }
  if (alignment_ == GridAlignment::OctoMapLattice)
    for (int a = 0; a < 3; ++a) {
      // A corner within rounding of a lattice plane (0.1 m voxels, -14.3 m) stays as given.
      const double q = box.min_m[a] / voxel_size_m_;
      if (std::abs(q - std::round(q)) >= 1e-6) origin_[a] = std::floor(q) * voxel_size_m_;
    }
  const Eigen::Vector3d covered = box.max_m - origin_;  // what the voxels must cover
  const double max_cells = 2.0e9;
  const Eigen::Vector3d cells = (covered / voxel_size_m_).array().ceil();
  if (cells.prod() > max_cells)
    throw InputError("map box " + formatValue(extent) + " m at " + formatValue(voxel_size_m_) +
                     " m voxels has " + formatValue(cells.prod()) + " voxels: at most 2e9");
  // Refused before any allocation when the planner's arrays would not fit in this machine's memory.
  const double need = cells.prod() * kPlannerBytesPerVoxel;
  const double have = physicalMemoryBytes();
  if (have > 0 && need > have)
    throw InputError("map box " + formatValue(extent) + " m at " + formatValue(voxel_size_m_) + " m voxels has " +
                     formatValue(cells.prod()) + " voxels: at about " + formatValue(kPlannerBytesPerVoxel) +
                     " bytes per voxel Vantage would need " + formatValue(need / 1e9) + " GB, more than this machine's " +
                     formatValue(have / 1e9) + " GB of memory; give a larger map.voxel_size_m or a smaller box");
  // A box edge that is a whole number of voxels (within rounding) gets exactly that many.
  auto count = [&](int a) {
    const double q = covered[a] / voxel_size_m_;
    const double r = std::round(q);
    return static_cast<int>(std::abs(q - r) < 1e-6 ? r : std::ceil(q));
  };
  nx_ = count(0);
  ny_ = count(1);
  nz_ = count(2);
  max_views_ = options.max_views_per_voxel;
  ground_layer_ = static_cast<int>(std::floor((0.0 - origin_.z()) / voxel_size_m_));
  threshold_log_odds_ = logit(options.occupancy_threshold);
  const std::int64_t n = size();
  log_odds_.assign(n, 0.0f);
  state_.assign(n, static_cast<std::uint8_t>(VoxelState::Unknown));
  surface_slot_.assign(n, -1);
  no_return_.assign(n, 0);
}

Eigen::Matrix3d VoxelGrid::covariance(std::int32_t s) const {
  const double* c = &covariance_[6 * static_cast<std::size_t>(s)];
  Eigen::Matrix3d m;
  m << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
  return m;
}

Eigen::Matrix3d VoxelGrid::information(std::int32_t s) const {
  return informationMatrix(&surface_information_[kInformationEigenSize * static_cast<std::size_t>(s)]);
}

void VoxelGrid::updateInformation(std::int32_t s) {
  informationEigen(covariance(s), &surface_information_[kInformationEigenSize * static_cast<std::size_t>(s)]);
}

void VoxelGrid::setLogOdds(std::int64_t i, float l) {
  const auto st = static_cast<std::uint8_t>(l > threshold_log_odds_ ? VoxelState::Occupied : VoxelState::Free);
  if (state_[i] != st) {
    ++stamp_.revision;
    ++stamp_.occupancy_revision;
  } else if (!(log_odds_[i] == l)) {
    ++stamp_.occupancy_revision;
  }
  log_odds_[i] = l;
  state_[i] = st;
}

std::int32_t VoxelGrid::ensureSlot(std::int64_t i) {
  if (surface_slot_[i] >= 0) return surface_slot_[i];
  const auto s = static_cast<std::int32_t>(slot_voxel_.size());
  surface_slot_[i] = s;
  slot_voxel_.push_back(i);
  const double v = options_.sigma_max_sq_m2;
  covariance_.insert(covariance_.end(), {v, 0.0, 0.0, v, 0.0, v});
  surface_information_.resize(surface_information_.size() + kInformationEigenSize);
  informationEigenIsotropic(v, &surface_information_[kInformationEigenSize * static_cast<std::size_t>(s)]);
  num_views_.push_back(0);
  views_.resize(views_.size() + max_views_, Eigen::Vector3f::Zero());
  surface_point_.push_back(center(i).cast<float>());
  confirmed_.push_back(0);
  miss_camera_.push_back(noMissCamera());
  return s;
}

void VoxelGrid::setCovariance(std::int32_t s, const Eigen::Matrix3d& c) {
  double* d = &covariance_[6 * static_cast<std::size_t>(s)];
  d[0] = c(0, 0);
  d[1] = 0.5 * (c(0, 1) + c(1, 0));
  d[2] = 0.5 * (c(0, 2) + c(2, 0));
  d[3] = c(1, 1);
  d[4] = 0.5 * (c(1, 2) + c(2, 1));
  d[5] = c(2, 2);
  updateInformation(s);
}

void VoxelGrid::clearSurfaceConfirmed(std::int32_t s) {
  confirmed_[s] = 0;
  miss_camera_[s] = noMissCamera();
}

bool VoxelGrid::addView(std::int32_t s, const Eigen::Vector3f& c) {
  const int n = num_views_[s];
  if (n >= max_views_) return false;
  views_[static_cast<std::size_t>(s) * max_views_ + n] = c;
  num_views_[s] = static_cast<std::uint8_t>(n + 1);
  return true;
}

void VoxelGrid::restore(std::vector<float> log_odds, std::vector<std::uint8_t> state,
                        std::vector<std::int64_t> slot_voxel, std::vector<double> covariance,
                        std::vector<std::uint8_t> num_views, std::vector<Eigen::Vector3f> views,
                        std::vector<Eigen::Vector3f> surface_points,
                        std::vector<std::uint8_t> confirmed,
                        std::vector<Eigen::Vector3f> miss_cameras) {
  const std::int64_t n = size();
  const std::size_t slots = slot_voxel.size();
  if (static_cast<std::int64_t>(log_odds.size()) != n || static_cast<std::int64_t>(state.size()) != n)
    throw InputError("map data has " + std::to_string(log_odds.size()) + " voxels, expected " +
                     std::to_string(n));
  if (covariance.size() != 6 * slots || num_views.size() != slots ||
      views.size() != slots * static_cast<std::size_t>(max_views_) ||
      surface_points.size() != slots || confirmed.size() != slots || miss_cameras.size() != slots)
    throw InputError("map surface data is inconsistent with its " + std::to_string(slots) +
                     " surface voxels");
  std::vector<std::int32_t> slot_of(n, -1);
  for (std::size_t s = 0; s < slots; ++s) {
    if (slot_voxel[s] < 0 || slot_voxel[s] >= n || slot_of[slot_voxel[s]] >= 0)
      throw InputError("map surface voxel " + std::to_string(s) + " has an invalid index");
    if (num_views[s] > max_views_)
      throw InputError("map surface voxel " + std::to_string(s) + " stores too many views");
    // Saved states are finite (unused views are zeros); a NaN would not even compare equal.
    const double* c = &covariance[6 * s];
    if (!std::all_of(c, c + 6, [](double v) { return std::isfinite(v); }))
      throw InputError("map surface voxel " + std::to_string(s) + " has a non-finite covariance");
    const auto first_view = views.begin() + static_cast<std::ptrdiff_t>(s * max_views_);
    if (!std::all_of(first_view, first_view + max_views_,
                     [](const Eigen::Vector3f& v) { return v.allFinite(); }))
      throw InputError("map surface voxel " + std::to_string(s) + " has a non-finite stored view");
    if (!surface_points[s].allFinite())
      throw InputError("map surface voxel " + std::to_string(s) +
                       " has a non-finite surface point");
    if (confirmed[s] > 1 ||
        (confirmed[s] == 1 &&
         state[slot_voxel[s]] != static_cast<std::uint8_t>(VoxelState::Occupied)))
      throw InputError("map surface voxel " + std::to_string(s) + " has confirmed flag " +
                       std::to_string(confirmed[s]) + ": must be 0, or 1 on an occupied voxel");
    const Eigen::Vector3f& c_miss = miss_cameras[s];
    if (!c_miss.allFinite() && !isNoMissCamera(c_miss))
      throw InputError("map surface voxel " + std::to_string(s) +
                       " has a last-miss camera that is neither finite nor all NaN (none)");
    if (c_miss.allFinite() && confirmed[s] == 0)
      throw InputError(
          "map surface voxel " + std::to_string(s) +
          " has a last-miss camera but is not confirmed (only a confirmed voxel has one)");
    slot_of[slot_voxel[s]] = static_cast<std::int32_t>(s);
  }
  for (std::int64_t i = 0; i < n; ++i)
    if (state[i] > static_cast<std::uint8_t>(VoxelState::Occupied))
      throw InputError("map voxel " + std::to_string(i) + " has an invalid state");
  log_odds_ = std::move(log_odds);
  state_ = std::move(state);
  surface_slot_ = std::move(slot_of);
  slot_voxel_ = std::move(slot_voxel);
  covariance_ = std::move(covariance);
  num_views_ = std::move(num_views);
  views_ = std::move(views);
  surface_point_ = std::move(surface_points);
  confirmed_ = std::move(confirmed);
  miss_camera_ = std::move(miss_cameras);
  surface_information_.assign(kInformationEigenSize * slots, 0.0);
  for (std::size_t s = 0; s < slots; ++s) updateInformation(static_cast<std::int32_t>(s));
  no_return_.assign(static_cast<std::size_t>(n), 0);
  ++stamp_.revision;
  ++stamp_.occupancy_revision;
}

void VoxelGrid::restoreNoReturnFrames(std::vector<std::uint8_t> counts) {
  if (static_cast<std::int64_t>(counts.size()) != size())
    throw InputError("map no-return counts cover " + std::to_string(counts.size()) + " voxels, expected " +
                     std::to_string(size()));
  no_return_ = std::move(counts);
  ++stamp_.revision;
}

namespace {
// Equal element by element, a NaN camera (none) equal to a NaN camera.
bool sameCameras(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const bool none_a = VoxelGrid::isNoMissCamera(a[k]), none_b = VoxelGrid::isNoMissCamera(b[k]);
    if (none_a != none_b || (!none_a && a[k] != b[k])) return false;
  }
  return true;
}
}  // namespace

bool VoxelGrid::operator==(const VoxelGrid& o) const {
  return nx_ == o.nx_ && ny_ == o.ny_ && nz_ == o.nz_ && origin_ == o.origin_ &&
         voxel_size_m_ == o.voxel_size_m_ && max_views_ == o.max_views_ &&
         log_odds_ == o.log_odds_ && state_ == o.state_ && surface_slot_ == o.surface_slot_ &&
         slot_voxel_ == o.slot_voxel_ && covariance_ == o.covariance_ &&
         num_views_ == o.num_views_ && views_ == o.views_ && surface_point_ == o.surface_point_ &&
         confirmed_ == o.confirmed_ && sameCameras(miss_camera_, o.miss_camera_) &&
         no_return_ == o.no_return_;
}

}  // namespace vantage
