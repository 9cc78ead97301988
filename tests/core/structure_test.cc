// BuildStructure: node placement (grid and lattice interiors), coverage
// within `spacing`, counts that scale with area, sharing along edges,
// normals, source triangles, the CSR lists and input errors.
#include "core/structure.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/mesh_loader.h"
#include "core/procedural_structures.h"

namespace coverwalk {
namespace {

Structure Build(const TriangleMesh& mesh, double spacing,
                const std::vector<uint8_t>& inspect = {}) {
  StructureOptions options;
  options.spacing = spacing;
  return BuildStructure(mesh, inspect, options);
}

std::vector<int32_t> NodesOf(const Structure& s, int32_t t) {
  return std::vector<int32_t>(
      s.triangle_node_ids.begin() + s.triangle_node_offsets[t],
      s.triangle_node_ids.begin() + s.triangle_node_offsets[t + 1]);
}

// Largest distance from a dense barycentric sample of triangle t to the
// nearest node in t's CSR list, or infinity when some sample has no node
// within `spacing`. Nodes are bucketed in cells of edge `spacing`, so every
// node within `spacing` of a sample lies in the 27 cells around it.
double WorstGapOnTriangle(const TriangleMesh& mesh, const Structure& s,
                          int32_t t, double spacing) {
  const Vec3& a = mesh.Corner(t, 0);
  const Vec3& b = mesh.Corner(t, 1);
  const Vec3& c = mesh.Corner(t, 2);
  const double longest =
      std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  auto cell_of = [spacing](const Vec3& p) {
    return Eigen::Vector3i((p / spacing).array().floor().cast<int>());
  };
  auto key = [](const Eigen::Vector3i& cell) {
    return (static_cast<int64_t>(cell.x()) * 73856093) ^
           (static_cast<int64_t>(cell.y()) * 19349663) ^
           (static_cast<int64_t>(cell.z()) * 83492791);
  };
  std::unordered_map<int64_t, std::vector<int32_t>> grid;
  for (int32_t id : NodesOf(s, t)) {
    grid[key(cell_of(s.nodes[id].position))].push_back(id);
  }
  // Sample step at most spacing / 8 along every edge direction.
  const int steps =
      std::max(16, static_cast<int>(std::ceil(8 * longest / spacing)));
  double worst = 0.0;
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; i + j <= steps; ++j) {
      const double u = static_cast<double>(i) / steps;
      const double v = static_cast<double>(j) / steps;
      const Vec3 p = (1.0 - u - v) * a + u * b + v * c;
      const Eigen::Vector3i cell = cell_of(p);
      double best = std::numeric_limits<double>::infinity();
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            const auto it = grid.find(key(cell + Eigen::Vector3i(dx, dy, dz)));
            if (it == grid.end()) continue;
            for (int32_t id : it->second) {
              best = std::min(best, (s.nodes[id].position - p).norm());
            }
          }
        }
      }
      if (best > spacing) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, best);
    }
  }
  return worst;
}

// Largest gap over all triangles, as a fraction of the spacing.
double WorstGapRatio(const TriangleMesh& mesh, double spacing) {
  const Structure s = Build(mesh, spacing);
  double worst = 0.0;
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    worst = std::max(worst, WorstGapOnTriangle(mesh, s, t, spacing) / spacing);
  }
  return worst;
}

// Closest pair of node positions (sweep over x-sorted nodes).
double MinPairwiseDistance(const Structure& s) {
  std::vector<int32_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    return s.nodes[a].position.x() < s.nodes[b].position.x();
  });
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < order.size(); ++i) {
    const Vec3& p = s.nodes[order[i]].position;
    for (size_t j = i + 1; j < order.size(); ++j) {
      const Vec3& q = s.nodes[order[j]].position;
      if (q.x() - p.x() >= best) break;
      best = std::min(best, (q - p).norm());
    }
  }
  return best;
}

// ceil(length / spacing), at least 1: the segments of an edge.
int64_t Segments(double length, double spacing) {
  return std::max<int64_t>(1,
                           static_cast<int64_t>(std::ceil(length / spacing)));
}

// Unique edges (sorted vertex pair) of the mesh.
std::set<std::pair<int32_t, int32_t>> UniqueEdges(const TriangleMesh& mesh) {
  std::set<std::pair<int32_t, int32_t>> edges;
  for (const Triangle& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      edges.insert({std::min(tri[k], tri[(k + 1) % 3]),
                    std::max(tri[k], tri[(k + 1) % 3])});
    }
  }
  return edges;
}

// Vertex nodes plus edge nodes: used vertices + sum over edges (n_e - 1).
// These come first in the node order; every later node is an interior one.
int64_t VertexAndEdgeNodeCount(const TriangleMesh& mesh, double spacing) {
  std::set<int32_t> vertices;
  for (const Triangle& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) vertices.insert(tri[k]);
  }
  int64_t count = static_cast<int64_t>(vertices.size());
  for (const auto& [a, b] : UniqueEdges(mesh)) {
    count +=
        Segments((mesh.vertices[a] - mesh.vertices[b]).norm(), spacing) - 1;
  }
  return count;
}

// The largest edge count n of triangle t and its barycentric grid's
// interior count (n - 1)(n - 2) / 2 (0 for n < 3).
int64_t GridN(const TriangleMesh& mesh, int32_t t, double spacing) {
  int64_t n = 1;
  for (int k = 0; k < 3; ++k) {
    n = std::max(
        n, Segments((mesh.Corner(t, (k + 1) % 3) - mesh.Corner(t, k)).norm(),
                    spacing));
  }
  return n;
}
int64_t GridCount(int64_t n) { return n >= 3 ? (n - 1) * (n - 2) / 2 : 0; }

// The header's rule for keeping the grid: at most 2 area / spacing^2 nodes.
bool KeepsGrid(const TriangleMesh& mesh, int32_t t, double spacing) {
  const double area = 0.5 * TriangleCross(mesh.Corner(t, 0), mesh.Corner(t, 1),
                                          mesh.Corner(t, 2))
                                .norm();
  return static_cast<double>(GridCount(GridN(mesh, t, spacing))) <=
         2.0 * area / (spacing * spacing);
}

// Points of the triangular lattice described in structure.h on triangle t,
// counted by brute force: every lattice point of a box around the triangle
// is tested against the three edge lines.
int64_t LatticePointCount(const TriangleMesh& mesh, int32_t t, double spacing) {
  const std::array<Vec3, 3> p = {mesh.Corner(t, 0), mesh.Corner(t, 1),
                                 mesh.Corner(t, 2)};
  int k = 0;
  double best = -1.0;
  double h = 0.0;
  for (int e = 0; e < 3; ++e) {
    const double len = (p[(e + 1) % 3] - p[e]).norm();
    h = std::max(h, len / static_cast<double>(Segments(len, spacing)));
    if (len > best) {
      best = len;
      k = e;
    }
  }
  const Vec3& a = p[k];
  const Vec3& b = p[(k + 1) % 3];
  const Vec3& c = p[(k + 2) % 3];
  const double length = (b - a).norm();
  const double xc = (c - a).dot(b - a) / length;
  const double twice_area = TriangleCross(p[0], p[1], p[2]).norm();
  const double height = twice_area / length;
  const double lac = (c - a).norm();
  const double lbc = (c - b).norm();
  const double w = std::sqrt(spacing * spacing - 0.25 * h * h);
  const double d = w - spacing / std::sqrt(3.0);
  if (twice_area / (length + lac + lbc) <= d) return 0;
  auto left = [&](double y) { return (d * lac + xc * y) / height; };
  auto right = [&](double y) {
    return length - (d * lbc + (length - xc) * y) / height;
  };
  const double row_step = std::sqrt(3.0) / 2.0 * spacing;
  const double y0 = d + row_step;
  const double x0 =
      0.5 * (left(y0) + right(y0)) -
      0.5 * spacing * std::floor(std::max(0.0, right(y0) - left(y0)) / spacing);
  const double slack = 1e-9 * spacing;
  int64_t count = 0;
  for (int r = 0;; ++r) {
    const double y = d + (r + 1) * row_step;
    if (y > height) break;
    const int m_lo = static_cast<int>(std::floor(-x0 / spacing)) - 2;
    const int m_hi = static_cast<int>(std::ceil((length - x0) / spacing)) + 2;
    for (int m = m_lo; m <= m_hi; ++m) {
      const double x = x0 + (m + 0.5 * (r % 2)) * spacing;
      if (x >= left(y) - slack && x <= right(y) + slack) ++count;
    }
  }
  return count;
}

// Interior nodes the header's rule gives triangle t (no degenerate ones in
// the meshes tested): none for n < 3, the grid when it keeps it, else the
// lattice unless that is empty (none) or not smaller than the grid.
int64_t ExpectedInteriorCount(const TriangleMesh& mesh, int32_t t,
                              double spacing) {
  const int64_t grid = GridCount(GridN(mesh, t, spacing));
  if (grid == 0 || KeepsGrid(mesh, t, spacing)) return grid;
  const int64_t lattice = LatticePointCount(mesh, t, spacing);
  return lattice < grid ? lattice : grid;
}

// Expected node count from the placement rule, computed independently:
// vertex and edge nodes plus each triangle's expected interior.
int64_t ExpectedNodeCount(const TriangleMesh& mesh, double spacing) {
  int64_t count = VertexAndEdgeNodeCount(mesh, spacing);
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    count += ExpectedInteriorCount(mesh, t, spacing);
  }
  return count;
}

// The previous placement: the full barycentric grid on every triangle.
int64_t FullGridNodeCount(const TriangleMesh& mesh, double spacing) {
  int64_t count = VertexAndEdgeNodeCount(mesh, spacing);
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    count += GridCount(GridN(mesh, t, spacing));
  }
  return count;
}

// The interior nodes listed for triangle t: ids from `first` on, the count
// of vertex and edge nodes (VertexAndEdgeNodeCount).
std::vector<int32_t> InteriorNodesOf(const Structure& s, int32_t t,
                                     int64_t first) {
  std::vector<int32_t> interior;
  for (int32_t id : NodesOf(s, t)) {
    if (id >= first) interior.push_back(id);
  }
  return interior;
}

// Total area and total (unique) edge length.
double Area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    area += 0.5 * TriangleCross(mesh.Corner(t, 0), mesh.Corner(t, 1),
                                mesh.Corner(t, 2))
                      .norm();
  }
  return area;
}
double EdgeLength(const TriangleMesh& mesh) {
  double length = 0.0;
  for (const auto& [a, b] : UniqueEdges(mesh)) {
    length += (mesh.vertices[a] - mesh.vertices[b]).norm();
  }
  return length;
}

// One triangle (0, 0, 0), (length, 0, 0), (apex_x, height, 0).
TriangleMesh Sliver(double length, double height, double apex_x) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(length, 0, 0), Vec3(apex_x, height, 0)};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

// The bundled closed stern section (40 m block, 5882 triangles), loaded with
// the default options.
const TriangleMesh& SternSection() {
  static const TriangleMesh mesh =
      LoadMesh(std::string(COVERWALK_TEST_DATA_DIR) +
                   "/stern_section_twin_nozzle_vesseljs.stl",
               MeshLoadOptions())
          .mesh;
  return mesh;
}

// A long thin triangle: 12 m by 0.3 m.
TriangleMesh LongThinTriangle() {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(12, 0, 0), Vec3(5, 0.3, 0.1)};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

// Triangles of very different sizes and shapes sharing edges: a fan from an
// off-centre point to an irregular polygon, closed by a second, sliver-rich
// fan below it.
TriangleMesh MixedSizeMesh() {
  TriangleMesh mesh;
  mesh.vertices.push_back(Vec3(0.3, -0.2, 0.4));  // apex
  const double angles[] = {0.0, 0.05, 0.4, 1.3, 1.35, 2.9, 3.3, 4.6, 5.5, 6.1};
  const double radii[] = {4.0, 3.5, 1.0, 6.0, 5.8, 2.0, 7.5, 3.0, 0.8, 5.0};
  const int n = 10;
  for (int i = 0; i < n; ++i) {
    mesh.vertices.push_back(Vec3(radii[i] * std::cos(angles[i]),
                                 radii[i] * std::sin(angles[i]), 0.0));
  }
  for (int i = 0; i < n; ++i) {
    mesh.triangles.push_back({0, 1 + i, 1 + (i + 1) % n});
  }
  const int32_t below = mesh.num_vertices();
  mesh.vertices.push_back(Vec3(-0.5, 0.7, -2.0));
  for (int i = 0; i < n; ++i) {
    mesh.triangles.push_back({below, 1 + (i + 1) % n, 1 + i});
  }
  return mesh;
}

// Two triangles making the unit square, sharing the diagonal (0, 2).
TriangleMesh UnitSquare() {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

TEST(Structure, SphereAtZeroSpacingHas482NodesOn960Triangles) {
  const TriangleMesh sphere = MakeUvSphere(UvSphereOptions());
  const Structure s = Build(sphere, 0.0);
  ASSERT_EQ(sphere.num_triangles(), 960);
  EXPECT_EQ(s.size(), 482);
  ASSERT_EQ(s.triangle_node_offsets.size(), 961u);
  for (int32_t t = 0; t < sphere.num_triangles(); ++t) {
    const std::vector<int32_t> ids = NodesOf(s, t);
    ASSERT_EQ(ids.size(), 3u);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(s.nodes[ids[c]].position, sphere.Corner(t, c));
    }
  }
}

TEST(Structure, CubesAtZeroSpacingHave84NodesOn144Triangles) {
  const TriangleMesh cubes = MakeRandomCubes(RandomCubesOptions());
  const Structure s = Build(cubes, 0.0);
  EXPECT_EQ(cubes.num_triangles(), 144);
  EXPECT_EQ(s.size(), 84);
  EXPECT_EQ(s.triangle_node_ids.size(), 3u * 144u);
}

TEST(Structure, ZeroSpacingPlacesNodesAtTheVerticesOfInspectedTrianglesOnly) {
  TriangleMesh mesh = UnitSquare();
  mesh.vertices.push_back(Vec3(5, 5, 5));  // used by no triangle
  const Structure all = Build(mesh, 0.0);
  EXPECT_EQ(all.size(), 4);
  // Triangle 1 obstacle-only: vertex 3 belongs to no inspected triangle.
  const Structure one = Build(mesh, 0.0, {1, 0});
  ASSERT_EQ(one.size(), 3);
  for (int v = 0; v < 3; ++v)
    EXPECT_EQ(one.nodes[v].position, mesh.vertices[v]);
}

TEST(Structure, NodeCountIsVerticesPlusEdgeNodesPlusGridOrLatticeInteriors) {
  const TriangleMesh sphere = MakeUvSphere(UvSphereOptions());
  const TriangleMesh cubes = MakeRandomCubes(RandomCubesOptions());
  const TriangleMesh tubes = MakeInterwovenTubes(InterwovenTubesOptions());
  for (double spacing : {0.5, 0.3, 0.17}) {
    EXPECT_EQ(Build(sphere, spacing).size(),
              ExpectedNodeCount(sphere, spacing));
    EXPECT_EQ(Build(cubes, spacing).size(), ExpectedNodeCount(cubes, spacing));
    EXPECT_EQ(Build(tubes, spacing).size(), ExpectedNodeCount(tubes, spacing));
    EXPECT_EQ(Build(MixedSizeMesh(), spacing).size(),
              ExpectedNodeCount(MixedSizeMesh(), spacing));
  }
  // At 0.5 m no triangle of the three procedural structures is thin enough
  // to leave the grid: the counts of the full grid, 3122, 300 and 4736.
  EXPECT_EQ(Build(sphere, 0.5).size(), FullGridNodeCount(sphere, 0.5));
  EXPECT_EQ(Build(sphere, 0.5).size(), 3122);
  EXPECT_EQ(Build(cubes, 0.5).size(), FullGridNodeCount(cubes, 0.5));
  EXPECT_EQ(Build(tubes, 0.5).size(), FullGridNodeCount(tubes, 0.5));
  EXPECT_EQ(Build(tubes, 0.5).size(), 4736);
  // Unit cubes at 0.5 m: 14 vertices, 12 cube edges of 1 m and 24 face
  // diagonals of 0.71 m with one midpoint each, no interior: 50 a cube.
  EXPECT_EQ(Build(cubes, 0.5).size(), 6 * 50);
}

TEST(Structure, NoTriangleGetsMoreInteriorNodesThanItsBarycentricGrid) {
  struct Case {
    const char* name;
    TriangleMesh mesh;
  };
  const std::vector<Case> cases = {
      {"sphere", MakeUvSphere(UvSphereOptions())},
      {"tubes", MakeInterwovenTubes(InterwovenTubesOptions())},
      {"mixed", MixedSizeMesh()},
      {"stern", SternSection()},
  };
  for (const Case& c : cases) {
    for (double spacing : {0.5, 0.3}) {
      const Structure s = Build(c.mesh, spacing);
      const int64_t first = VertexAndEdgeNodeCount(c.mesh, spacing);
      int grid_triangles = 0;
      for (int32_t t = 0; t < c.mesh.num_triangles(); ++t) {
        const int64_t n = GridN(c.mesh, t, spacing);
        const std::vector<int32_t> interior = InteriorNodesOf(s, t, first);
        ASSERT_LE(static_cast<int64_t>(interior.size()), GridCount(n))
            << c.name << " triangle " << t << " at " << spacing;
        if (!KeepsGrid(c.mesh, t, spacing) || n < 3) continue;
        // A kept grid is the previous placement, node for node.
        ++grid_triangles;
        ASSERT_EQ(static_cast<int64_t>(interior.size()), GridCount(n));
        // Weights as the header writes them, i/n computed as i * (1/n).
        const double inv = 1.0 / static_cast<double>(n);
        size_t k = 0;
        for (int64_t i = 1; i <= n - 2; ++i) {
          for (int64_t j = 1; i + j <= n - 1; ++j) {
            const double wi = static_cast<double>(i) * inv;
            const double wj = static_cast<double>(j) * inv;
            EXPECT_EQ(s.nodes[interior[k++]].position,
                      (1.0 - wi - wj) * c.mesh.Corner(t, 0) +
                          wi * c.mesh.Corner(t, 1) + wj * c.mesh.Corner(t, 2));
          }
        }
      }
      EXPECT_GT(grid_triangles, 0) << c.name << " at " << spacing;
    }
  }
}

TEST(Structure, TrianglesSharingAnEdgeShareItsNodes) {
  // Sides n_e = ceil(1 / 0.3) = 4, diagonal ceil(1.414 / 0.3) = 5, so each
  // triangle has a 5-grid: 6 interior nodes. 4 + 4 * 3 + 4 + 2 * 6 = 32.
  const TriangleMesh square = UnitSquare();
  const Structure s = Build(square, 0.3);
  EXPECT_EQ(s.size(), 32);
  const std::vector<int32_t> t0 = NodesOf(s, 0);
  const std::vector<int32_t> t1 = NodesOf(s, 1);
  EXPECT_EQ(t0.size(), 3u + 3u + 3u + 4u + 6u);
  EXPECT_EQ(t1.size(), t0.size());
  std::vector<int32_t> shared;
  std::vector<int32_t> a = t0, b = t1;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(),
                        std::back_inserter(shared));
  // The diagonal's two vertices and its four inner nodes, on the diagonal.
  ASSERT_EQ(shared.size(), 6u);
  for (int32_t id : shared) {
    const Vec3& p = s.nodes[id].position;
    EXPECT_NEAR(p.x(), p.y(), 1e-12);
  }
  // The inner diagonal nodes split it into 5 equal parts.
  std::vector<double> along;
  for (int32_t id : shared) along.push_back(s.nodes[id].position.x());
  std::sort(along.begin(), along.end());
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(along[k], k / 5.0, 1e-12);
}

TEST(Structure, EveryPointOfEveryTriangleIsWithinSpacingOfANode) {
  UvSphereOptions sphere;
  const TriangleMesh sphere_mesh = MakeUvSphere(sphere);
  const TriangleMesh cubes = MakeRandomCubes(RandomCubesOptions());
  const TriangleMesh tubes = MakeInterwovenTubes(InterwovenTubesOptions());
  struct Case {
    const char* name;
    TriangleMesh mesh;
    double spacing;
  };
  const std::vector<Case> cases = {
      {"sphere", sphere_mesh, 0.5},
      {"sphere", sphere_mesh, 0.3},
      {"sphere", sphere_mesh, 2.0},
      {"cubes", cubes, 0.5},
      {"cubes", cubes, 0.3},
      {"cubes", cubes, 0.25},
      {"tubes", tubes, 0.5},
      {"long thin", LongThinTriangle(), 0.5},
      {"long thin", LongThinTriangle(), 0.07},
      {"mixed", MixedSizeMesh(), 0.5},
      {"mixed", MixedSizeMesh(), 1.3},
      {"mixed", MixedSizeMesh(), 0.17},
      // Slivers: no interior nodes, and lattice interiors.
      {"40 x 0.02 sliver", Sliver(40.0, 0.02, 13.0), 0.5},
      {"40 x 0.02 right sliver", Sliver(40.0, 0.02, 0.0), 0.5},
      {"40 x 2 sliver", Sliver(40.0, 2.0, 13.0), 0.5},
      {"40 x 2 sliver", Sliver(40.0, 2.0, 13.0), 0.3},
      {"40 x 1.3 right sliver", Sliver(40.0, 1.3, 0.0), 0.5},
      {"20 x 4 triangle", Sliver(20.0, 4.0, 19.0), 0.5},
      {"8 x 0.9 sliver", Sliver(8.0, 0.9, 4.0), 0.5},
  };
  for (const Case& c : cases) {
    EXPECT_LE(WorstGapRatio(c.mesh, c.spacing), 1.0)
        << c.name << " at spacing " << c.spacing;
  }
  // The stern section: every thin triangle (height below 1/20 of the
  // longest edge: its slivers, up to 40 m long) and every 8th other one.
  const TriangleMesh& stern = SternSection();
  const Structure s = Build(stern, 0.5);
  int slivers = 0;
  double worst = 0.0;
  for (int32_t t = 0; t < stern.num_triangles(); ++t) {
    const Vec3& a = stern.Corner(t, 0);
    const Vec3& b = stern.Corner(t, 1);
    const Vec3& c = stern.Corner(t, 2);
    const double longest =
        std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const bool thin = TriangleCross(a, b, c).norm() / longest < longest / 20;
    if (!thin && t % 8 != 0) continue;
    slivers += thin;
    worst = std::max(worst, WorstGapOnTriangle(stern, s, t, 0.5) / 0.5);
  }
  EXPECT_GT(slivers, 1000);
  EXPECT_LE(worst, 1.0);
}

TEST(Structure, RandomTrianglesAreCoveredWithinSpacing) {
  std::mt19937_64 rng(7);
  auto u = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  double worst = 0.0;
  for (int it = 0; it < 300; ++it) {
    TriangleMesh mesh;
    const double scale = 0.3 + 6.0 * u();
    mesh.vertices = {Vec3::Zero(), Vec3(scale, 0, 0),
                     Vec3(scale * (3.0 * u() - 1.0), scale * u(), scale * u())};
    mesh.triangles = {{0, 1, 2}};
    worst = std::max(worst, WorstGapRatio(mesh, 1.0));
  }
  EXPECT_LE(worst, 1.0);
}

TEST(Structure, NoTwoNodesCoincide) {
  const TriangleMesh sphere = MakeUvSphere(UvSphereOptions());
  const TriangleMesh cubes = MakeRandomCubes(RandomCubesOptions());
  const TriangleMesh tubes = MakeInterwovenTubes(InterwovenTubesOptions());
  for (double spacing : {0.0, 0.5, 0.2}) {
    EXPECT_GT(MinPairwiseDistance(Build(sphere, spacing)), 1e-6) << spacing;
    EXPECT_GT(MinPairwiseDistance(Build(cubes, spacing)), 1e-6) << spacing;
    EXPECT_GT(MinPairwiseDistance(Build(tubes, spacing)), 1e-6) << spacing;
    EXPECT_GT(MinPairwiseDistance(Build(MixedSizeMesh(), spacing)), 1e-6)
        << spacing;
  }
}

TEST(Structure, InteriorNodesLieStrictlyInsideTheirTriangle) {
  const TriangleMesh mesh = MixedSizeMesh();
  const double spacing = 0.4;
  const Structure s = Build(mesh, spacing);
  std::vector<int> lists(s.size(), 0);
  for (int32_t id : s.triangle_node_ids) ++lists[id];
  int interior = 0;
  for (int32_t id = 0; id < s.size(); ++id) {
    if (lists[id] != 1) continue;  // vertex or shared edge node
    const int32_t t = s.nodes[id].triangle;
    const Vec3& a = mesh.Corner(t, 0);
    const Vec3& b = mesh.Corner(t, 1);
    const Vec3& c = mesh.Corner(t, 2);
    const Vec3& p = s.nodes[id].position;
    // Barycentric coordinates, all > 0; distance to the plane ~ 0.
    const Vec3 n = TriangleCross(a, b, c);
    const double area2 = n.squaredNorm();
    const double wa = TriangleCross(p, b, c).dot(n) / area2;
    const double wb = TriangleCross(a, p, c).dot(n) / area2;
    const double wc = TriangleCross(a, b, p).dot(n) / area2;
    EXPECT_GT(wa, 1e-9);
    EXPECT_GT(wb, 1e-9);
    EXPECT_GT(wc, 1e-9);
    EXPECT_NEAR(wa + wb + wc, 1.0, 1e-12);
    EXPECT_NEAR((p - a).dot(n.normalized()), 0.0, 1e-12);
    EXPECT_GT(
        std::min({PointSegmentDistance(p, a, b), PointSegmentDistance(p, b, c),
                  PointSegmentDistance(p, c, a)}),
        1e-6);
    ++interior;
  }
  EXPECT_GT(interior, 100);  // the closed mixed mesh: only interiors are single
}

TEST(Structure, NodeNormalsAreUnitAndPointOutwardOnTheSphere) {
  UvSphereOptions options;
  options.center = Vec3(1, -2, 3);
  const TriangleMesh sphere = MakeUvSphere(options);
  for (double spacing : {0.0, 0.5}) {
    const Structure s = Build(sphere, spacing);
    for (const StructureNode& node : s.nodes) {
      EXPECT_NEAR(node.normal.norm(), 1.0, 1e-12);
      const Vec3 radial = (node.position - options.center).normalized();
      EXPECT_GT(node.normal.dot(radial), std::cos(DegToRad(10.0)));
    }
  }
}

TEST(Structure, EdgeAndVertexNormalsAreAreaWeightedMeansOfIncidentTriangles) {
  // A hinge: triangle 0 in z = 0 (area 2), triangle 1 folded up (area 0.5).
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0),
                   Vec3(2, 0, 0.5)};
  mesh.triangles = {{0, 1, 2}, {0, 3, 1}};
  const Structure s = Build(mesh, 0.5);
  const Vec3 expected =
      (TriangleCross(mesh.vertices[0], mesh.vertices[1], mesh.vertices[2]) +
       TriangleCross(mesh.vertices[0], mesh.vertices[3], mesh.vertices[1]))
          .normalized();
  const std::vector<int32_t> t0 = NodesOf(s, 0);
  const std::vector<int32_t> t1 = NodesOf(s, 1);
  int shared = 0;
  for (int32_t id : t0) {
    if (std::find(t1.begin(), t1.end(), id) == t1.end()) {
      // On triangle 0 only: its own normal (vertex 2, its edges, interior).
      EXPECT_NEAR((s.nodes[id].normal - Vec3::UnitZ()).norm(), 0.0, 1e-12);
      continue;
    }
    ++shared;  // on the hinge edge (0, 1), vertices included
    EXPECT_NEAR((s.nodes[id].normal - expected).norm(), 0.0, 1e-12);
    EXPECT_EQ(s.nodes[id].triangle, 0);
  }
  EXPECT_EQ(shared, 5);  // 2 m at 0.5 m: 4 segments, 5 nodes
}

TEST(Structure, CancellingNormalsFallBackToAnIncidentTriangleNormal) {
  // A two-sided plate: the same triangle twice with opposite windings.
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 1}};
  const Structure s = Build(mesh, 0.0);
  ASSERT_EQ(s.size(), 3);
  for (const StructureNode& node : s.nodes) {
    EXPECT_NEAR(node.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::abs(node.normal.z()), 1.0, 1e-12);
  }
}

TEST(Structure, NodeTriangleIsTheLowestIndexInspectedTriangleListingIt) {
  const TriangleMesh mesh = MakeUvSphere(UvSphereOptions());
  std::vector<uint8_t> inspect(mesh.num_triangles(), 1);
  for (int32_t t = 0; t < mesh.num_triangles(); t += 3) inspect[t] = 0;
  const Structure s = Build(mesh, 0.4, inspect);
  std::vector<int32_t> lowest(s.size(), std::numeric_limits<int32_t>::max());
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    for (int32_t id : NodesOf(s, t)) lowest[id] = std::min(lowest[id], t);
  }
  for (int32_t id = 0; id < s.size(); ++id) {
    ASSERT_LT(lowest[id], mesh.num_triangles())
        << "node " << id << " in no list";
    EXPECT_EQ(s.nodes[id].triangle, lowest[id]);
    EXPECT_TRUE(inspect[s.nodes[id].triangle]);
  }
}

TEST(Structure, EveryListedNodeLiesOnItsTriangleAndListsHaveNoRepeats) {
  const TriangleMesh mesh = MixedSizeMesh();
  const Structure s = Build(mesh, 0.35);
  ASSERT_EQ(s.triangle_node_offsets.size(), mesh.triangles.size() + 1);
  EXPECT_EQ(s.triangle_node_offsets.front(), 0);
  EXPECT_EQ(static_cast<size_t>(s.triangle_node_offsets.back()),
            s.triangle_node_ids.size());
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    std::vector<int32_t> ids = NodesOf(s, t);
    const Vec3 n = mesh.TriangleNormal(t);
    for (int32_t id : ids) {
      ASSERT_GE(id, 0);
      ASSERT_LT(id, s.size());
      EXPECT_NEAR((s.nodes[id].position - mesh.Corner(t, 0)).dot(n), 0.0,
                  1e-12);
    }
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
  }
}

TEST(Structure, ObstacleTrianglesCarryNoNodes) {
  const TriangleMesh square = UnitSquare();
  const Structure s = Build(square, 0.3, {1, 0});
  EXPECT_EQ(s.triangle_node_offsets[1], s.triangle_node_offsets[2]);
  // Triangle 0 alone: 3 vertices, sides 3 + 3 inner nodes, diagonal 4, 6
  // interior. Vertex 3 (obstacle only) is not a node.
  EXPECT_EQ(s.size(), 3 + 3 + 3 + 4 + 6);
  for (const StructureNode& node : s.nodes) {
    EXPECT_EQ(node.triangle, 0);
    EXPECT_NE(node.position, square.vertices[3]);
    // On triangle 0 (x >= y), never strictly inside the obstacle.
    EXPECT_GE(node.position.x() - node.position.y(), -1e-12);
  }

  // Cubes with the first cube obstacle-only: no node on it.
  const TriangleMesh cubes = MakeRandomCubes(RandomCubesOptions());
  std::vector<uint8_t> inspect(cubes.num_triangles(), 1);
  std::fill(inspect.begin(), inspect.begin() + 24, 0);
  const Structure c = Build(cubes, 0.25, inspect);
  EXPECT_EQ(c.size(), Build(cubes, 0.25).size() * 5 / 6);
  Aabb first;
  for (int v = 0; v < 14; ++v) first.Extend(cubes.vertices[v]);
  for (int32_t t = 0; t < 24; ++t) {
    EXPECT_EQ(c.triangle_node_offsets[t], c.triangle_node_offsets[t + 1]);
  }
  for (const StructureNode& node : c.nodes) {
    EXPECT_FALSE(first.Grown(1e-9).Contains(node.position));
    EXPECT_GE(node.triangle, 24);
  }
}

TEST(Structure, EmptyMaskInspectsEveryTriangle) {
  const TriangleMesh mesh = MixedSizeMesh();
  const Structure empty = Build(mesh, 0.5);
  const Structure ones =
      Build(mesh, 0.5, std::vector<uint8_t>(mesh.num_triangles(), 1));
  ASSERT_EQ(empty.size(), ones.size());
  EXPECT_EQ(empty.triangle_node_ids, ones.triangle_node_ids);
  for (int32_t i = 0; i < empty.size(); ++i) {
    EXPECT_EQ(empty.nodes[i].position, ones.nodes[i].position);
  }
}

TEST(Structure, OrderIsVerticesThenEdgesThenInteriorsAndDeterministic) {
  const TriangleMesh mesh = MakeUvSphere(UvSphereOptions());
  const Structure a = Build(mesh, 0.45);
  const Structure b = Build(mesh, 0.45);
  ASSERT_EQ(a.size(), b.size());
  for (int32_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.nodes[i].position, b.nodes[i].position);
    EXPECT_EQ(a.nodes[i].normal, b.nodes[i].normal);
    EXPECT_EQ(a.nodes[i].triangle, b.nodes[i].triangle);
  }
  EXPECT_EQ(a.triangle_node_ids, b.triangle_node_ids);
  // Every vertex is used: the first 482 nodes are the vertices in order.
  for (int32_t v = 0; v < mesh.num_vertices(); ++v) {
    EXPECT_EQ(a.nodes[v].position, mesh.vertices[v]);
  }
  // Interior nodes (in one list only on a closed mesh) come after all edge
  // nodes (in two lists), grouped by ascending triangle.
  std::vector<int> lists(a.size(), 0);
  for (int32_t id : a.triangle_node_ids) ++lists[id];
  int32_t first_interior = a.size();
  for (int32_t i = 0; i < a.size(); ++i) {
    if (lists[i] == 1) {
      first_interior = i;
      break;
    }
  }
  ASSERT_LT(first_interior, a.size());
  for (int32_t i = first_interior; i < a.size(); ++i) {
    EXPECT_EQ(lists[i], 1);
    if (i > first_interior) {
      EXPECT_GE(a.nodes[i].triangle, a.nodes[i - 1].triangle);
    }
  }
  for (int32_t i = mesh.num_vertices(); i < first_interior; ++i) {
    EXPECT_EQ(lists[i], 2);
  }
}

TEST(Structure, LargeShipSizedMeshBuildsHundredsOfThousandsOfNodes) {
  // 60k triangles: a sphere of radius 40 m, about 0.8 m triangles at 0.5 m.
  UvSphereOptions options;
  options.radius = 40.0;
  options.segments = 300;
  options.rings = 100;
  const TriangleMesh mesh = MakeUvSphere(options);
  ASSERT_EQ(mesh.num_triangles(), 60000);
  const Structure s = Build(mesh, 0.5);
  EXPECT_EQ(s.size(), ExpectedNodeCount(mesh, 0.5));
  EXPECT_GT(s.size(), 100000);
  // The pole fans' slivers need no interior node: 219602 instead of 228002.
  EXPECT_LT(s.size(), FullGridNodeCount(mesh, 0.5));
}

TEST(Structure, SliverTriangleGetsNodesInProportionToItsAreaNotItsLength) {
  const double spacing = 0.5;
  // 40 m x 0.02 m (0.4 m^2): the grid had n = 80, 3081 interior nodes. Now
  // the edge nodes cover it (its inradius, 0.01 m, is far below the lattice
  // depth): 3 vertices + 79 + 26 + 54 edge nodes, none inside.
  const TriangleMesh thin = Sliver(40.0, 0.02, 13.0);
  const Structure s = Build(thin, spacing);
  EXPECT_EQ(GridCount(GridN(thin, 0, spacing)), 3081);
  EXPECT_EQ(s.size(), VertexAndEdgeNodeCount(thin, spacing));
  EXPECT_EQ(s.size(), 3 + 79 + 26 + 54);
  EXPECT_LE(s.size(), 3 + 2 * 40.0 / spacing);
  EXPECT_TRUE(
      InteriorNodesOf(s, 0, VertexAndEdgeNodeCount(thin, spacing)).empty());
  EXPECT_LE(WorstGapOnTriangle(thin, s, 0, spacing), spacing);

  // 40 m x 2 m (40 m^2, 160 spacing^2): a lattice of side 0.5 m in the
  // part deeper than 0.14 m, 101 nodes, against 3081 for the grid.
  const TriangleMesh wide = Sliver(40.0, 2.0, 13.0);
  const Structure t = Build(wide, spacing);
  const int64_t interior = static_cast<int64_t>(
      InteriorNodesOf(t, 0, VertexAndEdgeNodeCount(wide, spacing)).size());
  EXPECT_EQ(interior, LatticePointCount(wide, 0, spacing));
  EXPECT_GT(interior, 0);
  EXPECT_LE(interior, 40.0 / (spacing * spacing));
  EXPECT_LE(WorstGapOnTriangle(wide, t, 0, spacing), spacing);
}

TEST(Structure, LatticeInteriorNodesAreSpacingApartAndAwayFromTheEdges) {
  // A 20 m x 4 m triangle at 0.5 m: the grid (n = 40, 741 nodes) is more
  // than 2 area / spacing^2 = 320, so the interior is the lattice (139).
  const double spacing = 0.5;
  const TriangleMesh mesh = Sliver(20.0, 4.0, 19.0);
  ASSERT_FALSE(KeepsGrid(mesh, 0, spacing));
  const Structure s = Build(mesh, spacing);
  const std::vector<int32_t> interior =
      InteriorNodesOf(s, 0, VertexAndEdgeNodeCount(mesh, spacing));
  ASSERT_GT(interior.size(), 100u);
  EXPECT_LT(interior.size(), 741u);
  // Rows parallel to the longest edge (the x axis), spacing apart in x
  // within a row, sqrt(3)/2 spacing between rows.
  double closest = std::numeric_limits<double>::infinity();
  std::set<int64_t> rows;
  for (size_t a = 0; a < interior.size(); ++a) {
    const Vec3& p = s.nodes[interior[a]].position;
    // Depth >= w - spacing / sqrt(3) >= (sqrt(3)/2 - 1/sqrt(3)) spacing.
    EXPECT_GE(
        std::min({PointSegmentDistance(p, mesh.vertices[0], mesh.vertices[1]),
                  PointSegmentDistance(p, mesh.vertices[1], mesh.vertices[2]),
                  PointSegmentDistance(p, mesh.vertices[2], mesh.vertices[0])}),
        0.288 * spacing);
    const double row = p.y() / (std::sqrt(3.0) / 2.0 * spacing);  // rows
    rows.insert(std::llround(row * 1e6));
    for (size_t b = a + 1; b < interior.size(); ++b) {
      closest = std::min(closest, (s.nodes[interior[b]].position - p).norm());
    }
  }
  EXPECT_NEAR(closest, spacing, 1e-9);
  // Rows sit at depth + r sqrt(3)/2 spacing: all share one fractional part.
  std::set<int64_t> fractions;
  for (int64_t r : rows) fractions.insert(((r % 1000000) + 1000000) % 1000000);
  EXPECT_LE(fractions.size(), 2u);  // rounding at the 1e-6 boundary
  EXPECT_LE(WorstGapOnTriangle(mesh, s, 0, spacing), spacing);
}

TEST(Structure, NodeCountScalesWithAreaOnRealMesh) {
  // The bundled stern section at 0.5 m: 11530 m^2 of surface (46120
  // spacing^2), 25578 m of edges. The full grid gave 650855 nodes (its 40 m
  // slivers alone hundreds of thousands); measured now: 83239 = 2939
  // vertices + 47114 edge nodes + 33186 interior nodes (0.72 per
  // spacing^2). The edge nodes are fixed by the shared-edge rule.
  const TriangleMesh& mesh = SternSection();
  ASSERT_EQ(mesh.num_triangles(), 5882);
  const double spacing = 0.5;
  const Structure s = Build(mesh, spacing);
  const double area = Area(mesh);
  const double edge_length = EdgeLength(mesh);
  const int64_t boundary = VertexAndEdgeNodeCount(mesh, spacing);
  const int64_t interior = s.size() - boundary;
  EXPECT_EQ(FullGridNodeCount(mesh, spacing), 650855);
  EXPECT_EQ(s.size(), ExpectedNodeCount(mesh, spacing));
  // Bound: vertex nodes + edge nodes (each edge has ceil(L_e / s) - 1 <
  // L_e / s) + interior nodes, at most 2 area / s^2 on a grid triangle by
  // the rule and about 1.15 (area at depth) / s^2 on a lattice triangle.
  EXPECT_LE(interior, 2.0 * area / (spacing * spacing));
  std::set<int32_t> used;
  for (const Triangle& tri : mesh.triangles)
    used.insert(tri.begin(), tri.end());
  const double vertices = static_cast<double>(used.size());
  EXPECT_LE(s.size(), vertices + edge_length / spacing +
                          2.0 * area / (spacing * spacing));
  EXPECT_LT(s.size(), 100000);
}

TEST(Structure, InvalidOptionsThrowInputErrorNamingSpacing) {
  const TriangleMesh square = UnitSquare();
  for (double bad : {-0.1, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    StructureOptions options;
    options.spacing = bad;
    std::string error;
    EXPECT_FALSE(options.IsValid(&error));
    EXPECT_NE(error.find("spacing"), std::string::npos) << error;
    EXPECT_NE(error.find(">= 0"), std::string::npos) << error;
    EXPECT_THROW(BuildStructure(square, {}, options), InputError);
  }
  StructureOptions ok;
  EXPECT_TRUE(ok.IsValid(nullptr));
  try {
    BuildStructure(square, {1, 1, 1}, ok);
    FAIL() << "a 3-entry mask on 2 triangles was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inspect"), std::string::npos);
  }
  TriangleMesh broken = square;
  broken.triangles.push_back({0, 1, 7});
  EXPECT_THROW(Build(broken, 0.5), InputError);
}

TEST(Structure, SpacingThatWouldOverflowNodeIdsThrowsInputError) {
  const TriangleMesh sphere = MakeUvSphere(UvSphereOptions());
  EXPECT_THROW(Build(sphere, 1e-9), InputError);
}

}  // namespace
}  // namespace coverwalk
