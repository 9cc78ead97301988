#include "solvers/parity_separator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <unordered_set>
#include <utility>

#include "core/check.h"
#include "core/errors.h"
#include "solvers/disjoint_sets.h"
#include "solvers/gomory_hu_tree.h"

namespace coverwalk {

namespace {

// c_a of the cut for m rows containing the arc and crossing sign s.
inline int32_t Coefficient(int32_t m, int32_t s) {
  const int32_t v = m + s;  // >= -1
  return v <= 0 ? 0 : (v + 1) / 2;
}


uint64_t HashSet(const std::vector<uint8_t>& in_set) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < in_set.size(); ++i) {
    if (!in_set[i]) continue;
    h ^= static_cast<uint64_t>(i) + 0x9e3779b97f4a7c15ull;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

bool ParitySeparatorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error != nullptr) *error = "ParitySeparatorOptions: " + what;
    return false;
  };
  if (!(support_tolerance > 0.0 && support_tolerance < 0.5)) {
    std::ostringstream out;
    out << "support_tolerance = " << support_tolerance
        << " must be in (0, 0.5)";
    return fail(out.str());
  }
  if (!(violation_tolerance > 0.0 && violation_tolerance <= 0.5)) {
    std::ostringstream out;
    out << "violation_tolerance = " << violation_tolerance
        << " must be in (0, 0.5]";
    return fail(out.str());
  }
  if (max_cuts_per_round < 1) {
    return fail("max_cuts_per_round = " + std::to_string(max_cuts_per_round) +
                " must be >= 1");
  }
  if (max_tree_sets < 0) {
    return fail("max_tree_sets = " + std::to_string(max_tree_sets) +
                " must be >= 0");
  }
  return true;
}

ParitySeparator::ParitySeparator(const CoverageGraph& graph,
                                 std::vector<std::vector<int32_t>> rows,
                                 const ParitySeparatorOptions& options)
    : CutSeparator("parity", CutScope::kGlobal),
      graph_(graph),
      rows_(std::move(rows)),
      options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError(error);
  const int32_t m = graph_.num_arcs();
  for (size_t k = 0; k < rows_.size(); ++k) {
    for (const int32_t a : rows_[k]) {
      if (a < 0 || a >= m) {
        throw InputError("ParitySeparator: row " + std::to_string(k) +
                         " names arc " + std::to_string(a) + " outside [0, " +
                         std::to_string(m) + ")");
      }
    }
    std::sort(rows_[k].begin(), rows_[k].end());
    rows_[k].erase(std::unique(rows_[k].begin(), rows_[k].end()),
                   rows_[k].end());
  }
  std::vector<int32_t> depot_row;
  for (int32_t a = 0; a < m; ++a) {
    const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
    if (arc.tail == graph_.depot && arc.head != graph_.depot) {
      depot_row.push_back(a);
    }
  }
  if (!depot_row.empty()) rows_.push_back(std::move(depot_row));

  std::vector<int64_t> count(static_cast<size_t>(m) + 1, 0);
  for (const auto& row : rows_) {
    for (const int32_t a : row) ++count[static_cast<size_t>(a) + 1];
  }
  arc_row_start_.assign(static_cast<size_t>(m) + 1, 0);
  for (int32_t a = 0; a < m; ++a) {
    arc_row_start_[static_cast<size_t>(a) + 1] =
        arc_row_start_[static_cast<size_t>(a)] +
        count[static_cast<size_t>(a) + 1];
  }
  arc_rows_.resize(static_cast<size_t>(arc_row_start_.back()));
  std::vector<int64_t> fill(arc_row_start_.begin(), arc_row_start_.end() - 1);
  for (size_t k = 0; k < rows_.size(); ++k) {
    for (const int32_t a : rows_[k]) {
      arc_rows_[static_cast<size_t>(fill[static_cast<size_t>(a)]++)] =
          static_cast<int32_t>(k);
    }
  }
  std::vector<std::pair<int32_t, int32_t>> pairs;
  for (const auto& row : rows_) {
    if (row.empty()) continue;
    const GraphArc& first = graph_.arcs[static_cast<size_t>(row.front())];
    const int32_t u = std::min(first.tail, first.head);
    const int32_t v = std::max(first.tail, first.head);
    if (u == v) continue;
    bool same = true;
    for (const int32_t a : row) {
      const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
      if (std::min(arc.tail, arc.head) != u ||
          std::max(arc.tail, arc.head) != v) {
        same = false;
        break;
      }
    }
    if (same) pairs.emplace_back(u, v);
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  edge_like_pairs_ = std::move(pairs);

  row_cross_.assign(rows_.size(), 0.0);
  row_mark_.assign(rows_.size(), -1);
  arc_m_.assign(static_cast<size_t>(m), 0);
}

void ParitySeparator::PrepareRound(std::span<const double> x) {
  const int32_t m = graph_.num_arcs();
  support_arcs_.clear();
  for (int32_t a = 0; a < m; ++a) {
    if (x[static_cast<size_t>(a)] > options_.support_tolerance) {
      support_arcs_.push_back(a);
    }
  }
  row_x_.assign(rows_.size(), 0.0);
  row_support_.assign(rows_.size(), {});
  for (const int32_t a : support_arcs_) {
    for (int64_t p = arc_row_start_[static_cast<size_t>(a)];
         p < arc_row_start_[static_cast<size_t>(a) + 1]; ++p) {
      const int32_t k = arc_rows_[static_cast<size_t>(p)];
      row_x_[static_cast<size_t>(k)] += x[static_cast<size_t>(a)];
      row_support_[static_cast<size_t>(k)].push_back(a);
    }
  }
}

bool ParitySeparator::CutForSet(std::span<const double> x,
                                const std::vector<uint8_t>& in_set,
                                LpRow* cut, double* violation) {
  CW_CHECK(static_cast<int32_t>(in_set.size()) == graph_.num_nodes() &&
               static_cast<int64_t>(x.size()) >= graph_.num_arcs(),
           "ParitySeparator::CutForSet: sizes do not match the graph");
  PrepareRound(x);
  return CutForPreparedSet(x, in_set, cut, violation);
}

bool ParitySeparator::CutForPreparedSet(std::span<const double> x,
                                        const std::vector<uint8_t>& in_set,
                                        LpRow* cut, double* violation) {
  ++stats_.sets_tried;
  if (violation != nullptr) *violation = 0.0;
  auto sign = [&](int32_t a) {
    const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
    const bool t = in_set[static_cast<size_t>(arc.tail)] != 0;
    const bool h = in_set[static_cast<size_t>(arc.head)] != 0;
    return t == h ? 0 : (t ? 1 : -1);
  };
  // x(delta+(S)) over the support, and the crossing weight of every row
  // with a support arc crossing S.
  ++mark_;
  double out_plus = 0.0;
  std::vector<int32_t> candidates;
  for (const int32_t a : support_arcs_) {
    const int32_t s = sign(a);
    if (s == 0) continue;
    const double xa = x[static_cast<size_t>(a)];
    if (s > 0) out_plus += xa;
    for (int64_t p = arc_row_start_[static_cast<size_t>(a)];
         p < arc_row_start_[static_cast<size_t>(a) + 1]; ++p) {
      const int32_t k = arc_rows_[static_cast<size_t>(p)];
      if (row_mark_[static_cast<size_t>(k)] != mark_) {
        row_mark_[static_cast<size_t>(k)] = mark_;
        row_cross_[static_cast<size_t>(k)] = 0.0;
        candidates.push_back(k);
      }
      row_cross_[static_cast<size_t>(k)] += xa;
    }
  }
  // Rows whose weight outside delta(S) is below 1 can help (see the header).
  std::vector<std::pair<double, int32_t>> order;
  for (const int32_t k : candidates) {
    const double outside =
        row_x_[static_cast<size_t>(k)] - row_cross_[static_cast<size_t>(k)];
    if (outside < 1.0 - options_.violation_tolerance) {
      order.emplace_back(std::max(0.0, outside), k);
    }
  }
  if (order.empty()) return false;
  std::sort(order.begin(), order.end());
  // Greedy: add rows in that order with their exact increase of the
  // left-hand side over the support (m_a counted in arc_m_).
  double lhs = out_plus;
  int32_t best_size = 0;
  double best_violation = options_.violation_tolerance;
  std::vector<int32_t> chosen;
  for (const auto& [outside, k] : order) {
    double increase = 0.0;
    for (const int32_t a : row_support_[static_cast<size_t>(k)]) {
      const int32_t s = sign(a);
      const int32_t mm = arc_m_[static_cast<size_t>(a)];
      increase += (Coefficient(mm + 1, s) - Coefficient(mm, s)) *
                  x[static_cast<size_t>(a)];
    }
    if (increase >= 1.0 - options_.violation_tolerance) continue;
    for (const int32_t a : row_support_[static_cast<size_t>(k)]) {
      ++arc_m_[static_cast<size_t>(a)];
    }
    chosen.push_back(k);
    lhs += increase;
    const int32_t size = static_cast<int32_t>(chosen.size());
    if (size % 2 == 1) {
      const double v = static_cast<double>((size + 1) / 2) - lhs;
      if (v > best_violation + 1e-12) {
        best_violation = v;
        best_size = size;
      }
    }
  }
  for (const int32_t k : chosen) {
    for (const int32_t a : row_support_[static_cast<size_t>(k)]) {
      --arc_m_[static_cast<size_t>(a)];
    }
  }
  if (best_size == 0) return false;
  chosen.resize(static_cast<size_t>(best_size));

  // The exact cut over every arc: m_a over all arcs of the chosen rows,
  // plus the arcs of delta+(S).
  std::vector<int32_t> touched;
  for (const int32_t k : chosen) {
    for (const int32_t a : rows_[static_cast<size_t>(k)]) {
      if (arc_m_[static_cast<size_t>(a)]++ == 0) touched.push_back(a);
    }
  }
  for (int32_t a = 0; a < graph_.num_arcs(); ++a) {
    if (arc_m_[static_cast<size_t>(a)] == 0 && sign(a) > 0) touched.push_back(a);
  }
  std::sort(touched.begin(), touched.end());
  LpRow row;
  row.lo = static_cast<double>((best_size + 1) / 2);
  row.hi = kLpInfinity;
  double activity = 0.0;
  for (const int32_t a : touched) {
    const int32_t c = Coefficient(arc_m_[static_cast<size_t>(a)], sign(a));
    if (c > 0) {
      row.terms.push_back({a, static_cast<double>(c)});
      activity += c * x[static_cast<size_t>(a)];
    }
  }
  for (const int32_t a : touched) arc_m_[static_cast<size_t>(a)] = 0;
  const double v = row.lo - activity;
  if (violation != nullptr) *violation = v;
  if (v <= options_.violation_tolerance) return false;
  *cut = std::move(row);
  return true;
}

void ParitySeparator::DoSeparate(const SeparationContext& context,
                                 std::vector<LpRow>* cuts) {
  const std::span<const double> x = context.x;
  CW_CHECK(static_cast<int64_t>(x.size()) >= graph_.num_arcs(),
           "ParitySeparator: the LP point has fewer columns than arcs");
  ++stats_.rounds;
  PrepareRound(x);
  if (support_arcs_.empty()) return;
  const int32_t n = graph_.num_nodes();

  // Support nodes, renumbered 0 .. ns-1 for the tree.
  std::vector<int32_t> local(static_cast<size_t>(n), -1);
  std::vector<int32_t> nodes;
  for (const int32_t a : support_arcs_) {
    for (const int32_t v : {graph_.arcs[static_cast<size_t>(a)].tail,
                            graph_.arcs[static_cast<size_t>(a)].head}) {
      if (local[static_cast<size_t>(v)] < 0) {
        local[static_cast<size_t>(v)] = static_cast<int32_t>(nodes.size());
        nodes.push_back(v);
      }
    }
  }
  const int32_t ns = static_cast<int32_t>(nodes.size());

  std::vector<std::vector<uint8_t>> sets;
  std::unordered_set<uint64_t> seen;
  auto offer = [&](std::vector<uint8_t> in_set) {
    int32_t size = 0;
    for (const uint8_t b : in_set) size += b;
    if (size == 0 || size == n) return;
    if (seen.insert(HashSet(in_set)).second) sets.push_back(std::move(in_set));
  };

  if (options_.singleton_sets) {
    for (const int32_t v : nodes) {
      std::vector<uint8_t> s(static_cast<size_t>(n), 0);
      s[static_cast<size_t>(v)] = 1;
      offer(std::move(s));
    }
  }
  if (options_.component_sets) {
    for (const double threshold : {options_.support_tolerance, 0.5}) {
      std::vector<int32_t> parent(static_cast<size_t>(ns));
      std::iota(parent.begin(), parent.end(), 0);
      std::vector<uint8_t> used(static_cast<size_t>(ns), 0);
      for (const int32_t a : support_arcs_) {
        if (x[static_cast<size_t>(a)] <= threshold) continue;
        const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
        const int32_t p = FindSetRoot(parent, local[static_cast<size_t>(arc.tail)]);
        const int32_t q = FindSetRoot(parent, local[static_cast<size_t>(arc.head)]);
        used[static_cast<size_t>(local[static_cast<size_t>(arc.tail)])] = 1;
        used[static_cast<size_t>(local[static_cast<size_t>(arc.head)])] = 1;
        if (p != q) parent[static_cast<size_t>(std::max(p, q))] = std::min(p, q);
      }
      std::vector<std::vector<int32_t>> members(static_cast<size_t>(ns));
      for (int32_t i = 0; i < ns; ++i) {
        if (used[static_cast<size_t>(i)]) {
          members[static_cast<size_t>(FindSetRoot(parent, i))].push_back(i);
        }
      }
      for (const auto& comp : members) {
        if (comp.empty()) continue;
        std::vector<uint8_t> s(static_cast<size_t>(n), 0);
        for (const int32_t i : comp) s[static_cast<size_t>(nodes[static_cast<size_t>(i)])] = 1;
        offer(std::move(s));
      }
    }
  }
  if (options_.gomory_hu_sets && ns >= 2 && options_.max_tree_sets > 0) {
    // Symmetric capacities z_uv = x_uv + x_vu - [edge-like row on {u, v}].
    std::vector<UndirectedEdge> edges;
    std::vector<std::pair<int32_t, int32_t>> keys;
    for (const int32_t a : support_arcs_) {
      const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
      if (arc.tail == arc.head) continue;
      const int32_t u = std::min(arc.tail, arc.head);
      const int32_t v = std::max(arc.tail, arc.head);
      keys.emplace_back(u, v);
      edges.push_back({local[static_cast<size_t>(u)],
                       local[static_cast<size_t>(v)],
                       x[static_cast<size_t>(a)]});
    }
    // Merge parallel entries of one pair, then subtract the required use.
    std::vector<size_t> idx(edges.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(),
              [&](size_t p, size_t q) { return keys[p] < keys[q]; });
    std::vector<UndirectedEdge> merged;
    std::vector<std::pair<int32_t, int32_t>> merged_keys;
    for (const size_t i : idx) {
      if (!merged_keys.empty() && merged_keys.back() == keys[i]) {
        merged.back().capacity += edges[i].capacity;
      } else {
        merged.push_back(edges[i]);
        merged_keys.push_back(keys[i]);
      }
    }
    std::vector<int32_t> odd(static_cast<size_t>(ns), 0);
    for (size_t e = 0; e < merged.size(); ++e) {
      if (std::binary_search(edge_like_pairs_.begin(), edge_like_pairs_.end(),
                             merged_keys[e])) {
        merged[e].capacity = std::max(0.0, merged[e].capacity - 1.0);
      }
    }
    for (const auto& [u, v] : edge_like_pairs_) {
      // Edge-like rows force x_uv + x_vu >= 1, so both ends are support nodes.
      if (local[static_cast<size_t>(u)] < 0 || local[static_cast<size_t>(v)] < 0) {
        continue;
      }
      odd[static_cast<size_t>(local[static_cast<size_t>(u)])] ^= 1;
      odd[static_cast<size_t>(local[static_cast<size_t>(v)])] ^= 1;
    }
    const GomoryHuTree tree = BuildGomoryHuTree(ns, merged);
    ++stats_.gomory_hu_trees;
    // Subtree membership for every tree edge, lightest first; T-odd cuts
    // first among equals (they are the Padberg-Rao candidates).
    const std::vector<int32_t> topo = tree.TopologicalOrder();
    std::vector<int32_t> odd_count(static_cast<size_t>(ns), 0);
    for (auto it = topo.rbegin(); it != topo.rend(); ++it) {
      const int32_t v = *it;
      odd_count[static_cast<size_t>(v)] += odd[static_cast<size_t>(v)];
      if (v != 0) {
        odd_count[static_cast<size_t>(tree.parent[static_cast<size_t>(v)])] +=
            odd_count[static_cast<size_t>(v)];
      }
    }
    std::vector<int32_t> order;
    for (int32_t v = 1; v < ns; ++v) order.push_back(v);
    std::sort(order.begin(), order.end(), [&](int32_t p, int32_t q) {
      const bool op = odd_count[static_cast<size_t>(p)] % 2 == 1;
      const bool oq = odd_count[static_cast<size_t>(q)] % 2 == 1;
      if (op != oq) return op;
      const double wp = tree.weight[static_cast<size_t>(p)];
      const double wq = tree.weight[static_cast<size_t>(q)];
      if (wp != wq) return wp < wq;
      return p < q;
    });
    if (static_cast<int32_t>(order.size()) > options_.max_tree_sets) {
      order.resize(static_cast<size_t>(options_.max_tree_sets));
    }
    std::vector<uint8_t> side;
    for (const int32_t v : order) {
      tree.SubtreeOf(v, &side);
      std::vector<uint8_t> s(static_cast<size_t>(n), 0);
      for (int32_t u = 0; u < ns; ++u) {
        if (side[static_cast<size_t>(u)]) {
          s[static_cast<size_t>(nodes[static_cast<size_t>(u)])] = 1;
        }
      }
      offer(std::move(s));
    }
  }

  std::vector<std::pair<double, LpRow>> found;
  for (const auto& s : sets) {
    LpRow cut;
    double violation = 0.0;
    if (CutForPreparedSet(x, s, &cut, &violation)) {
      found.emplace_back(violation, std::move(cut));
    }
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  const size_t keep =
      std::min(found.size(), static_cast<size_t>(options_.max_cuts_per_round));
  for (size_t i = 0; i < keep; ++i) cuts->push_back(std::move(found[i].second));
  stats_.cuts += static_cast<int64_t>(keep);
}

}  // namespace coverwalk
