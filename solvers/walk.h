// The walk layer of the postman solvers: from an integral arc-use vector
// (x_a = how many times arc a is travelled, e.g. an optimum of IP (1) in
// DESIGN.md "Path-finding") to closed walks, and the approximate mode's
// CONNECT_SUBTOURS (Algorithm 5) that joins subtours into one walk through
// the depot q0.
//
// Use vectors
// -----------
// `use` has one entry per graph arc, each >= 0. It is balanced when
//
//   sum_{a in in(i)} use[a] = sum_{a in out(i)} use[a]   for every node i.
//
// Its support (arcs with use > 0) then splits into weakly connected
// components, and each component, being balanced, is strongly connected and
// has an Euler circuit (Hierholzer) that travels every arc a of it exactly
// use[a] times. Hierholzer here is deterministic: at every node it leaves by
// the lowest-numbered arc with uses left.
//
// Errors
// ------
// A use vector of the wrong size or with a negative entry, an unbalanced
// one (the message names the first unbalanced node and both sums), subtours
// that are not closed walks, arc ids out of range and negative or non-finite
// arc costs throw coverwalk::InputError. A subtour or the depot that cannot
// be reached is an expected outcome: ConnectSubtoursStatus::kUnreachable.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/coverage_graph.h"

namespace coverwalk {

// A closed arc sequence that starts and ends at the graph's depot:
// tail(arcs[0]) = head(arcs.back()) = depot and head(arcs[i]) =
// tail(arcs[i + 1]). The empty walk (stay at the depot) is closed.
struct Walk {
  std::vector<int32_t> arcs;
  double cost = 0.0;  // m, sum of the arcs' costs
};

// `walk` with every arc a replaced by arc_of[a] (a walk of a subgraph in
// the ids of the graph it was cut from: ArcSubgraph, ReducedPostmanGraph);
// the cost is kept.
Walk MapWalkArcs(const Walk& walk, const std::vector<int32_t>& arc_of);

// Sum of the costs of `arcs` (InputError for an arc id out of range).
double WalkCost(const CoverageGraph& graph, const std::vector<int32_t>& arcs);

// Throws InputError unless `use` is a valid, balanced use vector for `graph`
// (see the header comment); the message names the node.
void CheckBalanced(const CoverageGraph& graph,
                   const std::vector<int32_t>& use);

// One closed walk per connected component of the support of `use`, each
// travelling every arc a of its component exactly use[a] times. The
// component containing the depot comes first (if it has arcs) and its walk
// starts at the depot; the others follow in order of their lowest arc id and
// start at the tail of that arc. An all-zero `use` gives no subtours.
std::vector<std::vector<int32_t>> SplitSubtours(
    const CoverageGraph& graph, const std::vector<int32_t>& use);

// The Euler circuit from the depot of a balanced `use` whose support is
// connected and, if not empty, contains the depot. InputError when `use` is
// unbalanced or some arc in use is not connected to the depot. An all-zero
// `use` gives the empty walk.
Walk ExtractWalk(const CoverageGraph& graph, const std::vector<int32_t>& use);

enum class ConnectSubtoursStatus {
  kConnected,    // one closed walk through the depot and every subtour
  kUnreachable,  // a subtour, or the depot from the last one, is unreachable
};
const char* ConnectSubtoursStatusName(ConnectSubtoursStatus status);

struct ConnectSubtoursResult {
  ConnectSubtoursStatus status = ConnectSubtoursStatus::kConnected;
  std::string message;
  // The joined walk; empty unless status == kConnected.
  Walk walk;
  // Indices into the `subtours` argument in the order they were run.
  std::vector<int32_t> subtour_order;
  // One entry per arc of `walk`: 1 on a connecting shortest path, 0 inside
  // a subtour (empty unless kConnected).
  std::vector<uint8_t> connecting;
  int64_t subtour_steps = 0;  // arcs travelled inside subtours (Table I:
                              // "steps in subtours only")
  int64_t total_steps = 0;    // arcs of the whole walk (Table I: "steps in
                              // inspection path")
  double subtour_cost = 0.0;     // m, sum of the subtours' arc costs
  double connecting_cost = 0.0;  // m, sum of the shortest-path arcs' costs

  std::string BriefReport() const;  // one line
  std::string FullReport() const;
};

// Algorithm 5 (CONNECT_SUBTOURS). Each subtour must be a non-empty closed
// walk (arc ids in range, consecutive arcs meeting, last head = first tail);
// arc costs must be finite and >= 0 (InputError otherwise). Starting at the
// depot, with the first subtour that passes the depot (if any) rotated to
// start there, it repeatedly runs Dijkstra (arc costs, all graph arcs) from
// the current node to the nearest node of a subtour not yet run (smallest
// shortest-path distance; ties by lowest node id, then lowest subtour
// index), travels that path, runs the subtour rotated to start at the
// reached node (its first occurrence as a tail) and so ends where it
// entered; finally it returns to the depot by a shortest path.
//
//   walk.cost = subtour_cost + connecting_cost   (up to round-off)
//   total_steps = subtour_steps + number of connecting arcs
ConnectSubtoursResult ConnectSubtours(
    const CoverageGraph& graph,
    const std::vector<std::vector<int32_t>>& subtours);

// Targets (structure nodes) observed by at least one arc of `walk`, from the
// graph's cached observation sets (the sensor model's re-simulation is
// verify's job).
int32_t CountCoveredTargets(const CoverageGraph& graph, const Walk& walk);
// The targets observed by some arc of the graph but by no arc of `walk`,
// ascending.
std::vector<int32_t> UncoveredObservableTargets(const CoverageGraph& graph,
                                                const Walk& walk);
// True when every target observed by at least one graph arc is observed by
// `walk`.
bool CoversAllObservable(const CoverageGraph& graph, const Walk& walk);

}  // namespace coverwalk
