#include "solvers/postman_presolve.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "solvers/cbc_reference.h"
#include "tests/solvers/postman_catalogue.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Arc;
using test::Contains;
using test::ErrorOf;
using test::MakeGraph;
using test::PortableRandom;

constexpr double kTol = 1e-6;
using Ids = std::vector<int32_t>;

// A graph on `num_nodes` nodes along the x axis (1 m apart) whose arcs
// 0 -> 1 -> ... -> num_arcs - 1 -> 0 form a cycle through the depot 0 (one
// arc per node), arc a observing every target t with a in sets[t].
CoverageGraph CycleWithTargetSets(int32_t num_nodes,
                                  const std::vector<Ids>& sets) {
  std::vector<Vec3> positions;
  for (int32_t i = 0; i < num_nodes; ++i) positions.push_back(Vec3(i, 0, 0));
  CoverageGraph g = MakeGraph(positions, 0, static_cast<int32_t>(sets.size()));
  for (int32_t a = 0; a < num_nodes; ++a) {
    Ids observed;
    for (size_t t = 0; t < sets.size(); ++t) {
      if (std::find(sets[t].begin(), sets[t].end(), a) != sets[t].end()) {
        observed.push_back(static_cast<int32_t>(t));
      }
    }
    Arc(g, a, (a + 1) % num_nodes, observed);
  }
  return g;
}

// Depot triangle 0 (0,0) -> 1 (1,0) -> 2 (0,1) -> 0 (arcs 0-2); a one-way
// dead end 1 -> 3 (arc 3, node 3 has no way out); a separate digon
// 4 <-> 5 (arcs 5, 6) entered one-way by 2 -> 4 (arc 4). Targets: 0 seen by
// 0->1, 1 only by the dead end, 2 only by the digon, 3 by no arc.
CoverageGraph DeadEndAndSeparateCycle() {
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0),
                               Vec3(2, 0, 0), Vec3(0, 3, 0), Vec3(1, 3, 0)},
                              0, 4);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 2);
  Arc(g, 2, 0);
  Arc(g, 1, 3, {1});
  Arc(g, 2, 4);
  Arc(g, 4, 5, {2});
  Arc(g, 5, 4);
  return g;
}

TEST(PostmanPresolve, KeepsOnlyTheDepotComponentAndListsUnreachableTargets) {
  const PostmanPresolveResult r = PresolvePostman(DeadEndAndSeparateCycle());
  EXPECT_EQ(r.arc_usable, (std::vector<uint8_t>{1, 1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(r.node_usable, (std::vector<uint8_t>{1, 1, 1, 0, 0, 0}));
  EXPECT_EQ(r.num_usable_arcs, 3);
  EXPECT_EQ(r.num_usable_nodes, 3);
  EXPECT_EQ(r.num_usable_depot_out_arcs, 1);
  EXPECT_EQ(r.num_components, 3);  // {0,1,2}, {3}, {4,5}
  EXPECT_EQ(r.rows, (std::vector<Ids>{{0}}));
  EXPECT_EQ(r.row_targets, (std::vector<Ids>{{0}}));
  EXPECT_EQ(r.unreachable_targets, (Ids{1, 2}));
  EXPECT_EQ(r.num_observable_targets, 1);
  EXPECT_EQ(r.num_unobservable_targets, 1);
  EXPECT_EQ(r.row_of_target, (Ids{0, -1, -1, -1}));
  EXPECT_EQ(r.status, PostmanPresolveStatus::kInfeasible);
  EXPECT_TRUE(Contains(r.message, "2 target(s)")) << r.message;
  EXPECT_TRUE(Contains(r.message, ": 1, 2")) << r.message;
}

TEST(PostmanPresolve, AnyComponentModeKeepsSeparateCyclesButNotDeadEnds) {
  PostmanPresolveOptions options;
  options.restrict_to_depot_component = false;
  const PostmanPresolveResult r =
      PresolvePostman(DeadEndAndSeparateCycle(), options);
  EXPECT_EQ(r.arc_usable, (std::vector<uint8_t>{1, 1, 1, 0, 0, 1, 1}));
  EXPECT_EQ(r.node_usable, (std::vector<uint8_t>{1, 1, 1, 0, 1, 1}));
  EXPECT_EQ(r.rows, (std::vector<Ids>{{0}, {5}}));
  EXPECT_EQ(r.unreachable_targets, (Ids{1}));
  EXPECT_EQ(r.row_of_target, (Ids{0, -1, 1, -1}));
}

TEST(PostmanPresolve, NodeCountOfComponentsMatchesTarjanOnKnownGraph) {
  const internal::Components c =
      internal::StronglyConnectedComponents(DeadEndAndSeparateCycle());
  ASSERT_EQ(c.count, 3);
  EXPECT_EQ(c.component[0], c.component[1]);
  EXPECT_EQ(c.component[1], c.component[2]);
  EXPECT_EQ(c.component[4], c.component[5]);
  EXPECT_NE(c.component[3], c.component[0]);
  EXPECT_NE(c.component[3], c.component[4]);
  EXPECT_NE(c.component[0], c.component[4]);
  // Completion order is reverse topological: sinks first.
  EXPECT_LT(c.component[3], c.component[0]);
  EXPECT_LT(c.component[4], c.component[0]);
}

TEST(PostmanPresolve, MergesIdenticalRowsIntoOneRowListingAllTargets) {
  // Targets 0, 2, 3 share {1, 3}; target 1 is {0}.
  const CoverageGraph g = CycleWithTargetSets(4, {{1, 3}, {0}, {1, 3}, {1, 3}});
  const PostmanPresolveResult r = PresolvePostman(g);
  EXPECT_EQ(r.rows, (std::vector<Ids>{{1, 3}, {0}}));
  EXPECT_EQ(r.row_targets, (std::vector<Ids>{{0, 2, 3}, {1}}));
  EXPECT_EQ(r.row_of_target, (Ids{0, 1, 0, 0}));
  EXPECT_EQ(r.num_merged_rows, 2);
  EXPECT_EQ(r.num_dominated_rows, 0);
  EXPECT_EQ(r.status, PostmanPresolveStatus::kReduced);
}

TEST(PostmanPresolve, DropsRowWhoseArcSetStrictlyContainsAnother) {
  // {0, 2, 3} contains {2, 3}: covering target 1 covers target 0.
  const CoverageGraph g = CycleWithTargetSets(4, {{0, 2, 3}, {2, 3}});
  const PostmanPresolveResult r = PresolvePostman(g);
  EXPECT_EQ(r.rows, (std::vector<Ids>{{2, 3}}));
  EXPECT_EQ(r.row_targets, (std::vector<Ids>{{1}}));
  EXPECT_EQ(r.row_of_target, (Ids{0, 0}));
  EXPECT_EQ(r.num_dominated_rows, 1);
  EXPECT_EQ(r.num_merged_rows, 0);

  PostmanPresolveOptions keep;
  keep.drop_dominated_rows = false;
  EXPECT_EQ(PresolvePostman(g, keep).rows,
            (std::vector<Ids>{{0, 2, 3}, {2, 3}}));
}

TEST(PostmanPresolve, ChainOfDominanceKeepsOnlyTheSmallestRow) {
  // C = {0,1,2,3} contains B = {1,2,3} contains A = {2}; D = {0, 4} is
  // incomparable. C and B are implied by A.
  const CoverageGraph g =
      CycleWithTargetSets(5, {{0, 1, 2, 3}, {1, 2, 3}, {0, 4}, {2}});
  const PostmanPresolveResult r = PresolvePostman(g);
  EXPECT_EQ(r.rows, (std::vector<Ids>{{0, 4}, {2}}));
  EXPECT_EQ(r.row_targets, (std::vector<Ids>{{2}, {3}}));
  EXPECT_EQ(r.row_of_target, (Ids{1, 1, 0, 1}));
  EXPECT_EQ(r.num_dominated_rows, 2);
}

TEST(PostmanPresolve, EqualArcSetsCountAsMergeNotDominance) {
  const CoverageGraph g = CycleWithTargetSets(3, {{0, 1}, {0, 1}});
  const PostmanPresolveResult merged = PresolvePostman(g);
  EXPECT_EQ(merged.rows.size(), 1u);
  EXPECT_EQ(merged.num_merged_rows, 1);
  EXPECT_EQ(merged.num_dominated_rows, 0);

  PostmanPresolveOptions no_merge;
  no_merge.merge_identical_rows = false;
  const PostmanPresolveResult apart = PresolvePostman(g, no_merge);
  EXPECT_EQ(apart.rows, (std::vector<Ids>{{0, 1}, {0, 1}}));
  EXPECT_EQ(apart.row_targets, (std::vector<Ids>{{0}, {1}}));
  EXPECT_EQ(apart.num_merged_rows, 0);
  EXPECT_EQ(apart.num_dominated_rows, 0);
}

TEST(PostmanPresolve, TargetSeenOnlyByADeadEndArcIsUnreachable) {
  // Depot digon 0 <-> 1; the one-way 1 -> 2 sees target 0.
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, 0, 2);
  Arc(g, 0, 1, {1});
  Arc(g, 1, 0);
  Arc(g, 1, 2, {0});
  const PostmanPresolveResult r = PresolvePostman(g);
  EXPECT_EQ(r.unreachable_targets, (Ids{0}));
  EXPECT_EQ(r.status, PostmanPresolveStatus::kInfeasible);
  EXPECT_TRUE(Contains(r.message, "1 target(s)")) << r.message;
  EXPECT_EQ(SolveConnectedPostmanWithCbc(g).status,
            CbcReferenceStatus::kInfeasible);
}

TEST(PostmanPresolve, DepotOnNoCycleIsInfeasible) {
  CoverageGraph g =
      MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, 0, 1);
  Arc(g, 0, 1);
  Arc(g, 1, 2, {0});
  Arc(g, 2, 1);
  const PostmanPresolveResult r = PresolvePostman(g);
  EXPECT_EQ(r.num_usable_arcs, 0);
  EXPECT_EQ(r.num_usable_nodes, 1);  // the depot stays
  EXPECT_EQ(r.num_usable_depot_out_arcs, 0);
  EXPECT_EQ(r.status, PostmanPresolveStatus::kInfeasible);
  EXPECT_TRUE(Contains(r.message, "no usable arc leaves depot node 0"))
      << r.message;
}

TEST(PostmanPresolve, DominanceWorkCapKeepsRowsUncheckedAndSays) {
  const CoverageGraph g =
      CycleWithTargetSets(5, {{0}, {0, 1}, {0, 1, 2}, {0, 1, 2, 3}});
  PostmanPresolveOptions capped;
  capped.max_dominance_work = 1;
  const PostmanPresolveResult r = PresolvePostman(g, capped);
  EXPECT_TRUE(r.dominance_work_limit_hit);
  EXPECT_GT(r.rows.size(), 1u);
  EXPECT_TRUE(Contains(r.FullReport(), "cap hit"));
  // Without a cap the chain collapses to {0}.
  PostmanPresolveOptions unlimited;
  unlimited.max_dominance_work = 0;
  const PostmanPresolveResult full = PresolvePostman(g, unlimited);
  EXPECT_FALSE(full.dominance_work_limit_hit);
  EXPECT_EQ(full.rows, (std::vector<Ids>{{0}}));
}

TEST(PostmanPresolve, RejectsInvalidOptionsAndGraphs) {
  PostmanPresolveOptions bad;
  bad.max_dominance_work = -1;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_TRUE(Contains(error, "max_dominance_work")) << error;
  const CoverageGraph ok = CycleWithTargetSets(3, {{0}});
  EXPECT_TRUE(Contains(ErrorOf([&] { PresolvePostman(ok, bad); }),
                       "max_dominance_work"));
  CoverageGraph broken = ok;
  broken.arcs[1].head = 7;
  EXPECT_TRUE(test::StartsWith(ErrorOf([&] { PresolvePostman(broken); }),
                               "PresolvePostman"));
  EXPECT_TRUE(Contains(ErrorOf([&] { PresolvePostman(CoverageGraph()); }),
                       "PresolvePostman"));
}

TEST(PostmanPresolve, BriefReportStatesTheCounts) {
  const PostmanPresolveResult r = PresolvePostman(DeadEndAndSeparateCycle());
  const std::string brief = r.BriefReport();
  EXPECT_TRUE(Contains(brief, "infeasible")) << brief;
  EXPECT_TRUE(Contains(brief, "arcs 3/7")) << brief;
  EXPECT_TRUE(Contains(brief, "nodes 3/6")) << brief;
  EXPECT_TRUE(Contains(brief, "unreachable 2")) << brief;
  EXPECT_EQ(brief.find('\n'), std::string::npos);
}

// ---------------------------------------------------------------------------
// Random instances.

// A random digraph (not strongly connected in general): nodes 0 .. n-1 in a
// 10 m square, each ordered pair an arc with probability p_arc, a few
// self-loops (cost set to 0.5). Targets come in pairs: target t observed by
// random arcs, target t + half by a superset (or the same set) of t's arcs,
// so that rows merge and dominate.
CoverageGraph RandomPresolveInstance(uint64_t seed, int32_t n,
                                     int32_t num_targets, double p_arc) {
  PortableRandom rng(seed);
  std::vector<Vec3> positions;
  for (int32_t i = 0; i < n; ++i) {
    const double x = 10.0 * rng.Uniform();
    const double y = 10.0 * rng.Uniform();
    positions.push_back(Vec3(x, y, 0.0));
  }
  struct Draft {
    int32_t tail, head;
    double cost;
  };
  std::vector<Draft> drafts;
  for (int32_t t = 0; t < n; ++t) {
    for (int32_t h = 0; h < n; ++h) {
      const bool loop = t == h;
      if (!rng.Bernoulli(loop ? 0.1 : p_arc)) continue;
      drafts.push_back({t, h,
                        loop ? 0.5
                             : (positions[static_cast<size_t>(h)] -
                                positions[static_cast<size_t>(t)])
                                   .norm()});
    }
  }
  const int32_t m = static_cast<int32_t>(drafts.size());
  std::vector<std::vector<int32_t>> target_arcs(
      static_cast<size_t>(num_targets));
  const int32_t half = num_targets / 2;
  for (int32_t k = 0; k < half; ++k) {
    for (int32_t a = 0; a < m; ++a) {
      if (rng.Bernoulli(0.2)) target_arcs[static_cast<size_t>(k)].push_back(a);
    }
  }
  for (int32_t k = half; k < num_targets; ++k) {
    const std::vector<int32_t>& base =
        target_arcs[static_cast<size_t>(k - half)];
    for (int32_t a = 0; a < m; ++a) {
      const bool in_base = std::find(base.begin(), base.end(), a) != base.end();
      if (in_base || rng.Bernoulli(0.1)) {
        target_arcs[static_cast<size_t>(k)].push_back(a);
      }
    }
  }
  CoverageGraph g = MakeGraph(positions, 0, num_targets);
  for (int32_t a = 0; a < m; ++a) {
    std::vector<int32_t> observed;
    for (int32_t k = 0; k < num_targets; ++k) {
      const std::vector<int32_t>& arcs = target_arcs[static_cast<size_t>(k)];
      if (std::binary_search(arcs.begin(), arcs.end(), a))
        observed.push_back(k);
    }
    const Draft& d = drafts[static_cast<size_t>(a)];
    g.AddArc(d.tail, d.head, 0.0, observed);
    g.arcs.back().cost = d.cost;
  }
  return g;
}

// The reduced problem as a CoverageGraph: usable nodes (renumbered in
// order), usable arcs (in order), one target per kept row.
CoverageGraph ReducedGraph(const CoverageGraph& g,
                           const PostmanPresolveResult& p) {
  CoverageGraph r;
  std::vector<int32_t> node_map(static_cast<size_t>(g.num_nodes()), -1);
  for (int32_t i = 0; i < g.num_nodes(); ++i) {
    if (p.node_usable[static_cast<size_t>(i)] == 0) continue;
    node_map[static_cast<size_t>(i)] = r.num_nodes();
    r.nodes.push_back(g.nodes[static_cast<size_t>(i)]);
  }
  r.depot = node_map[static_cast<size_t>(g.depot)];
  r.num_targets = static_cast<int32_t>(p.rows.size());
  std::vector<std::vector<int32_t>> arc_rows(static_cast<size_t>(g.num_arcs()));
  for (size_t row = 0; row < p.rows.size(); ++row) {
    for (const int32_t a : p.rows[row]) {
      arc_rows[static_cast<size_t>(a)].push_back(static_cast<int32_t>(row));
    }
  }
  r.observation_offsets = {0};
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    if (p.arc_usable[static_cast<size_t>(a)] == 0) {
      EXPECT_TRUE(arc_rows[static_cast<size_t>(a)].empty());
      continue;
    }
    GraphArc arc = g.arcs[static_cast<size_t>(a)];
    arc.tail = node_map[static_cast<size_t>(arc.tail)];
    arc.head = node_map[static_cast<size_t>(arc.head)];
    r.arcs.push_back(arc);
    for (const int32_t row : arc_rows[static_cast<size_t>(a)]) {
      r.observation_ids.push_back(row);
    }
    r.observation_offsets.push_back(
        static_cast<int64_t>(r.observation_ids.size()));
  }
  r.Validate("ReducedGraph");
  return r;
}

bool DepotHasOutArc(const CoverageGraph& g) {
  for (const GraphArc& arc : g.arcs) {
    if (arc.tail == g.depot) return true;
  }
  return false;
}

// The presolved model has the same CBC optimum as the graph: the exact one
// in both modes, IP (1) in the any-component mode; in the depot mode IP (1)
// of the reduced model lies between IP (1) of the graph and the exact one.
TEST(PostmanPresolveProperty, CbcOptimaOfPresolvedModelEqualTheGraphs) {
  int32_t compared_exact = 0, compared_ip = 0, infeasible = 0, reduced = 0;
  int32_t removed_arcs = 0;
  for (uint64_t seed = 1; seed <= 24; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph g = RandomPresolveInstance(seed, 7, 10, 0.3);
    if (!DepotHasOutArc(g)) continue;
    const CbcReferenceResult ip = SolvePostmanIpWithCbc(g);
    const CbcReferenceResult exact = SolveConnectedPostmanWithCbc(g);
    ASSERT_NE(ip.status, CbcReferenceStatus::kOther) << ip.message;
    ASSERT_NE(exact.status, CbcReferenceStatus::kOther) << exact.message;
    for (const bool depot_only : {true, false}) {
      SCOPED_TRACE(depot_only ? "depot component" : "any component");
      PostmanPresolveOptions options;
      options.restrict_to_depot_component = depot_only;
      const PostmanPresolveResult p = PresolvePostman(g, options);
      const bool reference_infeasible =
          (depot_only ? exact.status : ip.status) ==
          CbcReferenceStatus::kInfeasible;
      ASSERT_EQ(p.status == PostmanPresolveStatus::kInfeasible,
                reference_infeasible)
          << p.FullReport();
      if (reference_infeasible) {
        ++infeasible;
        continue;
      }
      reduced += p.num_merged_rows + p.num_dominated_rows;
      removed_arcs += g.num_arcs() - p.num_usable_arcs;
      // Every target with a row is implied by it: the row's arcs all
      // observe the target.
      for (int32_t k = 0; k < g.num_targets; ++k) {
        const int32_t row = p.row_of_target[static_cast<size_t>(k)];
        if (row < 0) continue;
        for (const int32_t a : p.rows[static_cast<size_t>(row)]) {
          const auto obs = g.Observations(a);
          EXPECT_TRUE(std::binary_search(obs.begin(), obs.end(), k));
        }
      }
      const CoverageGraph r = ReducedGraph(g, p);
      const CbcReferenceResult r_ip = SolvePostmanIpWithCbc(r);
      const CbcReferenceResult r_exact = SolveConnectedPostmanWithCbc(r);
      ASSERT_EQ(r_ip.status, CbcReferenceStatus::kOptimal) << r_ip.message;
      EXPECT_EQ(r_exact.status, exact.status) << r_exact.message;
      if (exact.status == CbcReferenceStatus::kOptimal &&
          r_exact.status == CbcReferenceStatus::kOptimal) {
        EXPECT_NEAR(r_exact.objective, exact.objective, kTol);
        ++compared_exact;
      }
      if (depot_only) {
        EXPECT_GE(r_ip.objective, ip.objective - kTol);
        EXPECT_LE(r_ip.objective, exact.objective + kTol);
      } else {
        ASSERT_EQ(ip.status, CbcReferenceStatus::kOptimal);
        EXPECT_NEAR(r_ip.objective, ip.objective, kTol);
        ++compared_ip;
      }
    }
  }
  EXPECT_GE(compared_exact, 10);
  EXPECT_GE(compared_ip, 5);
  EXPECT_GE(infeasible, 1);     // the seeds exercise unreachable targets
  EXPECT_GE(reduced, 10);       // ... merged or dominated rows
  EXPECT_GE(removed_arcs, 10);  // ... and arcs outside the component
}

// Depot-component IP (1) can exceed IP (1) of the graph: a cheap cycle in
// another component covers a target in IP (1) only.
TEST(PostmanPresolveProperty, DepotModeIpOneIsStrongerThanGraphIpOne) {
  // Depot digon 0 <-> 1 (10 m, 0->1 sees target 0); a spur 0 <-> 4 (4 m,
  // 4->0 sees target 1); a cheap digon 2 <-> 3 (1 m, 2->3 sees target 1)
  // entered one-way by 1 -> 2.
  CoverageGraph g = MakeGraph({Vec3(0, 0, 0), Vec3(5, 0, 0), Vec3(6, 0, 0),
                               Vec3(6.5, 0, 0), Vec3(0, 2, 0)},
                              0, 2);
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 3, {1});
  Arc(g, 3, 2);
  Arc(g, 0, 4);
  Arc(g, 4, 0, {1});
  const CbcReferenceResult ip = SolvePostmanIpWithCbc(g);
  const CbcReferenceResult exact = SolveConnectedPostmanWithCbc(g);
  ASSERT_EQ(ip.status, CbcReferenceStatus::kOptimal) << ip.message;
  ASSERT_EQ(exact.status, CbcReferenceStatus::kOptimal) << exact.message;
  EXPECT_NEAR(ip.objective, 11.0, kTol);     // digons 0-1 and 2-3
  EXPECT_NEAR(exact.objective, 14.0, kTol);  // digon 0-1 and the spur

  const PostmanPresolveResult depot = PresolvePostman(g);
  EXPECT_EQ(depot.rows, (std::vector<Ids>{{0}, {6}}));
  const CbcReferenceResult depot_ip =
      SolvePostmanIpWithCbc(ReducedGraph(g, depot));
  ASSERT_EQ(depot_ip.status, CbcReferenceStatus::kOptimal);
  EXPECT_NEAR(depot_ip.objective, 14.0, kTol);  // = exact, > graph IP (1)

  PostmanPresolveOptions options;
  options.restrict_to_depot_component = false;
  const PostmanPresolveResult any = PresolvePostman(g, options);
  EXPECT_EQ(any.rows, (std::vector<Ids>{{0}, {3, 6}}));
  const CbcReferenceResult any_ip = SolvePostmanIpWithCbc(ReducedGraph(g, any));
  ASSERT_EQ(any_ip.status, CbcReferenceStatus::kOptimal);
  EXPECT_NEAR(any_ip.objective, 11.0, kTol);  // = graph IP (1)
}

// Dominance against the definition: the kept row sets are exactly the
// distinct sets that strictly contain no other set (brute force, O(T^2)).
TEST(PostmanPresolveProperty, KeptRowsAreTheMinimalDistinctSets) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    PortableRandom rng(seed);
    const int32_t num_arcs = 12;
    std::vector<Ids> sets;
    for (int32_t t = 0; t < 300; ++t) {
      Ids set;
      const double p = 0.1 + 0.4 * rng.Uniform();
      for (int32_t a = 0; a < num_arcs; ++a) {
        if (rng.Bernoulli(p)) set.push_back(a);
      }
      if (set.empty()) set.push_back(static_cast<int32_t>(rng.Int(0, 11)));
      sets.push_back(set);
    }
    const CoverageGraph g = CycleWithTargetSets(num_arcs, sets);
    const PostmanPresolveResult r = PresolvePostman(g);
    std::set<Ids> expected;
    for (const Ids& s : sets) {
      bool minimal = true;
      for (const Ids& o : sets) {
        if (o.size() < s.size() &&
            std::includes(s.begin(), s.end(), o.begin(), o.end())) {
          minimal = false;
          break;
        }
      }
      if (minimal) expected.insert(s);
    }
    const std::set<Ids> kept(r.rows.begin(), r.rows.end());
    EXPECT_EQ(kept, expected);
    EXPECT_EQ(r.rows.size(), expected.size());  // no duplicates
    EXPECT_EQ(r.num_merged_rows + r.num_dominated_rows +
                  static_cast<int32_t>(r.rows.size()),
              r.num_observable_targets);
    // Rows ordered by smallest target; each target's row is a subset of
    // its own set.
    for (size_t i = 1; i < r.row_targets.size(); ++i) {
      EXPECT_LT(r.row_targets[i - 1].front(), r.row_targets[i].front());
    }
    for (size_t t = 0; t < sets.size(); ++t) {
      const Ids& row = r.rows[static_cast<size_t>(r.row_of_target[t])];
      EXPECT_TRUE(std::includes(sets[t].begin(), sets[t].end(), row.begin(),
                                row.end()));
    }
    // Deterministic.
    const PostmanPresolveResult again = PresolvePostman(g);
    EXPECT_EQ(again.rows, r.rows);
    EXPECT_EQ(again.row_of_target, r.row_of_target);
  }
}

// Tarjan against forward/backward reachability on random digraphs.
TEST(PostmanPresolveProperty, ComponentsAgreeWithMutualReachability) {
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const CoverageGraph g = RandomPresolveInstance(seed, 12, 0, 0.12);
    const internal::Components c = internal::StronglyConnectedComponents(g);
    const int32_t n = g.num_nodes();
    // reach[i][j]: j reachable from i (Floyd-Warshall closure).
    std::vector<std::vector<uint8_t>> reach(
        static_cast<size_t>(n),
        std::vector<uint8_t>(static_cast<size_t>(n), 0));
    for (int32_t i = 0; i < n; ++i)
      reach[static_cast<size_t>(i)][static_cast<size_t>(i)] = 1;
    for (const GraphArc& arc : g.arcs) {
      reach[static_cast<size_t>(arc.tail)][static_cast<size_t>(arc.head)] = 1;
    }
    for (size_t k = 0; k < reach.size(); ++k) {
      for (size_t i = 0; i < reach.size(); ++i) {
        for (size_t j = 0; j < reach.size(); ++j) {
          if (reach[i][k] != 0 && reach[k][j] != 0) reach[i][j] = 1;
        }
      }
    }
    std::set<int32_t> ids;
    for (size_t i = 0; i < reach.size(); ++i) {
      ids.insert(c.component[i]);
      for (size_t j = 0; j < reach.size(); ++j) {
        const bool mutual = reach[i][j] != 0 && reach[j][i] != 0;
        EXPECT_EQ(c.component[i] == c.component[j], mutual)
            << "seed " << seed << " nodes " << i << ", " << j;
      }
    }
    EXPECT_EQ(static_cast<int32_t>(ids.size()), c.count);
  }
}

// A long one-way path (100k nodes, then back by one arc) does not overflow
// any stack: the Tarjan is iterative.
TEST(PostmanPresolve, HandlesAHundredThousandNodeCycleWithoutRecursion) {
  const int32_t n = 100000;
  CoverageGraph g;
  g.num_targets = 1;
  g.nodes.resize(static_cast<size_t>(n));
  for (int32_t i = 0; i < n; ++i) {
    g.nodes[static_cast<size_t>(i)].position = Vec3(i, 0, 0);
  }
  for (int32_t i = 0; i < n; ++i) {
    g.AddArc(i, (i + 1) % n, 0.0, i == n / 2 ? Ids{0} : Ids{});
  }
  g.AddArc(n / 2, n / 2 + 7, 0.0, {});  // a chord, still one component
  const PostmanPresolveResult r = PresolvePostman(g);
  EXPECT_EQ(r.num_components, 1);
  EXPECT_EQ(r.num_usable_arcs, n + 1);
  EXPECT_EQ(r.rows, (std::vector<Ids>{{n / 2}}));
}

}  // namespace
}  // namespace coverwalk
