#include "solvers/restricted_search.h"

#include <sstream>

#include "solvers/postman_solver.h"

namespace coverwalk {

bool RestrictedSearchOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (max_runs < 0) {
    out << "restricted_search.max_runs must be >= 0, got " << max_runs;
  } else if (calls_between_runs < 1) {
    out << "restricted_search.calls_between_runs must be >= 1, got "
        << calls_between_runs;
  } else if (node_limit < 1) {
    out << "restricted_search.node_limit must be >= 1, got " << node_limit;
  } else if (!(time_limit_seconds > 0.0)) {
    out << "restricted_search.time_limit_seconds must be > 0, got "
        << time_limit_seconds;
  } else if (!(max_time_fraction > 0.0 && max_time_fraction <= 1.0)) {
    out << "restricted_search.max_time_fraction must be in (0, 1], got "
        << max_time_fraction;
  } else if (threads < 0) {
    out << "restricted_search.threads must be >= 0, got " << threads;
  } else if (!(support_tolerance >= 0.0 && support_tolerance < 1.0)) {
    out << "restricted_search.support_tolerance must be in [0, 1), got "
        << support_tolerance;
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

std::optional<Walk> SolveRestricted(const CoverageGraph& graph,
                                    const std::vector<uint8_t>& keep,
                                    const PostmanSolverOptions& options) {
  std::vector<int32_t> arc_of;
  const CoverageGraph sub = ArcSubgraph(graph, keep, &arc_of);
  // Every target the whole graph observes must stay observable (the
  // subgraph's targets are a subset: equal counts, equal sets).
  if (sub.CountObservedTargets() != graph.CountObservedTargets()) {
    return std::nullopt;
  }
  PostmanSolverOptions run = options;
  run.restricted_search.max_runs = 0;
  run.search.verbosity = 0;
  // The run's IP (1) stage may use its whole (small) limit; the exact
  // search gets what is left.
  run.ip1_stage_fraction = 1.0;
  // No Cgl rounds: they would eat the runs' small budgets (a Cgl round on
  // the ship stern's exact LP took 0.44 s, a run has 10 s).
  run.cgl_cuts = false;
  const PostmanSolution solution = SolveExactPostman(sub, run);
  if (!solution.has_walk()) return std::nullopt;
  Walk walk = MapWalkArcs(solution.walk, arc_of);
  // A guard before the walk becomes an incumbent: it must cover everything.
  if (!CoversAllObservable(graph, walk)) return std::nullopt;
  return walk;
}

}  // namespace coverwalk
