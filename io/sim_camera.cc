#include "io/sim_camera.h"

#include <embree3/rtcore.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define VANTAGE_HAS_MXCSR 1
#endif

#include "core/error.h"

namespace vantage::io {
namespace {

// Flush-to-zero and denormals-are-zero on this thread for the guard's lifetime (Embree's
// recommendation for speed), restored afterwards.
class DenormalGuard {
 public:
  DenormalGuard() {
#ifdef VANTAGE_HAS_MXCSR
    saved_ = _mm_getcsr();
    _mm_setcsr(saved_ | 0x8040u);  // FTZ (bit 15) | DAZ (bit 6)
#endif
  }
  ~DenormalGuard() {
#ifdef VANTAGE_HAS_MXCSR
    _mm_setcsr(saved_);
#endif
  }
  DenormalGuard(const DenormalGuard&) = delete;
  DenormalGuard& operator=(const DenormalGuard&) = delete;

 private:
  unsigned int saved_ = 0;
};

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0)) {  // degenerate triangle: nearest of its edges' end points
    const double da = (p - a).squaredNorm(), db = (p - b).squaredNorm(), dc = (p - c).squaredNorm();
    return da <= db && da <= dc ? a : (db <= dc ? b : c);
  }
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;
}

}  // namespace

struct DepthRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  unsigned mesh_geom = RTC_INVALID_GEOMETRY_ID;
  std::vector<Eigen::Vector3d> vertices;  // copies for the exact distance query
  std::vector<Eigen::Vector3i> triangles;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  struct DistanceQuery {
    const Impl* impl;
    Eigen::Vector3d p;
    double best_sq;
  };

  static bool distanceCallback(RTCPointQueryFunctionArguments* args) {
    auto* q = static_cast<DistanceQuery*>(args->userPtr);
    if (args->geomID != q->impl->mesh_geom) return false;
    const Eigen::Vector3i& t = q->impl->triangles[args->primID];
    const auto& v = q->impl->vertices;
    const Eigen::Vector3d c = closestPointOnTriangle(q->p, v[t.x()], v[t.y()], v[t.z()]);
    const double d_sq = (c - q->p).squaredNorm();
    if (!(d_sq < q->best_sq)) return false;
    q->best_sq = d_sq;
    // Shrink the search radius (float, rounded up so that no closer triangle is cut off).
    args->query->radius = std::nextafter(static_cast<float>(std::sqrt(d_sq)) * (1.0f + 1e-6f),
                                         std::numeric_limits<float>::infinity());
    return true;
  }
};

namespace {

void attachTriangles(RTCDevice device, RTCScene scene, const std::vector<Eigen::Vector3f>& vertices,
                     const std::vector<Eigen::Vector3i>& triangles, unsigned* id) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), vertices.size()));
  auto* ix = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                            3 * sizeof(unsigned), triangles.size()));
  if (!v || !ix) {
    rtcReleaseGeometry(geom);
    throw Error("simulated camera: Embree could not allocate the mesh buffers");
  }
  for (std::size_t i = 0; i < vertices.size(); ++i)
    for (int a = 0; a < 3; ++a) v[3 * i + a] = vertices[i][a];
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int a = 0; a < 3; ++a) ix[3 * i + a] = static_cast<unsigned>(triangles[i][a]);
  rtcCommitGeometry(geom);
  *id = rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
}

}  // namespace

DepthRenderer::DepthRenderer(const TriangleMesh& mesh, bool ground_plane) : impl_(new Impl) {
  const std::int64_t n = static_cast<std::int64_t>(mesh.vertices_m.size());
  for (std::size_t i = 0; i < mesh.vertices_m.size(); ++i)
    if (!mesh.vertices_m[i].allFinite())
      throw InputError("simulated camera: mesh vertex " + std::to_string(i) + " has a non-finite coordinate");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int a = 0; a < 3; ++a)
      if (mesh.triangles[t][a] < 0 || mesh.triangles[t][a] >= n)
        throw InputError("simulated camera: mesh triangle " + std::to_string(t) + " uses vertex index " +
                         std::to_string(mesh.triangles[t][a]) + ", but the mesh has " + std::to_string(n) +
                         " vertices");

  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw Error("simulated camera: Embree device creation failed");
  impl_->scene = rtcNewScene(impl_->device);
  // Robust traversal and intersection: without it, rare rays pass between two triangles that
  // share an edge and see through a closed mesh (a default `simulate` of a generated 48-sided
  // silo carved a line of 25 voxels free inside it; docs/performance.md).
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  impl_->vertices.reserve(mesh.vertices_m.size());
  for (const auto& v : mesh.vertices_m) impl_->vertices.push_back(v.cast<double>());
  impl_->triangles = mesh.triangles;
  if (!mesh.triangles.empty())
    attachTriangles(impl_->device, impl_->scene, mesh.vertices_m, mesh.triangles, &impl_->mesh_geom);
  if (ground_plane) {
    Eigen::Vector3f lo(-1, -1, 0), hi(1, 1, 0);
    if (!mesh.vertices_m.empty()) {
      lo = mesh.boundsMin();
      hi = mesh.boundsMax();
    }
    constexpr float kMargin = 1e4f;
    const std::vector<Eigen::Vector3f> gv = {{lo.x() - kMargin, lo.y() - kMargin, 0.f},
                                             {hi.x() + kMargin, lo.y() - kMargin, 0.f},
                                             {hi.x() + kMargin, hi.y() + kMargin, 0.f},
                                             {lo.x() - kMargin, hi.y() + kMargin, 0.f}};
    const std::vector<Eigen::Vector3i> gt = {{0, 1, 2}, {0, 2, 3}};
    unsigned ground_id = 0;
    attachTriangles(impl_->device, impl_->scene, gv, gt, &ground_id);
  }
  rtcCommitScene(impl_->scene);
  if (rtcGetDeviceError(impl_->device) != RTC_ERROR_NONE)
    throw Error("simulated camera: Embree failed to build the scene");
}

DepthRenderer::~DepthRenderer() = default;

int DepthRenderer::numTriangles() const { return static_cast<int>(impl_->triangles.size()); }

DepthFrame DepthRenderer::render(const Pose& pose, const CameraOptions& camera, int size_px,
                                 std::uint64_t noise_seed) const {
  camera.validate();
  requireRange("render size_px", size_px, 1, 8192);
  requireFinite("render pose.position_m", pose.position_m);
  requireFinite("render pose.yaw_rad", pose.yaw_rad);
  requireFinite("render pose.pitch_rad", pose.pitch_rad);
  DenormalGuard denormals;

  DepthFrame frame;
  frame.width = frame.height = size_px;
  frame.fx_px = frame.fy_px = camera.focalPx(size_px);
  frame.cx_px = frame.cy_px = 0.5 * size_px;
  frame.T_world_camera = worldFromCamera(pose);
  frame.max_range_m = camera.max_range_m;
  frame.depth_m.assign(static_cast<std::size_t>(size_px) * size_px, 0.0f);

  const Eigen::Matrix3f r = frame.T_world_camera.linear().cast<float>();
  const Eigen::Vector3f org = pose.position_m.cast<float>();
  // Normalised image coordinates of the pixel centres (the same for rows and columns).
  std::vector<float> uv(static_cast<std::size_t>(size_px));
  for (int i = 0; i < size_px; ++i) uv[static_cast<std::size_t>(i)] = static_cast<float>((i + 0.5 - frame.cx_px) / frame.fx_px);
  const float max_range = static_cast<float>(camera.max_range_m);

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;

  // 4 x 4 pixel tiles, one 16-ray packet each. The camera-frame direction (u, v, 1) is not
  // normalised, so the hit distance t is the z-depth; tfar = range / |(u, v, 1)|.
  RTCRayHit16 rays;
  int valid[16];
  for (int r0 = 0; r0 < size_px; r0 += 4) {
    for (int c0 = 0; c0 < size_px; c0 += 4) {
      for (int k = 0; k < 16; ++k) {
        const int row = r0 + k / 4, col = c0 + k % 4;
        const bool inside = row < size_px && col < size_px;
        valid[k] = inside ? -1 : 0;
        const float u = inside ? uv[static_cast<std::size_t>(col)] : 0.0f;
        const float v = inside ? uv[static_cast<std::size_t>(row)] : 0.0f;
        const Eigen::Vector3f d = r.col(0) * u + r.col(1) * v + r.col(2);
        rays.ray.org_x[k] = org.x();
        rays.ray.org_y[k] = org.y();
        rays.ray.org_z[k] = org.z();
        rays.ray.dir_x[k] = d.x();
        rays.ray.dir_y[k] = d.y();
        rays.ray.dir_z[k] = d.z();
        rays.ray.tnear[k] = 0.0f;
        rays.ray.tfar[k] = max_range / std::sqrt(u * u + v * v + 1.0f);
        rays.ray.time[k] = 0.0f;
        rays.ray.mask[k] = 0xFFFFFFFFu;
        rays.ray.id[k] = static_cast<unsigned>(k);
        rays.ray.flags[k] = 0;
        rays.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rays.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, impl_->scene, &context, &rays);
      for (int k = 0; k < 16; ++k) {
        if (!valid[k] || rays.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
        const int row = r0 + k / 4, col = c0 + k % 4;
        frame.depth_m[static_cast<std::size_t>(row) * size_px + col] = rays.ray.tfar[k];
      }
    }
  }

  if (camera.depth_noise && camera.depth_noise_coeff_per_m > 0) {
    std::mt19937_64 rng(noise_seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (float& d : frame.depth_m) {
      if (d <= 0) continue;
      const double z = d;
      const double noisy = z + camera.depth_noise_coeff_per_m * z * z * normal(rng);
      d = static_cast<float>(noisy > 1e-3 ? noisy : 1e-3);
    }
  }
  return frame;
}

double DepthRenderer::distanceToMesh(const Eigen::Vector3d& p) const {
  if (impl_->triangles.empty()) return std::numeric_limits<double>::infinity();
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  query.radius = std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  Impl::DistanceQuery q{impl_.get(), p, std::numeric_limits<double>::infinity()};
  rtcPointQuery(impl_->scene, &query, &context, &Impl::distanceCallback, &q);
  return std::sqrt(q.best_sq);
}

bool DepthRenderer::enclosedByMesh(const Eigen::Vector3d& p) const {
  if (impl_->triangles.empty()) return false;
  std::vector<Eigen::Vector3d> dirs{Eigen::Vector3d::UnitZ()};
  for (int elevation = 0; elevation < 2; ++elevation)
    for (int k = 0; k < 8; ++k) {
      const double a = k * kPi / 4.0, e = elevation * kPi / 4.0;
      dirs.emplace_back(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    }
  for (const Eigen::Vector3d& d : dirs) {
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(p.x());
    rh.ray.org_y = static_cast<float>(p.y());
    rh.ray.org_z = static_cast<float>(p.z());
    rh.ray.dir_x = static_cast<float>(d.x());
    rh.ray.dir_y = static_cast<float>(d.y());
    rh.ray.dir_z = static_cast<float>(d.z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.time = 0.0f;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(impl_->scene, &context, &rh);
    if (rh.hit.geomID != impl_->mesh_geom) return false;  // open to the sky or the ground plane
  }
  return true;
}

}  // namespace vantage::io
