// Connectivity cuts for the exact postman model (postman_mip.h): the lazy
// constraints that force one connected closed walk through the depot q0.
//
// For a node set S not containing q0 (delta+(S) = arcs leaving S):
//   usage cut          x(delta+(S)) - y_a >= 0        tail(a) in S, a with
//                                                     a usage column;
//   group-cutset cut   x(delta+(S)) + sum_{a in R \ T(S)} x_a >= 1
//                                                     R a coverage row, T(S)
//                                                     the arcs touching S.
// Both are valid for every connected walk through q0: if the walk uses an
// arc with an end in S it must enter and leave S; otherwise row R is covered
// by an arc that touches no node of S (DESIGN.md "Solver notes").
//
// Integral points (SeparateIntegral): the weakly connected components of
// the support {a : x_a >= 1}. The point is feasible iff every coverage row
// has an arc in use inside q0's component; then the solution is x restricted
// to that component (dropping the other components never costs more) with
// y_a = 1 on its used arcs. Otherwise, for every other component S (and,
// when there are several, for their union): the usage cut of the arc with
// the largest y whose tail is in S, and group-cutset cuts for the rows
// covered only by arcs touching S (at most max_group_cuts_per_set). At
// least one cut is violated: a row R not covered in q0's component has
// y_a > 0 on some used arc a outside it (usage cut of a's component), and
// every used arc of R touches the union (its group-cutset cut).
//
// Fractional points (SeparateFractional): first the components of the
// support {x_a > support_tolerance} and of {x_a > 0.3} and {x_a > 0.7}
// (candidate sets S without q0), each with its back cut (below); then small
// sets grown greedily from every
// support node (greedy_set_size); then for the support nodes i != q0 in order
// of decreasing w_i = max_{tail(a) = i} y_a, a max-flow from i to q0
// (Boost.Graph push-relabel, capacities x_a); when it is below w_i by more than
// the violation tolerance, S = the nodes reachable from i in the residual graph
// gives the most violated usage cut over the arcs with tail in S and the most
// violated group-cutset cuts, and the nodes that cannot reach q0 in it give
// the back cut. Nodes already inside a set found in this round
// are skipped; at most max_cuts_per_round cuts per call. Last, when switched
// on, the row flows (row_flow_cuts): for every coverage row R with support in
// the depot's component, one max-flow from a super-source joined to the
// tails of R's support arcs (capacity x_a) to q0, and one joined to their
// heads. Its minimum cut S minimises x(delta+(S)) + x(R arcs whose tail
// (head) is not in S) over the sets inside the component: a relaxation of
// the group-cutset cut of R (an arc with an end in S touches S), so the
// group-cutset cut of that S is violated at least as much; separation of
// this relaxation is exact (tested against enumeration), the group-cutset
// separation itself is not (a row's "touches S" is not a cut function).
// (One end of each arc stands for the arc; a node-based max-flow alone
// misses sets whose row is covered from several places.) The rows' flows run on
// `threads` threads; the sets are used in row order, so the cuts do not depend
// on the thread count.
//
// Back cuts (Koch and Martin, "Solving Steiner tree problems in graphs to
// optimality", Networks 1998, where they speed up Steiner cut separation): of
// the sets with the same x(delta+(S)), the one nearest q0 (V minus q0's side:
// the nodes outside q0's component, or those that cannot reach q0 in the
// residual graph) as well as the one nearest the source. The LP cannot meet
// such a cut by reaching for a node it does not use yet. Without them the ship
// stern's root LP kept the depot on a loop of its own for all 100 cut rounds
// while the covering part, cut around its own nodes, reached for one more node
// each round (seed 1: root bound 734-737; with them 779-783, the optimum is
// 801.1; BENCHMARKS.md "Back cuts").
#pragma once

#include <cstdint>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/cut_separator.h"
#include "solvers/lp_model.h"
#include "solvers/postman_mip.h"

namespace coverwalk {

struct ConnectivitySeparatorOptions {
  bool usage_cuts = true;         // x(delta+(S)) >= y_a
  bool group_cutset_cuts = true;  // x(delta+(S)) + x(R \ T(S)) >= 1
  int32_t max_group_cuts_per_set = 10;  // >= 0
  int32_t max_cuts_per_round = 200;     // >= 1
  // Arcs with x_a above this form the fractional support. In (0, 0.5).
  double support_tolerance = 1e-6;
  // Cuts violated by less than this are not returned. In (0, 0.1].
  double violation_tolerance = 1e-6;
  // Greedy small sets: from every support node, grow S by the neighbour
  // most strongly connected to it (x in both directions), up to this many
  // nodes, trying the cuts of every S on the way. 0 = off. >= 0.
  int32_t greedy_set_size = 8;
  // Back cuts (see above): with each set S found, V minus the depot's side
  // of the same cut.
  bool back_cuts = true;
  // Max-flow runs per fractional round (0 = components only). >= 0.
  int32_t max_flow_runs_per_round = 1000000;
  // Row flows: for every coverage row R with support in the depot's
  // component, the minimum over S of x(delta+(S)) + x(R arcs whose tail is
  // outside S) by one max-flow from a super-source joined to the tails of
  // R's arcs (capacity x_a) to the depot, and the same with the heads. Both
  // are relaxations of the group-cutset cut for R (an arc whose tail or head
  // is in S touches S), so a set they find violates it at least as much.
  // Off by default: on the ship stern (seed 1, 60 s) the root's bound
  // trajectory is the same with and without them (after the first rounds
  // they find no violated set the others miss), and rural postman rpp 7
  // lost its 4.4 s proof in 60 s (BENCHMARKS.md "Row flows").
  bool row_flow_cuts = false;
  int32_t max_row_flow_cuts_per_round = 200;  // >= 0
  // Threads for the row flows (0 = all cores); the cuts do not depend on it.
  int32_t threads = 1;

  bool IsValid(std::string* error) const;
};

struct ConnectivitySeparatorStats {
  int64_t integral_calls = 0;
  int64_t fractional_calls = 0;
  int64_t max_flow_runs = 0;
  int64_t row_flow_runs = 0;
  int64_t row_flow_cuts = 0;  // cuts from the row flows' sets
  int64_t usage_cuts = 0;
  int64_t group_cuts = 0;
};

// As a CutSeparator ("connectivity", global) it runs SeparateFractional.
class ConnectivitySeparator final : public CutSeparator {
 public:
  // `graph` is the reduced graph and `mip` its exact model (mip.exact).
  // Both must outlive the separator. Throws InputError for invalid options.
  ConnectivitySeparator(const CoverageGraph& graph, const PostmanMip& mip,
                        const ConnectivitySeparatorOptions& options = {});

  // x: an integral point of the model (all columns). Returns true and fills
  // `solution` when feasible; otherwise appends violated cuts.
  bool SeparateIntegral(std::span<const double> x,
                        std::vector<double>* solution,
                        std::vector<LpRow>* cuts);
  // Appends cuts violated by the fractional point x.
  void SeparateFractional(std::span<const double> x, std::vector<LpRow>* cuts);

  const ConnectivitySeparatorStats& connectivity_stats() const {
    return stats_;
  }

 protected:
  void DoSeparate(const SeparationContext& context,
                  std::vector<LpRow>* cuts) override {
    SeparateFractional(context.x, cuts);
  }

 private:
  // Cuts for node set S (in_set marks it); returns how many were added.
  int32_t CutsForSet(std::span<const double> x,
                     const std::vector<uint8_t>& in_set,
                     std::vector<LpRow>* cuts);
  // Weak components of the arcs with x_a > threshold; component[i] = -1 for
  // nodes without such arcs.
  int32_t SupportComponents(std::span<const double> x, double threshold,
                            std::vector<int32_t>* component) const;

  // Max-flow from each support node to the depot (vertex: graph node ->
  // flow vertex of the depot's support component, or -1).
  void NodeFlowCuts(std::span<const double> x,
                    const std::vector<int32_t>& vertex,
                    const std::vector<int32_t>& node_of_vertex,
                    std::vector<LpRow>* cuts, size_t first);
  // The row flows (options.row_flow_cuts).
  void RowFlowCuts(std::span<const double> x,
                   const std::vector<int32_t>& vertex,
                   const std::vector<int32_t>& node_of_vertex,
                   std::set<std::vector<int32_t>>* tried,
                   std::vector<LpRow>* cuts);

  void GrowSets(std::span<const double> x, int32_t home,
                const std::vector<int32_t>& component,
                std::set<std::vector<int32_t>>* tried,
                std::vector<LpRow>* cuts, size_t first);

  const CoverageGraph& graph_;
  const PostmanMip& mip_;
  ConnectivitySeparatorOptions options_;
  ConnectivitySeparatorStats stats_;
  std::vector<std::vector<int32_t>> out_arcs_, in_arcs_;
};

}  // namespace coverwalk
