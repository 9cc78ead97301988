#include "solvers/connectivity_separator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/push_relabel_max_flow.hpp>

#include "core/check.h"
#include "core/errors.h"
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
    for (int32_t c = 0; c < count; ++c) {
      if (c == depot_component) continue;
      std::vector<int32_t> members;
      for (int32_t i = 0; i < n; ++i) {
        if (component[static_cast<size_t>(i)] == c) members.push_back(i);
      }
      if (tried.count(members) > 0) continue;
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
  if (home < 0 || options_.max_flow_runs_per_round == 0) return;

  // Max-flow from each support node to the depot on capacities x.
  std::vector<int32_t> vertex(static_cast<size_t>(n), -1);
  std::vector<int32_t> node_of_vertex;
  for (int32_t i = 0; i < n; ++i) {
    if (component[static_cast<size_t>(i)] == home) {
      vertex[static_cast<size_t>(i)] =
          static_cast<int32_t>(node_of_vertex.size());
      node_of_vertex.push_back(i);
    }
  }
  FlowGraph g(node_of_vertex.size());
  auto capacity = boost::get(boost::edge_capacity, g);
  auto residual = boost::get(boost::edge_residual_capacity, g);
  auto reverse = boost::get(boost::edge_reverse, g);
  for (int32_t a = 0; a < graph_.num_arcs(); ++a) {
    if (x[a] <= options_.support_tolerance) continue;
    const GraphArc& arc = graph_.arcs[static_cast<size_t>(a)];
    if (arc.tail == arc.head) continue;
    const int32_t u = vertex[static_cast<size_t>(arc.tail)];
    const int32_t v = vertex[static_cast<size_t>(arc.head)];
    if (u < 0 || v < 0) continue;  // another component (cut above)
    const auto e = boost::add_edge(u, v, g).first;
    const auto r = boost::add_edge(v, u, g).first;
    capacity[e] = x[a];
    capacity[r] = 0.0;
    reverse[e] = r;
    reverse[r] = e;
  }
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
  int32_t runs = 0;
  const int32_t sink = vertex[static_cast<size_t>(graph_.depot)];
  std::vector<int32_t> stack;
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
    // S = vertices reachable from the source in the residual graph.
    std::fill(in_set.begin(), in_set.end(), 0);
    in_set[static_cast<size_t>(i)] = 1;
    stack.assign(1, source);
    while (!stack.empty()) {
      const int32_t u = stack.back();
      stack.pop_back();
      for (auto [e, end] = boost::out_edges(u, g); e != end; ++e) {
        if (residual[*e] <= 1e-9) continue;
        const int32_t v = static_cast<int32_t>(boost::target(*e, g));
        const int32_t node = node_of_vertex[static_cast<size_t>(v)];
        if (in_set[static_cast<size_t>(node)]) continue;
        in_set[static_cast<size_t>(node)] = 1;
        stack.push_back(v);
      }
    }
    if (in_set[static_cast<size_t>(graph_.depot)]) continue;  // round-off
    if (CutsForSet(x, in_set, cuts) > 0) {
      for (int32_t k = 0; k < n; ++k) {
        if (in_set[static_cast<size_t>(k)]) done[static_cast<size_t>(k)] = 1;
      }
    }
    if (cuts->size() - first >=
        static_cast<size_t>(options_.max_cuts_per_round)) {
      break;
    }
  }
}

}  // namespace coverwalk
