// Parity (odd-cut) inequalities (solvers/parity_separator.h): a hand-made
// half-integral point, validity against every small integral covering
// circulation (enumerated), exact separation of the R-odd cuts of rural
// postman instances against brute force over every node set, and the
// solvers with parity cuts on and off against CBC's optima.
#include "solvers/parity_separator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "solvers/cbc_reference.h"
#include "solvers/lp_backend.h"
#include "solvers/postman_model.h"
#include "solvers/postman_solver.h"
#include "tests/solvers/postman_catalogue.h"
#include "tests/solvers/separation_support.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Arc;
using test::MakeGraph;
using test::PortableRandom;

// Coverage rows of `graph`: per observed target, the arcs that observe it.
std::vector<std::vector<int32_t>> RowsOf(const CoverageGraph& graph) {
  std::vector<std::vector<int32_t>> rows(static_cast<size_t>(graph.num_targets));
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    for (const int32_t t : graph.Observations(a)) {
      rows[static_cast<size_t>(t)].push_back(a);
    }
  }
  rows.erase(std::remove_if(rows.begin(), rows.end(),
                            [](const auto& r) { return r.empty(); }),
             rows.end());
  return rows;
}

using test::Activity;
using test::SolveRelaxation;

// Depot 0 joined to node 1 both ways (no targets); the edge {1, 2} is
// required (target 0 seen by 1 -> 2 and 2 -> 1).
CoverageGraph OneRequiredEdge() {
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, 0, 1);
  Arc(g, 0, 1);       // 0
  Arc(g, 1, 0);       // 1
  Arc(g, 1, 2, {0});  // 2
  Arc(g, 2, 1, {0});  // 3
  return g;
}

TEST(ParitySeparator, HalfTraversedRequiredEdgeGivesTheSingletonCut) {
  const CoverageGraph g = OneRequiredEdge();
  ParitySeparator separator(g, RowsOf(g));
  // Balanced, covering, depot row satisfied, but node 2 is left only
  // half a time: x(delta+({2})) = 0.5 while one required edge crosses.
  const std::vector<double> x = {1.0, 1.0, 0.5, 0.5};
  std::vector<uint8_t> s = {0, 0, 1};
  LpRow cut;
  double violation = 0.0;
  ASSERT_TRUE(separator.CutForSet(x, s, &cut, &violation));
  EXPECT_DOUBLE_EQ(violation, 0.5);
  EXPECT_DOUBLE_EQ(cut.lo, 1.0);
  ASSERT_EQ(cut.terms.size(), 1u);  // x_{2->1} >= 1
  EXPECT_EQ(cut.terms[0].index, 3);
  EXPECT_DOUBLE_EQ(cut.terms[0].value, 1.0);
}

TEST(ParitySeparator, IntegralPointsViolateNothing) {
  const CoverageGraph g = OneRequiredEdge();
  ParitySeparator separator(g, RowsOf(g));
  const std::vector<double> x = {1.0, 1.0, 1.0, 1.0};
  for (uint32_t mask = 1; mask < 7; ++mask) {
    std::vector<uint8_t> s = {static_cast<uint8_t>(mask & 1),
                              static_cast<uint8_t>(mask >> 1 & 1),
                              static_cast<uint8_t>(mask >> 2 & 1)};
    LpRow cut;
    EXPECT_FALSE(separator.CutForSet(x, s, &cut, nullptr)) << mask;
  }
}

TEST(ParitySeparator, RejectsRowsOutsideTheGraphAndBadOptions) {
  const CoverageGraph g = OneRequiredEdge();
  EXPECT_THROW(ParitySeparator(g, {{0, 9}}), InputError);
  ParitySeparatorOptions bad;
  bad.violation_tolerance = 0.0;
  EXPECT_THROW(ParitySeparator(g, RowsOf(g), bad), InputError);
}

// Small random instances: nodes 3-5, a spanning path plus random extra
// edges (both arcs), at most 8 arcs, 1-3 targets.
CoverageGraph TinyInstance(uint64_t seed) {
  PortableRandom rng(seed);
  const int32_t n = static_cast<int32_t>(rng.Int(3, 5));
  const int32_t k = static_cast<int32_t>(rng.Int(1, 3));
  std::vector<Vec3> p;
  for (int32_t i = 0; i < n; ++i) p.push_back(Vec3(10 * rng.Uniform(), 10 * rng.Uniform(), 0));
  CoverageGraph g = MakeGraph(p, 0, k);
  std::vector<std::pair<int32_t, int32_t>> edges;
  for (int32_t i = 1; i < n; ++i) edges.emplace_back(i - 1, i);
  while (edges.size() < 4 && rng.Bernoulli(0.7)) {
    const int32_t u = static_cast<int32_t>(rng.Int(0, n - 1));
    const int32_t v = static_cast<int32_t>(rng.Int(0, n - 1));
    if (u != v) edges.emplace_back(u, v);
  }
  std::vector<std::vector<int32_t>> sets(2 * edges.size());
  for (int32_t t = 0; t < k; ++t) {
    bool any = false;
    for (auto& set : sets) {
      if (rng.Bernoulli(0.3)) {
        set.push_back(t);
        any = true;
      }
    }
    if (!any) sets[static_cast<size_t>(rng.Int(0, static_cast<int64_t>(sets.size()) - 1))].push_back(t);
  }
  for (size_t e = 0; e < edges.size(); ++e) {
    Arc(g, edges[e].first, edges[e].second, sets[2 * e]);
    Arc(g, edges[e].second, edges[e].first, sets[2 * e + 1]);
  }
  return g;
}

// Every x in {0, 1, 2}^m that is balanced, covers every row and leaves the
// depot.
std::vector<std::vector<double>> CoveringCirculations(const CoverageGraph& g) {
  const std::vector<std::vector<int32_t>> rows = RowsOf(g);
  const int32_t m = g.num_arcs();
  std::vector<std::vector<double>> out;
  std::vector<int32_t> digit(static_cast<size_t>(m), 0);
  while (true) {
    std::vector<double> balance(static_cast<size_t>(g.num_nodes()), 0.0);
    double depot_out = 0.0;
    for (int32_t a = 0; a < m; ++a) {
      const GraphArc& arc = g.arcs[static_cast<size_t>(a)];
      balance[static_cast<size_t>(arc.tail)] += digit[static_cast<size_t>(a)];
      balance[static_cast<size_t>(arc.head)] -= digit[static_cast<size_t>(a)];
      if (arc.tail == g.depot) depot_out += digit[static_cast<size_t>(a)];
    }
    bool ok = depot_out >= 1 &&
              std::all_of(balance.begin(), balance.end(),
                          [](double b) { return b == 0.0; });
    for (const auto& row : rows) {
      double sum = 0.0;
      for (const int32_t a : row) sum += digit[static_cast<size_t>(a)];
      ok = ok && sum >= 1.0;
    }
    if (ok) out.emplace_back(digit.begin(), digit.end());
    int32_t pos = 0;
    while (pos < m && ++digit[static_cast<size_t>(pos)] == 3) digit[static_cast<size_t>(pos++)] = 0;
    if (pos == m) break;
  }
  return out;
}

TEST(ParitySeparator, NoCutCutsOffAnEnumeratedCoveringCirculation) {
  int64_t cuts_checked = 0;
  for (uint64_t seed = 1; seed <= 60; ++seed) {
    const CoverageGraph g = TinyInstance(seed);
    const std::vector<std::vector<double>> points = CoveringCirculations(g);
    ASSERT_FALSE(points.empty()) << seed;
    ParitySeparator separator(g, RowsOf(g));
    // Cuts of every node set at the LP optimum and at half of a covering
    // circulation plus half of another (balanced fractional points).
    std::vector<std::vector<double>> probes;
    const auto lp = SolveRelaxation(g);
    probes.push_back(lp->result.x);
    for (size_t i = 0; i + 1 < points.size() && probes.size() < 10; i += 2) {
      std::vector<double> mid(points[i].size());
      for (size_t a = 0; a < mid.size(); ++a) mid[a] = 0.5 * (points[i][a] + points[i + 1][a]);
      probes.push_back(mid);
    }
    for (const auto& x : probes) {
      const int32_t n = g.num_nodes();
      for (uint32_t mask = 1; mask + 1 < (1u << n); ++mask) {
        std::vector<uint8_t> s(static_cast<size_t>(n));
        for (int32_t i = 0; i < n; ++i) s[static_cast<size_t>(i)] = mask >> i & 1u;
        LpRow cut;
        double violation = 0.0;
        if (!separator.CutForSet(x, s, &cut, &violation)) continue;
        EXPECT_NEAR(cut.lo - Activity(cut, x), violation, 1e-12);
        ++cuts_checked;
        for (const auto& y : points) {
          ASSERT_GE(Activity(cut, y), cut.lo - 1e-9)
              << "seed " << seed << " set " << mask;
        }
      }
    }
  }
  EXPECT_GT(cuts_checked, 20);  // the check is not vacuous
}

// Undirected rural postman written as coverage: random connected graph,
// both arcs of every edge, each required edge a target seen by its two
// arcs.
CoverageGraph RuralPostman(uint64_t seed, int32_t min_nodes, int32_t max_nodes) {
  PortableRandom rng(seed);
  const int32_t n = static_cast<int32_t>(rng.Int(min_nodes, max_nodes));
  std::vector<Vec3> p;
  for (int32_t i = 0; i < n; ++i) p.push_back(Vec3(std::round(20 * rng.Uniform()), std::round(20 * rng.Uniform()), 0));
  std::vector<std::pair<int32_t, int32_t>> edges;
  for (int32_t i = 1; i < n; ++i) edges.emplace_back(static_cast<int32_t>(rng.Int(0, i - 1)), i);
  for (int32_t i = 0; i < n; ++i) {
    for (int32_t j = i + 1; j < n; ++j) {
      if ((p[i] - p[j]).norm() < 8.0 && rng.Bernoulli(0.4)) edges.emplace_back(i, j);
    }
  }
  std::vector<uint8_t> required(edges.size(), 0);
  int32_t k = 0;
  for (size_t e = 0; e < edges.size(); ++e) {
    if (rng.Bernoulli(0.45)) {
      required[e] = 1;
      ++k;
    }
  }
  if (k == 0) {
    required[0] = 1;
    k = 1;
  }
  CoverageGraph g = MakeGraph(p, 0, k);
  int32_t t = 0;
  for (size_t e = 0; e < edges.size(); ++e) {
    std::vector<int32_t> seen;
    if (required[e]) seen.push_back(t++);
    Arc(g, edges[e].first, edges[e].second, seen);
    Arc(g, edges[e].second, edges[e].first, seen);
  }
  return g;
}

TEST(ParitySeparator, FindsTheMostViolatedROddCutOfRuralPostmanPoints) {
  int32_t violated_points = 0;
  for (uint64_t seed = 1; seed <= 25; ++seed) {
    const CoverageGraph g = RuralPostman(seed, 6, 11);
    const auto lp = SolveRelaxation(g);
    const std::vector<double>& x = lp->result.x;
    const int32_t n = g.num_nodes();
    // Brute force: every S, F = the required edges crossing S, |F| odd:
    // violation (|F| + 1) / 2 - x(delta+(S)).
    double brute = 0.0;
    for (uint32_t mask = 1; mask + 1 < (1u << n); ++mask) {
      double out = 0.0;
      int32_t crossing = 0;
      for (int32_t a = 0; a < g.num_arcs(); ++a) {
        const GraphArc& arc = g.arcs[static_cast<size_t>(a)];
        const bool t = mask >> arc.tail & 1u, h = mask >> arc.head & 1u;
        if (t && !h) {
          out += x[static_cast<size_t>(a)];
          if (!g.Observations(a).empty()) ++crossing;
        }
      }
      if (crossing % 2 == 1) brute = std::max(brute, (crossing + 1) / 2 - out);
    }
    ParitySeparator separator(g, RowsOf(g));
    std::vector<LpRow> cuts;
    separator.Separate(lp->Context(), &cuts);
    double best = 0.0;
    for (const LpRow& cut : cuts) best = std::max(best, cut.lo - Activity(cut, x));
    if (brute > 1e-3) {
      ++violated_points;
      EXPECT_GE(best, brute - 1e-9) << "seed " << seed;
    }
  }
  EXPECT_GE(violated_points, 5);  // LP points of the RPP are often odd
}

TEST(ParitySeparator, ParityCutsKeepTheOptimaOfRuralPostmanInstances) {
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const CoverageGraph g = RuralPostman(seed, 8, 14);
    const CbcReferenceResult cbc = SolveConnectedPostmanWithCbc(g);
    ASSERT_EQ(cbc.status, CbcReferenceStatus::kOptimal) << cbc.message;
    const CbcReferenceResult cbc_ip1 = SolvePostmanIpWithCbc(g);
    ASSERT_EQ(cbc_ip1.status, CbcReferenceStatus::kOptimal) << cbc_ip1.message;
    double root_bound[2] = {0.0, 0.0};
    for (const bool parity : {false, true}) {
      PostmanSolverOptions options;
      options.parity_cuts = parity;
      const PostmanSolution approx = SolveApproximatePostman(g, options);
      EXPECT_NEAR(approx.ip1_objective, cbc_ip1.objective, 1e-6) << seed;
      const PostmanSolution exact = SolveExactPostman(g, options, &approx);
      ASSERT_EQ(exact.status, PostmanStatus::kOptimal) << exact.message;
      EXPECT_NEAR(exact.cost, cbc.objective, 1e-6) << "seed " << seed;
      EXPECT_LE(exact.search.root_bound, cbc.objective + 1e-6);
      root_bound[parity ? 1 : 0] = approx.search.root_bound;
    }
    // Parity cuts never weaken IP (1)'s root bound.
    EXPECT_GE(root_bound[1], root_bound[0] - 1e-6) << seed;
  }
}

}  // namespace
}  // namespace coverwalk
