#include "core/winding_number.h"

#include <cmath>

namespace coverwalk {

namespace {

// The signed solid angle of triangle t seen from p, by Van Oosterom and
// Strackee: tan(Omega / 2) = a . (b x c) / (|a||b||c| + (a.b)|c| +
// (a.c)|b| + (b.c)|a|); atan2 keeps the quadrant, so Omega is in
// (-2 pi, 2 pi].
double SolidAngle(const TriangleMesh& mesh, int32_t t, const Vec3& p) {
  const Vec3 a = mesh.Corner(t, 0) - p;
  const Vec3 b = mesh.Corner(t, 1) - p;
  const Vec3 c = mesh.Corner(t, 2) - p;
  const double la = a.norm();
  const double lb = b.norm();
  const double lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator =
      la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(numerator, denominator);
}

}  // namespace

double WindingNumber(const TriangleMesh& mesh, const Vec3& p) {
  double sum = 0.0;
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    sum += SolidAngle(mesh, t, p);
  }
  return sum / (4.0 * kPi);
}

double WindingNumber(const TriangleMesh& mesh,
                     std::span<const int32_t> triangles, const Vec3& p) {
  double sum = 0.0;
  for (int32_t t : triangles) sum += SolidAngle(mesh, t, p);
  return sum / (4.0 * kPi);
}

}  // namespace coverwalk
