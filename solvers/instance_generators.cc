#include "solvers/instance_generators.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "solvers/disjoint_sets.h"

namespace coverwalk {
namespace {

// Shortest text that reads back to the same double.
std::string Num(double x) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, ec == std::errc() ? ptr : buffer);
}

// Plain arithmetic on three doubles, so that no library routine (Eigen's
// vectorised reductions, a libm that is not correctly rounded) can make a
// result depend on the platform.
struct Point {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

double SquaredDistance(const Point& a, const Point& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  const double dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

// Squared distance from p to the segment [a, b].
double SquaredSegmentDistance(const Point& p, const Point& a, const Point& b) {
  const double ux = b.x - a.x;
  const double uy = b.y - a.y;
  const double uz = b.z - a.z;
  const double length2 = ux * ux + uy * uy + uz * uz;
  double t = 0.0;
  if (length2 > 0.0) {
    t = ((p.x - a.x) * ux + (p.y - a.y) * uy + (p.z - a.z) * uz) / length2;
    t = std::clamp(t, 0.0, 1.0);
  }
  const Point q{a.x + t * ux, a.y + t * uy, a.z + t * uz};
  return SquaredDistance(p, q);
}

// The `k` nearest other points of point i, ascending by (distance, index).
// Brute force: O(n) per point, O(n^2) for all, which is milliseconds at the
// sizes generated here.
void NearestNeighbours(const std::vector<Point>& points, int32_t i, int32_t k,
                       std::vector<std::pair<double, int32_t>>* scratch,
                       std::vector<int32_t>* out) {
  scratch->clear();
  const auto n = static_cast<int32_t>(points.size());
  for (int32_t j = 0; j < n; ++j) {
    if (j != i) {
      scratch->emplace_back(SquaredDistance(points[i], points[j]), j);
    }
  }
  const auto m =
      std::min<std::size_t>(static_cast<std::size_t>(k), scratch->size());
  // (distance, index) is a strict total order: the result is unique.
  std::partial_sort(scratch->begin(),
                    scratch->begin() + static_cast<std::ptrdiff_t>(m),
                    scratch->end());
  out->clear();
  for (std::size_t r = 0; r < m; ++r) out->push_back((*scratch)[r].second);
}

// Undirected simple edges (lower index first) in order of first appearance.
class EdgeList {
 public:
  explicit EdgeList(int32_t num_nodes)
      : adjacent_(static_cast<std::size_t>(num_nodes)) {}
  // Adds {a, b} unless present or a == b.
  void Add(int32_t a, int32_t b) {
    if (a == b) return;
    if (a > b) std::swap(a, b);
    std::vector<int32_t>& list = adjacent_[static_cast<std::size_t>(a)];
    if (std::find(list.begin(), list.end(), b) != list.end()) return;
    list.push_back(b);
    edges_.emplace_back(a, b);
  }
  const std::vector<std::pair<int32_t, int32_t>>& edges() const {
    return edges_;
  }

 private:
  std::vector<std::vector<int32_t>> adjacent_;  // neighbours with higher index
  std::vector<std::pair<int32_t, int32_t>> edges_;
};


// Adds edges until the graph is connected: while node 0's component S is not
// everything, the closest pair (u in S, v not in S) by (distance, u, v).
void Connect(const std::vector<Point>& points, EdgeList* edges) {
  const auto n = static_cast<int32_t>(points.size());
  std::vector<int32_t> parent(static_cast<std::size_t>(n));
  for (int32_t i = 0; i < n; ++i) parent[static_cast<std::size_t>(i)] = i;
  for (const auto& [a, b] : edges->edges()) {
    parent[static_cast<std::size_t>(FindSetRoot(parent, a))] = FindSetRoot(parent, b);
  }
  while (true) {
    const int32_t root = FindSetRoot(parent, 0);
    double best = std::numeric_limits<double>::infinity();
    int32_t best_u = -1;
    int32_t best_v = -1;
    for (int32_t u = 0; u < n; ++u) {
      if (FindSetRoot(parent, u) != root) continue;
      for (int32_t v = 0; v < n; ++v) {
        if (FindSetRoot(parent, v) == root) continue;
        const double d = SquaredDistance(points[static_cast<std::size_t>(u)],
                                         points[static_cast<std::size_t>(v)]);
        if (d < best) {  // strict: ties keep the lowest (u, v)
          best = d;
          best_u = u;
          best_v = v;
        }
      }
    }
    if (best_u < 0) return;  // one component
    edges->Add(best_u, best_v);
    parent[static_cast<std::size_t>(FindSetRoot(parent, best_v))] = root;
  }
}

// A graph of `points` (pitch 0) with depot and target count set, no arcs.
CoverageGraph EmptyGraph(const std::vector<Point>& points, int32_t depot,
                         int32_t num_targets) {
  CoverageGraph graph;
  graph.nodes.reserve(points.size());
  for (const Point& p : points) {
    Configuration q;
    q.position = Vec3(p.x, p.y, p.z);
    q.pitch = 0.0;
    graph.nodes.push_back(q);
  }
  graph.depot = depot;
  graph.num_targets = num_targets;
  graph.arcs.clear();
  graph.observation_offsets.assign(1, 0);
  graph.observation_ids.clear();
  return graph;
}

// Appends arc tail -> head (yaw 0) with `cost` and the ascending set `seen`.
void AppendArc(CoverageGraph* graph, int32_t tail, int32_t head, double cost,
               const std::vector<int32_t>& seen) {
  graph->arcs.push_back(GraphArc{tail, head, cost, 0.0});
  graph->observation_ids.insert(graph->observation_ids.end(), seen.begin(),
                                seen.end());
  graph->observation_offsets.push_back(
      static_cast<int64_t>(graph->observation_ids.size()));
}

double Distance(const Point& a, const Point& b) {
  return std::sqrt(SquaredDistance(a, b));
}

bool Fail(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

}  // namespace

// --- geometric ---------------------------------------------------------------

bool GeometricInstanceOptions::IsValid(std::string* error) const {
  const std::string where = "GeometricInstanceOptions: ";
  if (num_nodes < 2 || num_nodes > 1000000) {
    return Fail(error, where + "num_nodes = " + std::to_string(num_nodes) +
                           " must be in [2, 1000000]");
  }
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(size_x) || !positive(size_y)) {
    return Fail(error, where + "size_x = " + Num(size_x) + ", size_y = " +
                           Num(size_y) + " (m) must be finite and > 0");
  }
  if (!(std::isfinite(size_z) && size_z >= 0.0)) {
    return Fail(error, where + "size_z = " + Num(size_z) +
                           " (m) must be finite and >= 0");
  }
  if (neighbours < 1 || neighbours > num_nodes - 1) {
    return Fail(error, where + "neighbours = " + std::to_string(neighbours) +
                           " must be in [1, num_nodes - 1 = " +
                           std::to_string(num_nodes - 1) + "]");
  }
  if (num_targets < 1 || num_targets > 10000000) {
    return Fail(error, where + "num_targets = " + std::to_string(num_targets) +
                           " must be in [1, 10000000]");
  }
  if (!positive(sensing_radius)) {
    return Fail(error, where + "sensing_radius = " + Num(sensing_radius) +
                           " (m) must be finite and > 0");
  }
  if (!(observe_probability > 0.0 && observe_probability <= 1.0)) {
    return Fail(error, where + "observe_probability = " +
                           Num(observe_probability) + " must be in (0, 1]");
  }
  return true;
}

GeometricInstance RandomGeometricCoverageInstance(
    uint64_t seed, const GeometricInstanceOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  PortableRandom rng(seed);
  const int32_t n = options.num_nodes;
  const int32_t k = options.num_targets;

  std::vector<Point> nodes(static_cast<std::size_t>(n));
  for (Point& p : nodes) {
    p.x = options.size_x * rng.Uniform();
    p.y = options.size_y * rng.Uniform();
    p.z = options.size_z * rng.Uniform();
  }
  EdgeList edge_list(n);
  {
    std::vector<std::pair<double, int32_t>> scratch;
    std::vector<int32_t> nearest;
    for (int32_t i = 0; i < n; ++i) {
      NearestNeighbours(nodes, i, options.neighbours, &scratch, &nearest);
      for (const int32_t j : nearest) edge_list.Add(i, j);
    }
  }
  Connect(nodes, &edge_list);
  const std::vector<std::pair<int32_t, int32_t>>& edges = edge_list.edges();
  const auto num_edges = static_cast<int32_t>(edges.size());

  // A grid over x-y with cells no smaller than the radius; each edge is
  // listed (in edge order) in every cell its x-y box, grown by the radius,
  // overlaps, so a target's own cell lists every edge that can see it.
  const double r = options.sensing_radius;
  const auto cells_along = [&](double size) {
    const double cells = std::floor(size / std::max(r, size / 128.0));
    return static_cast<int32_t>(std::clamp(cells, 1.0, 128.0));
  };
  const int32_t gx = cells_along(options.size_x);
  const int32_t gy = cells_along(options.size_y);
  const auto cell_of = [](double v, double size, int32_t cells) {
    const double c = std::floor(v / size * cells);
    return static_cast<int32_t>(std::clamp(c, 0.0, cells - 1.0));
  };
  std::vector<std::vector<int32_t>> cell_edges(static_cast<std::size_t>(gx) *
                                               static_cast<std::size_t>(gy));
  for (int32_t e = 0; e < num_edges; ++e) {
    const Point& a = nodes[static_cast<std::size_t>(edges[e].first)];
    const Point& b = nodes[static_cast<std::size_t>(edges[e].second)];
    const int32_t x0 = cell_of(std::min(a.x, b.x) - r, options.size_x, gx);
    const int32_t x1 = cell_of(std::max(a.x, b.x) + r, options.size_x, gx);
    const int32_t y0 = cell_of(std::min(a.y, b.y) - r, options.size_y, gy);
    const int32_t y1 = cell_of(std::max(a.y, b.y) + r, options.size_y, gy);
    for (int32_t cx = x0; cx <= x1; ++cx) {
      for (int32_t cy = y0; cy <= y1; ++cy) {
        cell_edges[static_cast<std::size_t>(cx) * gy + cy].push_back(e);
      }
    }
  }

  // seen[arc] in ascending target order (targets are visited in order).
  std::vector<std::vector<int32_t>> seen(2 *
                                         static_cast<std::size_t>(num_edges));
  std::vector<int32_t> in_range;  // arcs within the radius of the target
  const double r2 = r * r;
  GeometricInstance instance;
  instance.target_points.reserve(static_cast<std::size_t>(k));
  for (int32_t t = 0; t < k; ++t) {
    Point p;
    p.x = options.size_x * rng.Uniform();
    p.y = options.size_y * rng.Uniform();
    p.z = options.size_z * rng.Uniform();
    instance.target_points.push_back(Vec3(p.x, p.y, p.z));
    const std::vector<int32_t>& candidates =
        cell_edges[static_cast<std::size_t>(cell_of(p.x, options.size_x, gx)) *
                       gy +
                   cell_of(p.y, options.size_y, gy)];
    in_range.clear();
    bool observed = false;
    for (const int32_t e : candidates) {
      const Point& a = nodes[static_cast<std::size_t>(edges[e].first)];
      const Point& b = nodes[static_cast<std::size_t>(edges[e].second)];
      if (SquaredSegmentDistance(p, a, b) > r2) continue;
      for (const int32_t arc : {2 * e, 2 * e + 1}) {
        in_range.push_back(arc);
        if (rng.Bernoulli(options.observe_probability)) {
          seen[static_cast<std::size_t>(arc)].push_back(t);
          observed = true;
        }
      }
    }
    if (observed) continue;
    int32_t arc = -1;
    if (!in_range.empty()) {
      arc = in_range[static_cast<std::size_t>(
          rng.Int(0, static_cast<int64_t>(in_range.size()) - 1))];
    } else {
      double best = std::numeric_limits<double>::infinity();
      int32_t best_edge = 0;
      for (int32_t e = 0; e < num_edges; ++e) {
        const double d = SquaredSegmentDistance(
            p, nodes[static_cast<std::size_t>(edges[e].first)],
            nodes[static_cast<std::size_t>(edges[e].second)]);
        if (d < best) {
          best = d;
          best_edge = e;
        }
      }
      arc = 2 * best_edge + static_cast<int32_t>(rng.Int(0, 1));
    }
    seen[static_cast<std::size_t>(arc)].push_back(t);
  }

  CoverageGraph& graph = instance.graph;
  graph = EmptyGraph(nodes, 0, k);
  graph.arcs.reserve(2 * static_cast<std::size_t>(num_edges));
  for (int32_t e = 0; e < num_edges; ++e) {
    const auto [a, b] = edges[static_cast<std::size_t>(e)];
    const double cost = Distance(nodes[static_cast<std::size_t>(a)],
                                 nodes[static_cast<std::size_t>(b)]);
    AppendArc(&graph, a, b, cost, seen[2 * static_cast<std::size_t>(e)]);
    AppendArc(&graph, b, a, cost, seen[2 * static_cast<std::size_t>(e) + 1]);
  }
  graph.SetMetadata("generator", "geometric");
  graph.SetMetadata("seed", std::to_string(seed));
  graph.SetMetadata(
      "options",
      "num_nodes=" + std::to_string(options.num_nodes) +
          " size=" + Num(options.size_x) + "x" + Num(options.size_y) + "x" +
          Num(options.size_z) +
          " neighbours=" + std::to_string(options.neighbours) +
          " num_targets=" + std::to_string(options.num_targets) +
          " sensing_radius=" + Num(options.sensing_radius) +
          " observe_probability=" + Num(options.observe_probability));
  graph.SetMetadata("coords", "given");
  graph.Validate("RandomGeometricCoverageInstance");
  return instance;
}

// --- rural postman -----------------------------------------------------------

const char* RppCostKindName(RppCostKind kind) {
  switch (kind) {
    case RppCostKind::kRoundedEuclidean:
      return "rounded";
    case RppCostKind::kEuclidean:
      return "euclidean";
    case RppCostKind::kUniformInteger:
      return "integer";
  }
  return "unknown";
}

bool RppInstanceOptions::IsValid(std::string* error) const {
  const std::string where = "RppInstanceOptions: ";
  if (min_nodes < 3 || max_nodes > 1000000 || min_nodes > max_nodes) {
    return Fail(error, where + "min_nodes = " + std::to_string(min_nodes) +
                           ", max_nodes = " + std::to_string(max_nodes) +
                           " must satisfy 3 <= min_nodes <= max_nodes <= "
                           "1000000");
  }
  if (!(std::isfinite(size) && size > 0.0)) {
    return Fail(error,
                where + "size = " + Num(size) + " (m) must be finite and > 0");
  }
  if (neighbours < 0 || neighbours > min_nodes - 1) {
    return Fail(error, where + "neighbours = " + std::to_string(neighbours) +
                           " must be in [0, min_nodes - 1 = " +
                           std::to_string(min_nodes - 1) + "]");
  }
  if (!(min_required_fraction > 0.0 && max_required_fraction <= 1.0 &&
        min_required_fraction <= max_required_fraction)) {
    return Fail(
        error, where + "min_required_fraction = " + Num(min_required_fraction) +
                   ", max_required_fraction = " + Num(max_required_fraction) +
                   " must satisfy 0 < min <= max <= 1");
  }
  if (costs != RppCostKind::kRoundedEuclidean &&
      costs != RppCostKind::kEuclidean &&
      costs != RppCostKind::kUniformInteger) {
    return Fail(error,
                where + "costs = " + std::to_string(static_cast<int>(costs)) +
                    " is not an RppCostKind");
  }
  if (max_integer_cost < 1 || max_integer_cost > 1000000) {
    return Fail(error, where + "max_integer_cost = " +
                           std::to_string(max_integer_cost) +
                           " must be in [1, 1000000]");
  }
  return true;
}

RppInstance RandomUndirectedRppInstance(uint64_t seed,
                                        const RppInstanceOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  PortableRandom rng(seed);
  const auto n =
      static_cast<int32_t>(rng.Int(options.min_nodes, options.max_nodes));
  std::vector<Point> nodes(static_cast<std::size_t>(n));
  for (Point& p : nodes) {
    p.x = options.size * rng.Uniform();
    p.y = options.size * rng.Uniform();
  }
  EdgeList edge_list(n);
  for (int32_t i = 1; i < n; ++i) {
    int32_t nearest = 0;
    double best = SquaredDistance(nodes[static_cast<std::size_t>(i)], nodes[0]);
    for (int32_t j = 1; j < i; ++j) {
      const double d = SquaredDistance(nodes[static_cast<std::size_t>(i)],
                                       nodes[static_cast<std::size_t>(j)]);
      if (d < best) {
        best = d;
        nearest = j;
      }
    }
    edge_list.Add(nearest, i);
  }
  if (options.neighbours > 0) {
    std::vector<std::pair<double, int32_t>> scratch;
    std::vector<int32_t> nearest;
    for (int32_t i = 0; i < n; ++i) {
      NearestNeighbours(nodes, i, options.neighbours, &scratch, &nearest);
      for (const int32_t j : nearest) edge_list.Add(i, j);
    }
  }
  RppInstance instance;
  instance.edge_ends = edge_list.edges();
  const auto num_edges = static_cast<int32_t>(instance.edge_ends.size());

  // Required edges: the first `count` of a random permutation (partial
  // Fisher-Yates), then sorted.
  const double fraction =
      options.min_required_fraction +
      (options.max_required_fraction - options.min_required_fraction) *
          rng.Uniform();
  const auto count = std::clamp<int32_t>(
      static_cast<int32_t>(std::lround(fraction * num_edges)), 1, num_edges);
  std::vector<int32_t> order(static_cast<std::size_t>(num_edges));
  for (int32_t e = 0; e < num_edges; ++e)
    order[static_cast<std::size_t>(e)] = e;
  for (int32_t i = 0; i < count; ++i) {
    const auto j = static_cast<std::size_t>(rng.Int(i, num_edges - 1));
    std::swap(order[static_cast<std::size_t>(i)], order[j]);
  }
  instance.required_edges.assign(order.begin(), order.begin() + count);
  std::sort(instance.required_edges.begin(), instance.required_edges.end());
  std::vector<int32_t> target_of(static_cast<std::size_t>(num_edges), -1);
  for (int32_t t = 0; t < count; ++t) {
    target_of[static_cast<std::size_t>(
        instance.required_edges[static_cast<std::size_t>(t)])] = t;
  }
  const int32_t depot_edge =
      instance.required_edges[static_cast<std::size_t>(rng.Int(0, count - 1))];
  const auto [depot_a, depot_b] =
      instance.edge_ends[static_cast<std::size_t>(depot_edge)];
  const int32_t depot = rng.Bernoulli(0.5) ? depot_b : depot_a;

  const bool layout_costs = options.costs != RppCostKind::kUniformInteger;
  std::vector<double> costs(static_cast<std::size_t>(num_edges));
  for (int32_t e = 0; e < num_edges; ++e) {
    const auto [a, b] = instance.edge_ends[static_cast<std::size_t>(e)];
    const double d = Distance(nodes[static_cast<std::size_t>(a)],
                              nodes[static_cast<std::size_t>(b)]);
    double& c = costs[static_cast<std::size_t>(e)];
    switch (options.costs) {
      case RppCostKind::kRoundedEuclidean:
        c = std::max(1.0, std::round(d));
        break;
      case RppCostKind::kEuclidean:
        c = d;
        break;
      case RppCostKind::kUniformInteger:
        c = static_cast<double>(rng.Int(1, options.max_integer_cost));
        break;
    }
  }
  if (!layout_costs) nodes.assign(nodes.size(), Point{});

  CoverageGraph& graph = instance.graph;
  graph = EmptyGraph(nodes, depot, count);
  graph.arcs.reserve(2 * static_cast<std::size_t>(num_edges));
  std::vector<int32_t> seen;
  for (int32_t e = 0; e < num_edges; ++e) {
    const auto [a, b] = instance.edge_ends[static_cast<std::size_t>(e)];
    seen.clear();
    if (target_of[static_cast<std::size_t>(e)] >= 0) {
      seen.push_back(target_of[static_cast<std::size_t>(e)]);
    }
    AppendArc(&graph, a, b, costs[static_cast<std::size_t>(e)], seen);
    AppendArc(&graph, b, a, costs[static_cast<std::size_t>(e)], seen);
  }
  graph.SetMetadata("generator", "rpp");
  graph.SetMetadata("seed", std::to_string(seed));
  graph.SetMetadata(
      "options",
      "nodes=" + std::to_string(options.min_nodes) + ".." +
          std::to_string(options.max_nodes) + " size=" + Num(options.size) +
          " neighbours=" + std::to_string(options.neighbours) +
          " required_fraction=" + Num(options.min_required_fraction) + ".." +
          Num(options.max_required_fraction) +
          " costs=" + RppCostKindName(options.costs) +
          (layout_costs ? std::string()
                        : " max_integer_cost=" +
                              std::to_string(options.max_integer_cost)));
  graph.SetMetadata("coords", layout_costs ? "given" : "absent");
  graph.Validate("RandomUndirectedRppInstance");
  return instance;
}

}  // namespace coverwalk
