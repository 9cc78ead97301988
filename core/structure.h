// The structure to inspect: dense nodes on the inspected triangles.
//
// Nodes are placed on a per-triangle barycentric grid whose step along every
// edge is at most `spacing`: each edge e of length L_e gets
// n_e = ceil(L_e / spacing) equal segments, and the interior of a triangle is
// filled with the grid of n = max over its edges. Edge nodes depend only on
// the edge, so two triangles sharing an edge (or a vertex) share its nodes:
// no duplicates. Contract: every point of an inspected triangle lies within
// `spacing` of a node assigned to that triangle.
// spacing == 0 places nodes at the mesh vertices used by inspected triangles.
//
// Placement on an inspected triangle (p0, p1, p2), n = max n_e of its edges:
//   - its vertices;
//   - on each edge (a, b), a < b by vertex index: a + k/n_e (b - a) for
//     k = 1..n_e-1 (computed once per edge, from the lower index);
//   - interior: (1 - i/n - j/n) p0 + i/n p1 + j/n p2 for i, j >= 1,
//     i + j <= n - 1: strictly inside, never on an edge. A degenerate triangle
//     (smallest height below 1e-9 of its longest edge) gets no interior nodes;
//     its edge nodes cover it.
// The full n-grid has steps L_e / n <= spacing, and the coarser edge rows
// (step L_e / n_e <= spacing) sit next to the first interior row; dense
// sampling (tests) and an adversarial search over triangle shapes put the
// largest distance from a point of the triangle to its nearest node at about
// 0.64 spacing.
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
  // Maximum grid step on each inspected triangle [m]; 0 = mesh vertices.
  // The paper uses about 0.5 m.
  double spacing = 0.5;

  bool IsValid(std::string* error) const;
};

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
  // vertex, then interior nodes by triangle index and (i, j).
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
// would need more than 2^31 - 1 nodes. O(triangles log triangles + nodes).
Structure BuildStructure(const TriangleMesh& mesh,
                         const std::vector<uint8_t>& inspect,
                         const StructureOptions& options);

}  // namespace coverwalk
