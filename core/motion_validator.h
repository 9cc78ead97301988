// Collision-freedom of configurations and straight moves for the sphere
// vehicle inside the C-space box.
#pragma once

#include "core/collision_checker.h"
#include "core/vehicle_model.h"

namespace coverwalk {

class MotionValidator {
 public:
  // Keeps a reference: `collisions` must outlive the validator; `cspace` and
  // `vehicle` are copied. Throws InputError when either fails IsValid.
  MotionValidator(const CollisionChecker& collisions, const CspaceBox& cspace,
                  const VehicleOptions& vehicle);

  // In the box (position and pitch, closed bounds) and the vehicle sphere
  // touches nothing.
  bool IsFree(const Configuration& q) const;
  // Both endpoints in the box and the swept capsule touches nothing. The box
  // is convex, so the whole segment is then inside it.
  bool IsMoveFree(const Configuration& from, const Configuration& to) const;

  const CspaceBox& cspace() const { return cspace_; }
  const VehicleOptions& vehicle() const { return vehicle_; }

 private:
  const CollisionChecker& collisions_;
  CspaceBox cspace_;
  VehicleOptions vehicle_;
};

}  // namespace coverwalk
