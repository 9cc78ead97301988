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

constexpr double kPi = 3.14159265358979323846;
inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

}  // namespace coverwalk
