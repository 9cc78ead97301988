#include "core/structure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/check.h"
#include "core/errors.h"
#include "core/memory_budget.h"

namespace coverwalk {
namespace {

// A triangle is treated as degenerate (no interior nodes) when its smallest
// height is below this fraction of its longest edge: its interior then lies
// within that distance of its edges, which the edge nodes already cover.
constexpr double kDegenerateHeightRatio = 1e-9;

// The barycentric grid is kept for a triangle while its interior count
// (n - 1)(n - 2) / 2 is at most this many nodes per spacing^2 of area;
// beyond that (long or thin triangles) the lattice of side `spacing` is used.
constexpr double kGridNodesPerSpacingSquared = 2.0;

// Row separation of the triangular lattice, in units of its side.
constexpr double kLatticeRowStep = 0.86602540378443864676;  // sqrt(3) / 2
// Covering radius of the triangular lattice, in units of its side.
constexpr double kLatticeCoveringRadius = 0.57735026918962576451;  // 1/sqrt(3)
// Relative slack (in units of the spacing) when deciding whether a lattice
// point lies in the region where interior nodes are placed: a point at most
// this far outside is still taken, which can only add nodes, never lose one
// the covering argument needs, and keeps every taken point strictly inside.
constexpr double kLatticeSlack = 1e-9;

// A summed (area-weighted) normal shorter than this fraction of the sum of the
// contributions' lengths has cancelled out (e.g. a vertex of a two-sided thin
// plate); the node then takes the normal of one incident triangle.
constexpr double kCancelledNormalRatio = 1e-12;

struct EdgeRecord {
  uint64_t key;      // (lower vertex << 32) | higher vertex
  int32_t triangle;  // an inspected triangle using the edge
  int32_t local;     // which edge of that triangle: corners (local, local+1)
};

uint64_t EdgeKey(int32_t a, int32_t b) {
  const uint32_t lo = static_cast<uint32_t>(std::min(a, b));
  const uint32_t hi = static_cast<uint32_t>(std::max(a, b));
  return (static_cast<uint64_t>(lo) << 32) | hi;
}

// Segments on an edge of length `length`: ceil(length / spacing), at least 1.
// spacing == 0 means "mesh vertices only": one segment.
int64_t SegmentsFor(double length, double spacing) {
  if (spacing == 0.0) return 1;
  const double n = std::ceil(length / spacing);
  if (!(n >= 1.0)) return 1;  // zero-length edge
  // Clamp so that int64 arithmetic below cannot overflow; the total node
  // count is checked against the int32 limit before anything is allocated.
  return n > 1e15 ? static_cast<int64_t>(1e15) : static_cast<int64_t>(n);
}

// Unit normal from an area-weighted sum, or the fallback when it cancelled.
Vec3 NodeNormal(const Vec3& weighted_sum, double weight_total,
                const Vec3& fallback) {
  const double len = weighted_sum.norm();
  if (len > kCancelledNormalRatio * weight_total && len > 0.0) {
    return weighted_sum / len;
  }
  return fallback;
}

// Node ids are int32: refuse inputs that would overflow them, with the
// number of nodes the spacing would have produced.
void CheckNodeCount(int64_t count, double spacing) {
  if (count > std::numeric_limits<int32_t>::max()) {
    std::ostringstream msg;
    msg << "BuildStructure: spacing = " << spacing << " m would place " << count
        << " structure nodes (more than " << std::numeric_limits<int32_t>::max()
        << "); use a larger spacing";
    throw InputError(msg.str());
  }
}

// Interior-node layout of one triangle.
enum class InteriorKind : uint8_t {
  kNone,     // no interior nodes
  kGrid,     // barycentric grid (i/n, j/n), i, j >= 1, i + j <= n - 1
  kLattice,  // triangular lattice of side `spacing`, rows along longest edge
};

// The triangle in the plane of its longest edge: corner a at the origin,
// corner b at (length, 0), apex c at (apex_x, height), height > 0. The
// lattice points kept are those at distance >= depth from all three edge
// lines (a triangle homothetic to this one, about its incentre).
struct LatticeFrame {
  int a = 0, b = 1, c = 2;  // local corners: longest edge (a, b), apex c
  double length = 0.0;      // |p_b - p_a|
  double apex_x = 0.0;      // (p_c - p_a) . (p_b - p_a) / length
  double height = 0.0;      // distance of p_c from the line (a, b)
  double length_ac = 0.0;   // |p_c - p_a|
  double length_bc = 0.0;   // |p_c - p_b|
  double depth = 0.0;       // d = w - spacing / sqrt(3) > 0
  double x0 = 0.0;          // lattice x offset (row 0 centred on its chord)
};

// Left and right ends of the chord at height y of the region at distance >=
// depth from the edge lines (a, c) and (b, c).
double ChordLeft(const LatticeFrame& f, double y) {
  return (f.depth * f.length_ac + f.apex_x * y) / f.height;
}
double ChordRight(const LatticeFrame& f, double y) {
  return f.length -
         (f.depth * f.length_bc + (f.length - f.apex_x) * y) / f.height;
}

// Height of lattice row r >= 0: depth + (r + 1) sqrt(3)/2 spacing. (A row at
// depth exactly d is never needed: see the header.)
double RowHeight(const LatticeFrame& f, double spacing, int64_t r) {
  return f.depth + static_cast<double>(r + 1) * kLatticeRowStep * spacing;
}

// Calls row(y, x_first, count) for each lattice row r = 0, 1, ... (height
// RowHeight) that holds lattice points of the region: the points are
// x_first + m * spacing, m = 0..count-1. Odd rows are shifted by spacing / 2.
// Stops early when row returns false.
template <typename RowFn>
void ForEachLatticeRow(const LatticeFrame& f, double spacing, RowFn&& row) {
  const double slack = kLatticeSlack * spacing;
  for (int64_t r = 0;; ++r) {
    const double y = RowHeight(f, spacing, r);
    const double left = ChordLeft(f, y);
    const double right = ChordRight(f, y);
    // The chord shrinks as y grows: past the apex of the region, stop.
    if (left > right + 2.0 * slack) return;
    const double shift = (r % 2 == 1) ? 0.5 * spacing : 0.0;
    const double first = std::ceil((left - slack - f.x0 - shift) / spacing);
    const double last = std::floor((right + slack - f.x0 - shift) / spacing);
    if (last < first) continue;
    if (!row(y, f.x0 + shift + first * spacing,
             static_cast<int64_t>(last - first) + 1)) {
      return;
    }
  }
}

}  // namespace

bool StructureOptions::IsValid(std::string* error) const {
  if (!std::isfinite(spacing) || spacing < 0.0) {
    if (error != nullptr) {
      std::ostringstream msg;
      msg << "StructureOptions.spacing = " << spacing
          << ": must be finite and >= 0 [m] (0 = nodes at the mesh vertices)";
      *error = msg.str();
    }
    return false;
  }
  return true;
}

Structure BuildStructure(const TriangleMesh& mesh,
                         const std::vector<uint8_t>& inspect,
                         const StructureOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  const int32_t num_triangles = mesh.num_triangles();
  const int32_t num_vertices = mesh.num_vertices();
  if (!inspect.empty() &&
      inspect.size() != static_cast<size_t>(num_triangles)) {
    std::ostringstream msg;
    msg << "BuildStructure: inspect mask has " << inspect.size()
        << " entries; expected 0 (inspect every triangle) or one per triangle ("
        << num_triangles << ")";
    throw InputError(msg.str());
  }
  for (int32_t t = 0; t < num_triangles; ++t) {
    for (int c = 0; c < 3; ++c) {
      const int32_t v = mesh.triangles[t][c];
      if (v < 0 || v >= num_vertices) {
        std::ostringstream msg;
        msg << "BuildStructure: triangle " << t << " corner " << c
            << " refers to vertex " << v << "; accepted: 0.."
            << num_vertices - 1;
        throw InputError(msg.str());
      }
    }
  }
  const double spacing = options.spacing;
  auto inspected = [&](int32_t t) {
    return inspect.empty() || inspect[t] != 0;
  };

  // Area-weighted normal sums use the unnormalised cross product (2 x area x
  // unit normal). Fallbacks come from the lowest-index incident triangle
  // whose normal is defined.
  std::vector<Vec3> triangle_cross(num_triangles, Vec3::Zero());
  for (int32_t t = 0; t < num_triangles; ++t) {
    if (inspected(t)) {
      triangle_cross[t] = TriangleCross(mesh.Corner(t, 0), mesh.Corner(t, 1),
                                        mesh.Corner(t, 2));
    }
  }
  auto unit_or_zero = [&](int32_t t) -> Vec3 {
    const double len = triangle_cross[t].norm();
    return len > 0.0 ? Vec3(triangle_cross[t] / len) : Vec3::Zero();
  };

  // ---- Vertex nodes: every vertex used by an inspected triangle. ----
  constexpr int32_t kNone = -1;
  std::vector<int32_t> vertex_triangle(num_vertices, kNone);  // lowest index
  std::vector<int32_t> vertex_fallback(num_vertices, kNone);  // normal source
  std::vector<Vec3> vertex_sum(num_vertices, Vec3::Zero());
  std::vector<double> vertex_weight(num_vertices, 0.0);
  for (int32_t t = 0; t < num_triangles; ++t) {
    if (!inspected(t)) continue;
    const Triangle& tri = mesh.triangles[t];
    const double weight = triangle_cross[t].norm();
    for (int c = 0; c < 3; ++c) {
      const int32_t v = tri[c];
      if ((c >= 1 && v == tri[0]) || (c == 2 && v == tri[1])) continue;
      if (vertex_triangle[v] == kNone) vertex_triangle[v] = t;
      if (vertex_fallback[v] == kNone && weight > 0.0) vertex_fallback[v] = t;
      vertex_sum[v] += triangle_cross[t];
      vertex_weight[v] += weight;
    }
  }
  std::vector<int32_t> vertex_node(num_vertices, kNone);
  int64_t node_count = 0;
  for (int32_t v = 0; v < num_vertices; ++v) {
    if (vertex_triangle[v] != kNone)
      vertex_node[v] = static_cast<int32_t>(node_count++);
  }

  // ---- Edges, keyed by the sorted vertex pair, in key order. ----
  std::vector<EdgeRecord> records;
  records.reserve(3 * static_cast<size_t>(num_triangles));
  for (int32_t t = 0; t < num_triangles; ++t) {
    if (!inspected(t)) continue;
    const Triangle& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const int32_t a = tri[k];
      const int32_t b = tri[(k + 1) % 3];
      if (a == b) continue;
      records.push_back({EdgeKey(a, b), t, k});
    }
  }
  std::sort(records.begin(), records.end(),
            [](const EdgeRecord& x, const EdgeRecord& y) {
              return x.key != y.key ? x.key < y.key : x.triangle < y.triangle;
            });

  struct Edge {
    int32_t lo, hi;      // vertex indices, lo < hi
    int64_t segments;    // n_e
    int64_t first_node;  // id of the node nearest `lo`; segments - 1 nodes
    int32_t triangle;    // lowest-index inspected triangle on the edge
    Vec3 normal;         // unit
  };
  std::vector<Edge> edges;
  // triangle_edge[3 t + k] = edge of corners (k, k+1) of triangle t, or kNone.
  std::vector<int32_t> triangle_edge(3 * static_cast<size_t>(num_triangles),
                                     kNone);
  for (size_t begin = 0; begin < records.size();) {
    size_t end = begin;
    Vec3 sum = Vec3::Zero();
    double weight = 0.0;
    int32_t fallback = kNone;
    const int32_t edge_id = static_cast<int32_t>(edges.size());
    while (end < records.size() && records[end].key == records[begin].key) {
      const int32_t t = records[end].triangle;
      // A triangle listing the same edge twice is degenerate: count it once.
      if (end == begin || records[end - 1].triangle != t) {
        sum += triangle_cross[t];
        weight += triangle_cross[t].norm();
        if (fallback == kNone && triangle_cross[t].norm() > 0.0) fallback = t;
      }
      triangle_edge[3 * static_cast<size_t>(t) + records[end].local] = edge_id;
      ++end;
    }
    Edge e;
    e.lo = static_cast<int32_t>(records[begin].key >> 32);
    e.hi = static_cast<int32_t>(records[begin].key & 0xffffffffu);
    e.segments = SegmentsFor((mesh.vertices[e.hi] - mesh.vertices[e.lo]).norm(),
                             spacing);
    e.first_node = node_count;
    e.triangle = records[begin].triangle;
    e.normal = NodeNormal(
        sum, weight,
        fallback != kNone ? unit_or_zero(fallback) : Vec3(Vec3::UnitZ()));
    node_count += e.segments - 1;
    CheckNodeCount(node_count, spacing);
    edges.push_back(e);
    begin = end;
  }
  records.clear();
  records.shrink_to_fit();

  // ---- Interior nodes: the barycentric grid or the lattice (header). ----
  std::vector<int64_t> interior_first(num_triangles, 0);
  std::vector<int64_t> interior_count(num_triangles, 0);
  std::vector<InteriorKind> interior_kind(num_triangles, InteriorKind::kNone);
  std::vector<int32_t> interior_n(num_triangles, 0);  // kGrid: its n
  std::vector<LatticeFrame> lattice_frames;           // kLattice triangles
  std::vector<int32_t> lattice_frame_of(num_triangles, kNone);
  for (int32_t t = 0; t < num_triangles; ++t) {
    if (!inspected(t)) continue;
    int64_t n = 1;
    double longest = 0.0;
    double largest_step = 0.0;  // h: largest edge-node step of t
    for (int k = 0; k < 3; ++k) {
      const int32_t e = triangle_edge[3 * static_cast<size_t>(t) + k];
      if (e == kNone) continue;
      const double length =
          (mesh.vertices[edges[e].hi] - mesh.vertices[edges[e].lo]).norm();
      n = std::max(n, edges[e].segments);
      longest = std::max(longest, length);
      largest_step = std::max(largest_step,
                              length / static_cast<double>(edges[e].segments));
    }
    // n < 3: every edge is at most 2 spacing long, so the inradius is at
    // most spacing / sqrt(3) < w and the edge nodes cover t (header).
    if (n < 3) continue;
    // Smallest height = 2 area / longest edge.
    const double twice_area = triangle_cross[t].norm();
    if (!(twice_area > kDegenerateHeightRatio * longest * longest)) continue;
    // n - 1 <= node_count (the edge nodes of the longest edge) <= int32 max,
    // so the grid count below fits int64.
    const int64_t grid_count = (n - 1) * (n - 2) / 2;
    interior_first[t] = node_count;
    auto use_grid = [&] {
      interior_kind[t] = InteriorKind::kGrid;
      interior_n[t] = static_cast<int32_t>(n);
      interior_count[t] = grid_count;
      node_count += grid_count;
      CheckNodeCount(node_count, spacing);
    };
    if (static_cast<double>(grid_count) <=
        kGridNodesPerSpacingSquared * 0.5 * twice_area / (spacing * spacing)) {
      use_grid();
      continue;
    }
    // Lattice. w: edge nodes cover the band of width w along the edges.
    LatticeFrame f;
    double best = -1.0;
    for (int k = 0; k < 3; ++k) {
      const double length =
          (mesh.Corner(t, (k + 1) % 3) - mesh.Corner(t, k)).norm();
      if (length > best) {
        best = length;
        f.a = k;
        f.b = (k + 1) % 3;
        f.c = (k + 2) % 3;
      }
    }
    const Vec3& pa = mesh.Corner(t, f.a);
    const Vec3& pb = mesh.Corner(t, f.b);
    const Vec3& pc = mesh.Corner(t, f.c);
    f.length = (pb - pa).norm();
    f.apex_x = (pc - pa).dot(pb - pa) / f.length;
    f.height = twice_area / f.length;
    f.length_ac = (pc - pa).norm();
    f.length_bc = (pc - pb).norm();
    const double w =
        std::sqrt(spacing * spacing - 0.25 * largest_step * largest_step);
    f.depth = w - kLatticeCoveringRadius * spacing;
    CW_CHECK(f.depth > 0.0, "structure lattice depth must be positive");
    // The region is empty when the inradius 2 area / perimeter <= depth.
    const double inradius = twice_area / (f.length + f.length_ac + f.length_bc);
    if (!(inradius > f.depth)) continue;  // the edge nodes cover t
    const double left0 = ChordLeft(f, RowHeight(f, spacing, 0));
    const double right0 = ChordRight(f, RowHeight(f, spacing, 0));
    const double span0 = std::max(0.0, right0 - left0);
    f.x0 = 0.5 * (left0 + right0) - 0.5 * spacing * std::floor(span0 / spacing);
    int64_t count = 0;
    ForEachLatticeRow(f, spacing, [&](double, double, int64_t row_count) {
      count += row_count;
      // Stop counting once the ids would overflow (checked below).
      return node_count + count <= std::numeric_limits<int32_t>::max();
    });
    if (count == 0) continue;
    if (count >= grid_count) {  // never more nodes than the grid
      use_grid();
      continue;
    }
    interior_kind[t] = InteriorKind::kLattice;
    interior_count[t] = count;
    lattice_frame_of[t] = static_cast<int32_t>(lattice_frames.size());
    lattice_frames.push_back(f);
    node_count += count;
    CheckNodeCount(node_count, spacing);
  }

  // ---- Nodes. ----
  {
    std::ostringstream context;
    context << "BuildStructure: spacing = " << spacing << " m";
    // Per node: the node, the node index's float copy and id, the
    // roadmap's and the verifier's per-target arrays.
    CheckMemoryEstimate(context.str(),
                        {{"structure nodes", static_cast<double>(node_count),
                          kMemoryPerStructureNode}});
  }
  Structure structure;
  structure.nodes.resize(static_cast<size_t>(node_count));
  for (int32_t v = 0; v < num_vertices; ++v) {
    if (vertex_node[v] == kNone) continue;
    StructureNode& node = structure.nodes[vertex_node[v]];
    node.position = mesh.vertices[v];
    node.triangle = vertex_triangle[v];
    node.normal = NodeNormal(vertex_sum[v], vertex_weight[v],
                             vertex_fallback[v] != kNone
                                 ? unit_or_zero(vertex_fallback[v])
                                 : Vec3(Vec3::UnitZ()));
  }
  for (const Edge& e : edges) {
    const Vec3& a = mesh.vertices[e.lo];
    const Vec3& b = mesh.vertices[e.hi];
    const double inv = 1.0 / static_cast<double>(e.segments);
    for (int64_t k = 1; k < e.segments; ++k) {
      StructureNode& node = structure.nodes[e.first_node + k - 1];
      const double s = static_cast<double>(k) * inv;
      node.position = (1.0 - s) * a + s * b;
      node.normal = e.normal;
      node.triangle = e.triangle;
    }
  }
  for (int32_t t = 0; t < num_triangles; ++t) {
    if (interior_kind[t] == InteriorKind::kNone) continue;
    const Vec3 normal = unit_or_zero(t);
    int64_t id = interior_first[t];
    auto emit = [&](const Vec3& position) {
      StructureNode& node = structure.nodes[id++];
      node.position = position;
      node.normal = normal;
      node.triangle = t;
    };
    if (interior_kind[t] == InteriorKind::kGrid) {
      const int32_t n = interior_n[t];
      const Vec3& p0 = mesh.Corner(t, 0);
      const Vec3& p1 = mesh.Corner(t, 1);
      const Vec3& p2 = mesh.Corner(t, 2);
      const double inv = 1.0 / n;
      for (int32_t i = 1; i <= n - 2; ++i) {
        for (int32_t j = 1; i + j <= n - 1; ++j) {
          const double wi = i * inv;
          const double wj = j * inv;
          emit((1.0 - wi - wj) * p0 + wi * p1 + wj * p2);
        }
      }
    } else {
      const LatticeFrame& f = lattice_frames[lattice_frame_of[t]];
      const Vec3& pa = mesh.Corner(t, f.a);
      const Vec3& pb = mesh.Corner(t, f.b);
      const Vec3& pc = mesh.Corner(t, f.c);
      ForEachLatticeRow(
          f, spacing, [&](double y, double x_first, int64_t row_count) {
            // Barycentric weights of (x, y): apex y / height, b from x.
            const double wc = y / f.height;
            for (int64_t m = 0; m < row_count; ++m) {
              const double x = x_first + static_cast<double>(m) * spacing;
              const double wb = (x - wc * f.apex_x) / f.length;
              emit((1.0 - wb - wc) * pa + wb * pb + wc * pc);
            }
            return true;
          });
    }
    CW_CHECK(id == interior_first[t] + interior_count[t],
             "structure interior count mismatch");
  }

  // ---- CSR: vertices (corner order), edges (edge order), interior. ----
  auto edge_of = [&](int32_t t, int k) {
    return triangle_edge[3 * static_cast<size_t>(t) + k];
  };
  // Distinct edges of t: a degenerate triangle can name one edge twice.
  auto distinct_edges = [&](int32_t t, int32_t* out) {
    int count = 0;
    for (int k = 0; k < 3; ++k) {
      const int32_t e = edge_of(t, k);
      if (e == kNone) continue;
      bool seen = false;
      for (int m = 0; m < count; ++m) seen = seen || out[m] == e;
      if (!seen) out[count++] = e;
    }
    return count;
  };
  structure.triangle_node_offsets.assign(static_cast<size_t>(num_triangles) + 1,
                                         0);
  int64_t csr_size = 0;
  for (int32_t t = 0; t < num_triangles; ++t) {
    structure.triangle_node_offsets[t] = static_cast<int32_t>(csr_size);
    if (!inspected(t)) continue;
    const Triangle& tri = mesh.triangles[t];
    csr_size += 1 + (tri[1] != tri[0]) + (tri[2] != tri[0] && tri[2] != tri[1]);
    int32_t tri_edges[3];
    const int count = distinct_edges(t, tri_edges);
    for (int m = 0; m < count; ++m)
      csr_size += edges[tri_edges[m]].segments - 1;
    csr_size += interior_count[t];
    CW_CHECK(csr_size <= std::numeric_limits<int32_t>::max(),
             "structure CSR exceeds int32 ids");
  }
  structure.triangle_node_offsets[num_triangles] =
      static_cast<int32_t>(csr_size);
  structure.triangle_node_ids.resize(static_cast<size_t>(csr_size));
  int32_t* out = structure.triangle_node_ids.data();
  for (int32_t t = 0; t < num_triangles; ++t) {
    if (!inspected(t)) continue;
    const Triangle& tri = mesh.triangles[t];
    for (int c = 0; c < 3; ++c) {
      if ((c >= 1 && tri[c] == tri[0]) || (c == 2 && tri[2] == tri[1]))
        continue;
      *out++ = vertex_node[tri[c]];
    }
    int32_t tri_edges[3];
    const int count = distinct_edges(t, tri_edges);
    for (int m = 0; m < count; ++m) {
      const Edge& e = edges[tri_edges[m]];
      for (int64_t k = 0; k < e.segments - 1; ++k) {
        *out++ = static_cast<int32_t>(e.first_node + k);
      }
    }
    const int64_t first = interior_first[t];
    for (int64_t k = 0; k < interior_count[t]; ++k) {
      *out++ = static_cast<int32_t>(first + k);
    }
  }
  CW_CHECK(out == structure.triangle_node_ids.data() + csr_size,
           "structure CSR size mismatch");
  return structure;
}

}  // namespace coverwalk
