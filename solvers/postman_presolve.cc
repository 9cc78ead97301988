#include "solvers/postman_presolve.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/errors.h"

namespace coverwalk {
namespace {

constexpr const char* kWhat = "PresolvePostman";
constexpr size_t kMaxNamedTargets = 20;  // in messages

// 64-bit signature of an arc set: bit (a mod 64) for every arc. sig(S) has a
// bit that sig(R) lacks => S is not a subset of R.
uint64_t Signature(const std::vector<int32_t>& arcs) {
  uint64_t sig = 0;
  for (const int32_t a : arcs)
    sig |= uint64_t{1} << (static_cast<uint32_t>(a) & 63u);
  return sig;
}

}  // namespace

namespace internal {

Components StronglyConnectedComponents(const CoverageGraph& graph) {
  const int32_t n = graph.num_nodes();
  const size_t un = static_cast<size_t>(n);
  // Out-arcs in CSR form.
  std::vector<int32_t> offsets(un + 1, 0);
  for (const GraphArc& arc : graph.arcs)
    ++offsets[static_cast<size_t>(arc.tail) + 1];
  for (size_t i = 1; i <= un; ++i) offsets[i] += offsets[i - 1];
  std::vector<int32_t> heads(graph.arcs.size());
  {
    std::vector<int32_t> next(offsets.begin(), offsets.end() - 1);
    for (const GraphArc& arc : graph.arcs) {
      heads[static_cast<size_t>(next[static_cast<size_t>(arc.tail)]++)] =
          arc.head;
    }
  }

  Components result;
  result.component.assign(un, -1);
  std::vector<int32_t> index(un, -1), low(un, 0), edge_pos(un, 0);
  std::vector<uint8_t> on_stack(un, 0);
  std::vector<int32_t> stack;  // Tarjan's node stack
  std::vector<int32_t> call;   // explicit DFS call stack
  int32_t next_index = 0;
  for (int32_t root = 0; root < n; ++root) {
    if (index[static_cast<size_t>(root)] >= 0) continue;
    call.push_back(root);
    index[static_cast<size_t>(root)] = low[static_cast<size_t>(root)] =
        next_index++;
    edge_pos[static_cast<size_t>(root)] = offsets[static_cast<size_t>(root)];
    stack.push_back(root);
    on_stack[static_cast<size_t>(root)] = 1;
    while (!call.empty()) {
      const int32_t v = call.back();
      const size_t uv = static_cast<size_t>(v);
      if (edge_pos[uv] < offsets[uv + 1]) {
        const int32_t w = heads[static_cast<size_t>(edge_pos[uv]++)];
        const size_t uw = static_cast<size_t>(w);
        if (index[uw] < 0) {
          index[uw] = low[uw] = next_index++;
          edge_pos[uw] = offsets[uw];
          stack.push_back(w);
          on_stack[uw] = 1;
          call.push_back(w);
        } else if (on_stack[uw] != 0) {
          low[uv] = std::min(low[uv], index[uw]);
        }
        continue;
      }
      // v is finished.
      call.pop_back();
      if (!call.empty()) {
        const size_t parent = static_cast<size_t>(call.back());
        low[parent] = std::min(low[parent], low[uv]);
      }
      if (low[uv] == index[uv]) {
        int32_t w = -1;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[static_cast<size_t>(w)] = 0;
          result.component[static_cast<size_t>(w)] = result.count;
        } while (w != v);
        ++result.count;
      }
    }
  }
  return result;
}

}  // namespace internal

bool PostmanPresolveOptions::IsValid(std::string* error) const {
  if (max_dominance_work < 0) {
    if (error != nullptr) {
      *error = "max_dominance_work is " + std::to_string(max_dominance_work) +
               "; expected >= 0 (0 = no cap)";
    }
    return false;
  }
  return true;
}

const char* PostmanPresolveStatusName(PostmanPresolveStatus status) {
  switch (status) {
    case PostmanPresolveStatus::kReduced:
      return "reduced";
    case PostmanPresolveStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

PostmanPresolveResult PresolvePostman(const CoverageGraph& graph,
                                      const PostmanPresolveOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) {
    throw InputError(std::string(kWhat) + ": invalid options: " + error);
  }
  graph.Validate(kWhat);

  PostmanPresolveResult result;
  const int32_t num_arcs = graph.num_arcs();
  const int32_t num_targets = graph.num_targets;
  const size_t utargets = static_cast<size_t>(num_targets);

  // 1. Usable arcs and nodes.
  const internal::Components scc = internal::StronglyConnectedComponents(graph);
  result.num_components = scc.count;
  const int32_t depot_component =
      scc.component[static_cast<size_t>(graph.depot)];
  result.arc_usable.assign(static_cast<size_t>(num_arcs), 0);
  result.node_usable.assign(static_cast<size_t>(graph.num_nodes()), 0);
  result.node_usable[static_cast<size_t>(graph.depot)] = 1;
  for (int32_t a = 0; a < num_arcs; ++a) {
    const GraphArc& arc = graph.arcs[static_cast<size_t>(a)];
    const int32_t ct = scc.component[static_cast<size_t>(arc.tail)];
    const int32_t ch = scc.component[static_cast<size_t>(arc.head)];
    const bool usable = ct == ch && (!options.restrict_to_depot_component ||
                                     ct == depot_component);
    if (!usable) continue;
    result.arc_usable[static_cast<size_t>(a)] = 1;
    ++result.num_usable_arcs;
    result.node_usable[static_cast<size_t>(arc.tail)] = 1;
    result.node_usable[static_cast<size_t>(arc.head)] = 1;
    if (arc.tail == graph.depot) ++result.num_usable_depot_out_arcs;
  }
  for (const uint8_t u : result.node_usable) result.num_usable_nodes += u;

  // 2. Coverage rows (arcs ascending because a ascends).
  std::vector<std::vector<int32_t>> target_arcs(utargets);
  std::vector<uint8_t> observed(utargets, 0);
  for (int32_t a = 0; a < num_arcs; ++a) {
    const bool usable = result.arc_usable[static_cast<size_t>(a)] != 0;
    for (const int32_t k : graph.Observations(a)) {
      observed[static_cast<size_t>(k)] = 1;
      if (usable) target_arcs[static_cast<size_t>(k)].push_back(a);
    }
  }
  std::vector<int32_t> observable;  // targets with a row, ascending
  for (int32_t k = 0; k < num_targets; ++k) {
    if (!target_arcs[static_cast<size_t>(k)].empty()) {
      observable.push_back(k);
    } else if (observed[static_cast<size_t>(k)] != 0) {
      result.unreachable_targets.push_back(k);
    } else {
      ++result.num_unobservable_targets;
    }
  }
  result.num_observable_targets = static_cast<int32_t>(observable.size());

  // 3. Distinct row sets. `order` sorts targets by (size, arcs, id): equal
  // sets become adjacent, sizes ascend (as dominance needs), ties by id.
  std::vector<int32_t> order = observable;
  std::sort(order.begin(), order.end(), [&](int32_t k, int32_t l) {
    const std::vector<int32_t>& rk = target_arcs[static_cast<size_t>(k)];
    const std::vector<int32_t>& rl = target_arcs[static_cast<size_t>(l)];
    if (rk.size() != rl.size()) return rk.size() < rl.size();
    if (rk != rl) return rk < rl;
    return k < l;
  });
  // groups[g] = targets of one candidate row (first = representative).
  std::vector<std::vector<int32_t>> groups;
  for (size_t i = 0; i < order.size(); ++i) {
    const int32_t k = order[i];
    if (options.merge_identical_rows && !groups.empty() &&
        target_arcs[static_cast<size_t>(groups.back().front())] ==
            target_arcs[static_cast<size_t>(k)]) {
      groups.back().push_back(k);
      ++result.num_merged_rows;
    } else {
      groups.push_back({k});
    }
  }
  // Within a group, targets ascend (the sort's tie-break).

  // 4. Dominance, groups in ascending size. implied_by[g] = group whose set
  // is a strict subset of g's (a kept one), or -1.
  const size_t num_groups = groups.size();
  std::vector<int32_t> implied_by(num_groups, -1);
  if (options.drop_dominated_rows && num_groups > 1) {
    std::vector<int32_t> freq(static_cast<size_t>(num_arcs), 0);
    for (const std::vector<int32_t>& g : groups) {
      for (const int32_t a : target_arcs[static_cast<size_t>(g.front())]) {
        ++freq[static_cast<size_t>(a)];
      }
    }
    std::vector<uint64_t> signature(num_groups);
    for (size_t g = 0; g < num_groups; ++g) {
      signature[g] =
          Signature(target_arcs[static_cast<size_t>(groups[g].front())]);
    }
    // index[a] = kept groups whose rarest arc is a.
    std::vector<std::vector<int32_t>> index(static_cast<size_t>(num_arcs));
    std::vector<int32_t> mark(static_cast<size_t>(num_arcs), -1);
    const int64_t cap = options.max_dominance_work;
    int64_t work = 0;
    for (size_t g = 0; g < num_groups; ++g) {
      const std::vector<int32_t>& row =
          target_arcs[static_cast<size_t>(groups[g].front())];
      if (cap > 0 && work >= cap) {
        result.dominance_work_limit_hit = true;
        break;  // the remaining groups are kept unchecked
      }
      for (const int32_t a : row)
        mark[static_cast<size_t>(a)] = static_cast<int32_t>(g);
      int32_t subset = -1;
      for (const int32_t a : row) {
        for (const int32_t s : index[static_cast<size_t>(a)]) {
          ++work;
          const std::vector<int32_t>& cand = target_arcs[static_cast<size_t>(
              groups[static_cast<size_t>(s)].front())];
          if (cand.size() >= row.size()) continue;  // distinct sets: no subset
          if ((signature[static_cast<size_t>(s)] & ~signature[g]) != 0)
            continue;
          bool contained = true;
          for (const int32_t b : cand) {
            ++work;
            if (mark[static_cast<size_t>(b)] != static_cast<int32_t>(g)) {
              contained = false;
              break;
            }
          }
          if (contained) {
            subset = s;
            break;
          }
        }
        if (subset >= 0) break;
      }
      if (subset >= 0) {
        implied_by[g] = subset;
        ++result.num_dominated_rows;
        continue;
      }
      int32_t rarest = row.front();
      for (const int32_t a : row) {
        if (freq[static_cast<size_t>(a)] < freq[static_cast<size_t>(rarest)])
          rarest = a;
      }
      index[static_cast<size_t>(rarest)].push_back(static_cast<int32_t>(g));
    }
    result.dominance_work = work;
  }

  // 5. Kept rows ordered by smallest target id.
  std::vector<int32_t> kept;
  for (size_t g = 0; g < num_groups; ++g) {
    if (implied_by[g] < 0) kept.push_back(static_cast<int32_t>(g));
  }
  std::sort(kept.begin(), kept.end(), [&](int32_t x, int32_t y) {
    return groups[static_cast<size_t>(x)].front() <
           groups[static_cast<size_t>(y)].front();
  });
  std::vector<int32_t> row_of_group(num_groups, -1);
  result.rows.reserve(kept.size());
  result.row_targets.reserve(kept.size());
  for (const int32_t g : kept) {
    row_of_group[static_cast<size_t>(g)] =
        static_cast<int32_t>(result.rows.size());
    result.row_targets.push_back(groups[static_cast<size_t>(g)]);
    result.rows.push_back(std::move(target_arcs[static_cast<size_t>(
        groups[static_cast<size_t>(g)].front())]));
  }
  result.row_of_target.assign(utargets, -1);
  for (size_t g = 0; g < num_groups; ++g) {
    const int32_t root =
        implied_by[g] < 0 ? static_cast<int32_t>(g) : implied_by[g];
    const int32_t row = row_of_group[static_cast<size_t>(root)];
    CW_CHECK(row >= 0, "a dominated row must point at a kept row");
    for (const int32_t k : groups[g])
      result.row_of_target[static_cast<size_t>(k)] = row;
  }

  // Status.
  std::ostringstream message;
  if (!result.unreachable_targets.empty()) {
    result.status = PostmanPresolveStatus::kInfeasible;
    message << result.unreachable_targets.size()
            << " target(s) observed only by arcs that no closed walk "
            << (options.restrict_to_depot_component ? "through the depot " : "")
            << "can use: ";
    for (size_t i = 0;
         i < result.unreachable_targets.size() && i < kMaxNamedTargets; ++i) {
      message << (i == 0 ? "" : ", ") << result.unreachable_targets[i];
    }
    if (result.unreachable_targets.size() > kMaxNamedTargets) {
      message << ", ... ("
              << result.unreachable_targets.size() - kMaxNamedTargets
              << " more)";
    }
  }
  if (result.num_usable_depot_out_arcs == 0) {
    result.status = PostmanPresolveStatus::kInfeasible;
    if (message.tellp() > 0) message << "; ";
    message << "no usable arc leaves depot node " << graph.depot;
  }
  if (result.status == PostmanPresolveStatus::kReduced) {
    message << "reduced to " << result.rows.size() << " coverage rows over "
            << result.num_usable_arcs << " usable arcs";
  }
  result.message = message.str();
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return result;
}

std::string PostmanPresolveResult::BriefReport() const {
  std::ostringstream s;
  s << "presolve: " << PostmanPresolveStatusName(status) << ", arcs "
    << num_usable_arcs << "/" << arc_usable.size() << ", nodes "
    << num_usable_nodes << "/" << node_usable.size() << ", rows " << rows.size()
    << " for " << num_observable_targets << " targets (" << num_merged_rows
    << " merged, " << num_dominated_rows << " dominated), unreachable "
    << unreachable_targets.size() << ", unobservable "
    << num_unobservable_targets << ", " << seconds << " s";
  return s.str();
}

std::string PostmanPresolveResult::FullReport() const {
  std::ostringstream s;
  s << "POSTMAN PRESOLVE\n"
    << "  status:                " << PostmanPresolveStatusName(status) << "\n"
    << "  message:               " << message << "\n"
    << "  components (SCC):      " << num_components << "\n"
    << "  usable arcs:           " << num_usable_arcs << " of "
    << arc_usable.size() << "\n"
    << "  usable nodes:          " << num_usable_nodes << " of "
    << node_usable.size() << "\n"
    << "  usable depot out-arcs: " << num_usable_depot_out_arcs << "\n"
    << "  observable targets:    " << num_observable_targets << "\n"
    << "  merged (identical):    " << num_merged_rows << "\n"
    << "  dominated rows:        " << num_dominated_rows << "\n"
    << "  kept rows:             " << rows.size() << "\n"
    << "  unreachable targets:   " << unreachable_targets.size() << "\n"
    << "  unobservable targets:  " << num_unobservable_targets << "\n"
    << "  dominance work:        " << dominance_work
    << (dominance_work_limit_hit ? " (cap hit: some rows unchecked)" : "")
    << "\n"
    << "  time:                  " << seconds << " s\n";
  return s.str();
}

}  // namespace coverwalk
