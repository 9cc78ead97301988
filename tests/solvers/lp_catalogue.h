// A catalogue of small LPs with known optima, run against every LP backend
// (lp_backend_test.cc), and generators of random LPs: a feasible, bounded
// family whose optimum the tests certify by duality, and min-cost
// circulations with covering rows shaped like the LP relaxation of IP (1)
// (DESIGN.md, "Path-finding").
//
// Each hand-made entry says why its optimum is what it is. Where the optimal
// x (or the row duals) is unique it is listed; the dual sign convention is
// the one of solvers/lp_backend.h (d = c - A^T y; y > 0 at active lower row
// bounds, y < 0 at active upper ones).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"

namespace coverwalk::testing {

struct LpExample {
  std::string name;
  LpModel model;
  LpStatus status = LpStatus::kOptimal;
  // Known optimal objective; nullopt for the random family (certified in the
  // test from a reference solve).
  std::optional<double> objective;
  std::optional<std::vector<double>> x;          // when the optimum is unique
  std::optional<std::vector<double>> row_duals;  // when the duals are unique
};

// Uniform doubles in [0, 1) from mt19937_64, whose output (unlike the
// <random> distributions) is the same on every standard library.
class LpRng {
 public:
  explicit LpRng(uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  int32_t Index(int32_t n) {  // in [0, n)
    return static_cast<int32_t>(engine_() % static_cast<uint64_t>(n));
  }

 private:
  std::mt19937_64 engine_;
};

inline LpTerm T(int32_t index, double value) { return LpTerm{index, value}; }

// --- Hand-made LPs ----------------------------------------------------------

// Wyndor Glass (Hillier & Lieberman): max 3 x1 + 5 x2 s.t. x1 <= 4,
// 2 x2 <= 12, 3 x1 + 2 x2 <= 18, x >= 0. Optimum x = (2, 6), value 36; as a
// minimisation -36 with duals (0, -3/2, -1) (rows at their upper bounds).
inline LpExample TextbookLp() {
  LpExample e{"textbook_wyndor",         {},
              LpStatus::kOptimal,        -36.0,
              std::vector<double>{2, 6}, std::vector<double>{0, -1.5, -1}};
  LpModel& m = e.model;
  m.AddColumn(-3, 0, kLpInfinity);
  m.AddColumn(-5, 0, kLpInfinity);
  m.AddRow(-kLpInfinity, 4, {T(0, 1)});
  m.AddRow(-kLpInfinity, 12, {T(1, 2)});
  m.AddRow(-kLpInfinity, 18, {T(0, 3), T(1, 2)});
  return e;
}

// Balanced transportation problem: supplies (20, 30), demands (10, 25, 15),
// costs [[8, 6, 10], [9, 12, 13]]. Optimal plan x12 = 20, x21 = 10, x22 = 5,
// x23 = 15, cost 465, certified by the potentials u = (-6, 0),
// v = (9, 12, 13): reduced costs of the empty cells 5 and 3 are positive, so
// the plan is the unique optimum. The equality rows are rank deficient (one
// is redundant), so the duals are not unique.
inline LpExample TransportationLp() {
  LpExample e{"transportation_2x3",
              {},
              LpStatus::kOptimal,
              465.0,
              std::vector<double>{0, 20, 0, 10, 5, 15},
              std::nullopt};
  LpModel& m = e.model;
  const double supply[2] = {20, 30}, demand[3] = {10, 25, 15};
  const double cost[2][3] = {{8, 6, 10}, {9, 12, 13}};
  for (double s : supply) m.AddRow(s, s, {});
  for (double d : demand) m.AddRow(d, d, {});
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 3; ++j) {
      const LpTerm entries[] = {T(i, 1), T(2 + j, 1)};
      m.AddColumn(cost[i][j], 0, kLpInfinity, entries);
    }
  }
  return e;
}

// Beale's cycling example (degenerate at the origin): min -3/4 x1 + 20 x2
// - 1/2 x3 + 6 x4 s.t. 1/4 x1 - 8 x2 - x3 + 9 x4 <= 0,
// 1/2 x1 - 12 x2 - 1/2 x3 + 3 x4 <= 0, x3 <= 1, x >= 0. Optimum -5/4 at
// x = (1, 0, 1, 0) with y = (0, -3/2, -5/4); the non-basic reduced costs
// (2, 21/2) are positive and the basic values non-zero, so x and y are
// unique.
inline LpExample BealeDegenerateLp() {
  LpExample e{"beale_degenerate",
              {},
              LpStatus::kOptimal,
              -1.25,
              std::vector<double>{1, 0, 1, 0},
              std::vector<double>{0, -1.5, -1.25}};
  LpModel& m = e.model;
  m.AddColumn(-0.75, 0, kLpInfinity);
  m.AddColumn(20, 0, kLpInfinity);
  m.AddColumn(-0.5, 0, kLpInfinity);
  m.AddColumn(6, 0, kLpInfinity);
  m.AddRow(-kLpInfinity, 0, {T(0, 0.25), T(1, -8), T(2, -1), T(3, 9)});
  m.AddRow(-kLpInfinity, 0, {T(0, 0.5), T(1, -12), T(2, -0.5), T(3, 3)});
  m.AddRow(-kLpInfinity, 1, {T(2, 1)});
  return e;
}

// A primal-degenerate optimum: min -x - y s.t. x + y <= 2, x <= 1, y <= 1,
// x + 2 y <= 3, x, y >= 0. All four rows are tight at the unique optimum
// (1, 1), value -2; the duals are not unique.
inline LpExample DegenerateVertexLp() {
  LpExample e{"degenerate_vertex",       {},          LpStatus::kOptimal, -2.0,
              std::vector<double>{1, 1}, std::nullopt};
  LpModel& m = e.model;
  m.AddColumn(-1, 0, kLpInfinity);
  m.AddColumn(-1, 0, kLpInfinity);
  m.AddRow(-kLpInfinity, 2, {T(0, 1), T(1, 1)});
  m.AddRow(-kLpInfinity, 1, {T(0, 1)});
  m.AddRow(-kLpInfinity, 1, {T(1, 1)});
  m.AddRow(-kLpInfinity, 3, {T(0, 1), T(1, 2)});
  return e;
}

// Equality rows: min x1 + 2 x2 + 3 x3 s.t. x1 + x2 + x3 = 1, x1 - x2 = 0,
// x >= 0. Feasible points are (t, t, 1 - 2t), t in [0, 1/2], with value
// 3 - 3t: optimum t = 1/2, x = (1/2, 1/2, 0), value 3/2, duals (3/2, -1/2)
// (d3 = 3/2 > 0).
inline LpExample EqualityRowsLp() {
  LpExample e{"equality_rows",
              {},
              LpStatus::kOptimal,
              1.5,
              std::vector<double>{0.5, 0.5, 0},
              std::vector<double>{1.5, -0.5}};
  LpModel& m = e.model;
  m.AddColumn(1, 0, kLpInfinity);
  m.AddColumn(2, 0, kLpInfinity);
  m.AddColumn(3, 0, kLpInfinity);
  m.AddRow(1, 1, {T(0, 1), T(1, 1), T(2, 1)});
  m.AddRow(0, 0, {T(0, 1), T(1, -1)});
  return e;
}

// Free variables: min t + x s.t. t - x + y >= -1, t + x - y >= 1,
// x + y = 4, with t, x, y free. t >= |x - y - 1| = |2x - 5|, so the value is
// |2x - 5| + x, minimised at x = 5/2: x = (t, x, y) = (0, 5/2, 3/2), value
// 5/2, duals (1/4, 3/4, 1/2) (all reduced costs of free columns are 0).
inline LpExample FreeVariablesLp() {
  LpExample e{"free_variables",
              {},
              LpStatus::kOptimal,
              2.5,
              std::vector<double>{0, 2.5, 1.5},
              std::vector<double>{0.25, 0.75, 0.5}};
  LpModel& m = e.model;
  m.AddColumn(1, -kLpInfinity, kLpInfinity);  // t
  m.AddColumn(1, -kLpInfinity, kLpInfinity);  // x
  m.AddColumn(0, -kLpInfinity, kLpInfinity);  // y
  m.AddRow(-1, kLpInfinity, {T(0, 1), T(1, -1), T(2, 1)});
  m.AddRow(1, kLpInfinity, {T(0, 1), T(1, 1), T(2, -1)});
  m.AddRow(4, 4, {T(1, 1), T(2, 1)});
  return e;
}

// No rows at all: min 2x - 3y + z over the box [-1, 4] x [0, 5] x [1, 2].
// Each column goes to the bound its cost favours: (-1, 5, 1), value -16.
inline LpExample ColumnBoundOptimumLp() {
  LpExample e{"column_bound_optimum",
              {},
              LpStatus::kOptimal,
              -16.0,
              std::vector<double>{-1, 5, 1},
              std::vector<double>{}};
  LpModel& m = e.model;
  m.AddColumn(2, -1, 4);
  m.AddColumn(-3, 0, 5);
  m.AddColumn(1, 1, 2);
  return e;
}

// A ranged row, a fixed column and a free row: min -x - y s.t.
// 1 <= x + y <= 3, x - y free (row with no bounds), x = 1/2 (fixed),
// y in [0, 10]. y = 5/2 puts the ranged row at its upper bound: value -3,
// duals (-1, 0).
inline LpExample RangedFixedFreeRowLp() {
  LpExample e{"ranged_fixed_free_row",
              {},
              LpStatus::kOptimal,
              -3.0,
              std::vector<double>{0.5, 2.5},
              std::vector<double>{-1, 0}};
  LpModel& m = e.model;
  m.AddColumn(-1, 0.5, 0.5);
  m.AddColumn(-1, 0, 10);
  m.AddRow(1, 3, {T(0, 1), T(1, 1)});
  m.AddRow(-kLpInfinity, kLpInfinity, {T(0, 1), T(1, -1)});
  return e;
}

// x + y <= 1 and x + y >= 2 with x, y >= 0.
inline LpExample InfeasibleLp() {
  LpExample e{"infeasible_rows", {},           LpStatus::kInfeasible,
              std::nullopt,      std::nullopt, std::nullopt};
  LpModel& m = e.model;
  m.AddColumn(1, 0, kLpInfinity);
  m.AddColumn(1, 0, kLpInfinity);
  m.AddRow(-kLpInfinity, 1, {T(0, 1), T(1, 1)});
  m.AddRow(2, kLpInfinity, {T(0, 1), T(1, 1)});
  return e;
}

// x + y >= 3 cannot be met inside the box [0, 1]^2.
inline LpExample InfeasibleBoxLp() {
  LpExample e{"infeasible_box", {},           LpStatus::kInfeasible,
              std::nullopt,     std::nullopt, std::nullopt};
  LpModel& m = e.model;
  m.AddColumn(-1, 0, 1);
  m.AddColumn(2, 0, 1);
  m.AddRow(3, kLpInfinity, {T(0, 1), T(1, 1)});
  return e;
}

// x + y >= 3, x - y = 0, x <= 1.4 over [0, 2]^2: each row alone can be met
// within the box, together they force x + y = 2x <= 2.8.
inline LpExample InfeasibleCombinationLp() {
  LpExample e{"infeasible_combination",
              {},
              LpStatus::kInfeasible,
              std::nullopt,
              std::nullopt,
              std::nullopt};
  LpModel& m = e.model;
  m.AddColumn(1, 0, 2);
  m.AddColumn(1, 0, 2);
  m.AddRow(3, kLpInfinity, {T(0, 1), T(1, 1)});
  m.AddRow(0, 0, {T(0, 1), T(1, -1)});
  m.AddRow(-kLpInfinity, 1.4, {T(0, 1)});
  return e;
}

// min -x - y s.t. x - y <= 1, x, y >= 0: (t, t) is feasible for all t.
inline LpExample UnboundedLp() {
  LpExample e{"unbounded_ray", {},           LpStatus::kUnbounded,
              std::nullopt,    std::nullopt, std::nullopt};
  LpModel& m = e.model;
  m.AddColumn(-1, 0, kLpInfinity);
  m.AddColumn(-1, 0, kLpInfinity);
  m.AddRow(-kLpInfinity, 1, {T(0, 1), T(1, -1)});
  return e;
}

// --- Circulations with covering rows (LP relaxations of IP (1)) -------------

struct CirculationArc {
  int32_t tail = 0, head = 0;
  double cost = 0.0;
};

// Builds the LP relaxation of IP (1): one column per arc (x_a >= 0, cost
// c_a), one balance row per node (out - in = 0), one covering row per target
// (sum over the arcs observing it >= 1), and the depot row
// (sum over out(0) >= 1), in that row order.
inline LpModel CirculationCoveringLp(
    int32_t num_nodes, const std::vector<CirculationArc>& arcs,
    const std::vector<std::vector<int32_t>>& observers) {
  LpModel m;
  for (int32_t v = 0; v < num_nodes; ++v) m.AddRow(0, 0, {});
  for (const CirculationArc& a : arcs) {
    const LpTerm entries[] = {T(a.tail, 1), T(a.head, -1)};
    m.AddColumn(a.cost, 0, kLpInfinity, entries);
  }
  for (const std::vector<int32_t>& target : observers) {
    std::vector<LpTerm> terms;
    for (int32_t a : target) terms.push_back(T(a, 1));
    m.AddRow(1, kLpInfinity, terms);
  }
  std::vector<LpTerm> depot;
  for (size_t a = 0; a < arcs.size(); ++a) {
    if (arcs[a].tail == 0) depot.push_back(T(static_cast<int32_t>(a), 1));
  }
  m.AddRow(1, kLpInfinity, depot);
  return m;
}

// Arcs 0->1 (1), 1->2 (1), 2->0 (1), 2->3 (1), 3->0 (2), 0->3 (5), 1->0 (3);
// target k1 is seen from 1->2, target k2 from 2->3 or 0->3. The simple cycles
// are 0-1-0 (4), 0-1-2-0 (3, sees k1), 0-1-2-3-0 (5, sees both), 0-3-0 (7,
// sees k2); covering both costs at least 5, reached only by the tour
// 0-1-2-3-0: an integral, unique LP optimum.
inline LpExample IntegralCirculationLp() {
  const std::vector<CirculationArc> arcs = {{0, 1, 1}, {1, 2, 1}, {2, 0, 1},
                                            {2, 3, 1}, {3, 0, 2}, {0, 3, 5},
                                            {1, 0, 3}};
  return LpExample{"circulation_integral",
                   CirculationCoveringLp(4, arcs, {{1}, {3, 5}}),
                   LpStatus::kOptimal,
                   5.0,
                   std::vector<double>{1, 1, 0, 1, 1, 0, 0},
                   std::nullopt};
}

// Three 2-cycles 0-i-0 (i = 1, 2, 3), every arc of cost 1. Targets are seen
// from the outgoing arcs of two cycles each: {0->1, 0->2}, {0->2, 0->3},
// {0->1, 0->3} (a vertex cover of a triangle). Summing the three covering
// rows gives 2 (x01 + x02 + x03) >= 3, so the LP value is >= 3, reached only
// with every arc at 1/2; the integer optimum is 4 (two whole cycles).
inline LpExample HalfIntegralCirculationLp() {
  const std::vector<CirculationArc> arcs = {{0, 1, 1}, {1, 0, 1}, {0, 2, 1},
                                            {2, 0, 1}, {0, 3, 1}, {3, 0, 1}};
  return LpExample{"circulation_half_integral",
                   CirculationCoveringLp(4, arcs, {{0, 2}, {2, 4}, {0, 4}}),
                   LpStatus::kOptimal,
                   3.0,
                   std::vector<double>(6, 0.5),
                   std::nullopt};
}

// Random roadmap-like instance: nodes uniform in a cube of side `side`
// metres, each joined to its `neighbours` nearest nodes (both arcs, cost =
// length), targets uniform in the cube. Arc u->v observes target t when t is
// within `view_radius` of the segment and on the starboard side (the cross
// product of the travel direction and t - u has negative z): opposite arcs
// see opposite sides, as with a side-looking sonar. A target no arc sees is
// given to the arc closest to it.
struct RandomCirculationSpec {
  int32_t nodes = 30;
  int32_t neighbours = 4;
  int32_t targets = 40;
  double side = 20.0;
  double view_radius = 3.0;
  uint64_t seed = 1;
};

struct RandomCirculation {
  int32_t num_nodes = 0;
  std::vector<CirculationArc> arcs;
  std::vector<std::vector<int32_t>> observers;  // per target: arc ids
  LpModel model;
};

inline RandomCirculation MakeRandomCirculation(const RandomCirculationSpec& s) {
  LpRng rng(s.seed);
  struct P {
    double x, y, z;
  };
  auto random_point = [&] {
    return P{rng.Uniform(0, s.side), rng.Uniform(0, s.side),
             rng.Uniform(0, s.side)};
  };
  std::vector<P> nodes(static_cast<size_t>(s.nodes));
  for (P& p : nodes) p = random_point();
  auto dist2 = [](const P& a, const P& b) {
    return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
           (a.z - b.z) * (a.z - b.z);
  };
  // Undirected k-nearest-neighbour edges, each once.
  std::vector<std::pair<int32_t, int32_t>> edges;
  std::vector<std::pair<double, int32_t>> order;
  for (int32_t u = 0; u < s.nodes; ++u) {
    order.clear();
    for (int32_t v = 0; v < s.nodes; ++v) {
      if (v != u) order.emplace_back(dist2(nodes[u], nodes[v]), v);
    }
    const size_t k =
        std::min<size_t>(static_cast<size_t>(s.neighbours), order.size());
    std::partial_sort(order.begin(), order.begin() + k, order.end());
    for (size_t q = 0; q < k; ++q) {
      edges.emplace_back(std::min(u, order[q].second),
                         std::max(u, order[q].second));
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  RandomCirculation out;
  out.num_nodes = s.nodes;
  for (const auto& [u, v] : edges) {
    const double length = std::sqrt(dist2(nodes[u], nodes[v]));
    out.arcs.push_back({u, v, length});
    out.arcs.push_back({v, u, length});
  }
  out.observers.resize(static_cast<size_t>(s.targets));
  for (int32_t t = 0; t < s.targets; ++t) {
    const P p = random_point();
    double best = std::numeric_limits<double>::infinity();
    int32_t best_arc = 0;
    for (int32_t a = 0; a < static_cast<int32_t>(out.arcs.size()); ++a) {
      const P& u = nodes[out.arcs[a].tail];
      const P& v = nodes[out.arcs[a].head];
      const P d{v.x - u.x, v.y - u.y, v.z - u.z};
      const P w{p.x - u.x, p.y - u.y, p.z - u.z};
      const double dd = d.x * d.x + d.y * d.y + d.z * d.z;
      const double along =
          std::clamp((w.x * d.x + w.y * d.y + w.z * d.z) / dd, 0.0, 1.0);
      const P c{u.x + along * d.x, u.y + along * d.y, u.z + along * d.z};
      const double r2 = dist2(p, c);
      if (r2 < best) {
        best = r2;
        best_arc = a;
      }
      const double cross_z = d.x * w.y - d.y * w.x;
      if (r2 <= s.view_radius * s.view_radius && cross_z < 0.0) {
        out.observers[t].push_back(a);
      }
    }
    if (out.observers[t].empty()) out.observers[t].push_back(best_arc);
  }
  out.model = CirculationCoveringLp(s.nodes, out.arcs, out.observers);
  return out;
}

// --- Random feasible, bounded LPs -------------------------------------------

// A random LP that is feasible (rows are built around a random point x0 that
// lies in the column bounds) and bounded (c = A^T y0 + d0 for a dual-feasible
// pair y0, d0, so the dual is feasible too). The mix of row types (<=, >=,
// ranged, equality, free) and column types (boxed, lower-bounded,
// upper-bounded, free, fixed) is drawn at random. The optimum is not known in
// advance: the tests certify a reference solve by its KKT conditions.
inline LpModel RandomFeasibleLp(int32_t rows, int32_t cols, double density,
                                uint64_t seed) {
  LpRng rng(seed);
  enum Kind { kBoxed, kLower, kUpper, kFree, kFixed };
  std::vector<int> col_kind(cols), row_kind(rows);
  std::vector<double> col_lo(cols), col_hi(cols), x0(cols);
  for (int32_t j = 0; j < cols; ++j) {
    const double u = rng.Uniform();
    col_kind[j] = u < 0.4    ? kBoxed
                  : u < 0.75 ? kLower
                  : u < 0.85 ? kUpper
                  : u < 0.95 ? kFree
                             : kFixed;
    const double a = std::round(rng.Uniform(-5, 5));
    const double b = a + std::round(rng.Uniform(1, 10));
    switch (col_kind[j]) {
      case kBoxed:
        col_lo[j] = a;
        col_hi[j] = b;
        break;
      case kLower:
        col_lo[j] = a;
        col_hi[j] = kLpInfinity;
        break;
      case kUpper:
        col_lo[j] = -kLpInfinity;
        col_hi[j] = b;
        break;
      case kFree:
        col_lo[j] = -kLpInfinity;
        col_hi[j] = kLpInfinity;
        break;
      default:
        col_lo[j] = col_hi[j] = a;
        break;
    }
    const double lo = std::isfinite(col_lo[j]) ? col_lo[j] : b - 10;
    const double hi = std::isfinite(col_hi[j]) ? col_hi[j] : lo + 10;
    x0[j] = col_lo[j] == col_hi[j] ? col_lo[j] : rng.Uniform(lo, hi);
  }
  std::vector<std::vector<LpTerm>> terms(rows);
  for (int32_t i = 0; i < rows; ++i) {
    for (int32_t j = 0; j < cols; ++j) {
      if (rng.Uniform() < density) {
        terms[i].push_back(T(j, std::round(rng.Uniform(-9, 9)) + 0.5));
      }
    }
    if (terms[i].empty()) terms[i].push_back(T(rng.Index(cols), 1.0));
  }
  // Dual-feasible y0 (sign allowed by the row's bounds) and d0.
  std::vector<double> y0(rows), d0(cols);
  LpModel m;
  std::vector<double> row_lo(rows), row_hi(rows);
  for (int32_t i = 0; i < rows; ++i) {
    double ax = 0.0;
    for (const LpTerm& t : terms[i]) ax += t.value * x0[t.index];
    const double u = rng.Uniform();
    row_kind[i] = u < 0.35   ? kUpper
                  : u < 0.7  ? kLower
                  : u < 0.85 ? kBoxed
                  : u < 0.95 ? kFixed
                             : kFree;
    const double slack_lo = rng.Uniform() < 0.5 ? 0.0 : rng.Uniform(0, 3);
    const double slack_hi = rng.Uniform() < 0.5 ? 0.0 : rng.Uniform(0, 3);
    switch (row_kind[i]) {
      case kUpper:
        row_lo[i] = -kLpInfinity;
        row_hi[i] = ax + slack_hi;
        break;
      case kLower:
        row_lo[i] = ax - slack_lo;
        row_hi[i] = kLpInfinity;
        break;
      case kBoxed:
        row_lo[i] = ax - slack_lo;
        row_hi[i] = ax + slack_hi + 1;
        break;
      case kFixed:
        row_lo[i] = row_hi[i] = ax;
        break;
      default:
        row_lo[i] = -kLpInfinity;
        row_hi[i] = kLpInfinity;
        break;
    }
    const double mag = rng.Uniform(0, 2);
    switch (row_kind[i]) {
      case kUpper:
        y0[i] = -mag;
        break;
      case kLower:
        y0[i] = mag;
        break;
      case kFree:
        y0[i] = 0.0;
        break;
      default:
        y0[i] = rng.Uniform(-2, 2);
        break;
    }
  }
  for (int32_t j = 0; j < cols; ++j) {
    const double mag = rng.Uniform(0, 2);
    switch (col_kind[j]) {
      case kLower:
        d0[j] = mag;
        break;
      case kUpper:
        d0[j] = -mag;
        break;
      case kFree:
        d0[j] = 0.0;
        break;
      default:
        d0[j] = rng.Uniform(-2, 2);
        break;
    }
  }
  std::vector<double> c = d0;
  for (int32_t i = 0; i < rows; ++i) {
    for (const LpTerm& t : terms[i]) c[t.index] += t.value * y0[i];
  }
  for (int32_t j = 0; j < cols; ++j) m.AddColumn(c[j], col_lo[j], col_hi[j]);
  for (int32_t i = 0; i < rows; ++i) m.AddRow(row_lo[i], row_hi[i], terms[i]);
  return m;
}

inline constexpr uint64_t kRandomLpSeeds[] = {11, 12, 13, 14, 15};

// --- The catalogue -----------------------------------------------------------

inline std::vector<LpExample> HandMadeLps() {
  return {TextbookLp(),
          TransportationLp(),
          BealeDegenerateLp(),
          DegenerateVertexLp(),
          EqualityRowsLp(),
          FreeVariablesLp(),
          ColumnBoundOptimumLp(),
          RangedFixedFreeRowLp(),
          InfeasibleLp(),
          InfeasibleBoxLp(),
          InfeasibleCombinationLp(),
          UnboundedLp(),
          IntegralCirculationLp(),
          HalfIntegralCirculationLp()};
}

// Random entries: objective unknown (nullopt), status optimal.
inline std::vector<LpExample> RandomLps() {
  std::vector<LpExample> out;
  for (uint64_t seed : kRandomLpSeeds) {
    out.push_back({"random_feasible_seed" + std::to_string(seed),
                   RandomFeasibleLp(14, 22, 0.3, seed), LpStatus::kOptimal,
                   std::nullopt, std::nullopt, std::nullopt});
  }
  RandomCirculationSpec spec;
  for (uint64_t seed : {21, 22}) {
    spec.seed = seed;
    out.push_back({"random_circulation_seed" + std::to_string(seed),
                   MakeRandomCirculation(spec).model, LpStatus::kOptimal,
                   std::nullopt, std::nullopt, std::nullopt});
  }
  return out;
}

inline std::vector<LpExample> LpCatalogue() {
  std::vector<LpExample> all = HandMadeLps();
  for (LpExample& e : RandomLps()) all.push_back(std::move(e));
  return all;
}

}  // namespace coverwalk::testing
