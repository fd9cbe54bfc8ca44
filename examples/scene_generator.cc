#include "examples/scene_generator.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/check.h"
#include "core/error.h"

namespace vantage::scenegen {
namespace {

enum class Shape { Box, LShape, Courtyard, UShape, Tower, Gable, Cylinder, Bridge };

const std::array<Shape, 8> kShapes = {Shape::Box,   Shape::LShape, Shape::Courtyard, Shape::UShape,
                                      Shape::Tower, Shape::Gable,  Shape::Cylinder,  Shape::Bridge};

constexpr int kCylinderSides = 48;  // a multiple of 4: vertices on both axes, exact bounds

const char* shapeName(Shape s) {
  switch (s) {
    case Shape::Box:
      return "box";
    case Shape::LShape:
      return "l_shape";
    case Shape::Courtyard:
      return "courtyard";
    case Shape::UShape:
      return "u_shape";
    case Shape::Tower:
      return "tower";
    case Shape::Gable:
      return "gable";
    case Shape::Cylinder:
      return "cylinder";
    case Shape::Bridge:
      return "bridge";
  }
  return "";
}

// "an l_shape" (read "an el-shape"), "a u_shape": for the rule text of a validation message.
std::string withArticle(Shape s) {
  return (s == Shape::LShape ? "an " : "a ") + std::string(shapeName(s));
}

Shape parseShape(const std::string& name) {
  std::string names;
  for (Shape s : kShapes) {
    if (name == shapeName(s)) return s;
    names += (names.empty() ? "" : ", ") + std::string(shapeName(s));
  }
  failOption("scene.shape", name, "must be one of " + names);
}

struct Bound {
  const char* name;  // as the operator would write it: "width_m / 2"
  double value_m;
};

// The tighter of the two bounds is named, so that the message says what to change.
void requireBelow(const std::string& field, double v, Bound a, Bound b, Shape s) {
  const Bound& tight = b.value_m < a.value_m ? b : a;
  if (!(v < tight.value_m))
    failOption(field, v,
               std::string("must be < ") + tight.name + " (" + formatValue(tight.value_m) +
                   ") for " + withArticle(s));
}

// A solid as a union of cells of a rectilinear grid: cell (i, j, k) spans
// [x_m[i], x_m[i+1]] x [y_m[j], y_m[j+1]] x [z_m[k], z_m[k+1]]. Building every shape on one grid
// means all faces share the grid's vertices: no T-junctions, so the surface is closed by
// construction, as long as no two cells touch along an edge only (none of the shapes do).
struct CellSolid {
  std::array<std::vector<double>, 3> edges_m;  // per axis, strictly increasing
  std::vector<char> filled;                    // cell i + nx * (j + ny * k)

  int cells(int axis) const { return static_cast<int>(edges_m[axis].size()) - 1; }
  int points(int axis) const { return static_cast<int>(edges_m[axis].size()); }
  std::size_t cellIndex(const Eigen::Vector3i& c) const {
    return static_cast<std::size_t>(c.x() + cells(0) * (c.y() + cells(1) * c.z()));
  }
  bool isFilled(const Eigen::Vector3i& c) const {
    for (int a = 0; a < 3; ++a)
      if (c[a] < 0 || c[a] >= cells(a)) return false;
    return filled[cellIndex(c)] != 0;
  }
};

CellSolid cellSolid(std::vector<double> x_m, std::vector<double> y_m, std::vector<double> z_m,
                    const std::function<bool(int i, int j, int k)>& inside) {
  CellSolid solid;
  solid.edges_m = {std::move(x_m), std::move(y_m), std::move(z_m)};
  solid.filled.assign(static_cast<std::size_t>(solid.cells(0) * solid.cells(1) * solid.cells(2)),
                      0);
  for (int k = 0; k < solid.cells(2); ++k)
    for (int j = 0; j < solid.cells(1); ++j)
      for (int i = 0; i < solid.cells(0); ++i)
        solid.filled[solid.cellIndex({i, j, k})] = inside(i, j, k);
  return solid;
}

CellSolid shapeCells(const SceneSpec& spec, Shape shape) {
  const double x = spec.length_m / 2, y = spec.width_m / 2, h = spec.height_m, w = spec.wing_m;
  switch (shape) {
    case Shape::Box:
      return cellSolid({-x, x}, {-y, y}, {0, h}, [](int, int, int) { return true; });
    case Shape::LShape:  // wings along the -y side (j = 0) and the -x side (i = 0)
      return cellSolid({-x, -x + w, x}, {-y, -y + w, y}, {0, h},
                       [](int i, int j, int) { return i == 0 || j == 0; });
    case Shape::Courtyard:
      return cellSolid({-x, -x + w, x - w, x}, {-y, -y + w, y - w, y}, {0, h},
                       [](int i, int j, int) { return i != 1 || j != 1; });
    case Shape::UShape:  // open towards +y
      return cellSolid({-x, -x + w, x - w, x}, {-y, -y + w, y}, {0, h},
                       [](int i, int j, int) { return i != 1 || j == 0; });
    case Shape::Tower:
      return cellSolid({-x, -w / 2, w / 2, x}, {-y, -w / 2, w / 2, y}, {0, h, spec.tower_height_m},
                       [](int i, int j, int k) { return k == 0 || (i == 1 && j == 1); });
    case Shape::Bridge:  // the piers i = 0 and 2, the deck k = 1
      return cellSolid({-x, -x + w, x - w, x}, {-y, y}, {0, spec.passage_height_m, h},
                       [](int i, int, int k) { return k == 1 || i != 1; });
    case Shape::Gable:
    case Shape::Cylinder:
      break;  // prisms (prismSurface)
  }
  return {};
}

// A right prism: the convex polygon `section` (counter-clockwise in the (u, v) plane, u, v and
// `axis` a right-handed triple of axes) from axis coordinate a0 to a1 > a0. Each cap is a fan
// about the polygon's vertex mean, each side a quad as two triangles; wound counter-clockwise
// seen from outside.
TriangleMesh prismSurface(const std::vector<Eigen::Vector2d>& section, int axis, double a0,
                          double a1) {
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const int n = static_cast<int>(section.size());
  TriangleMesh mesh;
  auto point = [&](const Eigen::Vector2d& q, double a) {
    Eigen::Vector3d p;
    p[u] = q.x();
    p[v] = q.y();
    p[axis] = a;
    mesh.vertices_m.push_back(p.cast<float>());
    return static_cast<int>(mesh.vertices_m.size()) - 1;
  };
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : section) mean += q / n;
  std::vector<int> low, high;
  for (const auto& q : section) low.push_back(point(q, a0));
  for (const auto& q : section) high.push_back(point(q, a1));
  const int low_centre = point(mean, a0), high_centre = point(mean, a1);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(high_centre, high[i], high[j]);  // faces +axis
    mesh.triangles.emplace_back(low_centre, low[j], low[i]);     // faces -axis
    // (low i, low j, high j, high i): the edge i -> j runs counter-clockwise, so its outward
    // normal is (dv, -du) in (u, v), and (low j - low i) x (high j - low i) points there.
    mesh.triangles.emplace_back(low[i], low[j], high[j]);
    mesh.triangles.emplace_back(low[i], high[j], high[i]);
  }
  return mesh;
}

// The pentagon of a gable's cross-section in (y, z), and the ellipse's polygon in (x, y).
std::vector<Eigen::Vector2d> gableSection(const SceneSpec& spec) {
  const double y = spec.width_m / 2, h = spec.height_m;
  return {{-y, 0}, {y, 0}, {y, h}, {0, spec.ridge_height_m}, {-y, h}};
}
std::vector<Eigen::Vector2d> cylinderSection(const SceneSpec& spec) {
  std::vector<Eigen::Vector2d> section;
  for (int i = 0; i < kCylinderSides; ++i) {
    // Quarter turns by exact values, so that the bounds are exactly +-length / 2, +-width / 2.
    const int quarter = i / (kCylinderSides / 4), rest = i % (kCylinderSides / 4);
    const double angle = 2 * M_PI * rest / kCylinderSides;
    double c = std::cos(angle), s = std::sin(angle);
    for (int q = 0; q < quarter; ++q) {  // rotate by +90 deg
      const double t = c;
      c = -s;
      s = t;
    }
    section.emplace_back(spec.length_m / 2 * c, spec.width_m / 2 * s);
  }
  return section;
}

// The boundary of the solid: every face between a filled cell and an empty one (or the outside),
// as two triangles wound counter-clockwise seen from the empty side.
class SurfaceBuilder {
 public:
  explicit SurfaceBuilder(const CellSolid& solid)
      : solid_(solid),
        vertex_of_(static_cast<std::size_t>(solid.points(0) * solid.points(1) * solid.points(2)),
                   -1) {}

  TriangleMesh build() {
    for (int k = 0; k < solid_.cells(2); ++k)
      for (int j = 0; j < solid_.cells(1); ++j)
        for (int i = 0; i < solid_.cells(0); ++i)
          if (solid_.isFilled({i, j, k})) addOpenFaces({i, j, k});
    return std::move(mesh_);
  }

 private:
  void addOpenFaces(const Eigen::Vector3i& cell) {
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        const Eigen::Vector3i neighbour = cell + (side ? 1 : -1) * Eigen::Vector3i::Unit(axis);
        if (!solid_.isFilled(neighbour)) addFace(cell, axis, side == 1);
      }
  }

  // The face of `cell` normal to `axis`, on its high side when `positive`. With b and c the next
  // two axes in cyclic order, e_b x e_c = e_axis, so corners (0,0), (1,0), (1,1), (0,1) in (b, c)
  // wind counter-clockwise seen from +axis.
  void addFace(const Eigen::Vector3i& cell, int axis, bool positive) {
    const Eigen::Vector3i p = cell + (positive ? 1 : 0) * Eigen::Vector3i::Unit(axis);
    const Eigen::Vector3i eb = Eigen::Vector3i::Unit((axis + 1) % 3),
                          ec = Eigen::Vector3i::Unit((axis + 2) % 3);
    std::array<int, 4> q = {vertex(p), vertex(p + eb), vertex(p + eb + ec), vertex(p + ec)};
    if (!positive) std::swap(q[1], q[3]);
    mesh_.triangles.emplace_back(q[0], q[1], q[2]);
    mesh_.triangles.emplace_back(q[0], q[2], q[3]);
  }

  // Each grid point becomes one vertex, the first time a face uses it.
  int vertex(const Eigen::Vector3i& p) {
    const auto index =
        static_cast<std::size_t>(p.x() + solid_.points(0) * (p.y() + solid_.points(1) * p.z()));
    if (vertex_of_[index] < 0) {
      vertex_of_[index] = static_cast<int>(mesh_.vertices_m.size());
      mesh_.vertices_m.emplace_back(static_cast<float>(solid_.edges_m[0][p.x()]),
                                    static_cast<float>(solid_.edges_m[1][p.y()]),
                                    static_cast<float>(solid_.edges_m[2][p.z()]));
    }
    return vertex_of_[index];
  }

  const CellSolid& solid_;
  std::vector<int> vertex_of_;  // grid point -> vertex index, -1 until used
  TriangleMesh mesh_;
};

}  // namespace

const std::vector<std::string>& knownShapes() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (Shape s : kShapes) v.emplace_back(shapeName(s));
    return v;
  }();
  return names;
}

void SceneSpec::validate() const {
  const Shape s = parseShape(shape);
  requirePositive("scene.length_m", length_m);
  requirePositive("scene.width_m", width_m);
  requirePositive("scene.height_m", height_m);
  if (s == Shape::Gable) {
    requireFinite("scene.ridge_height_m", ridge_height_m);
    if (!(ridge_height_m > height_m))
      failOption("scene.ridge_height_m", ridge_height_m,
                 "must be > height_m (" + formatValue(height_m) + ") for a gable");
  }
  if (s == Shape::Box || s == Shape::Gable || s == Shape::Cylinder) return;
  requirePositive("scene.wing_m", wing_m);
  switch (s) {
    case Shape::LShape:  // a wing as thick as the footprint would leave a box
    case Shape::Tower:   // a tower as wide as the podium would be a taller box
      requireBelow("scene.wing_m", wing_m, {"length_m", length_m}, {"width_m", width_m}, s);
      break;
    case Shape::Courtyard:
      requireBelow("scene.wing_m", wing_m, {"length_m / 2", length_m / 2},
                   {"width_m / 2", width_m / 2}, s);
      break;
    case Shape::UShape:
      requireBelow("scene.wing_m", wing_m, {"length_m / 2", length_m / 2}, {"width_m", width_m}, s);
      break;
    case Shape::Bridge:  // the piers must leave a passage between them
      if (!(wing_m < length_m / 2))
        failOption("scene.wing_m", wing_m,
                   "must be < length_m / 2 (" + formatValue(length_m / 2) + ") for a bridge");
      requirePositive("scene.passage_height_m", passage_height_m);
      if (!(passage_height_m < height_m))
        failOption("scene.passage_height_m", passage_height_m,
                   "must be < height_m (" + formatValue(height_m) + ") for a bridge");
      return;
    case Shape::Box:
    case Shape::Gable:
    case Shape::Cylinder:
      break;
  }
  if (s != Shape::Tower) return;
  requireFinite("scene.tower_height_m", tower_height_m);
  if (!(tower_height_m > height_m))
    failOption("scene.tower_height_m", tower_height_m,
               "must be > height_m (" + formatValue(height_m) + ") for a tower");
}

TriangleMesh makeScene(const SceneSpec& spec) {
  spec.validate();
  const Shape shape = parseShape(spec.shape);
  if (shape == Shape::Gable)
    return prismSurface(gableSection(spec), 0, -spec.length_m / 2, spec.length_m / 2);
  if (shape == Shape::Cylinder) return prismSurface(cylinderSection(spec), 2, 0, spec.height_m);
  const CellSolid solid = shapeCells(spec, shape);
  return SurfaceBuilder(solid).build();
}

double enclosedVolumeM3(const TriangleMesh& mesh) {
  // Sum of the signed volumes of the tetrahedra (origin, triangle).
  double six_volume = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices_m[t.x()].cast<double>();
    const Eigen::Vector3d b = mesh.vertices_m[t.y()].cast<double>();
    const Eigen::Vector3d c = mesh.vertices_m[t.z()].cast<double>();
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6;
}

double analyticVolumeM3(const SceneSpec& spec) {
  spec.validate();
  const double l = spec.length_m, w = spec.width_m, h = spec.height_m, t = spec.wing_m;
  switch (parseShape(spec.shape)) {
    case Shape::Box:
      return l * w * h;
    case Shape::LShape:
      return h * t * (l + w - t);
    case Shape::Courtyard:
      return h * (l * w - (l - 2 * t) * (w - 2 * t));
    case Shape::UShape:
      return h * (l * w - (l - 2 * t) * (w - t));
    case Shape::Tower:
      return l * w * h + t * t * (spec.tower_height_m - h);
    case Shape::Gable:
      return l * w * (h + spec.ridge_height_m) / 2;
    case Shape::Cylinder:  // the inscribed regular polygon of the ellipse
      return h * kCylinderSides / 2.0 * (l / 2) * (w / 2) * std::sin(2 * M_PI / kCylinderSides);
    case Shape::Bridge:
      return l * w * h - (l - 2 * t) * w * spec.passage_height_m;
  }
  return 0;
}

}  // namespace vantage::scenegen
