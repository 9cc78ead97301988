// CleanMesh, WeldVertices and ComputeTopology on small hand-made meshes.
#include "core/mesh_cleaning.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/mesh_topology.h"

namespace coverwalk {
namespace {

// Tetrahedron, outward CCW.
TriangleMesh Tetrahedron() {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

// Every corner its own vertex, as an STL file gives them.
TriangleMesh AsSoup(const TriangleMesh& mesh) {
  TriangleMesh soup;
  for (const Triangle& tri : mesh.triangles) {
    const int32_t base = soup.num_vertices();
    for (int32_t v : tri) soup.vertices.push_back(mesh.vertices[v]);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  return soup;
}

// ---------------------------------------------------------------- topology

TEST(MeshTopology, TetrahedronIsClosedWithSixManifoldEdgesAndOnePart) {
  const MeshTopologyReport report = ComputeTopology(Tetrahedron());
  EXPECT_EQ(report.edges, 6);
  EXPECT_EQ(report.manifold_edges, 6);
  EXPECT_EQ(report.boundary_edges, 0);
  EXPECT_EQ(report.non_manifold_edges, 0);
  EXPECT_EQ(report.parts, 1);
  EXPECT_TRUE(report.closed());
  EXPECT_EQ(report.bounds.min, Vec3(0, 0, 0));
  EXPECT_EQ(report.bounds.max, Vec3(1, 1, 1));
}

TEST(MeshTopology, TrianglePartsAreNumberedByLowestTriangleAndKnowIfClosed) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(5, 0, 0), Vec3(6, 0, 0), Vec3(5, 1, 0)};
  mesh.triangles = {{0, 1, 2}};  // part 0: one open triangle
  mesh.Append(Tetrahedron());    // part 1: closed
  mesh.Append(Tetrahedron());
  mesh.triangles.pop_back();  // part 2: a tetrahedron missing a face
  std::vector<uint8_t> closed;
  const std::vector<int32_t> parts = TriangleParts(mesh, &closed);
  const std::vector<int32_t> expected = {0, 1, 1, 1, 1, 2, 2, 2};
  EXPECT_EQ(parts, expected);
  EXPECT_EQ(closed, (std::vector<uint8_t>{0, 1, 0}));
  EXPECT_EQ(ComputeTopology(mesh).parts, 3);
}

TEST(MeshTopology, SingleTriangleHasThreeBoundaryEdgesAndIsOpen) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  mesh.triangles = {{0, 1, 2}};
  const MeshTopologyReport report = ComputeTopology(mesh);
  EXPECT_EQ(report.edges, 3);
  EXPECT_EQ(report.boundary_edges, 3);
  EXPECT_EQ(report.parts, 1);
  EXPECT_FALSE(report.closed());
}

TEST(MeshTopology, EdgeSharedByThreeTrianglesIsNonManifold) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0),
                   Vec3(0, 0, 1)};
  mesh.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const MeshTopologyReport report = ComputeTopology(mesh);
  EXPECT_EQ(report.edges, 7);
  EXPECT_EQ(report.non_manifold_edges, 1);
  EXPECT_EQ(report.boundary_edges, 6);
  EXPECT_EQ(report.manifold_edges, 0);
  EXPECT_FALSE(report.closed());
}

TEST(MeshTopology, DuplicatedTriangleMakesItsEdgesNonManifold) {
  TriangleMesh mesh = Tetrahedron();
  mesh.triangles.push_back({3, 2, 1});  // face {1, 2, 3} reversed
  const MeshTopologyReport report = ComputeTopology(mesh);
  EXPECT_EQ(report.edges, 6);
  EXPECT_EQ(report.non_manifold_edges, 3);
  EXPECT_EQ(report.manifold_edges, 3);
  EXPECT_FALSE(report.closed());
}

TEST(MeshTopology, TriangleWithARepeatedIndexAddsNoEdges) {
  TriangleMesh mesh = Tetrahedron();
  mesh.triangles.push_back({1, 2, 2});
  const MeshTopologyReport report = ComputeTopology(mesh);
  EXPECT_EQ(report.edges, 6);
  EXPECT_EQ(report.manifold_edges, 6);
  EXPECT_TRUE(report.closed());
}

TEST(MeshTopology, PartsAreComponentsBySharedVertexAndUnusedVerticesFormNone) {
  TriangleMesh mesh;
  // Two triangles touching at vertex 2 only (a bow tie), one apart, one
  // unused vertex.
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0),
                   Vec3(2, 1, 0), Vec3(2, 2, 0), Vec3(9, 9, 9),
                   Vec3(5, 0, 0), Vec3(6, 0, 0), Vec3(5, 1, 0)};
  mesh.triangles = {{6, 7, 8}, {0, 1, 2}, {2, 3, 4}};
  const MeshTopologyReport report = ComputeTopology(mesh);
  EXPECT_EQ(report.parts, 2);
  EXPECT_EQ(report.edges, 9);
  EXPECT_EQ(report.boundary_edges, 9);
  EXPECT_EQ(report.bounds.max, Vec3(6, 2, 0));  // the unused vertex is out
}

TEST(MeshTopology, EmptyMeshHasNothingAndIsNotClosed) {
  const MeshTopologyReport report = ComputeTopology(TriangleMesh());
  EXPECT_EQ(report.edges, 0);
  EXPECT_EQ(report.parts, 0);
  EXPECT_TRUE(report.bounds.IsEmpty());
  EXPECT_FALSE(report.closed());
  EXPECT_NE(report.OneLine().find("no bounds"), std::string::npos);
}

TEST(MeshTopology, OneLineStatesVerdictCountsAndBounds) {
  const std::string line = ComputeTopology(Tetrahedron()).OneLine();
  EXPECT_EQ(line,
            "closed: 6 edges (0 boundary, 6 manifold, 0 non-manifold), 1 part, "
            "bounds [0, 0, 0] .. [1, 1, 1] (size 1 x 1 x 1)");
}

// ----------------------------------------------------------------- welding

TEST(WeldVertices, ExactWeldRebuildsTheSharedCornersOfATriangleSoup) {
  const TriangleMesh soup = AsSoup(Tetrahedron());
  ASSERT_EQ(soup.num_vertices(), 12);
  int64_t welded = -1;
  const TriangleMesh mesh = WeldVertices(soup, 0.0, &welded);
  EXPECT_EQ(welded, 8);
  ASSERT_EQ(mesh.num_vertices(), 4);
  ASSERT_EQ(mesh.num_triangles(), 4);
  // Representatives in input order: first seen corners 0, 2, 1, then 3.
  EXPECT_EQ(mesh.vertices[0], Vec3(0, 0, 0));
  EXPECT_EQ(mesh.vertices[1], Vec3(0, 1, 0));
  EXPECT_EQ(mesh.vertices[2], Vec3(1, 0, 0));
  EXPECT_EQ(mesh.vertices[3], Vec3(0, 0, 1));
  EXPECT_TRUE(ComputeTopology(mesh).closed());
  EXPECT_FALSE(ComputeTopology(soup).closed());
}

TEST(WeldVertices, PositiveAndNegativeZeroWeld) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0.0, 1, 1), Vec3(-0.0, 1, 1), Vec3(1, 0, 0)};
  mesh.triangles = {{0, 1, 2}};
  int64_t welded = 0;
  EXPECT_EQ(WeldVertices(mesh, 0.0, &welded).num_vertices(), 2);
  EXPECT_EQ(welded, 1);
}

TEST(WeldVertices, ZeroToleranceKeepsVerticesThatDifferInTheLastBit) {
  TriangleMesh mesh;
  const double x = std::nextafter(1.0, 2.0);
  mesh.vertices = {Vec3(1, 0, 0), Vec3(x, 0, 0), Vec3(0, 1, 0)};
  mesh.triangles = {{0, 1, 2}};
  EXPECT_EQ(WeldVertices(mesh, 0.0, nullptr).num_vertices(), 3);
  EXPECT_EQ(WeldVertices(mesh, 1e-9, nullptr).num_vertices(), 2);
}

TEST(WeldVertices, ToleranceWeldKeepsTheRepresentativesPosition) {
  TriangleMesh mesh;
  // 0.625 apart, exactly (3-4-5 scaled by 1/8: no rounding anywhere).
  mesh.vertices = {Vec3(0, 0, 0), Vec3(0.375, 0.5, 0), Vec3(4, 0, 0)};
  mesh.triangles = {{0, 2, 1}};
  const TriangleMesh welded = WeldVertices(mesh, 0.625, nullptr);
  ASSERT_EQ(welded.num_vertices(), 2);
  EXPECT_EQ(welded.vertices[0], Vec3(0, 0, 0));
  EXPECT_EQ(welded.vertices[1], Vec3(4, 0, 0));
  EXPECT_EQ(welded.triangles[0], (Triangle{0, 1, 0}));
  // The tolerance is inclusive: just below it nothing welds.
  EXPECT_EQ(WeldVertices(mesh, 0.625 - 1e-12, nullptr).num_vertices(), 3);
}

TEST(WeldVertices, ToleranceWeldIsGreedyAndDoesNotChain) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(0.6, 0, 0), Vec3(1.2, 0, 0)};
  mesh.triangles = {{0, 1, 2}};
  // 0.6 joins 0; 1.2 is 1.2 from the representative 0: a new one.
  const TriangleMesh welded = WeldVertices(mesh, 1.0, nullptr);
  ASSERT_EQ(welded.num_vertices(), 2);
  EXPECT_EQ(welded.vertices[1], Vec3(1.2, 0, 0));
  EXPECT_EQ(welded.triangles[0], (Triangle{0, 0, 1}));
}

TEST(WeldVertices, ToleranceWeldJoinsTheNearestRepresentative) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1.2, 0, 0)};
  mesh.triangles = {{0, 1, 2}};
  // 1.2 is within 1.5 of both representatives and nearer to 2.
  const TriangleMesh welded = WeldVertices(mesh, 1.5, nullptr);
  ASSERT_EQ(welded.num_vertices(), 2);
  EXPECT_EQ(welded.triangles[0], (Triangle{0, 1, 1}));
}

// O(n^2) reference of the documented rule: in input order, join the nearest
// earlier representative within the tolerance (ties: the earlier), else
// become one.
std::vector<int32_t> ReferenceWeld(const std::vector<Vec3>& points,
                                   double tolerance) {
  std::vector<int32_t> representatives;
  std::vector<int32_t> out(points.size());
  for (size_t v = 0; v < points.size(); ++v) {
    int32_t best = -1;
    double best_distance = 0.0;
    for (size_t k = 0; k < representatives.size(); ++k) {
      const double d = (points[representatives[k]] - points[v]).norm();
      if (d <= tolerance && (best < 0 || d < best_distance)) {
        best = static_cast<int32_t>(k);
        best_distance = d;
      }
    }
    if (best < 0) {
      best = static_cast<int32_t>(representatives.size());
      representatives.push_back(static_cast<int32_t>(v));
    }
    out[v] = best;
  }
  return out;
}

TEST(WeldVertices, ToleranceWeldMatchesTheBruteForceRuleOnRandomClusters) {
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> centre(-3.0, 3.0);
    std::normal_distribution<double> jitter(0.0, 0.02);
    TriangleMesh mesh;
    for (int cluster = 0; cluster < 60; ++cluster) {
      const Vec3 c(centre(rng), centre(rng), centre(rng));
      for (int k = 0; k < 5; ++k) {
        mesh.vertices.push_back(c +
                                Vec3(jitter(rng), jitter(rng), jitter(rng)));
      }
    }
    for (int32_t v = 0; v + 2 < mesh.num_vertices(); v += 3) {
      mesh.triangles.push_back({v, v + 1, v + 2});
    }
    const double tolerance = 0.05;
    const std::vector<int32_t> expected =
        ReferenceWeld(mesh.vertices, tolerance);
    const TriangleMesh welded = WeldVertices(mesh, tolerance, nullptr);
    for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
      for (int corner = 0; corner < 3; ++corner) {
        ASSERT_EQ(welded.triangles[t][corner],
                  expected[mesh.triangles[t][corner]])
            << "seed " << seed << " triangle " << t;
      }
    }
  }
}

// ---------------------------------------------------------------- cleaning

TEST(MeshCleaning, CleanTetrahedronSoupComesOutWithFourVerticesAndNoChange) {
  MeshCleaningReport report;
  const TriangleMesh mesh =
      CleanMesh(AsSoup(Tetrahedron()), MeshCleaningOptions(), &report);
  EXPECT_EQ(report.input_vertices, 12);
  EXPECT_EQ(report.input_triangles, 4);
  EXPECT_EQ(report.welded_vertices, 8);
  EXPECT_EQ(report.degenerate_triangles, 0);
  EXPECT_EQ(report.duplicate_triangles, 0);
  EXPECT_EQ(report.unused_vertices, 0);
  EXPECT_EQ(report.output_vertices, 4);
  EXPECT_EQ(report.output_triangles, 4);
  EXPECT_TRUE(report.changed());  // welding is a change
  EXPECT_EQ(mesh.num_vertices(), 4);
  EXPECT_TRUE(ComputeTopology(mesh).closed());

  MeshCleaningReport again;
  CleanMesh(mesh, MeshCleaningOptions(), &again);
  EXPECT_FALSE(again.changed());
}

TEST(MeshCleaning, DropsTrianglesWithARepeatedIndexOrTinyArea) {
  TriangleMesh mesh = Tetrahedron();
  mesh.vertices.push_back(Vec3(2, 0, 0));  // 4: on the line of 0 and 1
  mesh.triangles.push_back({1, 1, 2});     // repeated index
  mesh.triangles.push_back({0, 1, 4});     // collinear: zero area
  mesh.vertices.push_back(Vec3(0, 1e-7, 0));
  mesh.triangles.push_back({0, 1, 5});  // area 5e-8 m^2
  MeshCleaningOptions options;
  options.min_triangle_area = 1e-6;
  MeshCleaningReport report;
  const TriangleMesh cleaned = CleanMesh(mesh, options, &report);
  EXPECT_EQ(report.degenerate_triangles, 3);
  EXPECT_EQ(report.unused_vertices, 2);
  EXPECT_EQ(cleaned.num_triangles(), 4);
  EXPECT_EQ(cleaned.num_vertices(), 4);
  EXPECT_TRUE(ComputeTopology(cleaned).closed());

  // With the minimum area at 0 (the default) the repeated index and the
  // exactly collinear triangle go; the 5e-8 m^2 sliver stays.
  options.min_triangle_area = 0.0;
  CleanMesh(mesh, options, &report);
  EXPECT_EQ(report.degenerate_triangles, 2);
}

TEST(MeshCleaning, WeldingCanMakeATriangleDegenerate) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0.001, 0),
                   Vec3(0, 1, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}};
  MeshCleaningOptions options;
  options.weld_tolerance = 0.01;
  MeshCleaningReport report;
  const TriangleMesh cleaned = CleanMesh(mesh, options, &report);
  EXPECT_EQ(report.welded_vertices, 1);
  EXPECT_EQ(report.degenerate_triangles, 1);
  ASSERT_EQ(cleaned.num_triangles(), 1);
  EXPECT_EQ(cleaned.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(cleaned.vertices[2], Vec3(0, 1, 0));
}

TEST(MeshCleaning, DropsDuplicatesInAnyOrientationKeepingTheFirst) {
  TriangleMesh mesh = Tetrahedron();
  // Face {1, 2, 3} gets a reversed copy in front of it; face {0, 1, 3} a
  // rotation, a reversal and a reversed rotation after it.
  mesh.triangles.insert(mesh.triangles.begin(), Triangle{3, 2, 1});
  mesh.triangles.push_back({1, 3, 0});
  mesh.triangles.push_back({0, 3, 1});
  mesh.triangles.push_back({3, 1, 0});
  MeshCleaningReport report;
  const TriangleMesh cleaned = CleanMesh(mesh, MeshCleaningOptions(), &report);
  EXPECT_EQ(report.duplicate_triangles, 4);
  EXPECT_EQ(report.degenerate_triangles, 0);
  ASSERT_EQ(cleaned.num_triangles(), 4);
  // The reversed copy {3, 2, 1} came first, so it is the one kept, in place.
  EXPECT_EQ(cleaned.triangles[0], (Triangle{3, 2, 1}));
  EXPECT_EQ(cleaned.triangles[1], (Triangle{0, 2, 1}));
  EXPECT_EQ(cleaned.triangles[2], (Triangle{0, 1, 3}));
  EXPECT_EQ(cleaned.triangles[3], (Triangle{0, 3, 2}));
}

TEST(MeshCleaning, CopyOfADegenerateTriangleCountsAsDegenerate) {
  TriangleMesh mesh = Tetrahedron();
  mesh.triangles.push_back({1, 1, 2});
  mesh.triangles.push_back({1, 1, 2});
  MeshCleaningReport report;
  CleanMesh(mesh, MeshCleaningOptions(), &report);
  EXPECT_EQ(report.degenerate_triangles, 2);
  EXPECT_EQ(report.duplicate_triangles, 0);
}

TEST(MeshCleaning, DropsUnusedVerticesAndKeepsOrderAndWinding) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(9, 9, 9), Vec3(0, 0, 0), Vec3(8, 8, 8),
                   Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  mesh.triangles = {{5, 3, 1}, {1, 3, 4}};
  MeshCleaningReport report;
  const TriangleMesh cleaned = CleanMesh(mesh, MeshCleaningOptions(), &report);
  EXPECT_EQ(report.unused_vertices, 2);
  EXPECT_EQ(report.output_vertices, 4);
  ASSERT_EQ(cleaned.num_vertices(), 4);
  EXPECT_EQ(cleaned.vertices[0], Vec3(0, 0, 0));
  EXPECT_EQ(cleaned.vertices[1], Vec3(1, 0, 0));
  EXPECT_EQ(cleaned.vertices[2], Vec3(0, 1, 0));
  EXPECT_EQ(cleaned.vertices[3], Vec3(0, 0, 1));
  EXPECT_EQ(cleaned.triangles[0], (Triangle{3, 1, 0}));
  EXPECT_EQ(cleaned.triangles[1], (Triangle{0, 1, 2}));
}

// A tetrahedron with a zero-thickness fin on edge {0, 1}: a triangle and its
// reverse. Both kept: edge {0, 1} has 4 uses. One kept: the mesh is open.
TriangleMesh TetrahedronWithFin() {
  TriangleMesh mesh = Tetrahedron();
  mesh.vertices.push_back(Vec3(0.5, -1, -1));
  mesh.triangles.push_back({0, 1, 4});
  mesh.triangles.push_back({1, 0, 4});
  return mesh;
}

TEST(MeshCleaning, KeepingOneTriangleOfAnOppositePairLeavesTheMeshOpen) {
  const TriangleMesh mesh = TetrahedronWithFin();
  const MeshTopologyReport raw = ComputeTopology(mesh);
  EXPECT_EQ(raw.non_manifold_edges, 1);
  EXPECT_EQ(raw.boundary_edges, 0);
  MeshCleaningReport report;
  const TriangleMesh cleaned = CleanMesh(mesh, MeshCleaningOptions(), &report);
  EXPECT_EQ(report.duplicate_triangles, 1);
  EXPECT_EQ(report.cancelled_triangles, 0);
  const MeshTopologyReport topology = ComputeTopology(cleaned);
  EXPECT_EQ(topology.boundary_edges, 2);
  EXPECT_EQ(topology.non_manifold_edges, 1);
}

TEST(MeshCleaning, CancellingOppositePairsRemovesAFinAndClosesTheMesh) {
  MeshCleaningOptions options;
  options.cancel_opposite_pairs = true;
  MeshCleaningReport report;
  const TriangleMesh cleaned =
      CleanMesh(TetrahedronWithFin(), options, &report);
  EXPECT_EQ(report.cancelled_triangles, 2);
  EXPECT_EQ(report.duplicate_triangles, 0);
  EXPECT_EQ(report.unused_vertices, 1);
  EXPECT_EQ(cleaned.num_triangles(), 4);
  EXPECT_TRUE(ComputeTopology(cleaned).closed());
}

TEST(MeshCleaning, CancellingOppositePairsKeepsTheFirstOfTheMajorityWinding) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  // Odd, even, even, even: one pair cancels, the first even one is kept and
  // the last is a duplicate.
  mesh.triangles = {{0, 2, 1}, {1, 2, 0}, {0, 1, 2}, {2, 0, 1}};
  MeshCleaningOptions options;
  options.cancel_opposite_pairs = true;
  MeshCleaningReport report;
  const TriangleMesh cleaned = CleanMesh(mesh, options, &report);
  EXPECT_EQ(report.cancelled_triangles, 2);
  EXPECT_EQ(report.duplicate_triangles, 1);
  ASSERT_EQ(cleaned.num_triangles(), 1);
  EXPECT_EQ(cleaned.triangles[0], (Triangle{1, 2, 0}));
}

TEST(MeshCleaning, CountsAddUpOnARandomSoupWithCopies) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coordinate(0, 4);
  TriangleMesh mesh;
  for (int v = 0; v < 300; ++v) {
    mesh.vertices.push_back(
        Vec3(coordinate(rng), coordinate(rng), coordinate(rng)));
  }
  std::uniform_int_distribution<int32_t> index(0, 299);
  for (int t = 0; t < 400; ++t) {
    mesh.triangles.push_back({index(rng), index(rng), index(rng)});
  }
  // Copies, reversed: duplicates (or opposite pairs) of the originals.
  for (int t = 0; t < 40; ++t) {
    const Triangle tri = mesh.triangles[t];
    mesh.triangles.push_back({tri[2], tri[1], tri[0]});
  }
  for (bool cancel : {false, true}) {
    MeshCleaningOptions options;
    options.cancel_opposite_pairs = cancel;
    MeshCleaningReport report;
    const TriangleMesh cleaned = CleanMesh(mesh, options, &report);
    EXPECT_GT(report.welded_vertices, 0);
    EXPECT_GT(report.degenerate_triangles, 0);
    EXPECT_GT(report.duplicate_triangles + report.cancelled_triangles, 0);
    EXPECT_EQ(report.output_vertices, report.input_vertices -
                                          report.welded_vertices -
                                          report.unused_vertices);
    EXPECT_EQ(report.output_triangles,
              report.input_triangles - report.degenerate_triangles -
                  report.duplicate_triangles - report.cancelled_triangles);
    EXPECT_EQ(cleaned.num_triangles(), report.output_triangles);
    EXPECT_EQ(cleaned.num_vertices(), report.output_vertices);
    // Deterministic: the same input gives the same output.
    const TriangleMesh again = CleanMesh(mesh, options, nullptr);
    EXPECT_EQ(again.triangles, cleaned.triangles);
    EXPECT_EQ(again.vertices, cleaned.vertices);
    // Idempotent: a cleaned mesh needs no more cleaning.
    MeshCleaningReport second;
    CleanMesh(cleaned, options, &second);
    EXPECT_FALSE(second.changed());
  }
}

TEST(MeshCleaning, OneLineReportsEveryCount) {
  TriangleMesh mesh = AsSoup(Tetrahedron());
  mesh.triangles.push_back({0, 0, 1});
  MeshCleaningReport report;
  CleanMesh(mesh, MeshCleaningOptions(), &report);
  EXPECT_EQ(report.OneLine(),
            "12 -> 4 vertices (8 welded, 0 unused), 5 -> 4 triangles "
            "(1 degenerate, 0 duplicate, 0 in cancelled opposite pairs)");
}

TEST(MeshCleaningOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(MeshCleaningOptions().IsValid(&error)) << error;
  EXPECT_TRUE(MeshCleaningOptions().IsValid(nullptr));
}

TEST(MeshCleaningOptions, RejectsNegativeOrNonFiniteTolerancesWithTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {-1e-9, nan, inf}) {
    MeshCleaningOptions options;
    options.weld_tolerance = bad;
    std::string error;
    EXPECT_FALSE(options.IsValid(&error));
    EXPECT_NE(error.find("weld_tolerance"), std::string::npos) << error;
  }
  for (double bad : {-1.0, nan, inf}) {
    MeshCleaningOptions options;
    options.min_triangle_area = bad;
    std::string error;
    EXPECT_FALSE(options.IsValid(&error));
    EXPECT_NE(error.find("min_triangle_area"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace coverwalk
