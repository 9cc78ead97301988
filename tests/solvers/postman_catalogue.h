// A catalogue of small postman instances with hand-checked optima, for the
// solver tests (reference solver, branch-and-cut, heuristics), and a
// generator of random strongly connected instances.
//
// ip1_optimum is the optimum of IP (1) (postman_model.h: covering
// circulation with the depot row, subtours allowed); exact_optimum the
// cheapest single closed walk through the depot that observes every
// observable target. Every `why` is the hand argument for both numbers.
//
// Two facts used below:
//   (F1) A circulation is a non-negative integer sum of directed cycles, so
//        IP (1) = the cheapest multiset of cycles that covers every target
//        and contains an arc out of the depot.
//   (F2) Rural postman with two required arcs r1 = a -> b, r2 = c -> d (the
//        only arcs that observe anything) and the depot a: a closed walk through both contains, in cyclic order,
//        r1, a b ~> c path, r2, a d ~> a path, so
//          exact = c(r1) + c(r2) + dist(b, c) + dist(d, a)
//        (shortest paths attain it), and by (F1)
//          IP (1) = min(exact, c(r1) + dist(b, a) + c(r2) + dist(d, c)).
//
// The instances avoid the ones of walk_test.cc and postman_model_test.cc
// (Triangle, TwoFarTriangles, RuralSquare, ...).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/instance_generators.h"
#include "tests/test_support.h"

namespace coverwalk::test {

struct CatalogueInstance {
  std::string name;
  CoverageGraph graph;
  double ip1_optimum = 0.0;    // m
  double exact_optimum = 0.0;  // m
  std::string why;
};

namespace catalogue_internal {

inline void SetCost(CoverageGraph& g, int32_t arc, double cost) {
  g.arcs[static_cast<size_t>(arc)].cost = cost;
}

// A one-way rectangle 0 (0,0) -> 1 (3,0) -> 2 (3,1) -> 3 (0,1) -> 0; arc k
// observes target k; target 4 is observed by no arc.
inline CatalogueInstance SingleCycle() {
  CatalogueInstance c;
  c.name = "single_cycle";
  c.graph = MakeGraph(
      {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 1, 0), Vec3(0, 1, 0)}, 0, 5);
  Arc(c.graph, 0, 1, {0});
  Arc(c.graph, 1, 2, {1});
  Arc(c.graph, 2, 3, {2});
  Arc(c.graph, 3, 0, {3});
  c.ip1_optimum = c.exact_optimum = 8.0;
  c.why =
      "the only cycle is the rectangle (3+1+3+1 = 8); the depot row needs "
      "it once, and it observes targets 0-3; target 4 is unobservable and "
      "has no row";
  return c;
}

// Directed rural postman on a 2 x 3 grid of unit squares: 0 (0,0), 1 (1,0),
// 2 (2,0) bottom, 3 (0,1), 4 (1,1), 5 (2,1) top. The bottom row is one-way
// east (0->1, 1->2), the top row one-way west (5->4, 4->3), the verticals
// two-way. Required arcs: 0->1 (target 0) and 5->4 (target 1), each the only
// arc that observes its target.
inline CatalogueInstance RuralPostmanOneWayGrid() {
  CatalogueInstance c;
  c.name = "rural_postman_one_way_grid";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0),
                       Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(2, 1, 0)},
                      0, 2);
  CoverageGraph& g = c.graph;
  Arc(g, 0, 1, {0});
  Arc(g, 1, 2);
  Arc(g, 5, 4, {1});
  Arc(g, 4, 3);
  for (int32_t i = 0; i < 3; ++i) {
    Arc(g, i, i + 3);
    Arc(g, i + 3, i);
  }
  c.ip1_optimum = c.exact_optimum = 6.0;
  c.why =
      "(F2) with r1 = 0->1, r2 = 5->4: dist(1,5) = 2 (1->2->5), dist(4,0) = "
      "2 (4->3->0), exact = 1+1+2+2 = 6 (the perimeter); separate cycles "
      "cost 1 + dist(1,0) = 1+3 (1->4->3->0) and 1 + dist(4,5) = 1+3 "
      "(4->1->2->5), 8 > 6, so IP (1) = 6";
  return c;
}

// Depot 0 (0,0) and node 1 (3,0), arcs 0->1 (target 1) and 1->0, and a
// self-loop at 1 of cost 1 (a sweep in place) that alone observes target 0.
inline CatalogueInstance SelfLoopOnTheWalk() {
  CatalogueInstance c;
  c.name = "self_loop_on_the_walk";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(3, 0, 0)}, 0, 2);
  Arc(c.graph, 0, 1, {1});
  Arc(c.graph, 1, 0);
  SetCost(c.graph, Arc(c.graph, 1, 1, {0}), 1.0);
  c.ip1_optimum = c.exact_optimum = 7.0;
  c.why =
      "the loop (1) is the only arc seeing target 0; the depot row needs "
      "0->1 and balance at 1 then 1->0 (3+3); the loop touches node 1, so "
      "the support is connected: 0->1, loop, 1->0 = 7";
  return c;
}

// Depot 0 (0,0), 1 (1,0), 2 (10,0); two-way 0-1 (0->1 sees target 1) and
// 1-2; a self-loop at 2 of cost 0.5 alone sees target 0.
inline CatalogueInstance SelfLoopSubtour() {
  CatalogueInstance c;
  c.name = "self_loop_subtour";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(10, 0, 0)}, 0, 2);
  CoverageGraph& g = c.graph;
  Arc(g, 0, 1, {1});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 1);
  SetCost(g, Arc(g, 2, 2, {0}), 0.5);
  c.ip1_optimum = 2.5;
  c.exact_optimum = 20.5;
  c.why =
      "IP (1): the loop alone is a cycle (0.5) and covers target 0; the "
      "depot row needs the digon 0-1-0 (2): 2.5, two subtours. Exact: the "
      "walk must reach node 2 and come back, 0->1->2 and 2->1->0 (10 each), "
      "plus the loop: 20.5";
  return c;
}

// Depot 0 (0,0), 1 (1,0); a cheap far digon 2 (10,0) <-> 3 (10.5,0) joined
// to 1 by 1 <-> 2 (9 each way); a dear near spur 0 <-> 4 (0,3). Target 0 is
// seen by 0->1 only; target 1 by 2->3 and by 4->0.
inline CatalogueInstance FarCheapCycle() {
  CatalogueInstance c;
  c.name = "far_cheap_cycle";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(10, 0, 0),
                       Vec3(10.5, 0, 0), Vec3(0, 3, 0)},
                      0, 2);
  CoverageGraph& g = c.graph;
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 1);
  Arc(g, 2, 3, {1});
  Arc(g, 3, 2);
  Arc(g, 0, 4);
  Arc(g, 4, 0, {1});
  c.ip1_optimum = 3.0;
  c.exact_optimum = 8.0;
  c.why =
      "IP (1): digon 0-1-0 (2, target 0 and the depot row) plus the far "
      "digon 2-3-2 (1, target 1): 3, two subtours. Exact: target 1 by 4->0 "
      "costs the spur 0->4->0 (6); by 2->3 it costs 1->2 and 2->1 (18) plus "
      "0.5+0.5; so 2 + 6 = 8";
  return c;
}

// Line 0 (0,0), 1 (1,0), 2 (5,0), 3 (6,0), 4 (10,0), 5 (11,0), two-way
// between neighbours; targets 0, 1, 2 seen by 0->1, 2->3, 4->5 only.
inline CatalogueInstance ChainOfClusters() {
  CatalogueInstance c;
  c.name = "chain_of_clusters";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(5, 0, 0),
                       Vec3(6, 0, 0), Vec3(10, 0, 0), Vec3(11, 0, 0)},
                      0, 3);
  CoverageGraph& g = c.graph;
  for (int32_t i = 0; i < 5; ++i) {
    const bool required = i % 2 == 0;
    Arc(g, i, i + 1,
        required ? std::vector<int32_t>{i / 2} : std::vector<int32_t>{});
    Arc(g, i + 1, i);
  }
  c.ip1_optimum = 6.0;
  c.exact_optimum = 22.0;
  c.why =
      "IP (1): the three digons 0-1, 2-3, 4-5 (2 each): 6, three subtours. "
      "Exact: the walk must travel 4->5, so it goes from 0 to 5 and back on "
      "a line: 2 * 11 = 22, and 0->...->5->...->0 sees all three";
  return c;
}

// 0 (0,0), 1 (3,0), 2 (3,4): one-way triangle 0->1->2->0 plus 2->1, which
// alone sees target 0.
inline CatalogueInstance AsymmetricOneWay() {
  CatalogueInstance c;
  c.name = "asymmetric_one_way";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(3, 4, 0)}, 0, 1);
  Arc(c.graph, 0, 1);
  Arc(c.graph, 1, 2);
  Arc(c.graph, 2, 0);
  Arc(c.graph, 2, 1, {0});
  c.ip1_optimum = c.exact_optimum = 20.0;
  c.why =
      "(F1): the only cycles are 0-1-2-0 (12) and 1-2-1 (8); target 0 "
      "needs 1-2-1, the depot row 0-1-2-0; they share nodes: 20, e.g. "
      "0->1->2->1->2->0, travelling 1->2 twice";
  return c;
}

// One-way ring 0 (0,0) -> 1 (10,0) -> 2 (10,10) -> 3 (0,10) -> 0 and two-way
// spurs 1 <-> 4 (10,-1), 3 <-> 5 (0,11); target 0 seen by 1->4, target 1 by
// 3->5, target 2 by 2->3 and by 4->1.
inline CatalogueInstance OneWayRingWithSpurs() {
  CatalogueInstance c;
  c.name = "one_way_ring_with_spurs";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0),
                       Vec3(0, 10, 0), Vec3(10, -1, 0), Vec3(0, 11, 0)},
                      0, 3);
  CoverageGraph& g = c.graph;
  Arc(g, 0, 1);
  Arc(g, 1, 2);
  Arc(g, 2, 3, {2});
  Arc(g, 3, 0);
  Arc(g, 1, 4, {0});
  Arc(g, 4, 1, {2});
  Arc(g, 3, 5, {1});
  Arc(g, 5, 3);
  c.ip1_optimum = c.exact_optimum = 44.0;
  c.why =
      "(F1): every cycle through the depot is the ring (40), needed once "
      "for the depot row; targets 0 and 1 need the spur digons (2 each); "
      "both touch the ring, so 40 + 2 + 2 = 44 connected; target 2 comes "
      "free with 2->3";
  return c;
}

// Depot 0 (0,0), node 1 (4,0) with two arcs each way: A 0->1 (cost 4,
// {0}), B 0->1 (cost 6, {0, 1}), C 1->0 (cost 4, {}), D 1->0 (cost 5, {1}).
inline CatalogueInstance ParallelArcs() {
  CatalogueInstance c;
  c.name = "parallel_arcs";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(4, 0, 0)}, 0, 2);
  CoverageGraph& g = c.graph;
  Arc(g, 0, 1, {0});
  SetCost(g, Arc(g, 0, 1, {0, 1}), 6.0);
  Arc(g, 1, 0);
  SetCost(g, Arc(g, 1, 0, {1}), 5.0);
  c.ip1_optimum = c.exact_optimum = 9.0;
  c.why =
      "one round trip needs one out and one back arc: A+D = 9, B+C = 10, "
      "B+D = 11 (A+C misses target 1); two round trips cost >= 16; two "
      "nodes, so connected: 9";
  return c;
}

// Depot 0 (0,0,0) pitch 0 and node 1 at the same place with pitch 0.5 (a
// pitch change: 0-cost arcs 0->1 {0}, 1->0 {1}); node 2 (2,0,0) with two-way
// arcs to 0 and 1 (2 each), 0->2 alone seeing target 2.
inline CatalogueInstance ZeroCostArcs() {
  CatalogueInstance c;
  c.name = "zero_cost_arcs";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(0, 0, 0), Vec3(2, 0, 0)}, 0, 3);
  CoverageGraph& g = c.graph;
  g.nodes[1].pitch = 0.5;
  Arc(g, 0, 1, {0});
  Arc(g, 1, 0, {1});
  Arc(g, 0, 2, {2});
  Arc(g, 2, 0);
  Arc(g, 1, 2);
  Arc(g, 2, 1);
  c.ip1_optimum = c.exact_optimum = 4.0;
  c.why =
      "target 2 needs 0->2 (2) and balance at 2 an arc out of 2 (2); the "
      "0-cost digon 0-1-0 sees targets 0 and 1 for free at the depot: "
      "0->1->0->2->0 = 4";
  return c;
}

// Depot 0 (0,0) with digons to 1 (1,0) and 2 (-1,0); target 0 seen by both
// 0->1 and 0->2.
inline CatalogueInstance TiedDigons() {
  CatalogueInstance c;
  c.name = "tied_digons";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0)}, 0, 1);
  Arc(c.graph, 0, 1, {0});
  Arc(c.graph, 1, 0);
  Arc(c.graph, 0, 2, {0});
  Arc(c.graph, 2, 0);
  c.ip1_optimum = c.exact_optimum = 2.0;
  c.why = "either digon (2) covers target 0; two optimal walks, same cost";
  return c;
}

// A star: depot 0 at the origin, spokes (two-way) to 1 (1,0), 2 (0,1),
// 3 (-1.5,0), 4 (0,-0.25); the out-arc of spoke i sees S_i: S1 = {0,1},
// S2 = {2,3}, S3 = {0,1,2}, S4 = {3}; in-arcs see nothing.
inline CatalogueInstance SetCoverStar() {
  CatalogueInstance c;
  c.name = "set_cover_star";
  c.graph = MakeGraph({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0),
                       Vec3(-1.5, 0, 0), Vec3(0, -0.25, 0)},
                      0, 4);
  CoverageGraph& g = c.graph;
  const std::vector<std::vector<int32_t>> sets = {
      {0, 1}, {2, 3}, {0, 1, 2}, {3}};
  for (int32_t i = 1; i <= 4; ++i) {
    Arc(g, 0, i, sets[static_cast<size_t>(i - 1)]);
    Arc(g, i, 0);
  }
  c.ip1_optimum = c.exact_optimum = 3.5;
  c.why =
      "every cycle is a spoke digon (2 r_i: 2, 2, 3, 0.5) through the depot, "
      "so both problems are weighted set cover: S3+S4 = 3.5 < S1+S2 = 4 < "
      "S2+S3 = 5 (target 0 is coverable by S1 or S3)";
  return c;
}

}  // namespace catalogue_internal

inline std::vector<CatalogueInstance> PostmanCatalogue() {
  using namespace catalogue_internal;
  std::vector<CatalogueInstance> out;
  out.push_back(SingleCycle());
  out.push_back(RuralPostmanOneWayGrid());
  out.push_back(SelfLoopOnTheWalk());
  out.push_back(SelfLoopSubtour());
  out.push_back(FarCheapCycle());
  out.push_back(ChainOfClusters());
  out.push_back(AsymmetricOneWay());
  out.push_back(OneWayRingWithSpurs());
  out.push_back(ParallelArcs());
  out.push_back(ZeroCostArcs());
  out.push_back(TiedDigons());
  out.push_back(SetCoverStar());
  return out;
}

struct RandomInstanceOptions {
  int32_t min_nodes = 5;  // graph nodes, drawn uniformly in [min, max];
                          // min_nodes >= 2
  int32_t max_nodes = 25;
  int32_t min_targets = 3;  // targets, drawn uniformly in [min, max]
  int32_t max_targets = 12;
  double box = 10.0;  // m, nodes uniform in [0, box]^2, z = 0
  // Extra edges (both arcs) between node pairs closer than edge_radius (m),
  // each with this probability, on top of a spanning tree.
  double edge_radius = 4.0;
  double edge_probability = 0.5;
  // Each arc observes each target with this probability; a target observed
  // by no arc is then given to one random arc.
  double observe_probability = 0.06;
};

// Deterministic draws: solvers/instance_generators.h's, also spelt
// test::PortableRandom for the suites that use it so.
using coverwalk::PortableRandom;

// A strongly connected instance: nodes uniform in the box (pitch 0), a
// spanning tree joining node i >= 1 to its nearest node among 0 .. i-1,
// extra edges between close pairs, both arcs of every edge (Euclidean
// costs, yaw 0), random observation sets in which every target is observed
// by at least one arc, and a random depot. Same seed and options, same
// graph, on every platform.
inline CoverageGraph RandomPostmanInstance(
    uint64_t seed, const RandomInstanceOptions& options = {}) {
  PortableRandom rng(seed);
  const int32_t n =
      static_cast<int32_t>(rng.Int(options.min_nodes, options.max_nodes));
  const int32_t k =
      static_cast<int32_t>(rng.Int(options.min_targets, options.max_targets));
  std::vector<Vec3> positions;
  for (int32_t i = 0; i < n; ++i) {
    const double x = options.box * rng.Uniform();
    const double y = options.box * rng.Uniform();
    positions.push_back(Vec3(x, y, 0.0));
  }
  const int32_t depot = static_cast<int32_t>(rng.Int(0, n - 1));
  CoverageGraph g = MakeGraph(positions, depot, k);

  std::vector<std::pair<int32_t, int32_t>> edges;
  std::vector<std::vector<uint8_t>> joined(
      static_cast<size_t>(n), std::vector<uint8_t>(static_cast<size_t>(n), 0));
  auto dist = [&](int32_t a, int32_t b) {
    return (positions[static_cast<size_t>(a)] -
            positions[static_cast<size_t>(b)])
        .norm();
  };
  auto join = [&](int32_t a, int32_t b) {
    joined[static_cast<size_t>(a)][static_cast<size_t>(b)] = 1;
    joined[static_cast<size_t>(b)][static_cast<size_t>(a)] = 1;
    edges.emplace_back(a, b);
  };
  for (int32_t i = 1; i < n; ++i) {
    int32_t nearest = 0;
    for (int32_t j = 1; j < i; ++j) {
      if (dist(i, j) < dist(i, nearest)) nearest = j;
    }
    join(nearest, i);
  }
  for (int32_t i = 0; i < n; ++i) {
    for (int32_t j = i + 1; j < n; ++j) {
      if (joined[static_cast<size_t>(i)][static_cast<size_t>(j)] != 0) continue;
      if (dist(i, j) < options.edge_radius &&
          rng.Bernoulli(options.edge_probability)) {
        join(i, j);
      }
    }
  }
  // Observation sets: arcs 2e (a -> b) and 2e + 1 (b -> a).
  const size_t num_arcs = 2 * edges.size();
  std::vector<std::vector<int32_t>> sets(num_arcs);
  std::vector<uint8_t> seen(static_cast<size_t>(k), 0);
  for (size_t a = 0; a < num_arcs; ++a) {
    for (int32_t t = 0; t < k; ++t) {
      if (rng.Bernoulli(options.observe_probability)) {
        sets[a].push_back(t);
        seen[static_cast<size_t>(t)] = 1;
      }
    }
  }
  for (int32_t t = 0; t < k; ++t) {
    if (seen[static_cast<size_t>(t)] != 0) continue;
    std::vector<int32_t>& set = sets[static_cast<size_t>(
        rng.Int(0, static_cast<int64_t>(num_arcs) - 1))];
    set.push_back(t);
    std::sort(set.begin(), set.end());
  }
  for (size_t e = 0; e < edges.size(); ++e) {
    Arc(g, edges[e].first, edges[e].second, sets[2 * e]);
    Arc(g, edges[e].second, edges[e].first, sets[2 * e + 1]);
  }
  return g;
}

}  // namespace coverwalk::test
