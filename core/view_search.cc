#include "core/view_search.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include "core/errors.h"

namespace coverwalk {
namespace {

constexpr int kNumResiduals = 4;

// Tolerances of the solve. Feasible targets have a zero-residual manifold of
// solutions, where Levenberg-Marquardt converges quadratically: a few extra
// steps take r_plane from 1e-8 to round-off, which the zero-thickness fan
// needs (the projection below then only removes the last ulps). Infeasible
// ones (a bound active at a non-zero cost) end by max_iterations at worst.
constexpr double kFunctionTolerance = 1e-14;
constexpr double kParameterTolerance = 1e-14;
constexpr double kGradientTolerance = 1e-16;

// Ceres solves per FindView: the first, then active-set re-solves (see
// FindView) while a bound blocks the descent.
constexpr int kMaxSolves = 3;
// Sensor-target distance below which the residuals count as undefined [m].
constexpr double kMinDistance = 1e-9;
// |dcost/dx_k| above which a coordinate on its bound counts as pushed out.
constexpr double kActiveGradient = 1e-12;

// The residuals of one target; see view_search.h for the maths. Templated on
// the scalar so that ceres::AutoDiffCostFunction differentiates it with Jets:
// the only branches on a Jet, the undefined-at-d = 0 guard and the hinge of
// r_front, compare the scalar part only (Ceres' Jet comparison operators),
// so every evaluated branch is differentiated exactly.
struct ViewResidual {
  Vec3 target;          // s [m]
  Vec3 normal;          // m, unit
  double inv_range;     // 1 / preferred_range [1/m]
  double range;         // preferred_range [m]
  double inv_half_fov;  // 2 / fov [1/rad]
  bool front;           // r_front on
  double cos_max_front;
  double front_weight;

  template <typename T>
  bool operator()(const T* p, const T* angles, T* r) const {
    const T d[3] = {T(target.x()) - p[0], T(target.y()) - p[1],
                    T(target.z()) - p[2]};
    const T cy = ceres::cos(angles[0]), sy = ceres::sin(angles[0]);
    const T cp = ceres::cos(angles[1]), sp = ceres::sin(angles[1]);
    // f = (cp cy, cp sy, sp), l = (-sy, cy, 0), n = f x l =
    // (-sp cy, -sp sy, cp).
    const T along = cp * cy * d[0] + cp * sy * d[1] + sp * d[2];
    const T across = -sy * d[0] + cy * d[1];
    const T off_plane = -sp * cy * d[0] - sp * sy * d[1] + cp * d[2];
    const T dist = ceres::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    // Undefined at d = 0 (and the derivatives blow up near it): report a
    // failed evaluation, which Ceres treats as a rejected step (silently,
    // unlike non-finite values, which it logs).
    if (dist <= kMinDistance) return false;
    r[0] = off_plane * inv_range;
    r[1] = ceres::atan2(across, along) * inv_half_fov;
    r[2] = (dist - range) * inv_range;
    r[3] = T(0.0);
    if (front) {
      const T g =
          cos_max_front +
          (normal.x() * d[0] + normal.y() * d[1] + normal.z() * d[2]) / dist;
      if (g > 0.0) r[3] = front_weight * g;
    }
    return true;
  }
};

using ViewCost = ceres::AutoDiffCostFunction<ViewResidual, kNumResiduals, 3, 2>;

bool Finite(double x) { return std::isfinite(x); }

std::string Str(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// Wraps an angle to [-pi, pi].
double WrapAngle(double a) { return std::remainder(a, 2.0 * kPi); }

// The fan at (psi, theta) and at (psi + pi, pi - theta) is the same set
// (f is the same, l and n change sign, |angle| and |n.d| do not). The solver
// therefore works with an unfolded pitch whose interval is
// [min, max] united with its mirror [pi - max, pi - min] (mod 2 pi) when the
// two touch: unbounded for the full [-pi/2, pi/2], [min, pi - min] when
// max = pi/2, [-pi - max, max] when min = -pi/2, else [min, max]. This keeps
// Ceres off the pitch bounds at +-pi/2 where its projected steps stall.
struct PitchInterval {
  double lo, hi;
};
PitchInterval SolverPitchRange(const CspaceBox& cspace) {
  constexpr double kTouch = 1e-12;  // rad
  const bool top = cspace.max_pitch >= kPi / 2.0 - kTouch;
  const bool bottom = cspace.min_pitch <= -kPi / 2.0 + kTouch;
  const double inf = std::numeric_limits<double>::infinity();
  if (top && bottom) return {-inf, inf};
  if (top) return {cspace.min_pitch, kPi - cspace.min_pitch};
  if (bottom) return {-kPi - cspace.max_pitch, cspace.max_pitch};
  return {cspace.min_pitch, cspace.max_pitch};
}

// The same fan with pitch in [-pi/2, pi/2] and yaw in [-pi, pi].
void FoldPitch(double* yaw, double* pitch) {
  double t = std::remainder(*pitch, 2.0 * kPi);
  if (t > kPi / 2.0) {
    t = kPi - t;
    *yaw += kPi;
  } else if (t < -kPi / 2.0) {
    t = -kPi - t;
    *yaw += kPi;
  }
  *pitch = t;
  *yaw = WrapAngle(*yaw);
}

// Why the exact InFan test rejects `pose`, in words (the first failed
// condition, in SonarModel::InFan's order).
std::string WhyNotInFan(const SonarOptions& sonar, const StructureNode& node,
                        const SonarPose& pose) {
  const SonarFrame frame = SonarFrame::FromYawPitch(pose.yaw, pose.pitch);
  const Vec3 d = node.position - pose.position;
  const double dist = d.norm();
  std::ostringstream out;
  const double slab =
      std::max(0.5 * sonar.beam_thickness, 1e-9 * std::max(1.0, dist));
  const double angle = std::atan2(frame.lateral.dot(d), frame.forward.dot(d));
  if (std::abs(frame.normal.dot(d)) > slab) {
    out << "target " << std::abs(frame.normal.dot(d)) << " m off the fan plane";
  } else if (dist < sonar.min_range || dist > sonar.max_range) {
    out << "range " << dist << " m outside [" << sonar.min_range << ", "
        << sonar.max_range << "] m";
  } else if (std::abs(angle) > 0.5 * DegToRad(sonar.field_of_view_deg)) {
    out << "fan angle " << RadToDeg(angle) << " deg outside +-"
        << 0.5 * sonar.field_of_view_deg << " deg";
  } else {
    out << "incidence beyond " << sonar.max_incidence_deg << " deg";
  }
  return out.str();
}

}  // namespace

bool ViewSearchOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!Finite(preferred_range) || preferred_range < 0.0) {
    out << "ViewSearchOptions.preferred_range = " << preferred_range
        << " m; expected 0 (middle of the sonar's range) or a range > 0 m";
  } else if (!Finite(max_front_angle_deg) || max_front_angle_deg <= 0.0 ||
             max_front_angle_deg > 90.0) {
    out << "ViewSearchOptions.max_front_angle_deg = " << max_front_angle_deg
        << "; expected an angle in (0, 90] deg";
  } else if (!Finite(front_weight) || front_weight < 0.0) {
    out << "ViewSearchOptions.front_weight = " << front_weight
        << "; expected a finite weight >= 0";
  } else if (max_iterations < 1) {
    out << "ViewSearchOptions.max_iterations = " << max_iterations
        << "; expected at least 1";
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

const char* ViewSearchStatusName(ViewSearchResult::Status status) {
  switch (status) {
    case ViewSearchResult::Status::kFound:
      return "found";
    case ViewSearchResult::Status::kNotInFan:
      return "not_in_fan";
    case ViewSearchResult::Status::kOccluded:
      return "occluded";
    case ViewSearchResult::Status::kInCollision:
      return "in_collision";
  }
  return "unknown";
}

std::string ViewSearchResult::BriefReport() const {
  std::ostringstream out;
  out << ViewSearchStatusName(status) << ": cost " << initial_cost << " -> "
      << final_cost << " in " << iterations << " iterations; " << message;
  return out.str();
}

ViewSearch::ViewSearch(const ViewSearchOptions& options,
                       const SonarModel& sonar,
                       const MotionValidator& validator)
    : options_(options), sonar_(sonar), validator_(validator) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("ViewSearch: " + error);
  const SonarOptions& so = sonar_.options();
  preferred_range_ = options_.preferred_range == 0.0
                         ? 0.5 * (so.min_range + so.max_range)
                         : options_.preferred_range;
  if (preferred_range_ < so.min_range || preferred_range_ > so.max_range) {
    throw InputError("ViewSearch: ViewSearchOptions.preferred_range = " +
                     Str(options_.preferred_range) +
                     " m is outside the sonar's range [" + Str(so.min_range) +
                     ", " + Str(so.max_range) +
                     "] m; expected 0 (the middle) or a range in it");
  }
}

namespace {

// A new cost function for node `node` (Ceres takes ownership when it is
// added to a problem).
std::unique_ptr<ViewCost> MakeCost(const StructureNode& node,
                                   const ViewSearchOptions& options,
                                   double preferred_range,
                                   const SonarOptions& sonar) {
  auto* functor =
      new ViewResidual{node.position,
                       node.normal,
                       1.0 / preferred_range,
                       preferred_range,
                       2.0 / DegToRad(sonar.field_of_view_deg),
                       options.view_from_front,
                       std::cos(DegToRad(options.max_front_angle_deg)),
                       options.front_weight};
  return std::make_unique<ViewCost>(functor);
}

void CheckTarget(int32_t target, const Structure& structure) {
  if (target < 0 || target >= structure.size()) {
    throw InputError("ViewSearch: target node " + std::to_string(target) +
                     " is outside the structure's ids [0, " +
                     std::to_string(structure.size()) + ")");
  }
}

}  // namespace

bool ViewSearch::EvaluateResiduals(
    int32_t target, const SonarPose& pose, Eigen::Vector4d* residuals,
    Eigen::Matrix<double, 4, 5>* jacobian) const {
  CheckTarget(target, sonar_.structure());
  const std::unique_ptr<ViewCost> cost =
      MakeCost(sonar_.structure().nodes[target], options_, preferred_range_,
               sonar_.options());
  const double p[3] = {pose.position.x(), pose.position.y(), pose.position.z()};
  const double angles[2] = {pose.yaw, pose.pitch};
  const double* parameters[2] = {p, angles};
  double r[kNumResiduals];
  // Ceres' layout: one row-major kNumResiduals x block_size matrix per block.
  double jp[kNumResiduals * 3];
  double ja[kNumResiduals * 2];
  double* jacobians[2] = {jp, ja};
  if (!cost->Evaluate(parameters, r,
                      jacobian != nullptr ? jacobians : nullptr)) {
    return false;
  }
  // Ceres checks finiteness in the solver, not in CostFunction::Evaluate.
  bool finite = std::all_of(r, r + kNumResiduals, Finite);
  if (jacobian != nullptr) {
    finite = finite && std::all_of(jp, jp + kNumResiduals * 3, Finite) &&
             std::all_of(ja, ja + kNumResiduals * 2, Finite);
  }
  if (!finite) return false;
  if (residuals != nullptr) {
    *residuals = Eigen::Vector4d(r[0], r[1], r[2], r[3]);
  }
  if (jacobian != nullptr) {
    for (int i = 0; i < kNumResiduals; ++i) {
      for (int j = 0; j < 3; ++j) (*jacobian)(i, j) = jp[3 * i + j];
      for (int j = 0; j < 2; ++j) (*jacobian)(i, 3 + j) = ja[2 * i + j];
    }
  }
  return true;
}

ViewSearchResult ViewSearch::FindView(int32_t target,
                                      const SonarPose& start) const {
  const Structure& structure = sonar_.structure();
  CheckTarget(target, structure);
  if (!start.position.allFinite() || !Finite(start.yaw) ||
      !Finite(start.pitch)) {
    throw InputError("ViewSearch: start pose (" + Str(start.position.x()) +
                     ", " + Str(start.position.y()) + ", " +
                     Str(start.position.z()) + "), yaw " + Str(start.yaw) +
                     ", pitch " + Str(start.pitch) + " must be finite");
  }
  const StructureNode& node = structure.nodes[target];
  const CspaceBox& cspace = validator_.cspace();
  const Aabb& box = cspace.box;

  // x = (p, psi, theta) in two blocks, started inside the bounds; theta is
  // the unfolded pitch (SolverPitchRange).
  const PitchInterval pitch_range = SolverPitchRange(cspace);
  double lo[5], hi[5];
  for (int k = 0; k < 3; ++k) {
    lo[k] = box.min[k];
    hi[k] = box.max[k];
  }
  lo[3] = -std::numeric_limits<double>::infinity();
  hi[3] = std::numeric_limits<double>::infinity();
  lo[4] = pitch_range.lo;
  hi[4] = pitch_range.hi;
  double p[3];
  for (int k = 0; k < 3; ++k) {
    p[k] = std::clamp(start.position[k], lo[k], hi[k]);
  }
  double angles[2] = {
      start.yaw, std::clamp(start.pitch, cspace.min_pitch, cspace.max_pitch)};
  double* const x[5] = {&p[0], &p[1], &p[2], &angles[0], &angles[1]};
  bool fixed[5];
  for (int k = 0; k < 5; ++k) fixed[k] = lo[k] == hi[k];

  ViewSearchResult result;
  result.pose = SonarPose{Vec3(p[0], p[1], p[2]), angles[0], angles[1]};
  if ((node.position - result.pose.position).norm() <= kMinDistance) {
    result.status = ViewSearchResult::Status::kNotInFan;
    result.message =
        "start on the target: the residuals are undefined there (no solve)";
    return result;
  }

  const std::unique_ptr<ViewCost> cost =
      MakeCost(node, options_, preferred_range_, sonar_.options());
  ceres::Solver::Options solver_options;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.function_tolerance = kFunctionTolerance;
  solver_options.parameter_tolerance = kParameterTolerance;
  solver_options.gradient_tolerance = kGradientTolerance;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.logging_type = ceres::SILENT;
  solver_options.num_threads = 1;

  ceres::Solver::Summary summary;
  for (int solve = 0; solve < kMaxSolves; ++solve) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);  // owns the manifolds
    problem.AddResidualBlock(cost.get(), nullptr, p, angles);
    std::vector<int> held;
    for (int k = 0; k < 3; ++k) {
      if (fixed[k]) {
        held.push_back(k);
      } else {
        problem.SetParameterLowerBound(p, k, lo[k]);
        problem.SetParameterUpperBound(p, k, hi[k]);
      }
    }
    if (held.size() == 3) {
      problem.SetParameterBlockConstant(p);
    } else if (!held.empty()) {
      problem.SetManifold(p, new ceres::SubsetManifold(3, held));
    }
    if (fixed[4]) {
      problem.SetManifold(angles, new ceres::SubsetManifold(2, {1}));
    } else if (std::isfinite(lo[4])) {
      problem.SetParameterLowerBound(angles, 1, lo[4]);
      problem.SetParameterUpperBound(angles, 1, hi[4]);
    }

    ceres::Solve(solver_options, &problem, &summary);
    if (solve == 0) result.initial_cost = summary.initial_cost;
    result.final_cost = summary.final_cost;
    result.iterations += std::max(0, summary.num_successful_steps) +
                         std::max(0, summary.num_unsuccessful_steps);
    result.solves = solve + 1;
    if (!summary.IsSolutionUsable() || solve + 1 == kMaxSolves) break;

    // Active set: hold the coordinates that sit on a bound with the
    // gradient J^T r pointing out of the box, and solve again.
    const double* parameters[2] = {p, angles};
    double r[kNumResiduals], jp[kNumResiduals * 3], ja[kNumResiduals * 2];
    double* jacobians[2] = {jp, ja};
    if (!cost->Evaluate(parameters, r, jacobians)) break;
    bool more = false;
    for (int k = 0; k < 5; ++k) {
      if (fixed[k]) continue;
      double g = 0.0;
      for (int i = 0; i < kNumResiduals; ++i) {
        g += r[i] * (k < 3 ? jp[3 * i + k] : ja[2 * i + (k - 3)]);
      }
      const bool out = (*x[k] <= lo[k] && g > kActiveGradient) ||
                       (*x[k] >= hi[k] && g < -kActiveGradient);
      if (!out) continue;
      *x[k] = *x[k] <= lo[k] ? lo[k] : hi[k];
      fixed[k] = true;
      more = true;
    }
    if (!more) break;
  }

  result.pose.position = Vec3(p[0], p[1], p[2]);
  result.pose.yaw = angles[0];
  result.pose.pitch = angles[1];
  FoldPitch(&result.pose.yaw, &result.pose.pitch);
  result.pose.pitch =
      std::clamp(result.pose.pitch, cspace.min_pitch, cspace.max_pitch);
  if (!summary.IsSolutionUsable() || !result.pose.position.allFinite() ||
      !Finite(result.pose.yaw) || !Finite(result.pose.pitch)) {
    result.status = ViewSearchResult::Status::kNotInFan;
    result.message = std::string("Ceres found no usable solution (") +
                     ceres::TerminationTypeToString(summary.termination_type) +
                     "): " + summary.message;
    return result;
  }

  // Onto the fan plane through the target, then back into the box.
  const SonarFrame frame =
      SonarFrame::FromYawPitch(result.pose.yaw, result.pose.pitch);
  const Vec3 on_plane =
      result.pose.position +
      frame.normal.dot(node.position - result.pose.position) * frame.normal;
  result.pose.position = on_plane.cwiseMax(box.min).cwiseMin(box.max);

  if (!sonar_.InFan(result.pose, target)) {
    result.status = ViewSearchResult::Status::kNotInFan;
    result.message =
        "not in fan: " + WhyNotInFan(sonar_.options(), node, result.pose) +
        " (Ceres: " + summary.message + ")";
    return result;
  }
  const Configuration q_view{result.pose.position, result.pose.pitch};
  if (!validator_.IsFree(q_view)) {
    result.status = ViewSearchResult::Status::kInCollision;
    result.message = cspace.Contains(q_view)
                         ? "in fan, the vehicle collides with the scene"
                         : "in fan, the vehicle is outside the C-space box";
    return result;
  }
  if (!sonar_.Sees(result.pose, target)) {
    result.status = ViewSearchResult::Status::kOccluded;
    result.message = "in fan, sight line occluded by the scene";
    return result;
  }
  result.status = ViewSearchResult::Status::kFound;
  result.message = "in fan, in line of sight, vehicle free";
  return result;
}

}  // namespace coverwalk
