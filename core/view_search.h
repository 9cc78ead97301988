// The missing-view search (Algorithm 3, ADD_MISSING_VIEW) as a bounded
// nonlinear least-squares problem solved by Ceres.
//
// Unknowns: sensor position p (3), yaw psi and pitch theta. With
// d = s - p for the target node s and the fan frame (f, l, n) of
// (psi, theta) (sonar_model.h), the residuals are
//   r_plane = n.d / preferred_range          the target in the fan plane
//   r_angle = atan2(l.d, f.d) / (fov / 2)    centred in the field of view
//   r_range = (|d| - preferred_range) / preferred_range
//   r_front = max(0, cos(max_front) + m.d / |d|) * front_weight   (optional:
//             view the node from the front of its surface, m its normal)
// with bounds theta in [min_pitch, max_pitch] and p in the C-space box
// (see "The solve" below for how the pitch bound is posed). Derivatives by
// Ceres automatic differentiation. A solved pose is accepted only after the
// exact checks: SonarModel::InFan and line of sight, and a collision-free
// vehicle (MotionValidator::IsFree).
//
// Derivatives. Forward-mode automatic differentiation (ceres::Jet) of the
// formulas above, so exact up to round-off wherever they are smooth. With
// R = preferred_range, h = fov / 2, rho = |d|, a = f.d, b = l.d, c = n.d
// (d = s - p, so dd/dp = -I) and the frame derivatives
//   df/dpsi = cos(theta) l,   df/dtheta = n,
//   dl/dpsi = (-cos psi, -sin psi, 0),   dl/dtheta = 0,
//   dn/dpsi = (sin theta sin psi, -sin theta cos psi, 0),   dn/dtheta = -f,
// they are
//   r_plane: d/dp = -n / R,  d/dpsi = (dn/dpsi).d / R,  d/dtheta = -a / R;
//   r_angle: d = (a db - b da) / ((a^2 + b^2) h) with da/dp = -f,
//            db/dp = -l, da/dpsi = cos(theta) b, da/dtheta = c,
//            db/dpsi = (dl/dpsi).d, db/dtheta = 0;
//   r_range: d/dp = -d / (rho R), zero in psi and theta;
//   r_front: where g = cos(max_front) + m.d / rho > 0,
//            d/dp = front_weight (-m / rho + (m.d) d / rho^3), zero in psi
//            and theta; identically zero where g <= 0 (the hinge's kink at
//            g = 0 takes the zero side: a subgradient). Zero everywhere when
//            view_from_front is off.
// atan2 is the principal value: r_angle jumps by 2 (fov units: +-pi / h)
// across the half-plane behind the sensor (a < 0, b = 0), where the
// derivative above is that of either side. At |d| <= 1e-9 m (the sensor
// on the target) nothing is defined: the evaluation fails (a start there is
// kNotInFan without a solve; a step there is rejected).
//
// The solve: one parameter block p (3) and one (psi, theta) (2).
// Levenberg-Marquardt with dense QR, logging off, tolerances tight enough
// (1e-14) that r_plane reaches round-off on feasible targets.
//   - Bounds: p in the C-space box. The fan at (psi, theta) and at
//     (psi + pi, pi - theta) is the same set (f is the same, l and n flip
//     sign, |angle| and |n.d| do not), so the solver's theta is an unfolded
//     pitch bounded to [min_pitch, max_pitch] united with its mirror
//     [pi - max_pitch, pi - min_pitch] (mod 2 pi) where the two touch: no
//     bound for the full [-pi/2, pi/2], [min, pi - min] when max = pi/2,
//     [-pi - max, max] when min = -pi/2, else [min, max]; afterwards
//     (psi, theta) is folded back to theta in [min_pitch, max_pitch] and psi
//     wrapped to [-pi, pi]. Why: Ceres handles bounds by projecting steps,
//     which stalls on an active bound: with plain pitch bounds 7-8% of
//     random starts on the paper's sphere stopped at pitch +-90 deg short of
//     a view (measured, 2400 starts, with or without the active set below);
//     unfolded, none did. A coordinate whose bounds coincide is held.
//   - Active set: when the solve ends with a coordinate on a box (or pitch)
//     bound and the gradient J^T r pushing outward, that coordinate is held
//     there and the solve repeated, at most kMaxSolves = 3 solves in all.
//   - Projection: the pose is then moved along n onto the fan plane through
//     s (p += (n.d) n, which leaves f.d, l.d, yaw and pitch unchanged and
//     shortens |d|) and clamped back into the box; this turns a solver
//     residual of, say, 1e-10 m into the exact plane that a zero-thickness
//     fan needs (InFan allows 1e-9 relative off the plane).
//
// Outcome, in the order tested: Ceres returned no usable solution or the
// exact InFan test fails -> kNotInFan; the vehicle at (p, theta) is outside
// the box or collides -> kInCollision; the sight line is blocked ->
// kOccluded; otherwise kFound.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "core/motion_validator.h"
#include "core/sonar_model.h"

namespace coverwalk {

struct ViewSearchOptions {
  // Range the search aims for [m], >= 0; 0 means the middle of the sonar's
  // [min_range, max_range], otherwise it must lie in that interval (checked
  // by ViewSearch, which knows the sonar).
  double preferred_range = 0.0;
  bool view_from_front = true;  // add r_front
  // Largest angle between -d (target to sensor) and the node normal that
  // r_front leaves unpenalised [deg], in (0, 90].
  double max_front_angle_deg = 80;
  double front_weight = 1.0;  // weight of r_front (unitless), >= 0
  // Ceres iterations per solve, >= 1 (a start runs 1 to 3 solves, see
  // "Active set" above).
  int max_iterations = 50;

  bool IsValid(std::string* error) const;
};

struct ViewSearchResult {
  enum class Status {
    kFound,        // pose sees the target and the vehicle is free there
    kNotInFan,     // the solver did not put the target in range/fov/plane
    kOccluded,     // in the fan but the sight line is blocked
    kInCollision,  // the vehicle collides at the pose (or is outside the box)
  };
  Status status = Status::kNotInFan;
  SonarPose pose;  // the solved pose (projected, clamped, yaw wrapped)
  double initial_cost = 0.0;  // Ceres' cost at the (clamped) start
  double final_cost = 0.0;    // Ceres' final cost (before the projection)
  int iterations = 0;         // Ceres steps taken (successful + unsuccessful),
                              // over all solves
  int solves = 0;             // Ceres solves (1 + active-set re-solves)
  std::string message;        // why, in words (e.g. "in fan, occluded by ...")

  // One line: status, cost, iterations and the message.
  std::string BriefReport() const;
};
const char* ViewSearchStatusName(ViewSearchResult::Status status);

// Thread-safe: FindView may run from many threads at once.
class ViewSearch {
 public:
  // Keeps references; all must outlive the search. Throws InputError when
  // the options fail IsValid or preferred_range is outside the sonar's
  // range.
  ViewSearch(const ViewSearchOptions& options, const SonarModel& sonar,
             const MotionValidator& validator);

  // One local solve from `start` for structure node `target`. A start
  // outside the box or the pitch bounds is clamped into them first (Ceres
  // needs a feasible start). Throws InputError for a target id outside the
  // structure or a non-finite start.
  ViewSearchResult FindView(int32_t target, const SonarPose& start) const;

  // The residuals (r_plane, r_angle, r_range, r_front) of `target` at `pose`
  // and, when `jacobian` is not null, their derivatives with respect to
  // (p_x, p_y, p_z, psi, theta), one row per residual: evaluated by the same
  // Ceres AutoDiffCostFunction that FindView solves with. Returns false when
  // the evaluation fails or a value asked for is not finite (e.g. the
  // derivatives at d = 0); the outputs are then unspecified.
  // Throws InputError for a target id outside the structure.
  bool EvaluateResiduals(int32_t target, const SonarPose& pose,
                         Eigen::Vector4d* residuals,
                         Eigen::Matrix<double, 4, 5>* jacobian) const;

  // The range r_range aims for [m] (options().preferred_range, or the middle
  // of the sonar's range when that is 0).
  double preferred_range() const { return preferred_range_; }

  const ViewSearchOptions& options() const { return options_; }

 private:
  ViewSearchOptions options_;
  double preferred_range_ = 0.0;
  const SonarModel& sonar_;
  const MotionValidator& validator_;
};

}  // namespace coverwalk
