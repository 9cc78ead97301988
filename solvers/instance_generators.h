// Random coverage instances for benchmarks and tests, deterministic from a
// seed on every platform.
//
// Determinism: every draw comes from std::mt19937_64, whose output sequence
// the C++ standard fixes, mapped to numbers by PortableRandom below (the
// standard distributions are implementation-defined and differ between
// libraries). Geometry uses only +, -, *, / and sqrt (correctly rounded in
// IEEE-754), compiled without FMA contraction, and every choice among equal
// distances is broken by index, so a seed and options give the same graph,
// bit for bit, on every IEEE-754 platform.
//
// Generated graphs have yaw 0 on every arc and pitch 0 on every node (as an
// instance file read back has), no unobservable nodes, and metadata naming
// the generator, its seed and its options.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/coverage_graph.h"

namespace coverwalk {

// Deterministic random draws from mt19937_64, mapped by hand.
class PortableRandom {
 public:
  explicit PortableRandom(uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform integer in [lo, hi] (lo <= hi), by rejection (no modulo bias).
  int64_t Int(int64_t lo, int64_t hi) {
    const uint64_t range = static_cast<uint64_t>(hi - lo) + 1;
    if (range == 0) return static_cast<int64_t>(engine_());
    const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
    uint64_t v = engine_();
    while (v >= limit) v = engine_();
    return lo + static_cast<int64_t>(v % range);
  }
  bool Bernoulli(double p) { return Uniform() < p; }

 private:
  std::mt19937_64 engine_;
};

// --- roadmap-like coverage instances ---------------------------------------
//
// Nodes uniform in the box [0, size_x] x [0, size_y] x [0, size_z]; node i
// is joined to each of its `neighbours` nearest nodes (Euclidean distance,
// ties by lower index) by an edge, i.e. both arcs, costing the distance; the
// edges of a k-nearest-neighbour graph form the union over all nodes, so a
// node can have more than k edges. If that graph is not connected, the
// component of node 0 is joined to the nearest other node (closest pair,
// ties by lower indices) until it is: the graph is strongly connected.
// Targets are points uniform in the same box; an arc observes target t when
// its segment passes within `sensing_radius` of t and an independent draw
// with `observe_probability` succeeds (the two arcs of an edge draw
// separately, as the two sweeps of a roadmap edge see differently). A target
// left with no arc gets one: a random arc among those within the radius or,
// if there is none, one arc (a fair draw) of the edge whose segment is
// closest to it. Depot: node 0.
//
// The defaults give a graph the size of the paper-scale bridge roadmap
// (DESIGN.md "Solver notes": ~1000 nodes, ~40k arcs, ~3200 targets): 1000
// nodes, about 40k arcs (seed 1: 40,100), 3000 targets, about 26 arcs per
// target row.
struct GeometricInstanceOptions {
  int32_t num_nodes = 1000;  // graph nodes, in [2, 1e6]
  // Box sides (m); size_x, size_y > 0, size_z >= 0 (0 = planar).
  double size_x = 100.0;
  double size_y = 100.0;
  double size_z = 20.0;
  // Nearest neighbours joined to each node, in [1, num_nodes - 1].
  int32_t neighbours = 35;
  int32_t num_targets = 3000;  // in [1, 1e7]
  // Distance (m) from a target within which an arc's segment can observe
  // it; > 0.
  double sensing_radius = 2.5;
  // Probability that an arc within the radius observes the target; (0, 1].
  double observe_probability = 0.5;

  bool IsValid(std::string* error) const;
};

// The generated instance and the target points it was made from.
struct GeometricInstance {
  CoverageGraph graph;
  std::vector<Vec3> target_points;  // m, target_points[t] is target t
};

// Throws InputError when !options.IsValid (the message names the field).
GeometricInstance RandomGeometricCoverageInstance(
    uint64_t seed, const GeometricInstanceOptions& options = {});

// --- undirected rural postman instances ------------------------------------
//
// The undirected rural postman problem as a coverage instance: a random
// connected graph, a random subset of its edges required, every edge two
// arcs (one per direction) of the same cost, and every required edge a
// target whose row is exactly its two arcs (travelling the edge either way
// serves it); non-required arcs observe nothing.
//
// Graph: the number of nodes n is drawn uniformly in [min_nodes, max_nodes];
// nodes uniform in the square [0, size]^2 (z = 0); node i >= 1 is joined to
// its nearest node among 0 .. i-1 (a spanning tree, so the graph is
// connected), and every node to its `neighbours` nearest nodes (ties by
// lower index); duplicates are dropped, edges numbered by their first
// appearance. Required: a fraction f drawn uniformly in
// [min_required_fraction, max_required_fraction] of the E edges,
// max(1, round(f E)) of them chosen uniformly at random; target k is the
// k-th required edge in edge order. Edge e has arcs 2e (lower -> higher
// node index) and 2e + 1. Depot: an endpoint, drawn at random, of a
// randomly drawn required edge (so it is always on the walk).
//
// Costs (RppCostKind): kRoundedEuclidean, the distance rounded to the
// nearest integer and at least 1 (integer costs as in the classic rural
// postman benchmark sets, with a geometric layout); kEuclidean, the
// distance; kUniformInteger, integers uniform in [1, max_integer_cost],
// independent of the layout: then the positions are meaningless, so they are
// all 0 and the metadata entry "coords" is "absent" (instance files are
// written without coords; NEAREST uses shortest-path distances).
enum class RppCostKind { kRoundedEuclidean, kEuclidean, kUniformInteger };
const char* RppCostKindName(RppCostKind kind);  // "rounded", "euclidean",
                                                // "integer"

struct RppInstanceOptions {
  int32_t min_nodes = 50;  // in [3, 1e6], min_nodes <= max_nodes
  int32_t max_nodes = 150;
  double size = 1000.0;  // side of the square (m), > 0
  // Nearest neighbours joined to each node, >= 0 (0 = the spanning tree
  // only); at most min_nodes - 1.
  int32_t neighbours = 3;
  // Fraction of the edges that are required, drawn per instance; in
  // (0, 1], min <= max.
  double min_required_fraction = 0.3;
  double max_required_fraction = 0.6;
  RppCostKind costs = RppCostKind::kRoundedEuclidean;
  int32_t max_integer_cost = 100;  // kUniformInteger only; in [1, 1e6]

  bool IsValid(std::string* error) const;
};

// The generated instance and the facts a test or bench needs about it.
struct RppInstance {
  CoverageGraph graph;
  // Edge e joins edge_ends[e] (lower index first); arcs 2e and 2e + 1.
  std::vector<std::pair<int32_t, int32_t>> edge_ends;
  // The required edges in ascending order; required_edges[k] is target k.
  std::vector<int32_t> required_edges;
};

// Throws InputError when !options.IsValid (the message names the field).
RppInstance RandomUndirectedRppInstance(uint64_t seed,
                                        const RppInstanceOptions& options = {});

}  // namespace coverwalk
