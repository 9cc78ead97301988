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

// What one distinct arc of the walk gives when re-simulated.
struct ArcCheck {
  int32_t arc = -1;
  size_t first_position = 0;  // first walk position travelling it
  bool outside_cspace = false;
  bool collides = false;
  bool yaw_mismatch = false;
  double model_yaw = 0.0;
  std::vector<int32_t> observed;
  int64_t cached_only = 0;
  int64_t simulated_only = 0;
  ObserveStats observe;
};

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

std::string ArcName(const CoverageGraph& graph, size_t position, int32_t arc) {
  const GraphArc& a = graph.arcs[static_cast<size_t>(arc)];
  return "walk position " + std::to_string(position) + ": arc " +
         std::to_string(arc) + " (node " + std::to_string(a.tail) +
         " -> node " + std::to_string(a.head) + ")";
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
    << "  closed at depot:         " << (closed_at_depot ? "yes" : "no") << "\n"
    << "  colliding arcs:          " << collision_arcs << "\n"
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

WalkVerifyResult VerifyWalk(const InspectionProblem& problem,
                            const CoverageGraph& graph, const Walk& walk,
                            const WalkVerifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw InputError("verify: " + error);
  CheckBelongs(problem, graph);

  WalkVerifyResult result;
  Collector collect(&result, options.max_messages);
  const std::vector<int32_t>& arcs = walk.arcs;
  const int32_t num_arcs = graph.num_arcs();
  auto valid = [&](int32_t a) { return a >= 0 && a < num_arcs; };
  result.walk_arcs = static_cast<int64_t>(arcs.size());
  result.walk_cost = walk.cost;

  // Structure: ids, chain, closure.
  for (size_t i = 0; i < arcs.size(); ++i) {
    if (!valid(arcs[i])) {
      ++result.invalid_arc_ids;
      collect.Problem(
          "walk position " + std::to_string(i) + ": arc id " +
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
        collect.Problem("walk positions " + std::to_string(i) + " -> " +
                        std::to_string(i + 1) + ": arc " +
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
          (valid(first) ? ArcName(graph, 0, first) + " starts at node " +
                              std::to_string(graph.arcs[first].tail)
                        : "its first arc id is out of range"));
    }
    if (!valid(last) ||
        graph.arcs[static_cast<size_t>(last)].head != graph.depot) {
      result.closed_at_depot = false;
      const size_t pos = arcs.size() - 1;
      collect.Problem("walk does not end at the depot (node " + depot + "): " +
                      (valid(last)
                           ? ArcName(graph, pos, last) + " ends at node " +
                                 std::to_string(graph.arcs[last].head)
                           : "its last arc id is out of range"));
    }
  }

  // Distinct in-range arcs, in order of first travel.
  std::vector<ArcCheck> checks;
  {
    std::vector<int32_t> slot(static_cast<size_t>(num_arcs), -1);
    for (size_t i = 0; i < arcs.size(); ++i) {
      if (!valid(arcs[i])) continue;
      int32_t& s = slot[static_cast<size_t>(arcs[i])];
      if (s >= 0) continue;
      s = static_cast<int32_t>(checks.size());
      ArcCheck check;
      check.arc = arcs[i];
      check.first_position = i;
      checks.push_back(std::move(check));
    }
  }
  result.distinct_arcs = static_cast<int64_t>(checks.size());

  // Re-simulation, one slot per distinct arc.
  const SonarModel& sonar = problem.sonar();
  const CspaceBox& cspace = problem.cspace();
  const CollisionChecker& collisions = problem.scene().collisions();
  const double radius = problem.validator().vehicle().radius;
  ParallelFor(static_cast<int>(checks.size()), options.threads, [&](int c) {
    ArcCheck& check = checks[static_cast<size_t>(c)];
    const GraphArc& arc = graph.arcs[static_cast<size_t>(check.arc)];
    const Configuration& u = graph.nodes[static_cast<size_t>(arc.tail)];
    const Configuration& v = graph.nodes[static_cast<size_t>(arc.head)];
    if (options.check_cspace) {
      check.outside_cspace = !cspace.Contains(u) || !cspace.Contains(v);
    }
    if (options.check_collisions) {
      check.collides =
          collisions.CapsuleCollides(u.position, v.position, radius);
    }
    check.model_yaw = ArcYaw(u.position, v.position, arc.yaw);
    if (options.check_yaw) {
      check.yaw_mismatch =
          !(AngleDifference(check.model_yaw, arc.yaw) <= options.yaw_tolerance);
    }
    check.observed = sonar.ObserveArc(u, v, check.model_yaw, &check.observe);
    SetDifferenceSizes(check.observed, graph.Observations(check.arc),
                       &check.simulated_only, &check.cached_only);
  });

  // Motion problems and set warnings, in order of first travel.
  std::vector<uint8_t> seen(static_cast<size_t>(graph.num_targets), 0);
  for (const ArcCheck& check : checks) {
    const GraphArc& arc = graph.arcs[static_cast<size_t>(check.arc)];
    const std::string name = ArcName(graph, check.first_position, check.arc);
    if (check.outside_cspace) {
      ++result.outside_cspace_arcs;
      const Configuration& u = graph.nodes[static_cast<size_t>(arc.tail)];
      const Configuration& v = graph.nodes[static_cast<size_t>(arc.head)];
      const bool tail_out = !cspace.Contains(u);
      const Configuration& q = tail_out ? u : v;
      collect.Problem(name + " leaves the C-space box: node " +
                      std::to_string(tail_out ? arc.tail : arc.head) + " at " +
                      Point(q.position) + " m, pitch " + Num(q.pitch) + " rad");
    }
    if (check.collides) {
      ++result.collision_arcs;
      collect.Problem(name + " collides: the vehicle sphere (radius " +
                      Num(radius) + " m) swept along it touches the scene");
    }
    if (check.yaw_mismatch) {
      ++result.yaw_mismatch_arcs;
      collect.Problem(name + " stores yaw " + Num(arc.yaw) +
                      " rad but the vehicle travels it at " +
                      Num(check.model_yaw) + " rad");
    }
    if (check.cached_only != 0 || check.simulated_only != 0) {
      ++result.arcs_with_set_mismatch;
      result.cached_only_observations += check.cached_only;
      result.simulated_only_observations += check.simulated_only;
      const std::string text =
          name +
          ": the cached observation set differs from the "
          "re-simulated one (" +
          std::to_string(check.cached_only) + " cached only, " +
          std::to_string(check.simulated_only) + " re-simulated only)";
      if (options.fail_on_set_mismatch) {
        collect.Problem(text);
      } else {
        collect.Warning(text);
      }
    }
    for (const int32_t k : check.observed) seen[static_cast<size_t>(k)] = 1;
    result.observe += check.observe;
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

  // Cost.
  result.cost_mismatch = result.walk_cost - result.length;
  const double bound = options.cost_tolerance * std::max(result.length, 1.0);
  if (!(std::abs(result.cost_mismatch) <= bound)) {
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

}  // namespace coverwalk
