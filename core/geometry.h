// Small geometric vocabulary shared by every module. Units: metres, radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

namespace coverwalk {

using Vec3 = Eigen::Vector3d;

// Axis-aligned box. A default-constructed box is empty (min > max).
struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());

  Aabb() = default;
  Aabb(const Vec3& lo, const Vec3& hi) : min(lo), max(hi) {}

  bool IsEmpty() const { return (min.array() > max.array()).any(); }
  void Extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Aabb& other) {
    min = min.cwiseMin(other.min);
    max = max.cwiseMax(other.max);
  }
  // Closed containment: points on the faces are inside.
  bool Contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Vec3 Size() const { return IsEmpty() ? Vec3::Zero() : Vec3(max - min); }
  Vec3 Center() const { return 0.5 * (min + max); }
  double Diagonal() const { return Size().norm(); }
  // The box grown by `margin` on every side.
  Aabb Grown(double margin) const {
    return Aabb(min - Vec3::Constant(margin), max + Vec3::Constant(margin));
  }
};

// Distance from p to the segment [a, b]; a == b is allowed.
inline double PointSegmentDistance(const Vec3& p, const Vec3& a,
                                   const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return (a + t * ab - p).norm();
}

// Unnormalised normal (b - a) x (c - a): its norm is twice the area, its
// direction follows the right-hand rule on the winding a, b, c.
inline Vec3 TriangleCross(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b - a).cross(c - a);
}

// The point of triangle (a, b, c) nearest to p, by the Voronoi regions of
// its vertices, edges and face (Ericson, Real-Time Collision Detection,
// 5.1.5). A degenerate triangle gives a point of its hull.
inline Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                   const Vec3& c) {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) return a;  // degenerate: every region test failed
  return a + (vb / sum) * ab + (vc / sum) * ac;
}

constexpr double kPi = 3.14159265358979323846;
inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace coverwalk
