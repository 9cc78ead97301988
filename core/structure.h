// The structure to inspect: nodes on the inspected triangles, shared along
// their edges, with every point of an inspected triangle within `spacing` of
// a node listed for that triangle. spacing == 0 places nodes at the mesh
// vertices used by inspected triangles.
//
// Placement on an inspected triangle T = (p0, p1, p2), spacing s > 0:
//   - its vertices;
//   - on each edge (a, b), a < b by vertex index, of length L_e:
//     n_e = ceil(L_e / s) equal segments, nodes a + k/n_e (b - a) for
//     k = 1..n_e-1 (computed once per edge, from the lower index). Edge nodes
//     depend only on the edge, so triangles sharing an edge (or a vertex)
//     share its nodes: no duplicates.
//   - interior nodes, strictly inside T, one of two layouts. With
//     n = max n_e over T's edges and A = area(T):
//       grid:    (1 - i/n - j/n) p0 + i/n p1 + j/n p2 for i, j >= 1,
//                i + j <= n - 1, when its (n - 1)(n - 2) / 2 nodes are at
//                most 2 A / s^2 (well-shaped triangles: about one node per
//                s^2);
//       lattice: otherwise (long or thin triangles, where the grid's count
//                grows with L_longest^2 instead of A): the points of a
//                triangular lattice of side s whose rows are parallel to
//                T's longest edge, at distance >= d = w - s / sqrt(3) from
//                all three edge lines (w below). In the frame a = (0, 0),
//                b = (L, 0), apex c = (x_c, H), (a, b) the longest edge (the
//                first of equal ones in corner order (0,1), (1,2), (2,0)),
//                row r >= 0 is at y = d + (r + 1) sqrt(3)/2 s, its points
//                are x0 + (m + (r odd) / 2) s, and x0 centres row 0 on its
//                chord. Lattice points at most 1e-9 s (along the row)
//                outside that region are taken too. If this gives no fewer
//                nodes than the grid, the grid is used. The lattice has
//                about A_d / (sqrt(3)/2 s^2) points, A_d the area at depth
//                >= d: it scales with the area, and a sliver whose inradius
//                is at most d gets none.
//     A triangle with n < 3 or degenerate (smallest height below 1e-9 of its
//     longest edge) gets no interior nodes.
//
// Covering argument (every point p of T within s of a node of T's list). Let
// h = max over T's edges of L_e / n_e (<= s) and w = sqrt(s^2 - h^2 / 4)
// (>= sqrt(3)/2 s).
//   1. If dist(p, boundary of T) <= w: the nearest boundary point q lies on
//      an edge; if q is a vertex, it is a node; otherwise p - q is
//      perpendicular to the edge and a node of that edge lies within h / 2 of
//      q along it, so that node is within sqrt(w^2 + h^2 / 4) = s of p.
//   2. Otherwise p is at distance > w from all three edge lines (for a
//      point of T, its distance to the boundary is the least of the three).
//      Both layouts are lattices within s / sqrt(3) of every point of the
//      plane. The grid's lattice tiles the plane with copies of T / n and
//      -T / n, and a triangle is within longest edge / sqrt(3) of its
//      corners everywhere (its circumradius if acute, half its longest edge
//      otherwise); here longest / n <= s since n >= ceil(longest / s). The
//      triangular lattice of side s has covering radius s / sqrt(3). So the
//      nearest lattice point g has |p - g| <= s / sqrt(3) < s and lies at
//      distance > w - s / sqrt(3) = d > 0 from every edge line: strictly
//      inside T, hence a grid interior node, or in the lattice's region,
//      hence a lattice node. Because the bound is strict, the lattice points
//      at depth exactly d (its rows sit at d + k sqrt(3)/2 s, k integer) are
//      never needed: rows start at k = 1.
// So n < 3 needs no interior node: the inradius is then at most s / sqrt(3)
// < w, and case 1 holds everywhere. Dense sampling (tests) puts the largest
// distance from a point of a triangle to its nearest node at about
// 0.87 spacing (the stern section mesh and 3000 random shapes,
// slivers included).
//
// Counts: vertices + sum over edges (n_e - 1) (< total edge length / s) +
// interior nodes, which are at most 2 A / s^2 per grid triangle and about
// 1.15 A_d / s^2 per lattice triangle, and never more than the grid.
//
// Nodes are keyed by vertex index: coincident but distinct vertices (an
// unwelded mesh) give coincident nodes, so clean meshes first
// (mesh_cleaning.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/triangle_mesh.h"

namespace coverwalk {

struct StructureOptions {
  // Covering radius on each inspected triangle [m]: every point lies within
  // `spacing` of a node; also the largest step between the nodes on an edge.
  // 0 = mesh vertices. The paper uses about 0.5 m.
  double spacing = 0.5;

  bool IsValid(std::string* error) const;
};

// Bytes the pipeline holds per structure node (the node, its copy in the
// node index, per-target arrays of the roadmap and the verifier), rounded
// up: BuildStructure refuses a spacing whose nodes would not fit in memory
// (core/memory_budget.h) before it allocates them.
inline constexpr double kMemoryPerStructureNode = 160.0;

struct StructureNode {
  Vec3 position;      // metres
  Vec3 normal;        // unit; area-weighted mean of the incident inspected
                      // triangles' normals (vertex and edge nodes), the
                      // triangle's normal (interior nodes). When the mean
                      // cancels (a two-sided plate), the normal of the
                      // lowest-index incident triangle with a defined normal;
                      // +z if none has one (all degenerate).
  int32_t triangle;   // the lowest-index inspected triangle holding the node
};

struct Structure {
  // Order: vertex nodes by vertex index, then edge nodes by edge (sorted
  // vertex pair, lexicographic) and along each edge from its lower-index
  // vertex, then interior nodes by triangle index and, within a triangle,
  // (i, j) for the grid or (row, m) for the lattice.
  std::vector<StructureNode> nodes;
  // CSR: the nodes on (or bounding) triangle t are
  // triangle_node_ids[triangle_node_offsets[t] .. triangle_node_offsets[t+1]).
  // Obstacle-only triangles hold none. Size num_triangles + 1. Each list
  // holds t's vertex nodes (corner order), its edges' nodes (edge order
  // (0,1), (1,2), (2,0)), then its interior nodes, each node once.
  std::vector<int32_t> triangle_node_offsets;
  std::vector<int32_t> triangle_node_ids;

  int32_t size() const { return static_cast<int32_t>(nodes.size()); }
};

// `inspect[t]` != 0 marks triangle t as inspected (size = num_triangles);
// an empty vector inspects every triangle. A vertex or edge shared by an
// inspected and an obstacle-only triangle is a node of the inspected one.
// Deterministic. Throws InputError for invalid options, an inspect mask of
// another size, a triangle index outside the vertex list, or a spacing that
// would need more than 2^31 - 1 nodes. O(triangles log triangles + nodes):
// no candidate points are generated and discarded.
Structure BuildStructure(const TriangleMesh& mesh,
                         const std::vector<uint8_t>& inspect,
                         const StructureOptions& options);

}  // namespace coverwalk
