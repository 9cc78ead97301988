#include "solvers/restricted_search.h"

#include <cmath>
#include <sstream>

#include "core/check.h"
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
  } else if (!(support_tolerance >= 0.0 && support_tolerance < 1.0)) {
    out << "restricted_search.support_tolerance must be in [0, 1), got "
        << support_tolerance;
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

CoverageGraph ArcSubgraph(const CoverageGraph& graph,
                          const std::vector<uint8_t>& keep,
                          std::vector<int32_t>* arc_of) {
  CW_CHECK(keep.size() == static_cast<size_t>(graph.num_arcs()),
           "ArcSubgraph: one keep flag per arc");
  CoverageGraph sub;
  sub.nodes = graph.nodes;
  sub.depot = graph.depot;
  sub.num_targets = graph.num_targets;
  arc_of->clear();
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    if (!keep[static_cast<size_t>(a)]) continue;
    sub.arcs.push_back(graph.arcs[static_cast<size_t>(a)]);
    const std::span<const int32_t> seen = graph.Observations(a);
    sub.observation_ids.insert(sub.observation_ids.end(), seen.begin(),
                               seen.end());
    sub.observation_offsets.push_back(
        static_cast<int64_t>(sub.observation_ids.size()));
    arc_of->push_back(a);
  }
  return sub;
}

std::optional<Walk> SolveRestricted(const CoverageGraph& graph,
                                    const std::vector<uint8_t>& keep,
                                    const PostmanSolverOptions& options) {
  std::vector<int32_t> arc_of;
  const CoverageGraph sub = ArcSubgraph(graph, keep, &arc_of);
  // Every target the whole graph observes must stay observable.
  std::vector<uint8_t> observable(static_cast<size_t>(graph.num_targets), 0);
  for (const int32_t t : graph.observation_ids) observable[static_cast<size_t>(t)] = 1;
  std::vector<uint8_t> kept(static_cast<size_t>(graph.num_targets), 0);
  for (const int32_t t : sub.observation_ids) kept[static_cast<size_t>(t)] = 1;
  if (kept != observable) return std::nullopt;

  PostmanSolverOptions run = options;
  run.restricted_search.max_runs = 0;
  run.search.verbosity = 0;
  const PostmanSolution solution = SolveExactPostman(sub, run);
  if (!solution.has_walk()) return std::nullopt;
  Walk walk;
  walk.cost = solution.walk.cost;
  walk.arcs.reserve(solution.walk.arcs.size());
  for (const int32_t b : solution.walk.arcs) {
    walk.arcs.push_back(arc_of[static_cast<size_t>(b)]);
  }
  // The run's walk covers every target its graph observes: all of them.
  std::vector<uint8_t> covered(static_cast<size_t>(graph.num_targets), 0);
  for (const int32_t a : walk.arcs) {
    for (const int32_t t : graph.Observations(a)) covered[static_cast<size_t>(t)] = 1;
  }
  if (covered != observable) return std::nullopt;
  return walk;
}

}  // namespace coverwalk
