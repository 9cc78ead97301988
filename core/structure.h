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
                      // triangles' normals (vertex and edge nodes)
  int32_t triangle;   // the lowest-index inspected triangle holding the node
};

struct Structure {
  std::vector<StructureNode> nodes;
  // CSR: the nodes on (or bounding) triangle t are
  // triangle_node_ids[triangle_node_offsets[t] .. triangle_node_offsets[t+1]).
  // Obstacle-only triangles hold none. Size num_triangles + 1.
  std::vector<int32_t> triangle_node_offsets;
  std::vector<int32_t> triangle_node_ids;

  int32_t size() const { return static_cast<int32_t>(nodes.size()); }
};

// `inspect[t]` != 0 marks triangle t as inspected (size = num_triangles);
// an empty vector inspects every triangle. Deterministic.
Structure BuildStructure(const TriangleMesh& mesh,
                         const std::vector<uint8_t>& inspect,
                         const StructureOptions& options);

}  // namespace coverwalk
