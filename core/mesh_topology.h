// Edge and part statistics of a triangle mesh: is it closed, where is it open.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/triangle_mesh.h"

namespace coverwalk {

// Edges are the undirected vertex pairs of the triangles. A triangle with a
// repeated vertex index (e.g. a sliver collapsed by welding) bounds no
// surface: it adds no edges, though it still joins its vertices into one
// part. Duplicate triangles count once per copy, so a duplicated triangle's
// edges are non-manifold.
struct MeshTopologyReport {
  int64_t edges = 0;               // distinct undirected edges
  int64_t boundary_edges = 0;      // edges used by exactly one triangle
  int64_t manifold_edges = 0;      // edges used by exactly two triangles
  int64_t non_manifold_edges = 0;  // edges used by three or more triangles
  int32_t parts = 0;               // connected components (sharing a vertex)
  Aabb bounds;

  // Closed: every edge is shared by exactly two triangles.
  bool closed() const {
    return edges > 0 && boundary_edges == 0 && non_manifold_edges == 0;
  }
  std::string OneLine() const;
};

MeshTopologyReport ComputeTopology(const TriangleMesh& mesh);

// The mesh's parts as ComputeTopology counts them (triangles joined through
// shared vertices): the part of each triangle, numbered by each part's
// lowest triangle, and in *closed (one entry per part) whether every edge
// of the part is shared by exactly two of its triangles and none has a
// repeated vertex.
std::vector<int32_t> TriangleParts(const TriangleMesh& mesh,
                                   std::vector<uint8_t>* closed);

// The warnings a user should see about a mesh's topology: "open mesh: N
// boundary edges" and "non-manifold mesh: N edges shared by 3 or more
// triangles" (none for a closed mesh). An open mesh is not an error.
std::vector<std::string> TopologyWarnings(const MeshTopologyReport& topology);

}  // namespace coverwalk
