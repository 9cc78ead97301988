// An indexed triangle soup: the one mesh type every module shares.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry.h"

namespace coverwalk {

using Triangle = std::array<int32_t, 3>;

struct TriangleMesh {
  std::vector<Vec3> vertices;       // metres
  std::vector<Triangle> triangles;  // indices into `vertices`, CCW = outward

  int32_t num_vertices() const { return static_cast<int32_t>(vertices.size()); }
  int32_t num_triangles() const {
    return static_cast<int32_t>(triangles.size());
  }
  bool empty() const { return triangles.empty(); }

  const Vec3& Corner(int32_t triangle, int corner) const {
    return vertices[triangles[triangle][corner]];
  }
  double TriangleArea(int32_t triangle) const;
  // Unit normal by the winding; zero for a degenerate triangle.
  Vec3 TriangleNormal(int32_t triangle) const;
  // Bounds of the vertices used by triangles (all vertices when none unused).
  Aabb Bounds() const;

  // Appends `other`, offsetting its indices. Returns the index of the first
  // appended triangle.
  int32_t Append(const TriangleMesh& other);
  // Maps every vertex p to transform * (scale * p): scale first, then the
  // rigid transform.
  void Transform(const Eigen::Isometry3d& transform, double scale = 1.0);
};

}  // namespace coverwalk
