#include "core/buried_nodes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <span>

#include "core/geometry.h"
#include "core/mesh_topology.h"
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

// The distance from p to the nearest of `triangles`.
double DistanceToTriangles(const TriangleMesh& mesh,
                           std::span<const int32_t> triangles, const Vec3& p) {
  double nearest = std::numeric_limits<double>::infinity();
  for (int32_t t : triangles) {
    const Vec3 q = ClosestPointOnTriangle(p, mesh.Corner(t, 0),
                                          mesh.Corner(t, 1), mesh.Corner(t, 2));
    nearest = std::min(nearest, (q - p).norm());
  }
  return nearest;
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
  const std::vector<int32_t> component = TriangleParts(mesh, &closed);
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
      if (DistanceToTriangles(mesh, solids[c], p) <= ball) continue;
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
