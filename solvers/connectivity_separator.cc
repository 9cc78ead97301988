// push_relabel_max_flow ends with BOOST_ASSERT(algo.is_flow()), which checks
// flow conservation of the double capacities (LP values) with exact
// equalities: a correct flow fails it by rounding, and a build without NDEBUG
// aborts (connectivity_separator_test.cc, BoostPushRelabelMaxFlow). Boost's
// asserts are off in this file, the only one that uses Boost.Graph; release
// builds (NDEBUG) compile the same code as before.
#define BOOST_DISABLE_ASSERTS

#include "solvers/connectivity_separator.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/push_relabel_max_flow.hpp>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/errors.h"
#include "core/parallel_for.h"
#include "solvers/disjoint_sets.h"

namespace coverwalk {

namespace {

using FlowTraits =
    boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using FlowGraph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS, boost::no_property,
    boost::property<
        boost::edge_capacity_t, double,
        boost::property<boost::edge_residual_capacity_t, double,
                        boost::property<boost::edge_reverse_t,
                                        FlowTraits::edge_descriptor>>>>;

// The support arcs between vertices of the flow graph (vertex[node] >= 0),
// capacities x_a; with `super_source`, one more vertex (the last) with an
// arc of capacity 0 to every other vertex, returned in `source_arcs`.
FlowGraph BuildFlowGraph(
    const CoverageGraph& graph, std::span<const double> x,
    double support_tolerance, const std::vector<int32_t>& vertex,
    int32_t num_vertices, bool super_source,
    std::vector<FlowTraits::edge_descriptor>* source_arcs) {
  FlowGraph g(static_cast<size_t>(num_vertices + (super_source ? 1 : 0)));
  auto capacity = boost::get(boost::edge_capacity, g);
  auto reverse = boost::get(boost::edge_reverse, g);
  auto add = [&](int32_t u, int32_t v, double c) {
    const auto e = boost::add_edge(u, v, g).first;
    const auto r = boost::add_edge(v, u, g).first;
    capacity[e] = c;
    capacity[r] = 0.0;
    reverse[e] = r;
    reverse[r] = e;
    return e;
  };
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    if (x[a] <= support_tolerance) continue;
    const GraphArc& arc = graph.arcs[static_cast<size_t>(a)];
    if (arc.tail == arc.head) continue;
    const int32_t u = vertex[static_cast<size_t>(arc.tail)];
    const int32_t v = vertex[static_cast<size_t>(arc.head)];
    if (u < 0 || v < 0) continue;  // another component (cut elsewhere)
    add(u, v, x[a]);
  }
  if (super_source) {
    source_arcs->clear();
    for (int32_t v = 0; v < num_vertices; ++v) {
      source_arcs->push_back(add(num_vertices, v, 0.0));
    }
  }
  return g;
}

// The vertices reachable from `source` in the residual graph of a maximum
// flow (the source side of the minimal minimum cut), as graph nodes.
void ResidualSourceSide(const FlowGraph& g, int32_t source,
                        const std::vector<int32_t>& node_of_vertex,
                        std::vector<int32_t>* nodes) {
  const auto residual = boost::get(boost::edge_residual_capacity, g);
  std::vector<uint8_t> seen(boost::num_vertices(g), 0);
  std::vector<int32_t> stack(1, source);
  seen[static_cast<size_t>(source)] = 1;
  nodes->clear();
  while (!stack.empty()) {
    const int32_t u = stack.back();
    stack.pop_back();
    if (u < static_cast<int32_t>(node_of_vertex.size())) {
      nodes->push_back(node_of_vertex[static_cast<size_t>(u)]);
    }
    for (auto [e, end] = boost::out_edges(u, g); e != end; ++e) {
      if (residual[*e] <= 1e-9) continue;
      const int32_t v = static_cast<int32_t>(boost::target(*e, g));
      if (seen[static_cast<size_t>(v)]) continue;
      seen[static_cast<size_t>(v)] = 1;
      stack.push_back(v);
    }
  }
  std::sort(nodes->begin(), nodes->end());
}

// Marks in `reaches` (size num_vertices of g) the vertices that reach `sink`
// in the residual graph of a maximum flow: the complement is the source side
// of the maximal minimum cut.
void ResidualSinkSide(const FlowGraph& g, int32_t sink,
                      std::vector<uint8_t>* reaches) {
  const auto residual = boost::get(boost::edge_residual_capacity, g);
  const auto reverse = boost::get(boost::edge_reverse, g);
  reaches->assign(boost::num_vertices(g), 0);
  std::vector<int32_t> stack(1, sink);
  (*reaches)[static_cast<size_t>(sink)] = 1;
  while (!stack.empty()) {
    const int32_t v = stack.back();
    stack.pop_back();
    // u reaches v when the residual arc u -> v (the reverse of v -> u) has
    // capacity left.
    for (auto [e, end] = boost::out_edges(v, g); e != end; ++e) {
      if (residual[reverse[*e]] <= 1e-9) continue;
      const int32_t u = static_cast<int32_t>(boost::target(*e, g));
      if ((*reaches)[static_cast<size_t>(u)]) continue;
      (*reaches)[static_cast<size_t>(u)] = 1;
      stack.push_back(u);
    }
  }
}

}  // namespace

bool ConnectivitySeparatorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error != nullptr) *error = "ConnectivitySeparatorOptions: " + what;
    return false;
  };
  if (!usage_cuts && !group_cutset_cuts) {
    return fail("usage_cuts and group_cutset_cuts are both off; at least one "
                "cut family is needed for a connected walk");
  }
  if (max_group_cuts_per_set < 0) {
    return fail("max_group_cuts_per_set = " +
                std::to_string(max_group_cuts_per_set) + " must be >= 0");
  }
  if (!usage_cuts && max_group_cuts_per_set == 0) {
    return fail("with usage_cuts off, max_group_cuts_per_set must be >= 1");
  }
  if (max_cuts_per_round < 1) {
    return fail("max_cuts_per_round = " + std::to_string(max_cuts_per_round) +
                " must be >= 1");
  }
  if (!(support_tolerance > 0.0 && support_tolerance < 0.5)) {
    std::ostringstream out;
    out << "support_tolerance = " << support_tolerance
        << " must be in (0, 0.5)";
    return fail(out.str());
  }
  if (!(violation_tolerance > 0.0 && violation_tolerance <= 0.1)) {
    std::ostringstream out;
    out << "violation_tolerance = " << violation_tolerance
        << " must be in (0, 0.1]";
    return fail(out.str());
  }
  if (greedy_set_size < 0) {
    return fail("greedy_set_size = " + std::to_string(greedy_set_size) +
                " must be >= 0");
  }
  if (max_row_flow_cuts_per_round < 0) {
    return fail("max_row_flow_cuts_per_round = " +
                std::to_string(max_row_flow_cuts_per_round) + " must be >= 0");
  }
  if (threads < 0) {
    return fail("threads = " + std::to_string(threads) + " must be >= 0");
  }
  if (max_flow_runs_per_round < 0) {
    return fail("max_flow_runs_per_round = " +
                std::to_string(max_flow_runs_per_round) + " must be >= 0");
  }
  return true;
}

ConnectivitySeparator::ConnectivitySeparator(
    const CoverageGraph& graph, const PostmanMip& mip,
    const ConnectivitySeparatorOptions& options)
    : CutSeparator("connectivity", CutScope::kGlobal),
      graph_(graph),
      mip_(mip),
      options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError(error);
  CW_CHECK(mip_.exact && mip_.num_arcs == graph_.num_arcs(),
           "ConnectivitySeparator: needs the exact model of `graph`");
  out_arcs_.resize(static_cast<size_t>(graph_.num_nodes()));
  in_arcs_.resize(static_cast<size_t>(graph_.num_nodes()));
  for (int32_t a = 0; a < graph_.num_arcs(); ++a) {
    const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
    out_arcs_[static_cast<size_t>(arc.tail)].push_back(a);
    in_arcs_[static_cast<size_t>(arc.head)].push_back(a);
  }
}

int32_t ConnectivitySeparator::SupportComponents(
    std::span<const double> x, double threshold,
    std::vector<int32_t>* component) const {
  const int32_t n = graph_.num_nodes();
  std::vector<int32_t> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<uint8_t> touched(static_cast<size_t>(n), 0);
  for (int32_t a = 0; a < graph_.num_arcs(); ++a) {
    if (x[a] <= threshold) continue;
    const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
    touched[static_cast<size_t>(arc.tail)] = 1;
    touched[static_cast<size_t>(arc.head)] = 1;
    const int32_t p = FindSetRoot(parent, arc.tail);
    const int32_t q = FindSetRoot(parent, arc.head);
    if (p != q) parent[static_cast<size_t>(std::max(p, q))] = std::min(p, q);
  }
  component->assign(static_cast<size_t>(n), -1);
  std::vector<int32_t> id_of_root(static_cast<size_t>(n), -1);
  int32_t count = 0;
  for (int32_t i = 0; i < n; ++i) {
    if (!touched[static_cast<size_t>(i)]) continue;
    const int32_t r = FindSetRoot(parent, i);
    if (id_of_root[static_cast<size_t>(r)] < 0) {
      id_of_root[static_cast<size_t>(r)] = count++;
    }
    (*component)[static_cast<size_t>(i)] = id_of_root[static_cast<size_t>(r)];
  }
  return count;
}

int32_t ConnectivitySeparator::CutsForSet(std::span<const double> x,
                                          const std::vector<uint8_t>& in_set,
                                          std::vector<LpRow>* cuts) {
  const double tol = options_.violation_tolerance;
  // Arc a is in T(S): it has an end in S.
  auto touches = [&](int32_t a) {
    const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
    return in_set[static_cast<size_t>(arc.tail)] ||
           in_set[static_cast<size_t>(arc.head)];
  };
  std::vector<LpTerm> out_terms;
  double best_y = -1.0;
  int32_t best_usage = -1;
  for (int32_t a = 0; a < graph_.num_arcs(); ++a) {
    const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
    if (!in_set[static_cast<size_t>(arc.tail)]) continue;
    if (!in_set[static_cast<size_t>(arc.head)]) out_terms.push_back({a, 1.0});
    const int32_t y = mip_.usage_column[static_cast<size_t>(a)];
    if (y >= 0 && x[y] > best_y) {
      best_y = x[y];
      best_usage = y;
    }
  }
  double out_value = 0.0;
  for (const LpTerm& t : out_terms) out_value += x[t.index];

  int32_t added = 0;
  if (options_.usage_cuts && best_usage >= 0 && best_y - out_value > tol) {
    LpRow row;
    row.lo = 0.0;
    row.terms = out_terms;
    row.terms.push_back({best_usage, -1.0});
    cuts->push_back(std::move(row));
    ++stats_.usage_cuts;
    ++added;
  }
  if (options_.group_cutset_cuts && options_.max_group_cuts_per_set > 0 &&
      1.0 - out_value > tol) {
    // Rows whose outside part (arcs touching no node of S) is below
    // 1 - x(delta+(S)).
    std::vector<std::pair<double, int32_t>> violated;
    for (size_t r = 0; r < mip_.coverage_rows.size(); ++r) {
      double outside = 0.0;
      for (const int32_t a : mip_.coverage_rows[r]) {
        if (touches(a)) continue;
        outside += x[a];
        if (outside + out_value >= 1.0 - tol) break;
      }
      const double violation = 1.0 - out_value - outside;
      if (violation > tol) {
        violated.emplace_back(-violation, static_cast<int32_t>(r));
      }
    }
    std::sort(violated.begin(), violated.end());
    // Rows entirely inside T(S) all give the same cut x(delta+(S)) >= 1:
    // emit it once.
    bool plain_cut_added = false;
    int32_t group_added = 0;
    for (size_t k = 0; k < violated.size() &&
                       group_added < options_.max_group_cuts_per_set;
         ++k) {
      LpRow row;
      row.lo = 1.0;
      row.terms = out_terms;
      for (const int32_t a :
           mip_.coverage_rows[static_cast<size_t>(violated[k].second)]) {
        if (!touches(a)) row.terms.push_back({a, 1.0});
      }
      if (row.terms.size() == out_terms.size()) {
        if (plain_cut_added) continue;
        plain_cut_added = true;
      }
      cuts->push_back(std::move(row));
      ++stats_.group_cuts;
      ++added;
      ++group_added;
    }
  }
  return added;
}

void ConnectivitySeparator::GrowSets(std::span<const double> x, int32_t home,
                                     const std::vector<int32_t>& component,
                                     std::set<std::vector<int32_t>>* tried,
                                     std::vector<LpRow>* cuts, size_t first) {
  const int32_t n = graph_.num_nodes();
  const double tol = options_.violation_tolerance;
  std::vector<uint8_t> in_set(static_cast<size_t>(n), 0);
  std::vector<double> score(static_cast<size_t>(n), 0.0);
  std::vector<int32_t> touched;
  std::vector<int32_t> members;
  for (int32_t start = 0; start < n; ++start) {
    if (start == graph_.depot ||
        component[static_cast<size_t>(start)] != home) {
      continue;
    }
    members.assign(1, start);
    in_set[static_cast<size_t>(start)] = 1;
    double out_value = 0.0;
    double max_y = 0.0;
    auto add_node = [&](int32_t v) {
      for (const int32_t a : out_arcs_[static_cast<size_t>(v)]) {
        const int32_t w = graph_.arcs[static_cast<size_t>(a)].head;
        const int32_t y = mip_.usage_column[static_cast<size_t>(a)];
        if (y >= 0) max_y = std::max(max_y, x[y]);
        if (!in_set[static_cast<size_t>(w)]) {
          out_value += x[a];
          if (x[a] > options_.support_tolerance) {
            if (score[static_cast<size_t>(w)] == 0.0) touched.push_back(w);
            score[static_cast<size_t>(w)] += x[a];
          }
        }
      }
      for (const int32_t a : in_arcs_[static_cast<size_t>(v)]) {
        const int32_t u = graph_.arcs[static_cast<size_t>(a)].tail;
        if (u == v) continue;
        if (in_set[static_cast<size_t>(u)]) {
          out_value -= x[a];  // was leaving S, now inside
        } else if (x[a] > options_.support_tolerance) {
          if (score[static_cast<size_t>(u)] == 0.0) touched.push_back(u);
          score[static_cast<size_t>(u)] += x[a];
        }
      }
    };
    add_node(start);
    while (true) {
      if (max_y - out_value > tol || out_value < 1.0 - tol) {
        std::vector<int32_t> sorted = members;
        std::sort(sorted.begin(), sorted.end());
        if (tried->count(sorted) == 0) {
          CutsForSet(x, in_set, cuts);
          tried->insert(std::move(sorted));
          if (cuts->size() - first >=
              static_cast<size_t>(options_.max_cuts_per_round)) {
            break;
          }
        }
      }
      if (static_cast<int32_t>(members.size()) >= options_.greedy_set_size) {
        break;
      }
      int32_t best = -1;
      for (const int32_t w : touched) {
        if (in_set[static_cast<size_t>(w)] || w == graph_.depot) continue;
        if (best < 0 || score[static_cast<size_t>(w)] >
                            score[static_cast<size_t>(best)]) {
          best = w;
        }
      }
      if (best < 0) break;
      in_set[static_cast<size_t>(best)] = 1;
      members.push_back(best);
      add_node(best);
    }
    for (const int32_t v : members) in_set[static_cast<size_t>(v)] = 0;
    for (const int32_t w : touched) score[static_cast<size_t>(w)] = 0.0;
    touched.clear();
    if (cuts->size() - first >=
        static_cast<size_t>(options_.max_cuts_per_round)) {
      return;
    }
  }
}

bool ConnectivitySeparator::SeparateIntegral(std::span<const double> x,
                                             std::vector<double>* solution,
                                             std::vector<LpRow>* cuts) {
  ++stats_.integral_calls;
  std::vector<int32_t> component;
  const int32_t count = SupportComponents(x, 0.5, &component);
  const int32_t home = component[static_cast<size_t>(graph_.depot)];
  bool feasible = home >= 0;
  for (size_t r = 0; feasible && r < mip_.coverage_rows.size(); ++r) {
    bool covered = false;
    for (const int32_t a : mip_.coverage_rows[r]) {
      if (x[a] >= 0.5 &&
          component[static_cast<size_t>(
              graph_.arcs[static_cast<size_t>(a)].tail)] == home) {
        covered = true;
        break;
      }
    }
    feasible = covered;
  }
  if (feasible) {
    solution->assign(x.begin(), x.end());
    for (int32_t a = 0; a < graph_.num_arcs(); ++a) {
      const bool keep =
          x[a] >= 0.5 &&
          component[static_cast<size_t>(
              graph_.arcs[static_cast<size_t>(a)].tail)] == home;
      if (!keep) (*solution)[static_cast<size_t>(a)] = 0.0;
      const int32_t y = mip_.usage_column[static_cast<size_t>(a)];
      if (y >= 0) (*solution)[static_cast<size_t>(y)] = keep ? 1.0 : 0.0;
    }
    return true;
  }
  std::vector<uint8_t> in_set(static_cast<size_t>(graph_.num_nodes()));
  int32_t others = 0;
  for (int32_t c = 0; c < count; ++c) {
    if (c == home) continue;
    ++others;
    for (size_t i = 0; i < in_set.size(); ++i) in_set[i] = component[i] == c;
    CutsForSet(x, in_set, cuts);
  }
  if (others > 1) {
    // The union of the other components: a row covered only away from q0
    // (possibly by several components, each of which alone leaves the row
    // covered outside it) violates its group-cutset cut for the union.
    for (size_t i = 0; i < in_set.size(); ++i) {
      in_set[i] = component[i] >= 0 && component[i] != home;
    }
    CutsForSet(x, in_set, cuts);
  }
  return false;
}

void ConnectivitySeparator::SeparateFractional(std::span<const double> x,
                                               std::vector<LpRow>* cuts) {
  ++stats_.fractional_calls;
  const size_t first = cuts->size();
  const int32_t n = graph_.num_nodes();
  std::vector<uint8_t> in_set(static_cast<size_t>(n));
  // Components of the support and of the arcs above a few thresholds: each
  // component S without the depot is a candidate set (x(delta+(S)) is 0 for
  // the support and small above a threshold). Sets seen at a lower
  // threshold are not tried again.
  std::vector<int32_t> component;
  std::set<std::vector<int32_t>> tried;
  int32_t home = -1;
  std::vector<int32_t> support_component;
  for (const double threshold : {options_.support_tolerance, 0.3, 0.7}) {
    const int32_t count = SupportComponents(x, threshold, &component);
    const int32_t depot_component = component[static_cast<size_t>(graph_.depot)];
    if (threshold == options_.support_tolerance) {
      home = depot_component;
      support_component = component;
    }
    // Candidates: every component without the depot, then (back cut) all
    // nodes outside the depot's component, untouched ones included.
    for (int32_t c = 0; c <= count; ++c) {
      if (c == depot_component) continue;
      if (c == count && (!options_.back_cuts || depot_component < 0)) break;
      std::vector<int32_t> members;
      for (int32_t i = 0; i < n; ++i) {
        const int32_t ci = component[static_cast<size_t>(i)];
        if (c < count ? ci == c : ci != depot_component) members.push_back(i);
      }
      if (members.empty() || tried.count(members) > 0) continue;
      std::fill(in_set.begin(), in_set.end(), 0);
      for (const int32_t i : members) in_set[static_cast<size_t>(i)] = 1;
      tried.insert(std::move(members));
      CutsForSet(x, in_set, cuts);
      if (cuts->size() - first >=
          static_cast<size_t>(options_.max_cuts_per_round)) {
        return;
      }
    }
  }
  component = std::move(support_component);
  if (home >= 0 && options_.greedy_set_size > 0) {
    GrowSets(x, home, component, &tried, cuts, first);
    if (cuts->size() - first >=
        static_cast<size_t>(options_.max_cuts_per_round)) {
      return;
    }
  }
  if (home < 0) return;

  // The depot's support component as a flow network.
  std::vector<int32_t> vertex(static_cast<size_t>(n), -1);
  std::vector<int32_t> node_of_vertex;
  for (int32_t i = 0; i < n; ++i) {
    if (component[static_cast<size_t>(i)] == home) {
      vertex[static_cast<size_t>(i)] =
          static_cast<int32_t>(node_of_vertex.size());
      node_of_vertex.push_back(i);
    }
  }
  if (options_.max_flow_runs_per_round > 0) {
    NodeFlowCuts(x, vertex, node_of_vertex, cuts, first);
  }
  if (options_.row_flow_cuts && options_.max_row_flow_cuts_per_round > 0) {
    RowFlowCuts(x, vertex, node_of_vertex, &tried, cuts);
  }
}

void ConnectivitySeparator::NodeFlowCuts(
    std::span<const double> x, const std::vector<int32_t>& vertex,
    const std::vector<int32_t>& node_of_vertex, std::vector<LpRow>* cuts,
    size_t first) {
  const int32_t n = graph_.num_nodes();
  FlowGraph g = BuildFlowGraph(graph_, x, options_.support_tolerance, vertex,
                               static_cast<int32_t>(node_of_vertex.size()),
                               false, nullptr);
  // Candidate sources by decreasing usage weight.
  std::vector<double> weight(static_cast<size_t>(n), 0.0);
  for (int32_t a = 0; a < graph_.num_arcs(); ++a) {
    const int32_t t = graph_.arcs[static_cast<size_t>(a)].tail;
    if (vertex[static_cast<size_t>(t)] < 0) continue;
    const int32_t y = mip_.usage_column[static_cast<size_t>(a)];
    const double w = y >= 0 ? x[y] : 0.0;
    weight[static_cast<size_t>(t)] =
        std::max(weight[static_cast<size_t>(t)], std::max(w, 1e-3 * x[a]));
  }
  std::vector<int32_t> order;
  for (const int32_t i : node_of_vertex) {
    if (i != graph_.depot && weight[static_cast<size_t>(i)] > 0.0) {
      order.push_back(i);
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](int32_t p, int32_t q) {
    return weight[static_cast<size_t>(p)] > weight[static_cast<size_t>(q)];
  });
  std::vector<uint8_t> done(static_cast<size_t>(n), 0);
  std::vector<uint8_t> in_set(static_cast<size_t>(n), 0);
  std::vector<int32_t> side;
  int32_t runs = 0;
  std::vector<uint8_t> reaches;
  const int32_t sink = vertex[static_cast<size_t>(graph_.depot)];
  for (const int32_t i : order) {
    if (done[static_cast<size_t>(i)]) continue;
    if (runs >= options_.max_flow_runs_per_round) break;
    ++runs;
    ++stats_.max_flow_runs;
    const int32_t source = vertex[static_cast<size_t>(i)];
    const double flow = boost::push_relabel_max_flow(g, source, sink);
    if (flow >= 1.0 - options_.violation_tolerance &&
        flow >= weight[static_cast<size_t>(i)]) {
      continue;
    }
    ResidualSourceSide(g, source, node_of_vertex, &side);
    if (std::binary_search(side.begin(), side.end(), graph_.depot)) {
      continue;  // round-off
    }
    for (const int32_t k : side) in_set[static_cast<size_t>(k)] = 1;
    const int32_t added = CutsForSet(x, in_set, cuts);
    for (const int32_t k : side) {
      in_set[static_cast<size_t>(k)] = 0;
      if (added > 0) done[static_cast<size_t>(k)] = 1;
    }
    if (options_.back_cuts) {
      // The back cut: every node that cannot reach the depot in the residual
      // graph (nodes outside the depot's component included).
      ResidualSinkSide(g, sink, &reaches);
      size_t size = 0;
      for (int32_t k = 0; k < n; ++k) {
        const int32_t v = vertex[static_cast<size_t>(k)];
        in_set[static_cast<size_t>(k)] =
            v < 0 || !reaches[static_cast<size_t>(v)] ? 1 : 0;
        size += in_set[static_cast<size_t>(k)];
      }
      if (size > side.size()) CutsForSet(x, in_set, cuts);
      std::fill(in_set.begin(), in_set.end(), 0);
    }
    if (cuts->size() - first >=
        static_cast<size_t>(options_.max_cuts_per_round)) {
      break;
    }
  }
}

void ConnectivitySeparator::RowFlowCuts(
    std::span<const double> x, const std::vector<int32_t>& vertex,
    const std::vector<int32_t>& node_of_vertex,
    std::set<std::vector<int32_t>>* tried, std::vector<LpRow>* cuts) {
  const int32_t n = graph_.num_nodes();
  const double tol = options_.violation_tolerance;
  const int32_t num_vertices = static_cast<int32_t>(node_of_vertex.size());
  const int32_t sink = vertex[static_cast<size_t>(graph_.depot)];
  // Rows with support in the depot's component, in row order.
  std::vector<int32_t> rows;
  for (size_t r = 0; r < mip_.coverage_rows.size(); ++r) {
    for (const int32_t a : mip_.coverage_rows[r]) {
      const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
      if (x[a] > options_.support_tolerance &&
          vertex[static_cast<size_t>(arc.tail)] >= 0) {
        rows.push_back(static_cast<int32_t>(r));
        break;
      }
    }
  }
  if (rows.empty()) return;
  // Two minimum cuts per row (arc ends: tails, then heads); set k of row
  // rows[i] in sets[2 i + k] (empty when not violated). Each row's cuts
  // depend on the row and x alone, so the threads' chunks give the same
  // sets as one thread.
  std::vector<std::vector<int32_t>> sets(2 * rows.size());
  const int threads = std::min<int>(ResolveThreadCount(options_.threads),
                                    static_cast<int>(rows.size()));
  std::vector<int64_t> flows_of_chunk(static_cast<size_t>(threads), 0);
  ParallelFor(threads, threads, [&](int chunk) {
    std::vector<FlowTraits::edge_descriptor> source_arcs;
    FlowGraph g = BuildFlowGraph(graph_, x, options_.support_tolerance, vertex,
                                 num_vertices, true, &source_arcs);
    auto capacity = boost::get(boost::edge_capacity, g);
    const size_t begin =
        rows.size() * static_cast<size_t>(chunk) / static_cast<size_t>(threads);
    const size_t end = rows.size() * static_cast<size_t>(chunk + 1) /
                       static_cast<size_t>(threads);
    std::vector<int32_t> used;
    for (size_t i = begin; i < end; ++i) {
      const std::vector<int32_t>& row =
          mip_.coverage_rows[static_cast<size_t>(rows[i])];
      for (int end_kind = 0; end_kind < 2; ++end_kind) {
        // Cost x_a for an arc of the row whose chosen end is outside S:
        // on the super-source's arcs; ends at the depot or outside the
        // component are always outside S.
        double fixed = 0.0;
        used.clear();
        for (const int32_t a : row) {
          if (x[a] <= options_.support_tolerance) continue;
          const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
          const int32_t node = end_kind == 0 ? arc.tail : arc.head;
          const int32_t v = vertex[static_cast<size_t>(node)];
          if (node == graph_.depot || v < 0) {
            fixed += x[a];
            continue;
          }
          if (capacity[source_arcs[static_cast<size_t>(v)]] == 0.0) {
            used.push_back(v);
          }
          capacity[source_arcs[static_cast<size_t>(v)]] += x[a];
        }
        if (fixed < 1.0 - tol && !used.empty()) {
          ++flows_of_chunk[static_cast<size_t>(chunk)];
          const double flow =
              boost::push_relabel_max_flow(g, num_vertices, sink);
          if (fixed + flow < 1.0 - tol) {
            std::vector<int32_t>& side = sets[2 * i + end_kind];
            ResidualSourceSide(g, num_vertices, node_of_vertex, &side);
            if (std::binary_search(side.begin(), side.end(), graph_.depot)) {
              side.clear();  // round-off
            }
          }
        }
        for (const int32_t v : used) {
          capacity[source_arcs[static_cast<size_t>(v)]] = 0.0;
        }
      }
    }
  });
  for (const int64_t f : flows_of_chunk) stats_.row_flow_runs += f;
  // The sets' cuts in row order.
  std::vector<uint8_t> in_set(static_cast<size_t>(n), 0);
  const size_t first = cuts->size();
  for (const std::vector<int32_t>& side : sets) {
    if (side.empty() || tried->count(side) > 0) continue;
    for (const int32_t k : side) in_set[static_cast<size_t>(k)] = 1;
    stats_.row_flow_cuts += CutsForSet(x, in_set, cuts);
    for (const int32_t k : side) in_set[static_cast<size_t>(k)] = 0;
    tried->insert(side);
    if (cuts->size() - first >=
        static_cast<size_t>(options_.max_row_flow_cuts_per_round)) {
      break;
    }
  }
}

}  // namespace coverwalk
