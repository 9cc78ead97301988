// `verify`: re-simulates a walk against the model of its inspection problem,
// from scratch, and says whether it is an inspection path (DESIGN.md
// "Path-finding": 100% of the observable nodes covered, no collisions, closed
// at q0). Nothing the planner cached is trusted: observation sets come from
// the SonarModel, motion checks from the scene, lengths from the node
// positions; the graph supplies only the arcs' endpoints (and, for vertical
// arcs, the yaw chosen by whoever created them).
//
// Two entry points:
//   VerifyWalk       a walk of arc ids (what `plan` holds in memory): every
//                    arc is flown between its graph nodes;
//   VerifyWaypoints  the rows of a walk CSV (walk_csv.h), what a vehicle
//                    would fly: every row is first checked against the graph
//                    (below), then the legs between consecutive rows are
//                    re-simulated from the rows' own poses, so that what is
//                    verified is what would be flown.
//
// For a walk W = (a_1, ..., a_m) of graph arcs (step k travels a_k, the
// walk CSV's row k), the verifier checks
//   structure   every id in [0, num_arcs); head(a_k) = tail(a_{k+1});
//               tail(a_1) = head(a_m) = depot (the empty walk is closed);
//   waypoints   (VerifyWaypoints only) row k says step k; row 0's position
//               and pitch are q0's (the depot node's) and its yaw is a_1's;
//               row k >= 1's position and pitch are those of head(a_k) and
//               its yaw is a_k's. Tolerances: |dp| <=
//               waypoint_position_tolerance (default 1e-6 m, Euclidean),
//               wrapped |d pitch|, |d yaw| <= waypoint_angle_tolerance
//               (default 1e-6 rad = 5.7e-5 deg); and the cumulative length_m
//               of row k within cost_tolerance * max(L_k, 1 m) of L_k, the
//               length of a_1..a_k re-measured from the node positions (so
//               the last row is the walk cost). The CSV holds 12 significant
//               digits, so a file as written is within about 1e-10 of the
//               graph;
//   motion      for every distinct leg (an arc, flown between its graph
//               nodes, or between rows k-1 and k): both poses in the
//               problem's C-space box (check_cspace), the capsule of the
//               vehicle radius around the leg's segment touches no triangle
//               (check_collisions); the arc's stored yaw equals the model's
//               psi_uv = atan2(v.y - u.y, v.x - u.x) of its graph nodes
//               within yaw_tolerance when the arc is not vertical
//               (check_yaw);
//   coverage    O(W) = union over distinct legs of
//                 SonarModel::ObserveArc(q_from, q_to, yaw),
//               with the graph nodes and yaw = ArcYaw(p_tail, p_head, stored
//               yaw) (= psi_uv, or the stored yaw for a vertical arc),
//               exactly the call the roadmap builder makes, or with the rows'
//               poses and row k's yaw. The observable targets are the
//               structure nodes the graph does not list as unobservable;
//               every one must be in O(W);
//   cost        (VerifyWalk; for rows the last row's length check is it)
//               |walk.cost - L| <= cost_tolerance * max(L, 1 m), with
//               L = sum_k |p_head(a_k) - p_tail(a_k)| over valid arcs.
// A failed check is a problem: the walk is then not verified, and the
// problem's text names the step k (the walk CSV's step column), arc id and
// node ids. Bad walks (ids out of range, broken chains) are problems too,
// never a crash. Checks that one error trips on many rows (a misnumbered
// step, cumulative lengths) report the first row and count the others.
//
// Warnings, which do not fail the walk by default: a walk arc whose cached
// graph set differs from its re-simulated set (the planner optimised on
// stale data, but coverage is judged on the re-simulation; make it a failure
// with fail_on_set_mismatch), and targets listed as unobservable that the
// walk nevertheless sees.
//
// "Observable" trusts the graph's unobservable list: a node listed there
// (also "not reached before the time limit") is not required. verify does
// not re-simulate the whole graph to prove those nodes unobservable; the
// report states how many there are, so coverage below 100% of the structure
// is never silent.
//
// Misuse raises InputError: invalid options, a graph that fails
// CoverageGraph::Validate, and a graph that does not belong to the problem
// (num_targets != structure nodes, or an unobservable node whose position is
// not that structure node's). Graph nodes outside the C-space box are not an
// error in themselves: only the walk's legs are checked, and a leg that
// leaves the box is a reported problem.
//
// Parallel over distinct legs (core/parallel_for.h); every result except
// `seconds` is independent of the thread count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/inspection_problem.h"
#include "core/sonar_model.h"
#include "experiments/walk_csv.h"
#include "solvers/walk.h"

namespace coverwalk {

struct WalkVerifyOptions {
  // Capsule of the vehicle radius around each distinct arc vs. the scene.
  bool check_collisions = true;
  // Both configurations of each distinct arc inside the problem's C-space
  // box (positions and pitch, closed bounds).
  bool check_cspace = true;
  // Stored yaw of each non-vertical arc equal to atan2 of its horizontal
  // displacement (the vehicle model's heading).
  bool check_yaw = true;
  double yaw_tolerance = 1e-9;  // rad, >= 0, on the wrapped difference
  // VerifyWaypoints: how far a row may be from its graph node (position,
  // Euclidean) and arc (yaw) or node (pitch); see the header comment.
  // >= 0; infinity disables the comparison (the rows are still flown).
  double waypoint_position_tolerance = 1e-6;  // m
  double waypoint_angle_tolerance = 1e-6;     // rad, on wrapped differences
  // Relative tolerance of walk.cost (and of each row's cumulative length_m)
  // against the re-measured length L: the bound is cost_tolerance *
  // max(L, 1 m). >= 0; infinity disables.
  double cost_tolerance = 1e-6;
  // Count a cached-vs-re-simulated set difference as a failure, not a
  // warning.
  bool fail_on_set_mismatch = false;
  // Problem and warning texts kept (each list); the counts keep counting.
  int max_messages = 20;  // >= 0
  int threads = 0;        // 0 = all hardware threads

  bool IsValid(std::string* error) const;
};

enum class WalkVerifyStatus {
  kVerified,  // every enabled check passed
  kFailed,    // at least one problem: see problems
};
const char* WalkVerifyStatusName(WalkVerifyStatus status);

struct WalkVerifyResult {
  WalkVerifyStatus status = WalkVerifyStatus::kFailed;
  std::string message;  // "walk verified" or the first problem
  // The first max_messages problems (step order within each check:
  // structure, waypoints, motion, coverage, cost) and warnings; num_* count
  // all of them.
  std::vector<std::string> problems;
  int64_t num_problems = 0;
  std::vector<std::string> warnings;
  int64_t num_warnings = 0;

  // Structure.
  int64_t walk_arcs = 0;         // walk.arcs.size()
  // Distinct legs re-simulated, once each: the distinct in-range arc ids
  // (VerifyWalk), or the distinct (arc, from row pose, to row pose, yaw).
  int64_t distinct_arcs = 0;
  int64_t invalid_arc_ids = 0;   // steps with an id out of range
  int64_t breaks = 0;            // steps k with head(a_k) != tail(a_k+1)
  bool closed_at_depot = false;  // starts and ends at the depot (valid ids)
  bool arcs_consistent = false;  // no invalid id and no break

  // Waypoints (VerifyWaypoints; all 0 for VerifyWalk).
  int64_t waypoints = 0;             // rows checked: walk arcs + 1
  int64_t misnumbered_rows = 0;      // row k whose step column is not k
  int64_t mismatched_rows = 0;       // position, pitch or yaw off the graph
  int64_t length_mismatch_rows = 0;  // length_m off the re-measured L_k

  // Motion, over distinct legs (0 when the check is off).
  int64_t collision_arcs = 0;
  int64_t outside_cspace_arcs = 0;
  int64_t yaw_mismatch_arcs = 0;

  // Coverage, from the re-simulated sets.
  int32_t num_targets = 0;           // structure nodes
  int32_t unobservable_targets = 0;  // distinct nodes in graph.unobservable
  int32_t observable_targets = 0;    // num_targets - unobservable_targets
  int32_t covered_targets = 0;       // observable targets the walk observes
  std::vector<int32_t> uncovered_targets;  // observable, not observed; asc.
  int32_t covered_unobservable = 0;        // listed unobservable, yet observed
  // Distinct walk arcs whose cached set differs from the re-simulated one,
  // and the ids only in the cached sets / only in the re-simulated sets
  // (summed over those arcs).
  int64_t arcs_with_set_mismatch = 0;
  int64_t cached_only_observations = 0;
  int64_t simulated_only_observations = 0;
  ObserveStats observe;  // ObserveArc counters, one call per distinct leg

  // Cost [m].
  double walk_cost = 0.0;      // walk.cost as given
  double length = 0.0;         // re-measured from node positions (valid ids)
  double graph_cost = 0.0;     // sum of the graph's stored arc costs
  double cost_mismatch = 0.0;  // walk_cost - length

  double seconds = 0.0;

  bool verified() const { return status == WalkVerifyStatus::kVerified; }
  // covered_targets / observable_targets (1 when nothing is observable).
  double coverage() const;
  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // every counter, problems and warnings
};

// Re-simulates `walk` on `graph` with `problem`'s models (see the header
// comment). InputError for invalid options and for a graph that is invalid
// or does not belong to `problem`; everything wrong with the walk itself is
// a problem in the result.
WalkVerifyResult VerifyWalk(const InspectionProblem& problem,
                            const CoverageGraph& graph, const Walk& walk,
                            const WalkVerifyOptions& options = {});

// Checks the rows of a walk CSV against `graph` and re-simulates the legs
// between them from the rows' poses (see the header comment); the walk is
// WalkOfWaypoints(rows). `rows` must hold at least row 0 (InputError
// otherwise, as for the other misuse above).
WalkVerifyResult VerifyWaypoints(const InspectionProblem& problem,
                                 const CoverageGraph& graph,
                                 const std::vector<WalkWaypoint>& rows,
                                 const WalkVerifyOptions& options = {});

}  // namespace coverwalk
