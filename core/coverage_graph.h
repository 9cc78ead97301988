// The roadmap as the postman solvers see it: graph nodes (configurations),
// directed arcs with cost and yaw, and what each arc observes.
//
// Arc a = tail -> head costs |p_head - p_tail| (metres) and is travelled at
// yaw `yaw` (DESIGN.md: turn and pitch at the tail, then translate). Its
// observed structure nodes are
//   observation_ids[observation_offsets[a] .. observation_offsets[a + 1])
// sorted ascending, each in [0, num_targets). The two arcs of one roadmap
// edge are separate arcs with their own sets.
//
// Invariants (checked by Validate, and by Load after reading a file):
//   - nodes: finite positions and pitch; at most INT32_MAX nodes and arcs;
//   - arcs: tail and head in [0, num_nodes); cost finite, >= 0 and at most
//     kMaxArcCost, and the sum of all arc costs at most kMaxTotalArcCost
//     (see there); yaw finite. Validate does not require
//     cost == |p_head - p_tail|, so graphs with given costs (e.g. rural
//     postman benchmark instances) are valid; AddArc always computes the
//     Euclidean length;
//   - observation_offsets: size num_arcs + 1, starts at 0, non-decreasing,
//     ends at observation_ids.size();
//   - each arc's set strictly ascending (no duplicates), ids in
//     [0, num_targets); num_targets >= 0;
//   - depot in [0, num_nodes) (so a graph without nodes is not valid);
//   - unobservable: node in [0, num_targets), finite position;
//   - metadata: non-empty, unique keys.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/vehicle_model.h"

namespace coverwalk {

// Largest accepted cost of one arc, and of all arcs together (m, or the
// instance's own unit). Why these numbers:
//   - kMaxTotalArcCost = 1e15 < 2^53 / 9 (2^53 ~ 9.007e15, the end of the
//     doubles that hold every integer). A walk that travels each arc at most
//     9 times costs at most 9e15: with integer costs (rural postman
//     benchmarks) that cost and every partial sum are exact doubles, so walk
//     costs come out the same in any summation order and compare exactly;
//     with real costs a sum of n terms is within n * 2^-53 relative. Nothing
//     overflows: even x_a = 1e9 on every arc keeps c^T x <= 1e24, below the
//     1e30 that LP codes read as infinite and far below DBL_MAX (two arcs of
//     1e308 used to overflow an LP objective to inf and turn a feasible
//     instance "infeasible").
//   - kMaxArcCost = 1e12 (a million km in metres): far above any roadmap
//     edge or published benchmark cost, so no real instance is refused, but
//     it stops the sentinels other formats use for "no arc" (1e20, 1e30,
//     DBL_MAX) at the arc that carries them, and a double near 1e12 still
//     resolves 1.2e-4, so a cost keeps its decimals. 1000 arcs at the
//     maximum reach the total.
// Readers check both (the instance reader naming the line, the cwg loader
// and Validate naming the arc).
inline constexpr double kMaxArcCost = 1e12;
inline constexpr double kMaxTotalArcCost = 1e15;

// Files give num_targets as a bare number, and nothing else in them pays
// for the per-target arrays `solve` allocates (tens of bytes per target): a
// 70-byte instance with "targets 2147483647" made it ask for tens of GiB.
// So readers (the cwg loader, the coverage-instance reader) accept at most
// max(L, kMaxUnlistedTargets) targets, L the number of target ids the file
// lists (the arcs' observation ids, plus a cwg's unobservable nodes): any
// more could only be targets that no arc observes and no entry names.
inline constexpr int64_t kMaxUnlistedTargets = int64_t{1} << 20;

struct GraphArc {
  int32_t tail = -1;
  int32_t head = -1;
  double cost = 0.0;  // m
  double yaw = 0.0;   // rad
};

// Bytes the pipeline holds per item of a coverage graph, for the memory
// checks of the readers (core/memory_budget.h): the graph's own arrays plus
// what the solvers build from them (adjacency lists, LP columns for x and y,
// coverage rows and their presolve copies), rounded up.
inline constexpr double kMemoryPerGraphNode = 128.0;
inline constexpr double kMemoryPerGraphArc = 256.0;
inline constexpr double kMemoryPerTarget = 64.0;
inline constexpr double kMemoryPerObservation = 16.0;

// Throws InputError (core/memory_budget.h) when a graph of these sizes
// would not fit in the memory this process may use.
void CheckCoverageGraphMemory(const std::string& context, double nodes,
                              double arcs, double targets, double observations);

// A structure node that no budgeted search could observe.
struct UnobservableNode {
  int32_t node = -1;
  Vec3 position = Vec3::Zero();
  std::string
      reason;  // e.g. "always occluded", "no collision-free pose in range"
};

// Free-form provenance stored with the graph (e.g. "seed" -> "7",
// "config" -> "configs/sphere.yaml"). Kept in insertion order, so the same
// graph always gives the same bytes.
struct GraphMetadataEntry {
  std::string key;
  std::string value;
};

class CoverageGraph {
 public:
  std::vector<Configuration> nodes;
  std::vector<GraphArc> arcs;
  std::vector<int64_t> observation_offsets = {0};  // size arcs + 1
  std::vector<int32_t> observation_ids;
  int32_t depot = 0;        // graph node of the start configuration q0
  int32_t num_targets = 0;  // structure nodes (observable or not)
  std::vector<UnobservableNode> unobservable;
  std::vector<GraphMetadataEntry> metadata;

  int32_t num_nodes() const { return static_cast<int32_t>(nodes.size()); }
  int32_t num_arcs() const { return static_cast<int32_t>(arcs.size()); }

  int32_t AddNode(const Configuration& q);
  // Appends an arc; `observed` must be strictly ascending and in
  // [0, num_targets) (set num_targets first), tail and head existing nodes,
  // yaw finite: violations are programmer errors (CW_CHECK aborts). Cost is
  // the Euclidean length of the move. Returns the arc index.
  int32_t AddArc(int32_t tail, int32_t head, double yaw,
                 std::span<const int32_t> observed);
  std::span<const int32_t> Observations(int32_t arc) const;

  // Structure nodes observed by at least one arc.
  int32_t CountObservedTargets() const;
  // Throws InputError (prefixed by `context`) when any invariant above is
  // broken: sizes, index ranges, sorted sets, costs in [0, kMaxArcCost]
  // with a sum <= kMaxTotalArcCost, a valid depot. The message names the
  // first broken invariant, the arc or node index and the offending value.
  void Validate(const std::string& context) const;
  // Bytes of the graph's arrays (nodes, arcs, observation offsets and ids):
  // the roadmap's memory, reported in plan's summary.
  double MemoryBytes() const;

  // Sets `key` to `value`, replacing an existing entry in place.
  void SetMetadata(const std::string& key, const std::string& value);
  // The value stored under `key`, or nullptr.
  const std::string* FindMetadata(const std::string& key) const;
};

// File format "cwg", version 1 (little-endian binary, full layout in
// coverage_graph.cc):
//   "CWGRAPH\0", uint32 version, uint64 file size in bytes, then sections
//   with explicit uint64 counts: nodes (x y z pitch float64), arcs (tail head
//   int32, cost yaw float64), observation offsets (int64), observation ids
//   (int32), depot and num_targets (int32), unobservable nodes (int32 node,
//   x y z float64, uint32 length + reason bytes), metadata (uint32 length +
//   key bytes, uint32 length + value bytes), and a trailing uint64 FNV-1a
//   checksum over every preceding byte.
// Save validates the graph first (InputError if invalid), writes
// `path + ".tmp.<pid>"` and renames it over `path`, so readers see the old
// file or the new one, never a part; the same graph gives byte-identical
// files. Load throws InputError naming the file for a missing, truncated,
// corrupt, foreign or newer-version file, and for a graph that fails
// Validate. Two saves to the same path from one process at the same time
// are not supported (they share the temporary name). The file is not
// fsync'ed: the rename is atomic for readers, not durable against power loss.
// The subgraph of `graph` with the arcs a where keep[a] != 0 (in order):
// the same nodes, depot, targets, unobservable list and metadata. arc_of
// (may be null) receives, per arc of the subgraph, the arc of `graph` it
// copies. keep must have one flag per arc (CW_CHECK).
CoverageGraph ArcSubgraph(const CoverageGraph& graph,
                          const std::vector<uint8_t>& keep,
                          std::vector<int32_t>* arc_of);

void SaveCoverageGraph(const CoverageGraph& graph, const std::string& path);
CoverageGraph LoadCoverageGraph(const std::string& path);

}  // namespace coverwalk
