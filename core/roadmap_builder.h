// BUILD_GRAPH (Algorithms 1-4 of Englot & Hover 2010): grows a roadmap
// until every structure node is observed by some arc, and hands it over as a
// CoverageGraph.
//
//   start from q0 (must be collision-free and in the C-space box);
//   while Unobserved is not empty and the budget lasts:
//     if |Unobserved| / |Structure| >= missing_view_fraction: ADD_TO_GRAPH
//     else ADD_MISSING_VIEW
//
// ADD_TO_GRAPH draws q_rand from the scrambled Sobol sequence over the box;
// FIND_NEIGHBORS takes its k nearest graph nodes under
// sqrt(|dp|^2 + (pitch_weight * dpitch)^2), keeps the collision-free edges,
// records both arcs' observations and removes what they see from
// Unobserved; q_rand joins the graph when it has a feasible neighbour (and,
// with require_new_coverage, when one of its arcs sees an unobserved node or
// it lies farther than connector_distance from every graph node).
//
// ADD_MISSING_VIEW takes unobserved nodes in id order; for each, starts
// from Sobol samples (with a yaw from the seed), the Ceres view search
// (view_search.h) finds a pose that sees it, DRAW_EDGE plants a short edge
// across the fan centred on that pose, moving along the fan normal (the
// direction that sweeps the fan fastest, with the horizontal component along
// the pose's yaw so the arc keeps it). The edge is kept when it is
// collision-free, its forward arc sees the node, and both endpoints connect
// to the roadmap. A node no try can observe is reported unobservable with
// the most frequent reason, and the build goes on.
//
// Parallel and deterministic: samples (and missing nodes) are taken in
// batches whose size depends only on the graph; the expensive work of a
// batch (collision checks, observations, view searches) runs on all threads
// against the graph as it was when the batch began, and the results are
// inserted in sample order. So the graph for a seed and config is the same
// whatever the thread count; only the time limit, when it is hit, makes a
// result depend on the machine.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/buried_nodes.h"
#include "core/coverage_graph.h"
#include "core/motion_validator.h"
#include "core/sonar_model.h"
#include "core/view_search.h"

namespace coverwalk {

// One row of the coverage trace, written after every batch.
struct CoverageTracePoint {
  double seconds = 0.0;
  int64_t samples = 0;
  int32_t nodes = 0;
  int32_t edges = 0;  // roadmap edges (two arcs each)
  // Observed targets / all targets, in [0, 1]: the targets are the
  // structure nodes not classified buried (all of them without a BuriedNodes
  // classification).
  double coverage = 0.0;
};

struct RoadmapOptions {
  int k = 10;                          // neighbours per sample (paper: 10)
  double missing_view_fraction = 0.05; // eps: switch to ADD_MISSING_VIEW below
  double pitch_weight = 1.0;           // m per rad in the C-space metric
  uint64_t seed = 1;                   // Sobol scramble and view-search starts
  int64_t max_samples = 200000;        // ADD_TO_GRAPH draws in all
  // Keep a sample only when one of its arcs observes a node still in
  // Unobserved. The paper keeps every sample with a feasible neighbour
  // (false); true gives roadmaps several times smaller for the same
  // coverage, at the price of fewer alternative routes for the solver.
  bool require_new_coverage = true;
  // With require_new_coverage, a sample that sees nothing new is still kept
  // as a connector when no graph node lies within this distance in the
  // C-space metric [m], so the roadmap explores past occluders toward what
  // it cannot see yet. 0 = the sonar's maximum range.
  double connector_distance = 0.0;
  // ADD_TO_GRAPH draws without any new coverage after which the build
  // switches to ADD_MISSING_VIEW even above missing_view_fraction (a large
  // unobservable region would otherwise use up max_samples).
  int64_t stall_samples = 5000;
  int view_tries = 100;                // view-search starts per missing node
  double view_edge_length = 1.0;       // m, DRAW_EDGE's edge across the fan
  double time_limit = 600.0;           // s of wall time for the whole build
  int max_batch = 64;                  // samples evaluated in parallel at most
  int threads = 0;                     // 0 = all hardware threads
  double vertical_yaw = 0.0;           // rad, yaw of sampled vertical arcs
  bool progress = true;                // a progress line on stderr
  double progress_interval = 1.0;      // s between progress lines
  // Called with every trace point (after every batch), on the thread that
  // runs Build; may be empty. For callers that show progress their own way
  // (the Python module's progress callable).
  std::function<void(const CoverageTracePoint&)> on_batch;
  ViewSearchOptions view_search;

  bool IsValid(std::string* error) const;
};

struct RoadmapResult {
  enum class Status {
    kComplete,      // every structure node observed (but the buried)
    kUnobservable,  // all budgets ran, some nodes reported unobservable
    kSampleLimit,   // max_samples reached with nodes left
    kTimeLimit,     // time_limit reached with nodes left
    kInterrupted,   // a stop request (core/interrupt.h) with nodes left
  };
  Status status = Status::kComplete;
  std::string message;
  CoverageGraph graph;
  std::vector<CoverageTracePoint> trace;

  int64_t samples = 0;             // Sobol draws by ADD_TO_GRAPH
  int64_t free_samples = 0;        // of which collision-free
  int64_t edges_tested = 0;        // candidate edges collision-checked
  int64_t view_searches = 0;       // FindView calls
  int64_t views_added = 0;         // DRAW_EDGE edges kept
  double seconds = 0.0;
  double seconds_to_95 = -1.0;     // first time coverage reached 95% (-1: never)
  double seconds_to_100 = -1.0;    // first time coverage reached 100%
  ObserveStats observe;
  // Structure nodes classified buried (Build's `buried`) that no arc
  // observes: listed unobservable with their reason, not targets.
  int32_t buried = 0;
  // Nodes classified buried that an arc does observe: they count as
  // observed (so never as buried). Expected 0; a positive count means the
  // classification was wrong for them.
  int32_t buried_observed = 0;

  // Observed structure nodes / all of them.
  double coverage() const;
  // Observed structure nodes / those not buried (the roadmap's targets).
  double exposed_coverage() const;
  std::string OneLine() const;
  std::string FullReport() const;
};
const char* RoadmapStatusName(RoadmapResult::Status status);

class RoadmapBuilder {
 public:
  // Keeps references; all must outlive the builder.
  RoadmapBuilder(const RoadmapOptions& options, const SonarModel& sonar,
                 const MotionValidator& validator);

  // Throws InputError when q0 is in collision or outside the box. Nodes
  // `buried` marks (core/buried_nodes.h; its size must be the structure's)
  // are not targets: no missing-view search for them, no wait for them
  // before the build is complete; an arc that observes one still records it.
  RoadmapResult Build(const Configuration& q0,
                      const BuriedNodes* buried = nullptr) const;

 private:
  RoadmapOptions options_;
  const SonarModel& sonar_;
  const MotionValidator& validator_;
};

}  // namespace coverwalk
