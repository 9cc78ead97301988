#include "experiments/walk_verifier.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/parallel_for.h"
#include "core/vehicle_model.h"

namespace coverwalk {
namespace {

// Largest difference between an unobservable node's stored position and
// the structure node's position before the graph counts as foreign [m].
constexpr double kPositionTolerance = 1e-6;
// Target ids quoted in the uncovered-targets problem.
constexpr size_t kQuotedTargets = 10;

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string Point(const Vec3& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

// Wrapped |a - b| in [0, pi].
double AngleDifference(double a, double b) {
  const double d = std::remainder(a - b, 2.0 * kPi);
  return std::abs(d);
}

// One distinct leg of the walk as flown: the arc of a step between two
// poses (its graph nodes, or the rows before and at the step), and what its
// re-simulation gives.
struct Leg {
  int32_t arc = -1;
  size_t first_step = 0;  // first step (1-based) travelling it
  Configuration from;
  Configuration to;
  double yaw = 0.0;          // the yaw the sonar is simulated with
  bool first_of_arc = true;  // the graph-arc checks (yaw) run once per arc
  bool outside_cspace = false;
  bool from_outside = false;  // which end left the box (the first one)
  bool collides = false;
  bool yaw_mismatch = false;
  double model_yaw = 0.0;  // psi_uv of the arc's graph nodes
  std::vector<int32_t> observed;
  int64_t cached_only = 0;
  int64_t simulated_only = 0;
  ObserveStats observe;
};

bool SamePose(const Configuration& a, const Configuration& b) {
  return a.position.x() == b.position.x() && a.position.y() == b.position.y() &&
         a.position.z() == b.position.z() && a.pitch == b.pitch;
}

std::string Degrees(double rad) { return Num(rad * 180.0 / kPi) + " deg"; }

// Sizes of a \ b and b \ a for ascending sets.
void SetDifferenceSizes(const std::vector<int32_t>& a,
                        std::span<const int32_t> b, int64_t* only_a,
                        int64_t* only_b) {
  *only_a = 0;
  *only_b = 0;
  size_t i = 0;
  size_t j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i] < b[j])) {
      ++*only_a;
      ++i;
    } else if (i == a.size() || b[j] < a[i]) {
      ++*only_b;
      ++j;
    } else {
      ++i;
      ++j;
    }
  }
}

class Collector {
 public:
  Collector(WalkVerifyResult* result, int max_messages)
      : result_(result), max_(static_cast<size_t>(max_messages)) {}
  void Problem(const std::string& text) {
    ++result_->num_problems;
    if (result_->problems.size() < max_) result_->problems.push_back(text);
    if (result_->message.empty()) result_->message = text;
  }
  void Warning(const std::string& text) {
    ++result_->num_warnings;
    if (result_->warnings.size() < max_) result_->warnings.push_back(text);
  }

 private:
  WalkVerifyResult* result_;
  size_t max_;
};

// "step k: arc A (node t -> node h)", k the 1-based step (the walk CSV's
// step column).
std::string ArcName(const CoverageGraph& graph, size_t step, int32_t arc) {
  const GraphArc& a = graph.arcs[static_cast<size_t>(arc)];
  return "step " + std::to_string(step) + ": arc " + std::to_string(arc) +
         " (node " + std::to_string(a.tail) + " -> node " +
         std::to_string(a.head) + ")";
}

void CheckBelongs(const InspectionProblem& problem,
                  const CoverageGraph& graph) {
  graph.Validate("verify: graph");
  const Structure& structure = problem.structure();
  if (graph.num_targets != structure.size()) {
    throw InputError("verify: the graph has num_targets = " +
                     std::to_string(graph.num_targets) +
                     " but the problem has " +
                     std::to_string(structure.size()) +
                     " structure nodes; expected the graph built for this "
                     "problem (same config, mesh and spacing)");
  }
  for (const UnobservableNode& u : graph.unobservable) {
    const Vec3& p = structure.nodes[static_cast<size_t>(u.node)].position;
    if (!((u.position - p).norm() <= kPositionTolerance)) {
      throw InputError("verify: the graph's unobservable node " +
                       std::to_string(u.node) + " is at " + Point(u.position) +
                       " m but structure node " + std::to_string(u.node) +
                       " is at " + Point(p) +
                       " m; expected the graph built for this problem");
    }
  }
}

}  // namespace

bool WalkVerifyOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!(yaw_tolerance >= 0.0) || std::isinf(yaw_tolerance)) {
    out << "yaw_tolerance must be a finite angle >= 0 rad, got "
        << yaw_tolerance;
  } else if (!(waypoint_position_tolerance >= 0.0)) {
    out << "waypoint_position_tolerance must be >= 0 m (infinity disables), "
           "got "
        << waypoint_position_tolerance;
  } else if (!(waypoint_angle_tolerance >= 0.0)) {
    out << "waypoint_angle_tolerance must be >= 0 rad (infinity disables), "
           "got "
        << waypoint_angle_tolerance;
  } else if (!(cost_tolerance >= 0.0)) {
    out << "cost_tolerance must be >= 0 (relative; infinity disables), got "
        << cost_tolerance;
  } else if (max_messages < 0) {
    out << "max_messages must be >= 0, got " << max_messages;
  } else if (threads < 0) {
    out << "threads must be >= 0 (0 = all hardware threads), got " << threads;
  }
  const std::string text = out.str();
  if (error != nullptr) *error = text;
  return text.empty();
}

const char* WalkVerifyStatusName(WalkVerifyStatus status) {
  switch (status) {
    case WalkVerifyStatus::kVerified:
      return "verified";
    case WalkVerifyStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

double WalkVerifyResult::coverage() const {
  if (observable_targets == 0) return 1.0;
  return static_cast<double>(covered_targets) / observable_targets;
}

std::string WalkVerifyResult::BriefReport() const {
  std::ostringstream s;
  s << "verify: " << WalkVerifyStatusName(status) << ", " << covered_targets
    << "/" << observable_targets << " observable targets covered ("
    << unobservable_targets << " unobservable), " << walk_arcs << " arcs, "
    << collision_arcs << " colliding, "
    << (closed_at_depot ? "closed at q0" : "not closed at q0") << ", length "
    << length << " m, " << num_problems << " problems, " << num_warnings
    << " warnings, " << seconds << " s";
  return s.str();
}

std::string WalkVerifyResult::FullReport() const {
  std::ostringstream s;
  s << "VERIFY WALK\n"
    << "  status:                  " << WalkVerifyStatusName(status) << "\n"
    << "  message:                 " << message << "\n"
    << "  walk arcs:               " << walk_arcs << " (" << distinct_arcs
    << " distinct)\n"
    << "  invalid arc ids:         " << invalid_arc_ids << "\n"
    << "  breaks:                  " << breaks << "\n"
    << "  closed at depot:         " << (closed_at_depot ? "yes" : "no")
    << "\n";
  if (waypoints > 0) {
    s << "  waypoints:               " << waypoints << " rows, "
      << misnumbered_rows << " misnumbered, " << mismatched_rows
      << " off the graph, " << length_mismatch_rows << " with a wrong length\n";
  }
  s << "  colliding arcs:          " << collision_arcs << "\n"
    << "  arcs outside C-space:    " << outside_cspace_arcs << "\n"
    << "  arcs with wrong yaw:     " << yaw_mismatch_arcs << "\n"
    << "  structure nodes:         " << num_targets << " ("
    << unobservable_targets << " listed unobservable)\n"
    << "  observable covered:      " << covered_targets << " of "
    << observable_targets << " (" << 100.0 * coverage() << "%)\n"
    << "  unobservable yet seen:   " << covered_unobservable << "\n"
    << "  arcs with stale sets:    " << arcs_with_set_mismatch << " ("
    << cached_only_observations << " cached only, "
    << simulated_only_observations << " re-simulated only)\n"
    << "  walk cost:               " << walk_cost << " m (re-measured "
    << length << " m, graph arc costs " << graph_cost << " m)\n"
    << "  sonar:                   " << observe.candidates << " candidates, "
    << observe.rays << " rays, " << observe.observed << " observations\n"
    << "  time:                    " << seconds << " s\n";
  s << "  problems (" << num_problems << "):\n";
  for (const std::string& p : problems) s << "    " << p << "\n";
  if (static_cast<int64_t>(problems.size()) < num_problems) {
    s << "    ... and " << num_problems - static_cast<int64_t>(problems.size())
      << " more\n";
  }
  s << "  warnings (" << num_warnings << "):\n";
  for (const std::string& w : warnings) s << "    " << w << "\n";
  if (static_cast<int64_t>(warnings.size()) < num_warnings) {
    s << "    ... and " << num_warnings - static_cast<int64_t>(warnings.size())
      << " more\n";
  }
  return s.str();
}

namespace {

// Row k of `rows` against the graph: the step column, the pose (q0's for
// row 0, the head of the row's arc otherwise), the yaw and the cumulative
// length (see the header comment). Rows of out-of-range arcs are left to the
// structure check; lengths are not compared from the first such row on.
void CheckWaypoints(const CoverageGraph& graph,
                    const std::vector<WalkWaypoint>& rows,
                    const WalkVerifyOptions& options, WalkVerifyResult* result,
                    Collector* collect) {
  const int32_t num_arcs = graph.num_arcs();
  auto valid = [&](int32_t a) { return a >= 0 && a < num_arcs; };
  result->waypoints = static_cast<int64_t>(rows.size());

  size_t first_misnumbered = 0;
  for (size_t k = 0; k < rows.size(); ++k) {
    if (rows[k].step == static_cast<int64_t>(k)) continue;
    if (result->misnumbered_rows++ == 0) first_misnumbered = k;
  }
  if (result->misnumbered_rows > 0) {
    const size_t k = first_misnumbered;
    collect->Problem(
        "step " + std::to_string(k) + ": the row's step column says " +
        std::to_string(rows[k].step) + ", expected " + std::to_string(k) +
        " (rows are numbered 0, 1, 2, ... in file order; " +
        std::to_string(result->misnumbered_rows) +
        " rows in all are misnumbered: is a row missing, repeated or out of "
        "order?)");
  }

  const std::string tolerances =
      " (tolerances " + Num(options.waypoint_position_tolerance) + " m, " +
      Degrees(options.waypoint_angle_tolerance) + "): ";
  double cumulative = 0.0;  // L_k from the graph's node positions
  bool lengths_known = true;
  size_t first_bad_length = 0;
  double first_bad_expected = 0.0;
  for (size_t k = 0; k < rows.size(); ++k) {
    const WalkWaypoint& row = rows[k];
    int32_t node = graph.depot;
    std::string name =
        "step 0 (q0, the depot node " + std::to_string(graph.depot) + ")";
    int32_t yaw_arc = -1;  // the arc whose yaw the row must carry
    if (k == 0) {
      if (rows.size() > 1 && valid(rows[1].arc)) yaw_arc = rows[1].arc;
    } else {
      if (!valid(row.arc)) {
        lengths_known = false;
        continue;
      }
      const GraphArc& arc = graph.arcs[static_cast<size_t>(row.arc)];
      node = arc.head;
      yaw_arc = row.arc;
      cumulative += (graph.nodes[static_cast<size_t>(arc.head)].position -
                     graph.nodes[static_cast<size_t>(arc.tail)].position)
                        .norm();
      name = "step " + std::to_string(k) + " (arc " + std::to_string(row.arc) +
             ", node " + std::to_string(arc.tail) + " -> node " +
             std::to_string(arc.head) + ")";
    }
    const Configuration& q = graph.nodes[static_cast<size_t>(node)];
    std::vector<std::string> off;
    const double distance = (row.pose.position - q.position).norm();
    if (!(distance <= options.waypoint_position_tolerance)) {
      off.push_back("position " + Point(row.pose.position) + " m is " +
                    Num(distance) + " m from node " + std::to_string(node) +
                    "'s " + Point(q.position) + " m");
    }
    if (!(AngleDifference(row.pose.pitch, q.pitch) <=
          options.waypoint_angle_tolerance)) {
      off.push_back("pitch " + Degrees(row.pose.pitch) + ", node " +
                    std::to_string(node) + "'s is " + Degrees(q.pitch));
    }
    if (yaw_arc >= 0) {
      const double yaw = graph.arcs[static_cast<size_t>(yaw_arc)].yaw;
      if (!(AngleDifference(row.yaw, yaw) <=
            options.waypoint_angle_tolerance)) {
        off.push_back("yaw " + Degrees(row.yaw) + ", arc " +
                      std::to_string(yaw_arc) + "'s is " + Degrees(yaw));
      }
    }
    if (!off.empty()) {
      ++result->mismatched_rows;
      std::string text = name + " does not match the graph" + tolerances;
      for (size_t i = 0; i < off.size(); ++i) {
        text += (i == 0 ? "" : "; ") + off[i];
      }
      collect->Problem(text);
    }
    if (lengths_known) {
      const double bound = options.cost_tolerance * std::max(cumulative, 1.0);
      if (!(std::abs(row.length - cumulative) <= bound)) {
        if (result->length_mismatch_rows++ == 0) {
          first_bad_length = k;
          first_bad_expected = cumulative;
        }
      }
    }
  }
  if (result->length_mismatch_rows > 0) {
    const size_t k = first_bad_length;
    const double bound =
        options.cost_tolerance * std::max(first_bad_expected, 1.0);
    collect->Problem(
        "step " + std::to_string(k) + ": length_m " + Num(rows[k].length) +
        " m differs from the cumulative length re-measured from the graph, " +
        Num(first_bad_expected) + " m, by more than " + Num(bound) + " m (" +
        std::to_string(result->length_mismatch_rows) + " of " +
        std::to_string(rows.size()) + " rows differ)");
  }
}

// The distinct legs of the walk, in order of first travel: the in-range
// arcs between their graph nodes (rows == nullptr), or between the rows
// before and at their step.
std::vector<Leg> DistinctLegs(const CoverageGraph& graph,
                              const std::vector<int32_t>& arcs,
                              const std::vector<WalkWaypoint>* rows) {
  const int32_t num_arcs = graph.num_arcs();
  std::vector<Leg> legs;
  // Per arc, its legs (indices into `legs`).
  std::vector<std::vector<int32_t>> of_arc(static_cast<size_t>(num_arcs));
  for (size_t i = 0; i < arcs.size(); ++i) {
    const int32_t id = arcs[i];
    if (id < 0 || id >= num_arcs) continue;
    const GraphArc& arc = graph.arcs[static_cast<size_t>(id)];
    Leg leg;
    leg.arc = id;
    leg.first_step = i + 1;
    if (rows == nullptr) {
      leg.from = graph.nodes[static_cast<size_t>(arc.tail)];
      leg.to = graph.nodes[static_cast<size_t>(arc.head)];
      leg.yaw = ArcYaw(leg.from.position, leg.to.position, arc.yaw);
    } else {
      leg.from = (*rows)[i].pose;
      leg.to = (*rows)[i + 1].pose;
      leg.yaw = (*rows)[i + 1].yaw;
    }
    std::vector<int32_t>& same_arc = of_arc[static_cast<size_t>(id)];
    const bool seen =
        std::any_of(same_arc.begin(), same_arc.end(), [&](int32_t other) {
          const Leg& o = legs[static_cast<size_t>(other)];
          return SamePose(o.from, leg.from) && SamePose(o.to, leg.to) &&
                 o.yaw == leg.yaw;
        });
    if (seen) continue;
    leg.first_of_arc = same_arc.empty();
    same_arc.push_back(static_cast<int32_t>(legs.size()));
    legs.push_back(std::move(leg));
  }
  return legs;
}

WalkVerifyResult Verify(const InspectionProblem& problem,
                        const CoverageGraph& graph, const Walk& walk,
                        const std::vector<WalkWaypoint>* rows,
                        const WalkVerifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  WalkVerifyResult result;
  Collector collect(&result, options.max_messages);
  const std::vector<int32_t>& arcs = walk.arcs;
  const int32_t num_arcs = graph.num_arcs();
  auto valid = [&](int32_t a) { return a >= 0 && a < num_arcs; };
  result.walk_arcs = static_cast<int64_t>(arcs.size());
  result.walk_cost = walk.cost;

  // Structure: ids, chain, closure. Step k (1-based) travels arcs[k - 1].
  for (size_t i = 0; i < arcs.size(); ++i) {
    const size_t step = i + 1;
    if (!valid(arcs[i])) {
      ++result.invalid_arc_ids;
      collect.Problem(
          "step " + std::to_string(step) + ": arc id " +
          std::to_string(arcs[i]) +
          " is out of range [0, num_arcs = " + std::to_string(num_arcs) + ")");
      continue;
    }
    const GraphArc& arc = graph.arcs[static_cast<size_t>(arcs[i])];
    result.length += (graph.nodes[static_cast<size_t>(arc.head)].position -
                      graph.nodes[static_cast<size_t>(arc.tail)].position)
                         .norm();
    result.graph_cost += arc.cost;
    if (i + 1 < arcs.size() && valid(arcs[i + 1])) {
      const GraphArc& next = graph.arcs[static_cast<size_t>(arcs[i + 1])];
      if (arc.head != next.tail) {
        ++result.breaks;
        collect.Problem("steps " + std::to_string(step) + " -> " +
                        std::to_string(step + 1) + ": arc " +
                        std::to_string(arcs[i]) + " ends at node " +
                        std::to_string(arc.head) + " but arc " +
                        std::to_string(arcs[i + 1]) + " starts at node " +
                        std::to_string(next.tail));
      }
    }
  }
  result.arcs_consistent = result.invalid_arc_ids == 0 && result.breaks == 0;
  result.closed_at_depot = true;
  if (!arcs.empty()) {
    const std::string depot = std::to_string(graph.depot);
    const int32_t first = arcs.front();
    const int32_t last = arcs.back();
    if (!valid(first) ||
        graph.arcs[static_cast<size_t>(first)].tail != graph.depot) {
      result.closed_at_depot = false;
      collect.Problem(
          "walk does not start at the depot (node " + depot + "): " +
          (valid(first) ? ArcName(graph, 1, first) + " starts at node " +
                              std::to_string(graph.arcs[first].tail)
                        : "its first arc id is out of range"));
    }
    if (!valid(last) ||
        graph.arcs[static_cast<size_t>(last)].head != graph.depot) {
      result.closed_at_depot = false;
      collect.Problem("walk does not end at the depot (node " + depot + "): " +
                      (valid(last) ? ArcName(graph, arcs.size(), last) +
                                         " ends at node " +
                                         std::to_string(graph.arcs[last].head)
                                   : "its last arc id is out of range"));
    }
  }

  if (rows != nullptr) CheckWaypoints(graph, *rows, options, &result, &collect);

  std::vector<Leg> legs = DistinctLegs(graph, arcs, rows);
  result.distinct_arcs = static_cast<int64_t>(legs.size());

  // Re-simulation, one slot per distinct leg.
  const SonarModel& sonar = problem.sonar();
  const CspaceBox& cspace = problem.cspace();
  const CollisionChecker& collisions = problem.scene().collisions();
  const double radius = problem.validator().vehicle().radius;
  ParallelFor(static_cast<int>(legs.size()), options.threads, [&](int l) {
    Leg& leg = legs[static_cast<size_t>(l)];
    const GraphArc& arc = graph.arcs[static_cast<size_t>(leg.arc)];
    if (options.check_cspace) {
      leg.from_outside = !cspace.Contains(leg.from);
      leg.outside_cspace = leg.from_outside || !cspace.Contains(leg.to);
    }
    if (options.check_collisions) {
      leg.collides = collisions.CapsuleCollides(leg.from.position,
                                                leg.to.position, radius);
    }
    leg.model_yaw =
        ArcYaw(graph.nodes[static_cast<size_t>(arc.tail)].position,
               graph.nodes[static_cast<size_t>(arc.head)].position, arc.yaw);
    if (options.check_yaw && leg.first_of_arc) {
      leg.yaw_mismatch =
          !(AngleDifference(leg.model_yaw, arc.yaw) <= options.yaw_tolerance);
    }
    leg.observed = sonar.ObserveArc(leg.from, leg.to, leg.yaw, &leg.observe);
    SetDifferenceSizes(leg.observed, graph.Observations(leg.arc),
                       &leg.simulated_only, &leg.cached_only);
  });

  // Motion problems and set warnings, in order of first travel.
  std::vector<uint8_t> seen(static_cast<size_t>(graph.num_targets), 0);
  for (const Leg& leg : legs) {
    const GraphArc& arc = graph.arcs[static_cast<size_t>(leg.arc)];
    const std::string name = ArcName(graph, leg.first_step, leg.arc);
    if (leg.outside_cspace) {
      ++result.outside_cspace_arcs;
      const Configuration& q = leg.from_outside ? leg.from : leg.to;
      const std::string where =
          rows == nullptr
              ? "node " + std::to_string(leg.from_outside ? arc.tail : arc.head)
              : "the waypoint of step " +
                    std::to_string(leg.first_step - (leg.from_outside ? 1 : 0));
      collect.Problem(name + " leaves the C-space box: " + where + " at " +
                      Point(q.position) + " m, pitch " + Degrees(q.pitch));
    }
    if (leg.collides) {
      ++result.collision_arcs;
      collect.Problem(name + " collides: the vehicle sphere (radius " +
                      Num(radius) + " m) swept along it touches the scene");
    }
    if (leg.yaw_mismatch) {
      ++result.yaw_mismatch_arcs;
      collect.Problem(name + " stores yaw " + Num(arc.yaw) +
                      " rad but the vehicle travels it at " +
                      Num(leg.model_yaw) + " rad");
    }
    if (leg.cached_only != 0 || leg.simulated_only != 0) {
      ++result.arcs_with_set_mismatch;
      result.cached_only_observations += leg.cached_only;
      result.simulated_only_observations += leg.simulated_only;
      const std::string text =
          name +
          ": the cached observation set differs from the "
          "re-simulated one (" +
          std::to_string(leg.cached_only) + " cached only, " +
          std::to_string(leg.simulated_only) + " re-simulated only)";
      if (options.fail_on_set_mismatch) {
        collect.Problem(text);
      } else {
        collect.Warning(text);
      }
    }
    for (const int32_t k : leg.observed) seen[static_cast<size_t>(k)] = 1;
    result.observe += leg.observe;
  }

  // Coverage.
  result.num_targets = graph.num_targets;
  std::vector<uint8_t> unobservable(static_cast<size_t>(graph.num_targets), 0);
  for (const UnobservableNode& u : graph.unobservable) {
    unobservable[static_cast<size_t>(u.node)] = 1;
  }
  for (int32_t k = 0; k < graph.num_targets; ++k) {
    const size_t i = static_cast<size_t>(k);
    if (unobservable[i]) {
      ++result.unobservable_targets;
      if (seen[i]) ++result.covered_unobservable;
    } else if (seen[i]) {
      ++result.covered_targets;
    } else {
      result.uncovered_targets.push_back(k);
    }
  }
  result.observable_targets = graph.num_targets - result.unobservable_targets;
  if (!result.uncovered_targets.empty()) {
    std::ostringstream s;
    s << result.uncovered_targets.size() << " of " << result.observable_targets
      << " observable targets are not observed by the walk (";
    for (size_t i = 0;
         i < std::min(kQuotedTargets, result.uncovered_targets.size()); ++i) {
      s << (i == 0 ? "" : ", ") << result.uncovered_targets[i];
    }
    if (result.uncovered_targets.size() > kQuotedTargets) s << ", ...";
    s << ")";
    collect.Problem(s.str());
  }
  if (result.covered_unobservable > 0) {
    collect.Warning(std::to_string(result.covered_unobservable) +
                    " targets the graph lists as unobservable are observed "
                    "by the walk");
  }

  // Cost; for rows, the last row's length check above is this check.
  result.cost_mismatch = result.walk_cost - result.length;
  const double bound = options.cost_tolerance * std::max(result.length, 1.0);
  if (rows == nullptr && !(std::abs(result.cost_mismatch) <= bound)) {
    collect.Problem("walk cost " + Num(result.walk_cost) +
                    " m differs from its re-measured length " +
                    Num(result.length) + " m by more than " + Num(bound) +
                    " m (graph arc costs sum to " + Num(result.graph_cost) +
                    " m)");
  }

  result.status = result.num_problems == 0 ? WalkVerifyStatus::kVerified
                                           : WalkVerifyStatus::kFailed;
  if (result.verified()) result.message = "walk verified";
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return result;
}

void CheckInputs(const InspectionProblem& problem, const CoverageGraph& graph,
                 const WalkVerifyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("verify: " + error);
  CheckBelongs(problem, graph);
}

}  // namespace

WalkVerifyResult VerifyWalk(const InspectionProblem& problem,
                            const CoverageGraph& graph, const Walk& walk,
                            const WalkVerifyOptions& options) {
  CheckInputs(problem, graph, options);
  return Verify(problem, graph, walk, nullptr, options);
}

WalkVerifyResult VerifyWaypoints(const InspectionProblem& problem,
                                 const CoverageGraph& graph,
                                 const std::vector<WalkWaypoint>& rows,
                                 const WalkVerifyOptions& options) {
  CheckInputs(problem, graph, options);
  if (rows.empty()) {
    throw InputError(
        "verify: no waypoints (a walk CSV has at least row 0, q0)");
  }
  return Verify(problem, graph, WalkOfWaypoints(rows), &rows, options);
}

}  // namespace coverwalk
