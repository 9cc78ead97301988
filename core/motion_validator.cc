#include "core/motion_validator.h"

#include <string>

#include "core/errors.h"

namespace coverwalk {

MotionValidator::MotionValidator(const CollisionChecker& collisions,
                                 const CspaceBox& cspace,
                                 const VehicleOptions& vehicle)
    : collisions_(collisions), cspace_(cspace), vehicle_(vehicle) {
  std::string error;
  if (!cspace_.IsValid(&error)) throw InputError("MotionValidator: " + error);
  if (!vehicle_.IsValid(&error)) throw InputError("MotionValidator: " + error);
}

bool MotionValidator::IsFree(const Configuration& q) const {
  return cspace_.Contains(q) &&
         !collisions_.SphereCollides(q.position, vehicle_.radius);
}

bool MotionValidator::IsMoveFree(const Configuration& from,
                                 const Configuration& to) const {
  return cspace_.Contains(from) && cspace_.Contains(to) &&
         !collisions_.CapsuleCollides(from.position, to.position,
                                      vehicle_.radius);
}

}  // namespace coverwalk
