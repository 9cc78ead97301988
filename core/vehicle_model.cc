#include "core/vehicle_model.h"

#include <cmath>
#include <sstream>

namespace coverwalk {
namespace {

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

std::string Str(const Vec3& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

std::string Str(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

bool CspaceBox::IsValid(std::string* error) const {
  if (!box.min.allFinite() || !box.max.allFinite()) {
    return Fail(error, "CspaceBox.box: corners min " + Str(box.min) +
                           " and max " + Str(box.max) + " must be finite [m]");
  }
  if (box.IsEmpty()) {
    return Fail(error,
                "CspaceBox.box: min " + Str(box.min) + " exceeds max " +
                    Str(box.max) +
                    " on some axis; expected min <= max on every axis [m]");
  }
  if (!(min_pitch >= -kPi / 2.0 && min_pitch <= kPi / 2.0)) {
    return Fail(error, "CspaceBox.min_pitch = " + Str(min_pitch) +
                           " rad is outside the accepted range [-pi/2, pi/2]");
  }
  if (!(max_pitch >= -kPi / 2.0 && max_pitch <= kPi / 2.0)) {
    return Fail(error, "CspaceBox.max_pitch = " + Str(max_pitch) +
                           " rad is outside the accepted range [-pi/2, pi/2]");
  }
  if (min_pitch > max_pitch) {
    return Fail(error,
                "CspaceBox.min_pitch = " + Str(min_pitch) +
                    " rad exceeds max_pitch = " + Str(max_pitch) +
                    " rad; expected -pi/2 <= min_pitch <= max_pitch <= pi/2");
  }
  return true;
}

bool VehicleOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(radius) && radius > 0.0)) {
    return Fail(error, "VehicleOptions.radius = " + Str(radius) +
                           " m; expected a finite radius > 0 m");
  }
  return true;
}

double ArcYaw(const Vec3& from, const Vec3& to, double vertical_yaw) {
  const double dx = to.x() - from.x();
  const double dy = to.y() - from.y();
  if (std::hypot(dx, dy) < kVerticalArcTolerance) return vertical_yaw;
  return std::atan2(dy, dx);
}

}  // namespace coverwalk
