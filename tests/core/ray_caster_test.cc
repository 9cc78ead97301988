#include "core/ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "core/errors.h"
#include "core/procedural_structures.h"
#include "core/triangle_mesh.h"

namespace coverwalk {
namespace {

// Square plate of side `size` in the plane z = `z`, centred on the z axis,
// two triangles wound towards +z.
TriangleMesh Plate(double size, double z) {
  const double h = 0.5 * size;
  TriangleMesh mesh;
  mesh.vertices = {Vec3(-h, -h, z), Vec3(h, -h, z), Vec3(h, h, z),
                   Vec3(-h, h, z)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

// Closed axis-aligned cube [lo, lo + side]^3 (MakeBox: 12 triangles
// wound outwards, faces split from their lowest corner).
TriangleMesh Cube(const Vec3& lo, double side) {
  return MakeBox(Aabb(lo, lo + Vec3::Constant(side)));
}

TriangleMesh UvSphere(double radius) {
  UvSphereOptions options;
  options.radius = radius;
  return MakeUvSphere(options);
}

TEST(RayCaster, EndToleranceIsOneMillimetreOrOneTenThousandthOfTheDistance) {
  EXPECT_DOUBLE_EQ(RayCaster::EndTolerance(0.0), 1e-3);
  EXPECT_DOUBLE_EQ(RayCaster::EndTolerance(1.0), 1e-3);
  EXPECT_DOUBLE_EQ(RayCaster::EndTolerance(10.0), 1e-3);
  EXPECT_DOUBLE_EQ(RayCaster::EndTolerance(50.0), 5e-3);
  EXPECT_DOUBLE_EQ(RayCaster::EndTolerance(100.0), 1e-2);
}

TEST(RayCaster, SegmentThroughPlateIsOccluded) {
  const RayCaster rays(Plate(2.0, 0.0));
  EXPECT_TRUE(rays.Occluded(Vec3(0, 0, 5), Vec3(0, 0, -5)));
  EXPECT_TRUE(rays.Occluded(Vec3(0.3, -0.2, 1), Vec3(-0.4, 0.6, -1)));
  // Through the plate's own diagonal edge (shared by its two triangles).
  EXPECT_TRUE(rays.Occluded(Vec3(0.25, 0.25, 3), Vec3(0.25, 0.25, -3)));
}

// Two plates at z = 0 and z = 2 (triangles 0-1 and 2-3): the first hit is
// the nearer plate's triangle at its distance, from either side; a segment
// that ends short of the plates, misses them or is not finite hits none.
TEST(RayCaster, FirstHitNamesTheNearestTriangleAndItsDistance) {
  TriangleMesh mesh = Plate(2.0, 0.0);
  mesh.Append(Plate(2.0, 2.0));
  const RayCaster rays(mesh);
  const auto down = rays.FirstHit(Vec3(0.5, -0.25, 5), Vec3(0.5, -0.25, -5));
  ASSERT_TRUE(down.has_value());
  EXPECT_NEAR(down->distance, 3.0, 1e-5);
  EXPECT_TRUE(down->triangle == 2 || down->triangle == 3) << down->triangle;
  const auto up = rays.FirstHit(Vec3(0.5, -0.25, -1), Vec3(0.5, -0.25, 9));
  ASSERT_TRUE(up.has_value());
  EXPECT_NEAR(up->distance, 1.0, 1e-5);
  EXPECT_TRUE(up->triangle == 0 || up->triangle == 1) << up->triangle;
  // (0.5, -0.25) is below the diagonal from (-1, -1) to (1, 1): triangle 0.
  EXPECT_EQ(up->triangle, 0);
  EXPECT_FALSE(rays.FirstHit(Vec3(0, 0, 5), Vec3(0, 0, 3)).has_value());
  EXPECT_FALSE(rays.FirstHit(Vec3(3, 0, 5), Vec3(3, 0, -5)).has_value());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(rays.FirstHit(Vec3(nan, 0, 5), Vec3(0, 0, -5)).has_value());
  EXPECT_FALSE(
      RayCaster(TriangleMesh()).FirstHit(Vec3(0, 0, 1), Vec3(0, 0, -1)));
}

TEST(RayCaster, BothSidesOfATriangleBlock) {
  const RayCaster rays(Plate(2.0, 0.0));  // wound towards +z
  EXPECT_TRUE(rays.Occluded(Vec3(0.1, 0.2, 5), Vec3(0.1, 0.2, -5)));
  EXPECT_TRUE(rays.Occluded(Vec3(0.1, 0.2, -5), Vec3(0.1, 0.2, 5)));
}

TEST(RayCaster, SegmentBesideOrShortOfPlateIsNotOccluded) {
  const RayCaster rays(Plate(2.0, 0.0));
  EXPECT_FALSE(rays.Occluded(Vec3(1.5, 0, 5), Vec3(1.5, 0, -5)));
  EXPECT_FALSE(rays.Occluded(Vec3(0, 0, 5), Vec3(0, 0, 0.1)));
  EXPECT_FALSE(rays.Occluded(Vec3(0, 0, 5), Vec3(3, 0, 5)));
}

TEST(RayCaster, SegmentEndingExactlyOnPlateSurfaceIsNotOccluded) {
  const RayCaster rays(Plate(4.0, 0.0));
  const Vec3 targets[] = {Vec3(0.2, 0.3, 0), Vec3(0.5, 0.5, 0),  // diagonal
                          Vec3(-1.3, 1.1, 0)};
  for (const Vec3& target : targets) {
    // Straight on and obliquely, down to a 2 degree grazing angle, from both
    // sides and at several distances.
    for (double elevation_deg : {90.0, 45.0, 10.0, 2.0}) {
      for (double distance : {1.0, 10.0, 50.0}) {
        for (double side : {1.0, -1.0}) {
          const double e = elevation_deg * kPi / 180.0;
          const Vec3 from =
              target + distance * Vec3(std::cos(e) * 0.6, std::cos(e) * 0.8,
                                       side * std::sin(e));
          EXPECT_FALSE(rays.Occluded(from, target))
              << "target " << target.transpose() << " elevation "
              << elevation_deg << " distance " << distance << " side " << side;
        }
      }
    }
  }
}

TEST(RayCaster, PlateOneCentimetreInFrontOfTargetBlocks) {
  const RayCaster rays(Plate(400.0, 0.0));
  const Vec3 target(0.1, 0.2, -0.01);
  for (double distance : {1.0, 10.0, 50.0, 99.0}) {
    EXPECT_TRUE(rays.Occluded(target + Vec3(0, 0, distance), target))
        << "distance " << distance;
    const Vec3 oblique = Vec3(1, 1, 1).normalized();
    EXPECT_TRUE(rays.Occluded(target + distance * oblique, target))
        << "oblique, distance " << distance;
  }
}

TEST(RayCaster, ZeroLengthSegmentIsNotOccluded) {
  const RayCaster rays(Plate(2.0, 0.0));
  EXPECT_FALSE(rays.Occluded(Vec3(0.1, 0.1, 0), Vec3(0.1, 0.1, 0)));
  EXPECT_FALSE(rays.Occluded(Vec3(3, 3, 3), Vec3(3, 3, 3)));
}

TEST(RayCaster, NonFiniteSegmentCountsAsOccluded) {
  const RayCaster rays(Plate(2.0, 0.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(rays.Occluded(Vec3(nan, 0, 1), Vec3(0, 0, 5)));
  EXPECT_TRUE(rays.Occluded(
      Vec3(0, 0, 5), Vec3(0, std::numeric_limits<double>::infinity(), 1)));
}

TEST(RayCaster, EmptyMeshOccludesNothing) {
  const RayCaster rays{TriangleMesh()};
  EXPECT_FALSE(rays.Occluded(Vec3(0, 0, 5), Vec3(0, 0, -5)));
  const std::vector<Vec3> from = {Vec3(0, 0, 5), Vec3(1, 1, 1)};
  const std::vector<Vec3> to = {Vec3(0, 0, -5), Vec3(1, 1, 1)};
  std::vector<uint8_t> occluded(2, 7);
  rays.OccludedBatch(from, to, occluded);
  EXPECT_EQ(occluded, std::vector<uint8_t>({0, 0}));
}

TEST(RayCaster, NodeOnSharedEdgeOfClosedCubeSeenFromOutsideIsNotOccluded) {
  const RayCaster rays(Cube(Vec3(0, 0, 0), 1.0));
  // Midpoint of the edge x = 1, z = 1 (between faces +x and +z), seen from
  // the exterior wedge: along the bisector and off it.
  const Vec3 node(1.0, 0.4, 1.0);
  for (const Vec3& dir : {Vec3(1, 0, 1), Vec3(1, 0.3, 0.2), Vec3(0.2, -0.5, 1),
                          Vec3(1, 0, 0.05)}) {
    EXPECT_FALSE(rays.Occluded(node + 5.0 * dir.normalized(), node))
        << "direction " << dir.transpose();
  }
  // A node on a face's internal diagonal (shared by its two triangles).
  const Vec3 diagonal(0.7, 0.7, 1.0);
  EXPECT_FALSE(rays.Occluded(diagonal + Vec3(0.3, -0.2, 4), diagonal));
}

TEST(RayCaster, NodeOnSharedEdgeOfClosedCubeSeenFromOppositeSideIsOccluded) {
  const RayCaster rays(Cube(Vec3(0, 0, 0), 1.0));
  const Vec3 node(1.0, 0.4, 1.0);
  EXPECT_TRUE(rays.Occluded(node + 5.0 * Vec3(-1, 0, -1).normalized(), node));
  EXPECT_TRUE(rays.Occluded(Vec3(-3, 0.4, 0.5), node));
}

TEST(RayCaster, NodeOnCubeVertexSeenFromOutsideIsNotOccluded) {
  const RayCaster rays(Cube(Vec3(0, 0, 0), 1.0));
  // (1, 1, 1) is shared by 6 triangles; (0, 0, 0) and (1, 1, 1) are also on
  // the faces' diagonals.
  for (const Vec3& vertex : {Vec3(1, 1, 1), Vec3(0, 0, 0), Vec3(1, 0, 0)}) {
    const Vec3 outward = (vertex - Vec3(0.5, 0.5, 0.5)).normalized();
    EXPECT_FALSE(rays.Occluded(vertex + 4.0 * outward, vertex))
        << "vertex " << vertex.transpose();
    const Vec3 skew = (outward + Vec3(0.2, -0.3, 0.1)).normalized();
    EXPECT_FALSE(rays.Occluded(vertex + 4.0 * skew, vertex))
        << "vertex " << vertex.transpose();
  }
}

TEST(RayCaster, NodeOnCubeVertexSeenFromOppositeSideIsOccluded) {
  const RayCaster rays(Cube(Vec3(0, 0, 0), 1.0));
  const Vec3 vertex(1, 1, 1);
  EXPECT_TRUE(rays.Occluded(Vec3(-2, -2, -2), vertex));
  EXPECT_TRUE(rays.Occluded(Vec3(-1, 0.5, 0.3), vertex));
}

TEST(RayCaster, SightLineThroughClosedCubeIsOccludedEvenAtEdgesAndVertices) {
  const RayCaster rays(Cube(Vec3(0, 0, 0), 1.0));
  // Through two face diagonals (shared edges) and through two vertices: the
  // watertight test leaves no gap.
  EXPECT_TRUE(rays.Occluded(Vec3(0.3, 0.3, 3), Vec3(0.3, 0.3, -3)));
  EXPECT_TRUE(rays.Occluded(Vec3(-1, -1, -1), Vec3(2, 2, 2)));
  // Through the cube edge x = 1, y = 1 and on inside.
  EXPECT_TRUE(rays.Occluded(Vec3(2, 2, 0.5), Vec3(0.5, 0.5, 0.5)));
}

TEST(RayCaster, NoSightLineSlipsThroughSharedEdgesOrVerticesOfClosedSphere) {
  // From points inside the closed sphere, aim exactly at every vertex and at
  // points on every edge, and go on to 10 m: each such segment crosses the
  // shell once, at an edge or vertex shared by 2 to 24 triangles.
  const TriangleMesh sphere = UvSphere(5.0);
  const RayCaster rays(sphere);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> from, to;
  for (const Vec3& origin : {Vec3(0, 0, 0), Vec3(1.3, -0.7, 0.4), Vec3(0, 0, 2),
                             Vec3(-3.1, 2.2, 0.01)}) {
    auto aim = [&](const Vec3& p) {
      from.push_back(origin);
      to.push_back(origin + 10.0 * (p - origin).normalized());
    };
    for (const Vec3& v : sphere.vertices) aim(v);
    for (int t = 0; t < sphere.num_triangles(); ++t) {
      for (int e = 0; e < 3; ++e) {
        const Vec3& a = sphere.Corner(t, e);
        const Vec3& b = sphere.Corner(t, (e + 1) % 3);
        aim(0.5 * (a + b));
        for (int k = 0; k < 5; ++k) aim(a + unit(rng) * (b - a));
      }
    }
  }
  std::vector<uint8_t> batch(from.size());
  rays.OccludedBatch(from, to, batch);
  int single_misses = 0, batch_misses = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    single_misses += !rays.Occluded(from[i], to[i]);
    batch_misses += !batch[i];
  }
  EXPECT_EQ(single_misses, 0) << "of " << from.size();
  EXPECT_EQ(batch_misses, 0) << "of " << from.size();
}

TEST(RayCaster, NodesOnFarAwayCubeAreNotSelfOccluded) {
  // 300 m from the origin: float precision would be 16x coarser without the
  // shift to the mesh's centre.
  // The +x face lies at x = 301.9999863, which rounds to the float 302: 1.4e-5
  // m towards the viewers below.
  const Vec3 lo(299.9999863, -250.7654321, -80.3141593);
  const RayCaster rays(Cube(lo, 2.0));
  const Vec3 nodes[] = {lo + Vec3(2, 0.8, 1.1), lo + Vec3(2, 2, 2),
                        lo + Vec3(2, 1, 1), lo + Vec3(1.3, 2, 0.4)};
  for (const Vec3& node : nodes) {
    EXPECT_FALSE(rays.Occluded(lo + Vec3(9, 7, 5), node)) << node.transpose();
    EXPECT_TRUE(rays.Occluded(lo + Vec3(-7, -5, -3), node)) << node.transpose();
  }
  // Grazing views (half a degree off the +x face, from 10 m) of a grid of
  // nodes on that face, some on its diagonal: the stopped end is only
  // 1 mm * sin(0.5 deg) = 8.7e-6 m off the face, less than the rounding of a
  // float coordinate near 300 m (up to 1.5e-5 m), far more than near 10 m.
  const double g = 0.5 * kPi / 180.0;
  const Vec3 dir(std::sin(g), 0.6 * std::cos(g), 0.8 * std::cos(g));
  int self_occluded = 0, k = 0;
  for (double u = 0.1; u < 2.0; u += 0.3) {
    for (double v = 0.1; v < 2.0; v += 0.3, ++k) {
      const Vec3 node = lo + Vec3(2, u, v);
      // Distances vary so that the viewpoints round differently.
      self_occluded += rays.Occluded(node + (10.0 + 0.0137 * k) * dir, node);
    }
  }
  EXPECT_EQ(self_occluded, 0) << "of " << k;
}

TEST(RayCaster, ConstructorRejectsVertexIndexOutOfRange) {
  TriangleMesh mesh = Plate(1.0, 0.0);
  mesh.triangles.push_back({0, 1, 4});
  EXPECT_THROW(RayCaster rays(mesh), InputError);
}

TEST(RayCaster, BatchEqualsSingleForRandomSegments) {
  const TriangleMesh sphere = UvSphere(5.0);
  ASSERT_EQ(sphere.num_triangles(), 960);
  const RayCaster rays(sphere);
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> coord(-12.0, 12.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec3> from, to;
  for (int i = 0; i < 5000; ++i) {
    const Vec3 a(coord(rng), coord(rng), coord(rng));
    Vec3 b;
    switch (i % 4) {
      case 0:  // anywhere
        b = Vec3(coord(rng), coord(rng), coord(rng));
        break;
      case 1:  // a vertex of the sphere
        b = sphere.vertices[i % sphere.num_vertices()];
        break;
      case 2: {  // a point inside a triangle
        const int t = static_cast<int>(i % sphere.num_triangles());
        double u = unit(rng), v = unit(rng);
        if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
        b = sphere.Corner(t, 0) +
            u * (sphere.Corner(t, 1) - sphere.Corner(t, 0)) +
            v * (sphere.Corner(t, 2) - sphere.Corner(t, 0));
        break;
      }
      default:  // degenerate
        b = a;
    }
    from.push_back(a);
    to.push_back(b);
  }
  std::vector<uint8_t> batch(from.size(), 7);
  rays.OccludedBatch(from, to, batch);
  int occluded = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    ASSERT_EQ(batch[i], rays.Occluded(from[i], to[i]) ? 1 : 0)
        << "segment " << i;
    occluded += batch[i];
  }
  // Both answers are well represented.
  EXPECT_GT(occluded, 1000);
  EXPECT_LT(occluded, 4000);
}

// Fills the stack below the caller's frame with 1e30, so that whatever a
// callee leaves uninitialised there reads as a ray that Embree traces
// (0 <= tnear <= tfar) and rejects (its origin is beyond Embree's 1.8e18
// limit), rather than as harmless leftovers.
__attribute__((noinline)) void PoisonStack() {
  volatile float junk[16384];
  for (size_t i = 0; i < 16384; ++i) {
    junk[i] = 1e30f;
  }
  (void)junk[0];
}

// A batch that does not fill its last packet leaves lanes unused. Embree
// builds without native 16-wide packets (AVX2 machines) trace rtcOccluded16
// through the ray-stream filter, which ignores the valid mask and traces
// every lane with tnear <= tfar: the unused lanes must hold a valid ray
// (Debian's Embree asserts on an invalid one and aborts).
TEST(RayCaster, BatchOfFewerSegmentsThanAPacketGivesTheSingleAnswers) {
  const RayCaster rays(Plate(2.0, 0.0));
  for (const size_t n : {1, 2, 7, 9, 15, 17}) {
    std::vector<Vec3> from, to;
    for (size_t i = 0; i < n; ++i) {
      const double x = 0.05 * static_cast<double>(i) - 0.4;
      from.push_back(Vec3(x, 0.1, i % 2 == 0 ? 1.0 : 0.5));
      to.push_back(Vec3(x, 0.1, -1.0));
    }
    from.push_back(Vec3(5, 5, 1));  // beside the plate
    to.push_back(Vec3(5, 5, -1));
    std::vector<uint8_t> batch(from.size(), 7);
    PoisonStack();
    rays.OccludedBatch(from, to, batch);
    for (size_t i = 0; i < from.size(); ++i) {
      EXPECT_EQ(batch[i], i < n ? 1 : 0) << n << " segments, segment " << i;
    }
  }
}

TEST(RayCaster, ConcurrentQueriesGiveTheSameAnswers) {
  const RayCaster rays(UvSphere(5.0));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-10.0, 10.0);
  std::vector<Vec3> from, to;
  for (int i = 0; i < 4000; ++i) {
    from.emplace_back(coord(rng), coord(rng), coord(rng));
    to.emplace_back(coord(rng), coord(rng), coord(rng));
  }
  std::vector<uint8_t> expected(from.size());
  for (size_t i = 0; i < from.size(); ++i)
    expected[i] = rays.Occluded(from[i], to[i]);

  constexpr int kThreads = 4;
  std::vector<std::vector<uint8_t>> single(kThreads), batch(kThreads);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) {
    threads.emplace_back([&, k] {
      single[k].resize(from.size());
      batch[k].resize(from.size());
      for (int repeat = 0; repeat < 3; ++repeat) {
        for (size_t i = 0; i < from.size(); ++i) {
          single[k][i] = rays.Occluded(from[i], to[i]);
        }
        rays.OccludedBatch(from, to, batch[k]);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) {
    EXPECT_EQ(single[k], expected) << "thread " << k;
    EXPECT_EQ(batch[k], expected) << "thread " << k;
  }
}

}  // namespace
}  // namespace coverwalk
