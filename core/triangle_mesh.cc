#include "core/triangle_mesh.h"

namespace coverwalk {

double TriangleMesh::TriangleArea(int32_t t) const {
  return 0.5 * TriangleCross(Corner(t, 0), Corner(t, 1), Corner(t, 2)).norm();
}

Vec3 TriangleMesh::TriangleNormal(int32_t t) const {
  const Vec3 n = TriangleCross(Corner(t, 0), Corner(t, 1), Corner(t, 2));
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3::Zero();
}

Aabb TriangleMesh::Bounds() const {
  Aabb box;
  for (const Triangle& tri : triangles) {
    for (int32_t v : tri) box.Extend(vertices[v]);
  }
  return box;
}

int32_t TriangleMesh::Append(const TriangleMesh& other) {
  const int32_t vertex_offset = num_vertices();
  const int32_t first_triangle = num_triangles();
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Triangle& tri : other.triangles) {
    triangles.push_back(
        {tri[0] + vertex_offset, tri[1] + vertex_offset, tri[2] + vertex_offset});
  }
  return first_triangle;
}

void TriangleMesh::Transform(const Eigen::Isometry3d& transform, double scale) {
  for (Vec3& v : vertices) v = transform * (scale * v);
}

}  // namespace coverwalk
