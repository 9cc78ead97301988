#include "core/mesh_topology.h"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <vector>

#include "core/check.h"

namespace coverwalk {
namespace {

// Undirected edge {a, b} packed as (min << 32) | max; a sort of the packed
// keys groups equal edges, which is faster than a hash map and needs no
// hashing policy to be deterministic.
uint64_t EdgeKey(int32_t a, int32_t b) {
  const uint32_t lo = static_cast<uint32_t>(std::min(a, b));
  const uint32_t hi = static_cast<uint32_t>(std::max(a, b));
  return (static_cast<uint64_t>(lo) << 32) | hi;
}

int32_t FindRoot(std::vector<int32_t>& parent, int32_t v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];  // path halving
    v = parent[v];
  }
  return v;
}

// Every triangle's edges as EdgeKeys, sorted (equal edges adjacent).
std::vector<uint64_t> SortedEdgeKeys(const TriangleMesh& mesh) {
  const int32_t num_vertices = mesh.num_vertices();
  std::vector<uint64_t> keys;
  keys.reserve(3 * mesh.triangles.size());
  for (const Triangle& tri : mesh.triangles) {
    for (int32_t v : tri) {
      CW_CHECK(v >= 0 && v < num_vertices,
               "ComputeTopology: triangle index out of range");
    }
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
    keys.push_back(EdgeKey(tri[0], tri[1]));
    keys.push_back(EdgeKey(tri[1], tri[2]));
    keys.push_back(EdgeKey(tri[2], tri[0]));
  }
  std::sort(keys.begin(), keys.end());
  return keys;
}

}  // namespace

std::vector<int32_t> TriangleParts(const TriangleMesh& mesh,
                                   std::vector<uint8_t>* closed) {
  const int32_t num_vertices = mesh.num_vertices();
  std::vector<int32_t> parent(num_vertices);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Triangle& tri : mesh.triangles) {
    for (int corner = 1; corner < 3; ++corner) {
      const int32_t a = FindRoot(parent, tri[0]);
      const int32_t b = FindRoot(parent, tri[corner]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int32_t> part(mesh.triangles.size(), -1);
  std::vector<int32_t> id_of_root(num_vertices, -1);
  int32_t next = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    int32_t& id = id_of_root[FindRoot(parent, mesh.triangles[t][0])];
    if (id < 0) id = next++;
    part[t] = id;
  }
  closed->assign(static_cast<size_t>(next), 1);
  std::vector<std::pair<uint64_t, int32_t>> edges;  // key, part
  edges.reserve(3 * mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      (*closed)[part[t]] = 0;
      continue;
    }
    for (int e = 0; e < 3; ++e) {
      edges.emplace_back(EdgeKey(tri[e], tri[(e + 1) % 3]), part[t]);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i != 2) (*closed)[edges[i].second] = 0;
    i = j;
  }
  return part;
}

MeshTopologyReport ComputeTopology(const TriangleMesh& mesh) {
  MeshTopologyReport report;
  const int32_t num_vertices = mesh.num_vertices();

  const std::vector<uint64_t> keys = SortedEdgeKeys(mesh);
  for (size_t i = 0; i < keys.size();) {
    size_t j = i + 1;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    const size_t uses = j - i;
    ++report.edges;
    if (uses == 1) {
      ++report.boundary_edges;
    } else if (uses == 2) {
      ++report.manifold_edges;
    } else {
      ++report.non_manifold_edges;
    }
    i = j;
  }

  // Parts: union-find over the vertices, joined by every triangle; vertices
  // used by no triangle form no part.
  std::vector<int32_t> parent(num_vertices);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<uint8_t> used(num_vertices, 0);
  for (const Triangle& tri : mesh.triangles) {
    int32_t root = FindRoot(parent, tri[0]);
    used[tri[0]] = 1;
    for (int corner = 1; corner < 3; ++corner) {
      used[tri[corner]] = 1;
      const int32_t other = FindRoot(parent, tri[corner]);
      if (other == root) continue;
      // The smaller index becomes the root: the forest, and so the result,
      // depends only on the input order.
      parent[std::max(root, other)] = std::min(root, other);
      root = std::min(root, other);
    }
  }
  for (int32_t v = 0; v < num_vertices; ++v) {
    if (used[v] && FindRoot(parent, v) == v) ++report.parts;
  }

  report.bounds = mesh.Bounds();
  return report;
}

std::string MeshTopologyReport::OneLine() const {
  char buffer[512];
  int length = std::snprintf(
      buffer, sizeof(buffer),
      "%s: %lld edges (%lld boundary, %lld manifold, %lld non-manifold), "
      "%d part%s",
      closed() ? "closed" : "open", static_cast<long long>(edges),
      static_cast<long long>(boundary_edges),
      static_cast<long long>(manifold_edges),
      static_cast<long long>(non_manifold_edges), parts, parts == 1 ? "" : "s");
  if (length < 0 || length >= static_cast<int>(sizeof(buffer))) return buffer;
  if (bounds.IsEmpty()) {
    std::snprintf(buffer + length, sizeof(buffer) - length, ", no bounds");
  } else {
    const Vec3 size = bounds.Size();
    std::snprintf(buffer + length, sizeof(buffer) - length,
                  ", bounds [%.6g, %.6g, %.6g] .. [%.6g, %.6g, %.6g] "
                  "(size %.6g x %.6g x %.6g)",
                  bounds.min.x(), bounds.min.y(), bounds.min.z(),
                  bounds.max.x(), bounds.max.y(), bounds.max.z(), size.x(),
                  size.y(), size.z());
  }
  return buffer;
}

std::vector<std::string> TopologyWarnings(const MeshTopologyReport& topology) {
  std::vector<std::string> warnings;
  if (topology.boundary_edges > 0) {
    warnings.push_back("open mesh: " + std::to_string(topology.boundary_edges) +
                       " boundary edges");
  }
  if (topology.non_manifold_edges > 0) {
    warnings.push_back("non-manifold mesh: " +
                       std::to_string(topology.non_manifold_edges) +
                       " edges shared by 3 or more triangles");
  }
  return warnings;
}

}  // namespace coverwalk
