#include "core/buried_nodes.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>

#include "core/errors.h"
#include "core/geometry.h"
#include "core/mesh_topology.h"
#include "core/parallel_for.h"
#include "core/winding_number.h"

namespace coverwalk {

bool BuriedNodeOptions::IsValid(std::string* error) const {
  if (rays < 4 || rays > 100000) {
    *error = "buried rays = " + std::to_string(rays) +
             " is out of range (accepted: 4 <= rays <= 100000)";
    return false;
  }
  if (!(min_winding > 0.0 && min_winding <= 1.0)) {
    *error = "buried min_winding = " + std::to_string(min_winding) +
             " is out of range (accepted: 0 < min_winding <= 1)";
    return false;
  }
  return true;
}

namespace {

// How far below min_winding the fast approximation must be to settle a node
// as not buried (its error was at most 0.05 on 2000 nodes of the stern
// section, and an error can only keep a buried node a target, as before).
constexpr double kMargin = 0.25;
// FastWindingNumber's opening distance (cluster radii): at 2, 4 times faster
// than at 3 (error at most 0.014 there).
constexpr double kFastAccuracy = 2.0;

// `count` unit directions spread evenly over the sphere (the Fibonacci
// lattice: heights 1 - (2i + 1) / count, longitudes i x the golden angle).
std::vector<Vec3> SphereDirections(int count) {
  std::vector<Vec3> d;
  d.reserve(static_cast<size_t>(count));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    d.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return d;
}

// Points in the openings of the mesh, to aim sight lines through them: for
// each connected set of boundary edges (a hole's rim, as a rule) its
// centroid c, and for each of its edges' midpoints m, c + 0.5 (m - c) and
// c + 0.95 (m - c). At most kMaxHolePoints, taken evenly, deterministic.
constexpr size_t kMaxHolePoints = 2048;

std::vector<Vec3> HolePoints(const TriangleMesh& mesh) {
  const std::vector<std::array<int32_t, 2>> edges = BoundaryEdges(mesh);
  if (edges.empty()) return {};
  // Union-find over the rims' vertices, the smaller index as root.
  std::map<int32_t, int32_t> parent;
  const auto find = [&](int32_t v) {
    while (parent.at(v) != v) v = parent.at(v) = parent.at(parent.at(v));
    return v;
  };
  for (const auto& e : edges) {
    parent.emplace(e[0], e[0]);
    parent.emplace(e[1], e[1]);
  }
  for (const auto& e : edges) {
    const int32_t a = find(e[0]);
    const int32_t b = find(e[1]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::map<int32_t, std::pair<Vec3, int>> centroid;  // root -> sum, count
  for (const auto& [v, unused] : parent) {
    auto& [sum, count] =
        centroid.try_emplace(find(v), Vec3::Zero(), 0).first->second;
    sum += mesh.vertices[static_cast<size_t>(v)];
    ++count;
  }
  std::vector<Vec3> points;
  for (const auto& [root, sum_count] : centroid) {
    points.push_back(sum_count.first / sum_count.second);
  }
  for (const auto& e : edges) {
    const auto& [sum, count] = centroid.at(find(e[0]));
    const Vec3 c = sum / count;
    const Vec3 m = 0.5 * (mesh.vertices[static_cast<size_t>(e[0])] +
                          mesh.vertices[static_cast<size_t>(e[1])]);
    points.push_back(c + 0.5 * (m - c));
    points.push_back(c + 0.95 * (m - c));
  }
  if (points.size() <= kMaxHolePoints) return points;
  std::vector<Vec3> taken;
  taken.reserve(kMaxHolePoints);
  for (size_t i = 0; i < kMaxHolePoints; ++i) {
    taken.push_back(points[i * points.size() / kMaxHolePoints]);
  }
  return taken;
}

// Whether the ball of radius 1.5 tol around the node holds nothing but the
// node's own surface, a disc through it that the normal crosses: no other
// triangle comes within the ball, every triangle through the node faces
// along the normal (a height field over the normal's plane, so p + tol n
// and p - tol n lie on its two sides), and every edge through the node is
// shared by exactly two of them (no boundary, no non-manifold edge). Then
// the winding number at p +- tol n stands for each side of the ball: every
// end point p + t d (t <= tol) of a sight line to the node is on one of
// them.
bool OnlyItsOwnSurfaceNear(const TriangleMesh& mesh,
                           const FastWindingNumber& tree,
                           const StructureNode& node, double tol,
                           double touch) {
  const Vec3& p = node.position;
  const double ball = 1.5 * tol;
  std::map<std::pair<int32_t, int32_t>, int> edge_uses;
  for (int32_t t : tree.TrianglesNear(p, ball)) {
    const Vec3& a = mesh.Corner(t, 0);
    const Vec3& b = mesh.Corner(t, 1);
    const Vec3& c = mesh.Corner(t, 2);
    const double distance = (ClosestPointOnTriangle(p, a, b, c) - p).norm();
    if (distance > ball) continue;
    if (distance > touch) return false;  // another surface within the ball
    if (!(mesh.TriangleNormal(t).dot(node.normal) > 0.0)) return false;
    const Triangle& tri = mesh.triangles[static_cast<size_t>(t)];
    for (int e = 0; e < 3; ++e) {
      const int32_t u = tri[e];
      const int32_t v = tri[(e + 1) % 3];
      const Vec3& x = mesh.vertices[static_cast<size_t>(u)];
      const Vec3& y = mesh.vertices[static_cast<size_t>(v)];
      const double along = std::clamp(
          (p - x).dot(y - x) / std::max((y - x).squaredNorm(), 1e-300), 0.0,
          1.0);
      if ((x + along * (y - x) - p).norm() <= touch) {
        ++edge_uses[{std::min(u, v), std::max(u, v)}];
      }
    }
  }
  for (const auto& [edge, uses] : edge_uses) {
    if (uses != 2) return false;
  }
  return true;
}

std::string Fixed2(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

}  // namespace

std::string BuriedNodes::Reason(int32_t k) const {
  return "buried inside the structure's solid (winding number >= " +
         Fixed2(winding[static_cast<size_t>(k)]) + " on both sides; none of " +
         std::to_string(sight_lines) + " sight lines escapes)";
}

std::string BuriedNodes::OneLine() const {
  return "buried: " + std::to_string(count) + " of " +
         std::to_string(buried.size()) +
         " structure nodes inside the scene's solid (" +
         std::to_string(enclosed) + " enclosed, " + Fixed2(seconds) + " s)";
}

BuriedNodes ClassifyBuriedNodes(const InspectionProblem& problem,
                                const BuriedNodeOptions& options, int threads) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("structure: " + error);
  const auto start = std::chrono::steady_clock::now();
  const Structure& structure = problem.structure();
  const Scene& scene = problem.scene();
  const int32_t n = structure.size();
  BuriedNodes result;
  result.buried.assign(static_cast<size_t>(n), 0);
  result.winding.assign(static_cast<size_t>(n),
                        std::numeric_limits<double>::quiet_NaN());
  if (!options.exclude || n == 0) return result;

  const SonarOptions& sonar = problem.sonar().options();
  // Where the ray caster ends the longest sight line short of its node.
  const double tol = RayCaster::EndTolerance(sonar.max_range);
  const Aabb bounds = scene.Bounds();
  // Long enough to leave the bounding box from any point in it.
  const double far = 2.0 * (bounds.max - bounds.min).norm() + 1.0;
  const std::vector<Vec3> directions = SphereDirections(options.rays);
  const std::vector<Vec3> holes = HolePoints(scene.mesh());
  result.sight_lines = options.rays + 1 + static_cast<int32_t>(holes.size());
  // A node lies on the triangles this close to it (rounding of the node
  // placement), relative to the scene's size.
  const double touch = 1e-9 * std::max(1.0, (bounds.max - bounds.min).norm());

  // Cheapest first: the sight line along the normal (free for most nodes
  // of any scene; under an overhang it reaches the front of another face,
  // which a node inside a part's solid cannot, for outward-oriented parts),
  // then the fast winding number at +-n when it is further than kMargin
  // below min_winding; then test 1 with every direction and hole, then
  // test 2 with exact sums. The shortcuts can only keep a node a target (an
  // inside-out part, an approximation error), never bury one.
  const TriangleMesh& mesh = scene.mesh();
  const FastWindingNumber fast(mesh, kFastAccuracy);
  std::vector<uint8_t> enclosed(static_cast<size_t>(n), 0);
  ParallelFor(n, threads, [&](int i) {
    const auto k = static_cast<size_t>(i);
    const StructureNode& node = structure.nodes[k];
    const auto free = [&](const Vec3& d) {
      return !scene.rays().Occluded(node.position + tol * d,
                                    node.position + far * d);
    };
    // Along the normal: escaping, or reaching the front of a triangle (the
    // start is then outside that part), settles the node.
    const std::optional<RayCaster::Hit> hit = scene.rays().FirstHit(
        node.position + tol * node.normal, node.position + far * node.normal);
    if (!hit || mesh.TriangleNormal(hit->triangle).dot(node.normal) < 0.0) {
      return;
    }
    const auto inside_of = [](double least, double most) {
      return least > 0.0 ? least : -most;
    };
    const double outer = fast(node.position + tol * node.normal);
    const double inner = fast(node.position - tol * node.normal);
    const double rough =
        inside_of(std::min(outer, inner), std::max(outer, inner));
    if (rough < options.min_winding - kMargin) return;
    for (const Vec3& d : directions) {
      if (free(d)) return;
    }
    for (const Vec3& h : holes) {
      const Vec3 d = h - node.position;
      if (d.norm() > 0.0 && free(d.normalized())) return;
    }
    enclosed[k] = 1;
    if (!OnlyItsOwnSurfaceNear(mesh, fast, node, tol, touch)) return;
    const double w_out = WindingNumber(mesh, node.position + tol * node.normal);
    const double w_in = WindingNumber(mesh, node.position - tol * node.normal);
    const double least = std::min(w_out, w_in);
    const double most = std::max(w_out, w_in);
    result.winding[k] = inside_of(least, most);
    result.buried[k] =
        least > options.min_winding || -most > options.min_winding ? 1 : 0;
  });
  for (uint8_t e : enclosed) result.enclosed += e;
  for (uint8_t b : result.buried) result.count += b;
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return result;
}

}  // namespace coverwalk
