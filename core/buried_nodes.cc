#include "core/buried_nodes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>

#include "core/geometry.h"
#include "core/parallel_for.h"
#include "core/winding_number.h"

namespace coverwalk {

bool BuriedNodeOptions::IsValid(std::string* error) const {
  (void)error;  // a bool has no invalid value
  return true;
}

namespace {

// A winding number within this of a non-zero integer: inside a closed part.
constexpr double kIntegerTolerance = 1e-3;

int32_t FindRoot(std::vector<int32_t>& parent, int32_t v) {
  while (parent[static_cast<size_t>(v)] != v) {
    parent[static_cast<size_t>(v)] =
        parent[static_cast<size_t>(parent[static_cast<size_t>(v)])];
    v = parent[static_cast<size_t>(v)];
  }
  return v;
}

uint64_t EdgeKey(int32_t a, int32_t b) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(std::min(a, b))) << 32) |
         static_cast<uint32_t>(std::max(a, b));
}

// The mesh's components (triangles joined through shared vertices),
// numbered by their lowest triangle, and whether each is closed.
std::vector<int32_t> Components(const TriangleMesh& mesh,
                                std::vector<uint8_t>* closed) {
  const int32_t nv = mesh.num_vertices();
  std::vector<int32_t> parent(static_cast<size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  for (const Triangle& t : mesh.triangles) {
    for (int c = 1; c < 3; ++c) {
      const int32_t a = FindRoot(parent, t[0]);
      const int32_t b = FindRoot(parent, t[c]);
      if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  std::vector<int32_t> component(mesh.triangles.size(), -1);
  std::vector<int32_t> id_of_root(static_cast<size_t>(nv), -1);
  int32_t next = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int32_t root = FindRoot(parent, mesh.triangles[t][0]);
    int32_t& id = id_of_root[static_cast<size_t>(root)];
    if (id < 0) id = next++;
    component[t] = id;
  }
  // Closed: every edge used by exactly two triangles (of its component:
  // an edge's vertices belong to one), no triangle with a repeated vertex.
  closed->assign(static_cast<size_t>(next), 1);
  std::vector<std::pair<uint64_t, int32_t>> edges;  // key, component
  edges.reserve(3 * mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Triangle& tri = mesh.triangles[t];
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
      (*closed)[static_cast<size_t>(component[t])] = 0;
      continue;
    }
    for (int e = 0; e < 3; ++e) {
      edges.emplace_back(EdgeKey(tri[e], tri[(e + 1) % 3]), component[t]);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i != 2) (*closed)[static_cast<size_t>(edges[i].second)] = 0;
    i = j;
  }
  return component;
}

}  // namespace

std::string BuriedNodes::Reason(int32_t k) const {
  const int32_t c = holder[static_cast<size_t>(k)];
  const Component& comp = components[static_cast<size_t>(c)];
  const std::string part =
      comp.part >= 0 && comp.part < static_cast<int32_t>(part_names.size())
          ? part_names[static_cast<size_t>(comp.part)]
          : std::string("?");
  return "buried inside the closed solid of part '" + part + "' (component " +
         std::to_string(c) + ", " + std::to_string(comp.triangles) +
         " triangles)";
}

std::string BuriedNodes::OneLine() const {
  char seconds_text[32];
  std::snprintf(seconds_text, sizeof seconds_text, "%.2f", seconds);
  return "buried: " + std::to_string(count) + " of " +
         std::to_string(buried.size()) +
         " structure nodes inside closed parts of the scene (" +
         std::to_string(closed_components) + " closed components of " +
         std::to_string(components.size()) + "; " + std::to_string(candidates) +
         " candidates, " + seconds_text + " s)";
}

BuriedNodes ClassifyBuriedNodes(const InspectionProblem& problem,
                                const BuriedNodeOptions& options, int threads) {
  const auto start = std::chrono::steady_clock::now();
  const Structure& structure = problem.structure();
  const Scene& scene = problem.scene();
  const TriangleMesh& mesh = scene.mesh();
  const int32_t n = structure.size();
  BuriedNodes result;
  result.buried.assign(static_cast<size_t>(n), 0);
  result.holder.assign(static_cast<size_t>(n), -1);
  if (!options.exclude || n == 0) return result;
  for (const ScenePart& part : scene.parts()) {
    result.part_names.push_back(part.name);
  }

  std::vector<uint8_t> closed;
  const std::vector<int32_t> component = Components(mesh, &closed);
  const auto num_components = closed.size();
  result.components.resize(num_components);
  std::vector<Aabb> boxes(num_components);
  std::vector<std::vector<int32_t>> solids(num_components);  // closed only
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto c = static_cast<size_t>(component[t]);
    BuriedNodes::Component& comp = result.components[c];
    if (comp.part < 0) comp.part = scene.triangle_part()[t];
    ++comp.triangles;
    comp.closed = closed[c] != 0;
    for (int k = 0; k < 3; ++k) {
      boxes[c].Extend(mesh.Corner(static_cast<int32_t>(t), k));
    }
  }
  for (size_t c = 0; c < num_components; ++c) {
    result.closed_components += closed[c];
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto c = static_cast<size_t>(component[t]);
    if (closed[c]) solids[c].push_back(static_cast<int32_t>(t));
  }
  if (result.closed_components == 0) {
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    return result;
  }

  const double tol =
      RayCaster::EndTolerance(problem.sonar().options().max_range);
  const double ball = 1.5 * tol;
  const Aabb bounds = scene.Bounds();
  const double far = 2.0 * (bounds.max - bounds.min).norm() + 1.0;
  const FastWindingNumber tree(mesh);  // for TrianglesNear
  std::vector<uint8_t> candidate(static_cast<size_t>(n), 0);
  ParallelFor(n, threads, [&](int i) {
    const auto k = static_cast<size_t>(i);
    const StructureNode& node = structure.nodes[k];
    const Vec3& p = node.position;
    const int32_t own = component[static_cast<size_t>(node.triangle)];
    // The sight line along the normal: escaping, or reaching the front of a
    // triangle, puts p + tol n outside every outward-oriented closed part
    // (a line from inside one leaves it through the back of a triangle).
    const std::optional<RayCaster::Hit> hit =
        scene.rays().FirstHit(p + tol * node.normal, p + far * node.normal);
    if (!hit || mesh.TriangleNormal(hit->triangle).dot(node.normal) < 0.0) {
      return;
    }
    candidate[k] = 1;
    for (size_t c = 0; c < num_components; ++c) {
      if (!closed[c] || static_cast<int32_t>(c) == own) continue;
      const Aabb& box = boxes[c];
      if ((p.array() < box.min.array()).any() ||
          (p.array() > box.max.array()).any()) {
        continue;
      }
      const double w = WindingNumber(mesh, solids[c], p);
      const double rounded = std::round(w);
      if (rounded == 0.0 || std::abs(w - rounded) > kIntegerTolerance) continue;
      bool near = false;
      for (int32_t t : tree.TrianglesNear(p, ball)) {
        if (component[static_cast<size_t>(t)] != static_cast<int32_t>(c)) {
          continue;
        }
        const Vec3 q = ClosestPointOnTriangle(
            p, mesh.Corner(t, 0), mesh.Corner(t, 1), mesh.Corner(t, 2));
        if ((q - p).norm() <= ball) {
          near = true;
          break;
        }
      }
      if (near) continue;
      result.buried[k] = 1;
      result.holder[k] = static_cast<int32_t>(c);
      return;
    }
  });
  for (uint8_t c : candidate) result.candidates += c;
  for (uint8_t b : result.buried) result.count += b;
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return result;
}

}  // namespace coverwalk
