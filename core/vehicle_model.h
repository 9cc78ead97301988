// The hovering vehicle: configurations, the C-space box and arcs.
//
// A configuration q = (x, y, z, pitch): position [m] and sonar pitch [rad] in
// [-pi/2, pi/2]. Yaw is not part of q; it is set by the arc travelled: on an
// arc u -> v the vehicle turns to psi_uv = atan2(v.y - u.y, v.x - u.x) and
// pitches the sonar to pitch_v at u (both cost-free), then translates to v.
#pragma once

#include <string>

#include "core/geometry.h"

namespace coverwalk {

struct Configuration {
  Vec3 position = Vec3::Zero();  // m
  double pitch = 0.0;            // rad, sonar pitch
};

// The sonar's pose while it moves: position, yaw and pitch [m, rad].
struct SonarPose {
  Vec3 position = Vec3::Zero();
  double yaw = 0.0;
  double pitch = 0.0;
};

struct CspaceBox {
  Aabb box;                          // allowed vehicle centres [m]
  double min_pitch = -kPi / 2.0;     // rad
  double max_pitch = kPi / 2.0;      // rad

  bool Contains(const Configuration& q) const {
    return box.Contains(q.position) && q.pitch >= min_pitch &&
           q.pitch <= max_pitch;
  }
  bool IsValid(std::string* error) const;
};

struct VehicleOptions {
  // Radius of the sphere that bounds the vehicle hull, with margin [m]. At
  // least half the diagonal of the hull's box (HAUV: about 1 m).
  double radius = 1.0;

  bool IsValid(std::string* error) const;
};

// Horizontal displacement below which an arc counts as vertical [m].
constexpr double kVerticalArcTolerance = 1e-9;

// Yaw of the arc u -> v: atan2 of the horizontal displacement, or
// `vertical_yaw` (chosen by whoever creates the arc) when it is vertical.
double ArcYaw(const Vec3& from, const Vec3& to, double vertical_yaw);

}  // namespace coverwalk
