#include "core/reference_gain.h"

#include "core/error.h"
#include "core/gain_model.h"
#include "core/gain_policies.h"
#include "core/gain_walk.h"

namespace vantage {

ReferenceSideData makeReferenceSideData(const VoxelGrid& grid) {
  const detail::DdaFrame f(grid);
  if (!f.aligned)
    throw InputError("reference gain: the map box min corner " + formatValue(grid.origin()) +
                     " must be a multiple of the voxel size " + formatValue(grid.voxelSize()) + " m");
  ReferenceSideData side;
  side.key_min = f.key_offset;
  side.key_max = f.key_offset + grid.dims() - Eigen::Vector3i::Ones();
  side.sigma_max_sq_m2 = grid.options().sigma_max_sq_m2;
  side.occupied_threshold_log_odds = grid.occupiedThresholdLogOdds();
  octomap::OcTree keyer(grid.voxelSize());
  auto keyOf = [&](std::int64_t i, octomap::OcTreeKey& key) {
    const Eigen::Vector3d c = grid.center(i);
    return keyer.coordToKeyChecked(
        octomap::point3d(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())), key);
  };
  for (std::int32_t s = 0; s < grid.numSlots(); ++s) {
    octomap::OcTreeKey key;
    if (!keyOf(grid.slotVoxel(s), key)) continue;
    ReferenceSideData::Surface& surf = side.surfaces[key];
    const double* info = &grid.surfaceInformationArray()[kInformationEigenSize * static_cast<std::size_t>(s)];
    std::copy(info, info + kInformationEigenSize, surf.information.begin());
    for (int k = 0; k < grid.numViews(s); ++k) surf.views.push_back(grid.view(s, k));
  }
  for (std::int64_t i = 0; i < grid.size(); ++i) {
    octomap::OcTreeKey key;
    if (grid.noReturnFrames(i) != 0 && keyOf(i, key)) side.no_return_frames[key] = grid.noReturnFrames(i);
  }
  return side;
}

ReferenceGain::ReferenceGain(const GainOptions& gain, const CameraOptions& camera, const MapOptions& map)
    : gain_(gain), camera_(camera), map_(map) {
  gain_.validate();
  camera_.validate();
  map_.validate();
  depth_ = detail::depthModelOf(camera_, map_);
  rays_ = gainRayDirections(gain_.rays_per_axis, camera_.fov_deg);
}

namespace {

// An OcTree voxel as a policy sample (gain_policies.h): the node is searched eagerly (its state),
// the KeySet and the surface hash map lazily, as the dense engine does with its arrays.
struct TreeSample {
  const ReferenceSideData* side = nullptr;
  octomap::KeySet* visited = nullptr;
  octomap::OcTreeKey okey;
  int key[3] = {0, 0, 0};
  double res = 0.5;
  VoxelState st = VoxelState::Unknown;
  float l = 0.0f;
  mutable const ReferenceSideData::Surface* surface = nullptr;
  mutable bool looked_up = false;

  VoxelState state() const { return st; }
  float logOdds() const { return l; }
  bool firstVisit() { return visited->insert(okey).second; }
  Eigen::Vector3d center() const {  // (k + 0.5) s: the arithmetic of OcTree::keyToCoord
    return Eigen::Vector3d((key[0] + 0.5) * res, (key[1] + 0.5) * res, (key[2] + 0.5) * res);
  }
  const ReferenceSideData::Surface* surf() const {
    if (!looked_up && st == VoxelState::Occupied) {
      const auto it = side->surfaces.find(okey);
      surface = it == side->surfaces.end() ? nullptr : &it->second;
      looked_up = true;
    }
    return surface;
  }
  const double* information() const { return surf() ? surf()->information.data() : nullptr; }
  const Eigen::Vector3f* views() const { return surf() ? surf()->views.data() : nullptr; }
  int numViews() const { return surf() ? static_cast<int>(surf()->views.size()) : 0; }
  int noReturnFrames() const {
    const auto it = side->no_return_frames.find(okey);
    return it == side->no_return_frames.end() ? 0 : it->second;
  }
};

template <class Policy>
double treeFrameGain(const octomap::OcTree& tree, const ReferenceSideData& side, const Policy& policy,
                     const std::vector<Eigen::Vector3d>& rays, double r_max, const Pose& view,
                     std::int64_t* steps) {
  const Eigen::Matrix3d R = rotationWorldCamera(view.yaw_rad, view.pitch_rad);
  const Eigen::Vector3f of = view.position_m.cast<float>();
  const octomap::point3d o(of.x(), of.y(), of.z());
  const int kmax = 32768;  // OcTree tree_max_val at depth 16
  octomap::KeySet visited;
  octomap::KeyRay ray_keys;
  typename Policy::Frame frame;
  frame.view_m = view.position_m;
  TreeSample s;
  s.side = &side;
  s.visited = &visited;
  s.res = tree.getResolution();
  for (const auto& d : rays) {
    const Eigen::Vector3f dir = (R * d).cast<float>();
    const octomap::point3d e = o + octomap::point3d(dir.x(), dir.y(), dir.z()) * static_cast<float>(r_max);
    typename Policy::Ray ray;
    policy.beginRay(ray);
    if (tree.computeRayKeys(o, e, ray_keys)) {
      bool entered = false;
      for (const octomap::OcTreeKey& key : ray_keys) {
        const int kx = static_cast<int>(key[0]) - kmax, ky = static_cast<int>(key[1]) - kmax,
                  kz = static_cast<int>(key[2]) - kmax;
        if (kx < side.key_min.x() || ky < side.key_min.y() || kz < side.key_min.z() ||
            kx > side.key_max.x() || ky > side.key_max.y() || kz > side.key_max.z()) {
          if (entered) break;
          continue;
        }
        entered = true;
        ++*steps;
        const octomap::OcTreeNode* node = tree.search(key);
        s.okey = key;
        s.key[0] = kx;
        s.key[1] = ky;
        s.key[2] = kz;
        s.looked_up = false;
        s.surface = nullptr;
        if (node == nullptr) {
          s.st = VoxelState::Unknown;
          s.l = 0.0f;
        } else {
          s.l = node->getLogOdds();
          s.st = s.l > side.occupied_threshold_log_odds ? VoxelState::Occupied : VoxelState::Free;
        }
        if (!policy.visit(s, ray, frame)) break;
      }
    }
    policy.endRay(ray, frame);
  }
  return policy.value(frame);
}

}  // namespace

double ReferenceGain::frameGain(const octomap::OcTree& tree, const ReferenceSideData& side,
                                const Pose& view) const {
  if (std::abs(tree.getResolution() - map_.voxel_size_m) > 1e-12)
    throw InputError("reference gain: octree resolution " + formatValue(tree.getResolution()) +
                     " m differs from map.voxel_size_m " + formatValue(map_.voxel_size_m));
  detail::PolicyParams p = detail::policyParams(gain_, depth_);
  p.rank_one_ci = false;  // the general closed form on formed matrices: a cross-check of the dense one
  double value = 0;
  detail::withPolicy(gain_.model, p, [&](auto policy) {
    value = treeFrameGain(tree, side, policy, rays_, camera_.max_range_m, view, &voxel_steps_);
  });
  return value;
}

double referenceFrameGain(const octomap::OcTree& tree, const ReferenceSideData& side,
                          const GainOptions& gain, const CameraOptions& camera, const MapOptions& map,
                          const Pose& view) {
  return ReferenceGain(gain, camera, map).frameGain(tree, side, view);
}

}  // namespace vantage
