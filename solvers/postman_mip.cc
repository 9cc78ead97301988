#include "solvers/postman_mip.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "core/check.h"

namespace coverwalk {

CoverageGraph ReducedPostmanGraph(const CoverageGraph& graph,
                                  const PostmanPresolveResult& presolve,
                                  std::vector<int32_t>* original_arc) {
  CW_CHECK(presolve.arc_usable.size() == graph.arcs.size(),
           "ReducedPostmanGraph: presolve of another graph");
  return ArcSubgraph(graph, presolve.arc_usable, original_arc);
}

namespace {

// Reduced ids of `rows` (original ids); every arc of a kept row is usable.
std::vector<std::vector<int32_t>> ReducedRows(
    const CoverageGraph& reduced, const std::vector<std::vector<int32_t>>& rows,
    const std::vector<int32_t>& original_arc) {
  CW_CHECK(original_arc.size() == reduced.arcs.size(),
           "BuildPostmanMip: original_arc does not match the reduced graph");
  std::vector<std::vector<int32_t>> out;
  out.reserve(rows.size());
  for (const std::vector<int32_t>& row : rows) {
    std::vector<int32_t> r;
    r.reserve(row.size());
    for (const int32_t a : row) {
      const auto it =
          std::lower_bound(original_arc.begin(), original_arc.end(), a);
      CW_CHECK(it != original_arc.end() && *it == a,
               "BuildPostmanMip: a coverage row names an unusable arc");
      r.push_back(static_cast<int32_t>(it - original_arc.begin()));
    }
    out.push_back(std::move(r));
  }
  return out;
}

// Columns x, balance rows and the depot row, shared by both models.
PostmanMip FlowPart(const CoverageGraph& reduced,
                    const std::vector<std::vector<int32_t>>& rows,
                    const std::vector<int32_t>& original_arc) {
  PostmanMip mip;
  mip.coverage_rows = ReducedRows(reduced, rows, original_arc);
  mip.num_arcs = reduced.num_arcs();
  LpModel& lp = mip.problem.lp;
  std::vector<int32_t> degree(static_cast<size_t>(reduced.num_nodes()), 0);
  for (const GraphArc& arc : reduced.arcs) {
    if (arc.tail == arc.head) continue;
    ++degree[static_cast<size_t>(arc.tail)];
    ++degree[static_cast<size_t>(arc.head)];
  }
  std::vector<int32_t> balance_row(static_cast<size_t>(reduced.num_nodes()),
                                   -1);
  // The balance rows of one strongly connected component sum to zero: the
  // depot's is implied by the others and left out (a full-rank A; Ipopt
  // also mistakes an LP with as many equality rows as columns for a square
  // system and ignores the objective).
  for (int32_t i = 0; i < reduced.num_nodes(); ++i) {
    if (degree[static_cast<size_t>(i)] > 0 && i != reduced.depot) {
      balance_row[static_cast<size_t>(i)] =
          lp.AddRow(0.0, 0.0, std::span<const LpTerm>());
    }
  }
  std::vector<LpTerm> depot_terms;
  for (int32_t a = 0; a < reduced.num_arcs(); ++a) {
    const GraphArc& arc = reduced.arcs[static_cast<size_t>(a)];
    std::vector<LpTerm> entries;
    if (arc.tail != arc.head) {
      if (arc.tail != reduced.depot) {
        entries.push_back({balance_row[static_cast<size_t>(arc.tail)], 1.0});
      }
      if (arc.head != reduced.depot) {
        entries.push_back({balance_row[static_cast<size_t>(arc.head)], -1.0});
      }
      std::sort(entries.begin(), entries.end(),
                [](const LpTerm& p, const LpTerm& q) {
                  return p.index < q.index;
                });
    }
    lp.AddColumn(arc.cost, 0.0, kLpInfinity, entries);
    if (arc.tail == reduced.depot) depot_terms.push_back({a, 1.0});
  }
  CW_CHECK(!depot_terms.empty(), "BuildPostmanMip: no arc leaves the depot");
  lp.AddRow(1.0, kLpInfinity, depot_terms);
  mip.problem.integer.assign(static_cast<size_t>(mip.num_arcs), 1);
  mip.problem.branch_priority.assign(static_cast<size_t>(mip.num_arcs), 0);
  mip.usage_column.assign(static_cast<size_t>(mip.num_arcs), -1);
  return mip;
}

}  // namespace

PostmanMip BuildApproximatePostmanMip(
    const CoverageGraph& reduced, const std::vector<std::vector<int32_t>>& rows,
    const std::vector<int32_t>& original_arc) {
  PostmanMip mip = FlowPart(reduced, rows, original_arc);
  for (const std::vector<int32_t>& row : mip.coverage_rows) {
    std::vector<LpTerm> terms;
    terms.reserve(row.size());
    for (const int32_t a : row) terms.push_back({a, 1.0});
    mip.problem.lp.AddRow(1.0, kLpInfinity, terms);
  }
  mip.problem.name = "ip1";
  return mip;
}

PostmanMip BuildExactPostmanMip(const CoverageGraph& reduced,
                                const std::vector<std::vector<int32_t>>& rows,
                                const std::vector<int32_t>& original_arc) {
  PostmanMip mip = FlowPart(reduced, rows, original_arc);
  mip.exact = true;
  LpModel& lp = mip.problem.lp;
  for (const std::vector<int32_t>& row : mip.coverage_rows) {
    for (const int32_t a : row) {
      if (mip.usage_column[static_cast<size_t>(a)] >= 0) continue;
      const int32_t y = lp.AddColumn(0.0, 0.0, 1.0);
      mip.usage_column[static_cast<size_t>(a)] = y;
      mip.problem.integer.push_back(1);
      mip.problem.branch_priority.push_back(1);
      mip.problem.implications.emplace_back(y, a);
    }
  }
  for (int32_t a = 0; a < mip.num_arcs; ++a) {
    const int32_t y = mip.usage_column[static_cast<size_t>(a)];
    if (y < 0) continue;
    lp.AddRow(-kLpInfinity, 0.0, {{a, -1.0}, {y, 1.0}});
  }
  for (const std::vector<int32_t>& row : mip.coverage_rows) {
    std::vector<LpTerm> terms;
    terms.reserve(row.size());
    for (const int32_t a : row) {
      terms.push_back({mip.usage_column[static_cast<size_t>(a)], 1.0});
    }
    std::sort(terms.begin(), terms.end(),
              [](const LpTerm& p, const LpTerm& q) { return p.index < q.index; });
    lp.AddRow(1.0, kLpInfinity, terms);
  }
  mip.problem.name = "exact";
  return mip;
}

std::vector<int32_t> ArcUseOfSolution(const PostmanMip& mip,
                                      const std::vector<double>& solution) {
  CW_CHECK(static_cast<int32_t>(solution.size()) >= mip.num_arcs,
           "ArcUseOfSolution: solution too short");
  std::vector<int32_t> use(static_cast<size_t>(mip.num_arcs));
  for (int32_t a = 0; a < mip.num_arcs; ++a) {
    use[static_cast<size_t>(a)] =
        static_cast<int32_t>(std::lround(std::max(0.0, solution[a])));
  }
  return use;
}

std::vector<double> SolutionOfArcUse(const PostmanMip& mip,
                                     const std::vector<int32_t>& use) {
  CW_CHECK(static_cast<int32_t>(use.size()) == mip.num_arcs,
           "SolutionOfArcUse: use vector of the wrong size");
  std::vector<double> solution(
      static_cast<size_t>(mip.problem.lp.num_cols()), 0.0);
  for (int32_t a = 0; a < mip.num_arcs; ++a) {
    solution[static_cast<size_t>(a)] = use[static_cast<size_t>(a)];
    const int32_t y = mip.usage_column[static_cast<size_t>(a)];
    if (y >= 0 && use[static_cast<size_t>(a)] > 0) {
      solution[static_cast<size_t>(y)] = 1.0;
    }
  }
  return solution;
}

}  // namespace coverwalk
