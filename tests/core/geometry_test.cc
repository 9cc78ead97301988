#include "core/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/triangle_mesh.h"

namespace coverwalk {
namespace {

constexpr double kTol = 1e-12;

TEST(Aabb, DefaultConstructedBoxIsEmptyWithZeroSize) {
  const Aabb box;
  EXPECT_TRUE(box.IsEmpty());
  EXPECT_EQ(box.Size(), Vec3::Zero());
  EXPECT_EQ(box.Diagonal(), 0.0);
  EXPECT_FALSE(box.Contains(Vec3::Zero()));
}

TEST(Aabb, ExtendByPointsGivesTheirComponentwiseBounds) {
  Aabb box;
  box.Extend(Vec3(1.0, -2.0, 3.0));
  EXPECT_FALSE(box.IsEmpty());
  EXPECT_EQ(box.min, Vec3(1.0, -2.0, 3.0));
  EXPECT_EQ(box.max, Vec3(1.0, -2.0, 3.0));
  box.Extend(Vec3(-1.0, 4.0, 2.0));
  EXPECT_EQ(box.min, Vec3(-1.0, -2.0, 2.0));
  EXPECT_EQ(box.max, Vec3(1.0, 4.0, 3.0));
  EXPECT_EQ(box.Size(), Vec3(2.0, 6.0, 1.0));
  EXPECT_EQ(box.Center(), Vec3(0.0, 1.0, 2.5));
  EXPECT_NEAR(box.Diagonal(), std::sqrt(4.0 + 36.0 + 1.0), kTol);
}

TEST(Aabb, ExtendByBoxIsTheUnionAndIgnoresAnEmptyBox) {
  Aabb box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  box.Extend(Aabb());
  EXPECT_EQ(box.min, Vec3(0, 0, 0));
  EXPECT_EQ(box.max, Vec3(1, 1, 1));
  box.Extend(Aabb(Vec3(-1, 0.5, 0.5), Vec3(0.5, 0.6, 3)));
  EXPECT_EQ(box.min, Vec3(-1, 0, 0));
  EXPECT_EQ(box.max, Vec3(1, 1, 3));
}

TEST(Aabb, ContainsIsClosedOnTheFaces) {
  const Aabb box(Vec3(0, 0, 0), Vec3(1, 2, 3));
  EXPECT_TRUE(box.Contains(Vec3(0.5, 1.0, 1.5)));
  EXPECT_TRUE(box.Contains(Vec3(0, 0, 0)));
  EXPECT_TRUE(box.Contains(Vec3(1, 2, 3)));
  EXPECT_TRUE(box.Contains(Vec3(1, 0.3, 0)));
  EXPECT_FALSE(box.Contains(Vec3(1.0 + 1e-12, 1, 1)));
  EXPECT_FALSE(box.Contains(Vec3(0.5, -1e-12, 1)));
  EXPECT_FALSE(box.Contains(Vec3(0.5, 1, 3.5)));
}

TEST(Aabb, FlatBoxIsNotEmptyButInvertedAxisIs) {
  EXPECT_FALSE(Aabb(Vec3(0, 0, 1), Vec3(1, 1, 1)).IsEmpty());
  EXPECT_TRUE(Aabb(Vec3(0, 0, 1), Vec3(1, 1, 0.5)).IsEmpty());
  EXPECT_EQ(Aabb(Vec3(0, 0, 1), Vec3(1, 1, 0.5)).Size(), Vec3::Zero());
}

TEST(Aabb, GrownAddsTheMarginOnEverySide) {
  const Aabb grown = Aabb(Vec3(0, 0, 0), Vec3(1, 2, 3)).Grown(0.5);
  EXPECT_EQ(grown.min, Vec3(-0.5, -0.5, -0.5));
  EXPECT_EQ(grown.max, Vec3(1.5, 2.5, 3.5));
  EXPECT_EQ(grown.Size(), Vec3(2, 3, 4));
}

TEST(PointSegmentDistance, IsThePerpendicularDistanceWhenTheFootIsInside) {
  const Vec3 a(0, 0, 0), b(4, 0, 0);
  EXPECT_NEAR(PointSegmentDistance(Vec3(1, 3, 0), a, b), 3.0, kTol);
  EXPECT_NEAR(PointSegmentDistance(Vec3(2, 3, 4), a, b), 5.0, kTol);
  EXPECT_NEAR(PointSegmentDistance(Vec3(2.5, 0, 0), a, b), 0.0, kTol);
}

TEST(PointSegmentDistance, IsTheDistanceToTheNearerEndBeyondTheSegment) {
  const Vec3 a(0, 0, 0), b(4, 0, 0);
  EXPECT_NEAR(PointSegmentDistance(Vec3(-3, 4, 0), a, b), 5.0, kTol);
  EXPECT_NEAR(PointSegmentDistance(Vec3(7, 0, 4), a, b), 5.0, kTol);
  // Symmetric in the ends.
  EXPECT_NEAR(PointSegmentDistance(Vec3(7, 0, 4), b, a), 5.0, kTol);
}

TEST(PointSegmentDistance, DegenerateSegmentIsAPoint) {
  const Vec3 a(1, 1, 1);
  EXPECT_NEAR(PointSegmentDistance(Vec3(1, 4, 5), a, a), 5.0, kTol);
  EXPECT_EQ(PointSegmentDistance(a, a, a), 0.0);
}

TEST(ClosestPointOnTriangle, IsTheFaceEdgeOrVertexPointNearestToP) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  // Above the face: its foot.
  EXPECT_TRUE(ClosestPointOnTriangle(Vec3(0.5, 0.5, 3), a, b, c)
                  .isApprox(Vec3(0.5, 0.5, 0), kTol));
  // Beyond each vertex.
  EXPECT_EQ(ClosestPointOnTriangle(Vec3(-1, -1, 1), a, b, c), a);
  EXPECT_EQ(ClosestPointOnTriangle(Vec3(3, -1, 0), a, b, c), b);
  EXPECT_EQ(ClosestPointOnTriangle(Vec3(-0.5, 4, 0), a, b, c), c);
  // Beyond each edge: the foot on the edge.
  EXPECT_TRUE(ClosestPointOnTriangle(Vec3(1, -2, 1), a, b, c)
                  .isApprox(Vec3(1, 0, 0), kTol));
  EXPECT_TRUE(ClosestPointOnTriangle(Vec3(-3, 1, 0), a, b, c)
                  .isApprox(Vec3(0, 1, 0), kTol));
  EXPECT_TRUE(ClosestPointOnTriangle(Vec3(2, 2, 0), a, b, c)
                  .isApprox(Vec3(1, 1, 0), kTol));
  // Against brute force over a fine grid of the triangle.
  for (const Vec3& p : {Vec3(0.3, 1.9, -0.7), Vec3(2.5, 0.4, 0.2),
                        Vec3(-0.2, -0.3, 0.1), Vec3(0.9, 0.8, 0.05)}) {
    double best = 1e300;
    for (int i = 0; i <= 400; ++i) {
      for (int j = 0; i + j <= 400; ++j) {
        const Vec3 q = a + (i / 400.0) * (b - a) + (j / 400.0) * (c - a);
        best = std::min(best, (q - p).norm());
      }
    }
    const double got = (ClosestPointOnTriangle(p, a, b, c) - p).norm();
    EXPECT_LE(got, best + 1e-12);
    EXPECT_GE(got, best - 0.01);
  }
}

TEST(TriangleCross, NormIsTwiceTheAreaAndFollowsTheWinding) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 3, 0);
  EXPECT_EQ(TriangleCross(a, b, c), Vec3(0, 0, 6));
  EXPECT_EQ(TriangleCross(a, c, b), Vec3(0, 0, -6));
}

TEST(Angles, DegreesAndRadiansRoundTrip) {
  EXPECT_NEAR(DegToRad(180.0), kPi, kTol);
  EXPECT_NEAR(RadToDeg(kPi / 6.0), 30.0, kTol);
  EXPECT_NEAR(RadToDeg(DegToRad(-37.5)), -37.5, kTol);
}

TriangleMesh RightTriangle() {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(0, 4, 0)};
  mesh.triangles = {{0, 1, 2}};
  return mesh;
}

TEST(TriangleMesh, TriangleAreaIsHalfBaseTimesHeight) {
  const TriangleMesh mesh = RightTriangle();
  EXPECT_NEAR(mesh.TriangleArea(0), 6.0, kTol);
  TriangleMesh tilted;
  tilted.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 1)};
  tilted.triangles = {{0, 1, 2}};
  EXPECT_NEAR(tilted.TriangleArea(0), 0.5 * std::sqrt(2.0), kTol);
}

TEST(TriangleMesh, TriangleNormalIsUnitByTheWindingAndZeroWhenDegenerate) {
  TriangleMesh mesh = RightTriangle();
  mesh.triangles.push_back({0, 2, 1});
  mesh.vertices.push_back(Vec3(6, 0, 0));
  mesh.triangles.push_back({0, 1, 3});  // collinear
  EXPECT_NEAR((mesh.TriangleNormal(0) - Vec3(0, 0, 1)).norm(), 0.0, kTol);
  EXPECT_NEAR((mesh.TriangleNormal(1) - Vec3(0, 0, -1)).norm(), 0.0, kTol);
  EXPECT_EQ(mesh.TriangleNormal(2), Vec3::Zero());
  EXPECT_EQ(mesh.TriangleArea(2), 0.0);
}

TEST(TriangleMesh, BoundsCoverOnlyVerticesUsedByTriangles) {
  TriangleMesh mesh = RightTriangle();
  mesh.vertices.push_back(Vec3(100, -100, 50));  // unused
  const Aabb box = mesh.Bounds();
  EXPECT_EQ(box.min, Vec3(0, 0, 0));
  EXPECT_EQ(box.max, Vec3(3, 4, 0));
}

TEST(TriangleMesh, BoundsOfAMeshWithoutTrianglesAreEmpty) {
  TriangleMesh mesh;
  EXPECT_TRUE(mesh.empty());
  EXPECT_TRUE(mesh.Bounds().IsEmpty());
  mesh.vertices.push_back(Vec3(1, 2, 3));
  EXPECT_TRUE(mesh.Bounds().IsEmpty());
}

TEST(TriangleMesh, AppendOffsetsIndicesAndReturnsTheFirstAppendedTriangle) {
  TriangleMesh mesh = RightTriangle();
  TriangleMesh other;
  other.vertices = {Vec3(10, 0, 0), Vec3(11, 0, 0), Vec3(10, 1, 0),
                    Vec3(10, 0, 1)};
  other.triangles = {{0, 1, 2}, {0, 2, 3}};
  EXPECT_EQ(mesh.Append(other), 1);
  ASSERT_EQ(mesh.num_vertices(), 7);
  ASSERT_EQ(mesh.num_triangles(), 3);
  EXPECT_EQ(mesh.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(mesh.triangles[1], (Triangle{3, 4, 5}));
  EXPECT_EQ(mesh.triangles[2], (Triangle{3, 5, 6}));
  EXPECT_EQ(mesh.Corner(2, 2), Vec3(10, 0, 1));
  EXPECT_EQ(mesh.Append(TriangleMesh()), 3);
  EXPECT_EQ(mesh.num_triangles(), 3);
}

TEST(TriangleMesh, TransformScalesFirstThenAppliesTheRigidTransform) {
  TriangleMesh mesh = RightTriangle();
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.rotate(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()));
  transform.pretranslate(Vec3(0, 0, 5));
  mesh.Transform(transform, 2.0);
  // (3, 0, 0) -> scale (6, 0, 0) -> rotate (0, 6, 0) -> move (0, 6, 5).
  EXPECT_NEAR((mesh.vertices[0] - Vec3(0, 0, 5)).norm(), 0.0, kTol);
  EXPECT_NEAR((mesh.vertices[1] - Vec3(0, 6, 5)).norm(), 0.0, kTol);
  EXPECT_NEAR((mesh.vertices[2] - Vec3(-8, 0, 5)).norm(), 0.0, kTol);
  EXPECT_NEAR(mesh.TriangleArea(0), 24.0, 1e-9);
  // A rotation keeps the winding: the normal turns with the mesh.
  EXPECT_NEAR((mesh.TriangleNormal(0) - Vec3(0, 0, 1)).norm(), 0.0, kTol);
}

}  // namespace
}  // namespace coverwalk
