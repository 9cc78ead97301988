// Vehicle collision through an FCL BVH over every triangle of the scene.
// The vehicle is a sphere; a straight move sweeps a capsule.
#pragma once

#include <memory>

#include "core/triangle_mesh.h"

namespace coverwalk {

// Thread-safe after construction.
class CollisionChecker {
 public:
  explicit CollisionChecker(const TriangleMesh& mesh);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  // True when the sphere of `radius` at `center` touches a triangle.
  bool SphereCollides(const Vec3& center, double radius) const;
  // True when the capsule of `radius` around segment [a, b] touches a
  // triangle. a == b is the sphere case.
  bool CapsuleCollides(const Vec3& a, const Vec3& b, double radius) const;
  // Distance from p to the nearest triangle [m]; 0 when p lies on one.
  // Returns `max_distance` when nothing is nearer (cheap early exit).
  double Clearance(const Vec3& p, double max_distance) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coverwalk
