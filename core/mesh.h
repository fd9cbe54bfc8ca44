#pragma once
// A triangle soup in the world frame (metres, z up). Both faces of every triangle count.

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace vantage {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices_m;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices_m

  Eigen::Vector3f boundsMin() const;
  Eigen::Vector3f boundsMax() const;
};

inline Eigen::Vector3f TriangleMesh::boundsMin() const {
  Eigen::Vector3f m = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  for (const auto& v : vertices_m) m = m.cwiseMin(v);
  return m;
}
inline Eigen::Vector3f TriangleMesh::boundsMax() const {
  Eigen::Vector3f m = Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity());
  for (const auto& v : vertices_m) m = m.cwiseMax(v);
  return m;
}

}  // namespace vantage
