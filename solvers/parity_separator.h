// Parity (odd-cut) inequalities for covering circulations: the directed,
// generalised form of the rural postman's R-odd cuts, valid for IP (1) and
// for the exact (connected) model alike.
//
// The inequality
// --------------
// Let x >= 0 be integral and balanced (x(out(i)) = x(in(i)) at every node),
// and let every row k of a family F satisfy x(R_k) >= 1 (a coverage row, or
// the depot row x(out(q0)) >= 1). For a node set S, summing the balance rows
// of S gives x(delta+(S)) - x(delta-(S)) = 0; adding the rows of F gives
//
//   sum_a (m_a + s_a) x_a >= |F|,   m_a = #{k in F : a in R_k},
//                                   s_a = +1 on delta+(S), -1 on delta-(S),
//                                         0 otherwise.
//
// Rounding every coefficient up to an even number keeps it valid (x >= 0);
// halving it and rounding the right-hand side up is a Chvatal-Gomory
// (zero-half) cut:
//
//   sum_a c_a x_a >= ceil(|F| / 2),   c_a = max(0, ceil((m_a + s_a) / 2)).
//
// With |F| odd and the rows pairwise disjoint this reads
//   x(delta+(S)) + sum_{k in F} x(R_k \ delta(S)) >= (|F| + 1) / 2,
// and when every R_k lies in delta(S) (every arc that sees k crosses S) it is
// x(delta+(S)) >= (|F| + 1) / 2, i.e. x(delta(S)) >= |F| + 1: the LP only
// implies |F|. For the undirected rural postman written as coverage (each
// required edge a row of its two arcs) these are exactly the R-odd cuts of
// Corberan & Sanchis (1994) / Ghiani & Laporte (2000): z(delta(S)) >= 1 for
// S crossed by an odd number of required edges, z = x minus the required
// traversal.
//
// Separation (what is implemented)
// --------------------------------
// Candidate sets S, for the support graph (arcs with x_a > tolerance):
//  1. Exact for rows that lie on one node pair ("edge-like" rows, e.g. a
//     required edge's two arcs): Padberg & Rao (1982) as used for the RPP by
//     Corberan, Letchford & Sanchis (2001) and Ghiani & Laporte (2000): a
//     Gomory-Hu tree (gomory_hu_tree.h) of the support graph with symmetric
//     capacities z_uv = x_uv + x_vu - [an edge-like row on {u, v}] (clamped
//     at 0), T = the nodes incident to an odd number of edge-like pairs; the
//     minimum T-odd cut, hence the most violated R-odd cut over edge-like
//     rows, is one of the tree's fundamental cuts. Every fundamental cut of
//     the tree is tried (lightest first), T-odd or not, since general rows
//     can make any of them odd.
//  2. Heuristic for general rows (targets seen by arcs of many edges):
//     single nodes {v}, and the connected components of the support at
//     x > tolerance and x > 1/2 (the components of the "required-like"
//     structure, as Ghiani & Laporte's connectivity/R-odd heuristic).
// For each S the family F is chosen greedily: rows with an arc of the
// support crossing S, by increasing x(R_k \ delta(S)), each added with its
// exact increase of the left-hand side (shared arcs counted through m_a);
// the best odd prefix gives the cut, and the cut is computed exactly from
// c_a above over every arc (not only the support) before its violation is
// checked. At most max_cuts_per_round cuts, most violated first, one per
// set.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "solvers/cut_separator.h"
#include "solvers/lp_model.h"

namespace coverwalk {

struct ParitySeparatorOptions {
  // Arcs with x_a above this form the support. In (0, 0.5).
  double support_tolerance = 1e-6;
  // Cuts violated by less than this (in arc uses) are not returned.
  // In (0, 0.5].
  double violation_tolerance = 1e-3;
  int32_t max_cuts_per_round = 100;  // >= 1
  // Candidate-set families (see the top of this file).
  bool gomory_hu_sets = true;
  bool singleton_sets = true;
  bool component_sets = true;
  // At most this many fundamental cuts of the Gomory-Hu tree are tried per
  // round (lightest first). >= 0.
  int32_t max_tree_sets = 2000;

  bool IsValid(std::string* error) const;
};

struct ParitySeparatorStats {
  int64_t rounds = 0;
  int64_t gomory_hu_trees = 0;
  int64_t sets_tried = 0;
  int64_t cuts = 0;
};

class ParitySeparator final : public CutSeparator {
 public:
  // `graph`: its arcs are LP columns 0 .. num_arcs - 1 (other columns, e.g.
  // usage variables, get no coefficient). `rows`: the coverage rows as arc
  // ids (each means x(R) >= 1); the depot row x(out(depot)) >= 1 is added.
  // `graph` must outlive the separator. Throws InputError for invalid
  // options or a row naming an arc outside the graph.
  ParitySeparator(const CoverageGraph& graph,
                  std::vector<std::vector<int32_t>> rows,
                  const ParitySeparatorOptions& options = {});

  // The parity cut the greedy choice of F gives for node set S (in_set, size
  // num_nodes) at point x (at least num_arcs entries); false when S has no
  // odd family with a positive violation. `violation` (may be null) gets
  // rhs - lhs at x.
  bool CutForSet(std::span<const double> x, const std::vector<uint8_t>& in_set,
                 LpRow* cut, double* violation);

  const ParitySeparatorStats& parity_stats() const { return stats_; }
  int32_t num_rows() const { return static_cast<int32_t>(rows_.size()); }

 protected:
  void DoSeparate(const SeparationContext& context,
                  std::vector<LpRow>* cuts) override;

 private:
  // Per-point data shared by the sets of one round.
  void PrepareRound(std::span<const double> x);
  // CutForSet after PrepareRound(x).
  bool CutForPreparedSet(std::span<const double> x,
                         const std::vector<uint8_t>& in_set, LpRow* cut,
                         double* violation);

  const CoverageGraph& graph_;
  std::vector<std::vector<int32_t>> rows_;  // including the depot row
  ParitySeparatorOptions options_;
  ParitySeparatorStats stats_;
  // CSR arc -> rows containing it.
  std::vector<int64_t> arc_row_start_;
  std::vector<int32_t> arc_rows_;
  // Per node pair with an edge-like row: that pair (u < v).
  std::vector<std::pair<int32_t, int32_t>> edge_like_pairs_;

  // Round data.
  std::vector<double> row_x_;               // x(R_k)
  std::vector<std::vector<int32_t>> row_support_;  // support arcs of R_k
  std::vector<int32_t> support_arcs_;
  // Scratch.
  std::vector<double> row_cross_;
  std::vector<int32_t> row_mark_;
  std::vector<int32_t> arc_m_;
  int32_t mark_ = 0;
};

}  // namespace coverwalk
