// The only translation unit that includes CGAL (STACK.md: one file takes about a minute).
#include "geometry/hull.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <unordered_map>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include "core/error.h"

namespace vantage::geometry {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point3>;
using SearchTraits = CGAL::Search_traits_3<Kernel>;
using NeighborSearch = CGAL::Orthogonal_k_neighbor_search<SearchTraits>;
using KdTree = NeighborSearch::Tree;

constexpr int kMaxRefineRounds = 6;

// An undirected edge (a, b) of vertex indices as one number.
std::uint64_t edgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}
using TriangleKey = std::array<int, 3>;  // sorted vertex indices
struct TriangleKeyHash {
  std::size_t operator()(const TriangleKey& t) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (const int v : t) h = (h ^ static_cast<std::uint32_t>(v)) * 0x100000001b3ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

// Splits edges whose midpoint lies more than `tolerance` off the offset surface (distance
// `offset` from the points) and moves the new vertex onto it along the edge's normal (the mean of
// its two faces' normals); triangles are re-split 1-to-2, 1-to-3 or 1-to-4 so the mesh stays
// conforming (closed and 2-manifold). A triangle whose centroid is off but no edge midpoint is
// gets its longest edge split. Moving along a shared normal, not towards the nearest point,
// keeps neighbouring new vertices from crossing at creases; steps of |d - offset| never cross
// the offset surface because the distance is 1-Lipschitz.
void refine(const std::vector<Point3>& points, double offset, double tolerance, Hull& hull) {
  const KdTree tree(points.begin(), points.end());
  auto distanceTo = [&](const Eigen::Vector3d& p) {
    NeighborSearch search(tree, Point3(p.x(), p.y(), p.z()), 1);
    return std::sqrt(static_cast<double>(search.begin()->second));
  };
  // Orientation: the signed volume tells whether face normals point outwards.
  double volume6 = 0.0;
  for (const Eigen::Vector3i& t : hull.triangles)
    volume6 += hull.vertices[t[0]].dot(hull.vertices[t[1]].cross(hull.vertices[t[2]]));
  const double outward = volume6 >= 0 ? 1.0 : -1.0;
  auto faceNormal = [&](const Eigen::Vector3i& t) {
    const Eigen::Vector3d n = (hull.vertices[t[1]] - hull.vertices[t[0]])
                                  .cross(hull.vertices[t[2]] - hull.vertices[t[0]]);
    const double norm = n.norm();
    return norm > 0 ? Eigen::Vector3d(outward * n / norm) : Eigen::Vector3d::Zero();
  };
  // Steps along `normal` while they bring the point closer to the offset surface.
  auto march = [&](Eigen::Vector3d p, const Eigen::Vector3d& normal) {
    if (!normal.allFinite()) return p;
    double error = offset - distanceTo(p);
    for (int k = 0; k < 12 && std::abs(error) >= 0.01 * tolerance; ++k) {
      const Eigen::Vector3d q = p + error * normal;
      const double next = offset - distanceTo(q);
      if (!(std::abs(next) < std::abs(error))) break;
      p = q;
      error = next;
    }
    return p;
  };
  // Vertices never move once placed, so an edge's midpoint test and a triangle's centroid test
  // give the same answer in every round: they are asked once. The tables are only looked up,
  // never iterated, so their order cannot change the mesh.
  std::unordered_map<std::uint64_t, bool> midpoint_off;
  std::unordered_map<TriangleKey, bool, TriangleKeyHash> centroid_off;
  auto offSurface = [&](const Eigen::Vector3d& p) { return std::abs(distanceTo(p) - offset) > tolerance; };
  for (int round = 0; round < kMaxRefineRounds; ++round) {
    std::unordered_map<std::uint64_t, Eigen::Vector3d> edge_normal;
    edge_normal.reserve(2 * hull.triangles.size());
    for (const Eigen::Vector3i& t : hull.triangles) {
      const Eigen::Vector3d n = faceNormal(t);
      for (int k = 0; k < 3; ++k) {
        auto [it, fresh] = edge_normal.try_emplace(edgeKey(t[k], t[(k + 1) % 3]), n);
        if (!fresh) it->second += n;
      }
    }
    std::unordered_map<std::uint64_t, int> split;  // edgeKey -> new vertex, -1 = keep
    split.reserve(2 * hull.triangles.size());
    auto edgeVertex = [&](int a, int b, bool force) {
      const std::uint64_t key = edgeKey(a, b);
      auto it = split.find(key);
      if (it != split.end() && (it->second >= 0 || !force)) return it->second;
      const Eigen::Vector3d m = 0.5 * (hull.vertices[a] + hull.vertices[b]);
      int index = -1;
      bool off = force;
      if (!off) {
        const auto [known, fresh] = midpoint_off.try_emplace(key, false);
        if (fresh) known->second = offSurface(m);
        off = known->second;
      }
      if (off) {
        index = static_cast<int>(hull.vertices.size());
        hull.vertices.push_back(march(m, edge_normal[key].normalized()));
      }
      split[key] = index;
      return index;
    };
    bool changed = false;
    for (const Eigen::Vector3i& t : hull.triangles) {
      bool any = false;
      for (int k = 0; k < 3; ++k) any |= edgeVertex(t[k], t[(k + 1) % 3], false) >= 0;
      if (!any) {
        TriangleKey key{t[0], t[1], t[2]};
        std::sort(key.begin(), key.end());
        const auto [known, fresh] = centroid_off.try_emplace(key, false);
        if (fresh) known->second = offSurface((hull.vertices[t[0]] + hull.vertices[t[1]] + hull.vertices[t[2]]) / 3.0);
        if (known->second) {
          int longest = 0;
          double best = -1.0;
          for (int k = 0; k < 3; ++k) {
            const double l = (hull.vertices[t[(k + 1) % 3]] - hull.vertices[t[k]]).squaredNorm();
            if (l > best) best = l, longest = k;
          }
          edgeVertex(t[longest], t[(longest + 1) % 3], true);
          any = true;
        }
      }
      changed |= any;
    }
    if (!changed) return;
    std::vector<Eigen::Vector3i> next;
    next.reserve(hull.triangles.size() * 2);
    for (const Eigen::Vector3i& t : hull.triangles) {
      std::array<int, 3> v{t[0], t[1], t[2]};
      std::array<int, 3> m{};  // m[k]: new vertex on edge v[k] - v[k+1], or -1
      int count = 0;
      for (int k = 0; k < 3; ++k) {
        const auto it = split.find(edgeKey(v[k], v[(k + 1) % 3]));
        m[k] = it == split.end() ? -1 : it->second;
        count += m[k] >= 0;
      }
      if (count == 0) {
        next.push_back(t);
        continue;
      }
      // Rotate to a canonical pattern: one split on edge 0; two splits on edges 0 and 1.
      auto rotate = [&] {
        std::rotate(v.begin(), v.begin() + 1, v.end());
        std::rotate(m.begin(), m.begin() + 1, m.end());
      };
      if (count == 1) {
        while (m[0] < 0) rotate();
        next.emplace_back(v[0], m[0], v[2]);
        next.emplace_back(m[0], v[1], v[2]);
      } else if (count == 2) {
        while (!(m[0] >= 0 && m[1] >= 0)) rotate();
        next.emplace_back(m[0], v[1], m[1]);
        next.emplace_back(v[0], m[0], m[1]);
        next.emplace_back(v[0], m[1], v[2]);
      } else {
        next.emplace_back(v[0], m[0], m[2]);
        next.emplace_back(m[0], v[1], m[1]);
        next.emplace_back(m[2], m[1], v[2]);
        next.emplace_back(m[0], m[1], m[2]);
      }
    }
    hull.triangles = std::move(next);
  }
}

}  // namespace

double Hull::areaM2() const {
  double area = 0.0;
  for (const Eigen::Vector3i& t : triangles)
    area += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  return area;
}

std::vector<Eigen::Vector3d> boundaryNonFreeCentres(const VoxelGrid& grid) {
  std::vector<Eigen::Vector3d> points;
  const std::vector<std::uint8_t>& state = grid.stateArray();
  const auto free_state = static_cast<std::uint8_t>(VoxelState::Free);
  const int nx = grid.nx(), ny = grid.ny(), nz = grid.nz();
  const std::int64_t sy = nx, sz = static_cast<std::int64_t>(nx) * ny;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const std::int64_t i = grid.index(ix, iy, iz);
        if (state[i] == free_state) continue;
        const bool on_face =
            ix == 0 || iy == 0 || iz == 0 || ix == nx - 1 || iy == ny - 1 || iz == nz - 1;
        if (on_face || state[i - 1] == free_state || state[i + 1] == free_state ||
            state[i - sy] == free_state || state[i + sy] == free_state ||
            state[i - sz] == free_state || state[i + sz] == free_state)
          points.push_back(grid.center(Eigen::Vector3i(ix, iy, iz)));
      }
  return points;
}

namespace {

// buildHull of the boundary points already in hull.input_points (options validated).
void wrapPoints(const VoxelGrid& grid, const HullOptions& options, Hull& hull) {
  if (hull.input_points.empty())
    throw InputError("hull: the map over box " + formatValue(grid.box().min_m) + " .. " +
                     formatValue(grid.box().max_m) +
                     " has no occupied or unknown voxel: there is nothing to wrap");
  std::vector<Point3> points;
  points.reserve(hull.input_points.size());
  for (const Eigen::Vector3d& p : hull.input_points) points.emplace_back(p.x(), p.y(), p.z());
  Mesh wrap;
  CGAL::alpha_wrap_3(points, options.alpha_m, options.offset_m, wrap);
  if (wrap.number_of_faces() == 0)
    throw PlanningError("hull: CGAL alpha_wrap_3 of " + std::to_string(points.size()) +
                        " points (alpha " + formatValue(options.alpha_m) + " m, offset " +
                        formatValue(options.offset_m) + " m) gave an empty mesh");
  std::vector<int> new_index(wrap.number_of_vertices() + wrap.number_of_removed_vertices(), -1);
  hull.vertices.reserve(wrap.number_of_vertices());
  for (Mesh::Vertex_index v : wrap.vertices()) {
    new_index[v.idx()] = static_cast<int>(hull.vertices.size());
    const Point3& p = wrap.point(v);
    hull.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  hull.triangles.reserve(wrap.number_of_faces());
  for (Mesh::Face_index f : wrap.faces()) {
    Eigen::Vector3i t;
    int k = 0;
    for (Mesh::Vertex_index v : CGAL::vertices_around_face(wrap.halfedge(f), wrap)) {
      if (k < 3) t[k] = new_index[v.idx()];
      ++k;
    }
    if (k == 3) hull.triangles.push_back(t);
  }
  if (options.refine_tolerance_m > 0) refine(points, options.offset_m, options.refine_tolerance_m, hull);
}

}  // namespace

Hull buildHull(const VoxelGrid& grid, const HullOptions& options) {
  options.validate();
  Hull hull;
  hull.input_points = boundaryNonFreeCentres(grid);
  wrapPoints(grid, options, hull);
  return hull;
}

const Hull& HullCache::build(const VoxelGrid& grid, const HullOptions& options) {
  options.validate();
  std::vector<Eigen::Vector3d> points = boundaryNonFreeCentres(grid);
  reused_ = valid_ && options == options_ && points == hull_.input_points;
  if (reused_) return hull_;
  valid_ = false;  // until the wrap below has succeeded
  hull_ = Hull{};
  hull_.input_points = std::move(points);
  wrapPoints(grid, options, hull_);
  options_ = options;
  valid_ = true;
  return hull_;
}

bool hullSelfIntersects(const Hull& hull) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> index;
  index.reserve(hull.vertices.size());
  for (const Eigen::Vector3d& v : hull.vertices) index.push_back(mesh.add_vertex(Point3(v.x(), v.y(), v.z())));
  for (const Eigen::Vector3i& t : hull.triangles)
    if (mesh.add_face(index[t[0]], index[t[1]], index[t[2]]) == Mesh::null_face()) return true;
  return CGAL::Polygon_mesh_processing::does_self_intersect(mesh);
}

}  // namespace vantage::geometry
