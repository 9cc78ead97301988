#include "solvers/postman_model.h"

#include <cmath>
#include <cstddef>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"

namespace coverwalk {

void ValidatePostmanGraph(const CoverageGraph& graph, const char* what) {
  if (graph.num_nodes() == 0) {
    throw InputError(std::string(what) +
                     ": the graph is empty (no nodes); a depot node is "
                     "required");
  }
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const double cost = graph.arcs[static_cast<size_t>(a)].cost;
    if (!std::isfinite(cost) || cost < 0.0) {
      std::ostringstream out;
      out << what << ": arc " << a << " has cost " << cost
          << "; arc costs must be finite and >= 0";
      throw InputError(out.str());
    }
  }
  graph.Validate(what);
}

PostmanModel BuildPostmanModel(const CoverageGraph& graph) {
  constexpr const char* kWhat = "BuildPostmanModel";
  ValidatePostmanGraph(graph, kWhat);

  const int32_t depot = graph.depot;
  std::vector<LpTerm> depot_terms;
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    if (graph.arcs[static_cast<size_t>(a)].tail == depot) {
      depot_terms.push_back({a, 1.0});
    }
  }
  if (depot_terms.empty()) {
    std::ostringstream out;
    out << kWhat << ": depot node " << depot
        << " has no out-arcs; no walk can leave it";
    throw InputError(out.str());
  }

  PostmanModel model;
  model.balance_rows.reserve(static_cast<size_t>(graph.num_nodes()));
  for (int32_t i = 0; i < graph.num_nodes(); ++i) {
    model.balance_rows.push_back(
        model.lp.AddRow(0.0, 0.0, std::span<const LpTerm>()));
  }

  std::vector<std::vector<LpTerm>> covering(
      static_cast<size_t>(graph.num_targets));
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const GraphArc& arc = graph.arcs[static_cast<size_t>(a)];
    std::vector<LpTerm> entries;
    if (arc.tail != arc.head) {
      entries.push_back(
          {model.balance_rows[static_cast<size_t>(arc.tail)], 1.0});
      entries.push_back(
          {model.balance_rows[static_cast<size_t>(arc.head)], -1.0});
    }
    model.lp.AddColumn(arc.cost, 0.0, kLpInfinity, entries);
    for (const int32_t k : graph.Observations(a)) {
      covering[static_cast<size_t>(k)].push_back({a, 1.0});
    }
  }
  model.num_arc_columns = graph.num_arcs();

  for (int32_t k = 0; k < graph.num_targets; ++k) {
    const std::vector<LpTerm>& terms = covering[static_cast<size_t>(k)];
    if (terms.empty()) {
      ++model.num_unobserved_targets;
      continue;
    }
    model.coverage_rows.push_back(model.lp.AddRow(1.0, kLpInfinity, terms));
    model.coverage_targets.push_back(k);
  }
  model.depot_row = model.lp.AddRow(1.0, kLpInfinity, depot_terms);
  model.integer.assign(static_cast<size_t>(model.lp.num_cols()), 1);
  return model;
}

}  // namespace coverwalk
