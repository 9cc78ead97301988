// Vehicle collision through an FCL BVH over every triangle of the scene.
// The vehicle is a sphere; a straight move sweeps a capsule.
#pragma once

#include <memory>

#include "core/triangle_mesh.h"

namespace coverwalk {

// Thread-safe after construction.
//
// The triangles form a surface, not a solid: a closed mesh is a shell, and a
// sphere or capsule wholly inside it touches nothing and does not collide.
// An interior configuration can thus be free, but a roadmap grown from a
// start outside never reaches it: every arc into the interior crosses the
// shell and collides.
//
// FCL BVHModel<OBBRSS> over all triangles, narrow phase GST_LIBCCD.
// Accuracy against analytic answers (collision_checker_test): sphere tests
// and distances exact up to rounding (asserted to 1e-9 relative); the
// capsule test to 1e-7 m (it may miss a penetration below 1e-8 m). A radius
// that is negative or not finite is a programming error (aborts); a non-finite
// position counts as colliding, with clearance 0. An empty mesh touches
// nothing.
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
  // Distance from p to the nearest triangle [m]; 0 when p lies on one
  // (nearer than 1e-9 m). Returns `max_distance` (>= 0, may be infinite)
  // when nothing is nearer (cheap early exit).
  double Clearance(const Vec3& p, double max_distance) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coverwalk
