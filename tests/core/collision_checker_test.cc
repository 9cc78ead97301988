#include "core/collision_checker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/errors.h"
#include "core/motion_validator.h"
#include "core/procedural_structures.h"
#include "core/triangle_mesh.h"
#include "core/vehicle_model.h"

namespace coverwalk {
namespace {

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

// --- Brute-force references (exact geometry, no BVH) ---

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection,
// 5.1.5), written out here independently of FCL.
Vec3 ClosestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                       const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double PointMeshDistance(const TriangleMesh& mesh, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Vec3 q = ClosestOnTriangle(p, mesh.Corner(t, 0), mesh.Corner(t, 1),
                                     mesh.Corner(t, 2));
    best = std::min(best, (q - p).norm());
  }
  return best;
}

// Distance between segments [p0, p1] and [q0, q1] by dense sampling plus a
// local refinement: slow, simple and independent of FCL.
double SegmentSegmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                              const Vec3& q1) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 64; ++i) {
    best = std::min(best,
                    PointSegmentDistance(p0 + (i / 64.0) * (p1 - p0), q0, q1));
  }
  // Golden-section on the convex function s -> dist(p(s), [q0, q1]).
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double m1 = lo + (hi - lo) * 0.381966, m2 = lo + (hi - lo) * 0.618034;
    if (PointSegmentDistance(p0 + m1 * (p1 - p0), q0, q1) <
        PointSegmentDistance(p0 + m2 * (p1 - p0), q0, q1)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  return std::min(best, PointSegmentDistance(p0 + lo * (p1 - p0), q0, q1));
}

bool SegmentCrossesTriangle(const Vec3& p, const Vec3& q, const Vec3& a,
                            const Vec3& b, const Vec3& c) {
  const Vec3 n = TriangleCross(a, b, c);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if (dp * dq > 0 || dp == dq) return false;
  const Vec3 x = p + dp / (dp - dq) * (q - p);
  return (ClosestOnTriangle(x, a, b, c) - x).norm() < 1e-12;
}

// Distance from segment [p, q] to triangle abc: 0 when they cross, else the
// minimum over the segment's endpoints against the triangle and the
// segment against the triangle's edges.
double SegmentTriangleDistance(const Vec3& p, const Vec3& q, const Vec3& a,
                               const Vec3& b, const Vec3& c) {
  if (SegmentCrossesTriangle(p, q, a, b, c)) return 0.0;
  double best = std::min((ClosestOnTriangle(p, a, b, c) - p).norm(),
                         (ClosestOnTriangle(q, a, b, c) - q).norm());
  best = std::min(best, SegmentSegmentDistance(p, q, a, b));
  best = std::min(best, SegmentSegmentDistance(p, q, b, c));
  best = std::min(best, SegmentSegmentDistance(p, q, c, a));
  return best;
}

double SegmentMeshDistance(const TriangleMesh& mesh, const Vec3& p,
                           const Vec3& q) {
  double best = std::numeric_limits<double>::infinity();
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Vec3& a = mesh.Corner(t, 0);
    const Vec3& b = mesh.Corner(t, 1);
    const Vec3& c = mesh.Corner(t, 2);
    // Skip triangles whose bounding sphere (around the centroid) is farther
    // than the best distance so far: a lower bound, so nothing is lost.
    const Vec3 centroid = (a + b + c) / 3.0;
    const double bound = std::max(
        {(a - centroid).norm(), (b - centroid).norm(), (c - centroid).norm()});
    if (PointSegmentDistance(centroid, p, q) - bound > best) continue;
    best = std::min(best, SegmentTriangleDistance(p, q, a, b, c));
  }
  return best;
}

constexpr double kR = 1.0;     // vehicle radius in the box cases [m]
constexpr double kGap = 0.01;  // the +- 1 cm of the box cases [m]

// --- Spheres ---

TEST(CollisionChecker, SphereClearOfBoxFacesEdgesAndCornersIsFree) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  const Vec3 corner(1, 1, 1);
  const Vec3 edge(1, 0.5, 1);
  for (double r : {kR + kGap, kR + 1e-6}) {
    EXPECT_FALSE(box.SphereCollides(Vec3(0.5, 0.5, 1 + r), kR)) << r;
    EXPECT_FALSE(box.SphereCollides(Vec3(-r, 0.3, 0.7), kR)) << r;
    EXPECT_FALSE(box.SphereCollides(edge + r * Vec3(1, 0, 1).normalized(), kR))
        << r;
    EXPECT_FALSE(
        box.SphereCollides(corner + r * Vec3(1, 1, 1).normalized(), kR))
        << r;
  }
}

TEST(CollisionChecker, SphereReachingBoxFacesEdgesAndCornersCollides) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  const Vec3 corner(1, 1, 1);
  const Vec3 edge(1, 0.5, 1);
  for (double r : {kR - kGap, kR - 1e-6}) {
    EXPECT_TRUE(box.SphereCollides(Vec3(0.5, 0.5, 1 + r), kR)) << r;
    EXPECT_TRUE(box.SphereCollides(Vec3(-r, 0.3, 0.7), kR)) << r;
    EXPECT_TRUE(box.SphereCollides(edge + r * Vec3(1, 0, 1).normalized(), kR))
        << r;
    EXPECT_TRUE(box.SphereCollides(corner + r * Vec3(1, 1, 1).normalized(), kR))
        << r;
  }
}

TEST(CollisionChecker, SphereInsideClosedShellDoesNotTouchIt) {
  // The mesh is a surface: a sphere wholly inside a closed box touches no
  // triangle and is "free". Planning must keep the vehicle out by other
  // means (C-space box, arcs crossing the shell collide).
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 2.0));
  EXPECT_FALSE(box.SphereCollides(Vec3(1, 1, 1), 0.9));
  EXPECT_TRUE(box.SphereCollides(Vec3(1, 1, 1), 1.1));
  EXPECT_DOUBLE_EQ(box.Clearance(Vec3(1, 1, 1), 10.0), 1.0);
}

// --- Capsules ---

TEST(CollisionChecker, CapsulePassingAtRadiusPlusOneCentimetreIsFree) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  const double d = kR + kGap;
  // Over the top face, parallel to it, longer than the box.
  EXPECT_FALSE(
      box.CapsuleCollides(Vec3(-2, 0.5, 1 + d), Vec3(3, 0.5, 1 + d), kR));
  // Past the edge x = 1, z = 1, parallel to it.
  const Vec3 e = d * Vec3(1, 0, 1).normalized();
  EXPECT_FALSE(box.CapsuleCollides(Vec3(1, -2, 1) + e, Vec3(1, 3, 1) + e, kR));
  // Past the corner (1, 1, 1), skew to every axis.
  const Vec3 n = Vec3(1, 1, 1).normalized(), u = Vec3(1, -1, 0).normalized();
  const Vec3 c = Vec3(1, 1, 1) + d * n;
  EXPECT_FALSE(box.CapsuleCollides(c - 3 * u, c + 3 * u, kR));
}

TEST(CollisionChecker, CapsulePassingAtRadiusMinusOneCentimetreCollides) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  const double d = kR - kGap;
  EXPECT_TRUE(
      box.CapsuleCollides(Vec3(-2, 0.5, 1 + d), Vec3(3, 0.5, 1 + d), kR));
  const Vec3 e = d * Vec3(1, 0, 1).normalized();
  EXPECT_TRUE(box.CapsuleCollides(Vec3(1, -2, 1) + e, Vec3(1, 3, 1) + e, kR));
  const Vec3 n = Vec3(1, 1, 1).normalized(), u = Vec3(1, -1, 0).normalized();
  const Vec3 c = Vec3(1, 1, 1) + d * n;
  EXPECT_TRUE(box.CapsuleCollides(c - 3 * u, c + 3 * u, kR));
}

TEST(CollisionChecker, CapsuleWithFreeEndpointsCrossingTheBoxCollides) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  const Vec3 a(-3, 0.5, 0.5), b(4, 0.5, 0.5);
  ASSERT_FALSE(box.SphereCollides(a, kR));
  ASSERT_FALSE(box.SphereCollides(b, kR));
  EXPECT_TRUE(box.CapsuleCollides(a, b, kR));
  // Also when the segment itself misses the box by less than R.
  EXPECT_TRUE(box.CapsuleCollides(Vec3(-3, 0.5, 1.5), Vec3(4, 0.5, 1.5), kR));
}

TEST(CollisionChecker, CapsuleIsOrientedAlongItsSegmentInEveryDirection) {
  // The capsule's axis must follow b - a. A capsule standing on its end above
  // the top face is free when its lower cap clears the face by 1 cm and
  // collides when it dips 1 cm into reach; a capsule oriented wrongly (e.g.
  // lying along x around the midpoint) would give other answers.
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  const Vec3 top(0.5, 0.5, 1.0);
  for (double sign : {1.0, -1.0}) {  // b above a, and a above b (antiparallel)
    const Vec3 low_free = top + Vec3(0, 0, kR + kGap);
    const Vec3 low_hit = top + Vec3(0, 0, kR - kGap);
    const Vec3 high = top + Vec3(0, 0, 6.0);
    if (sign > 0) {
      EXPECT_FALSE(box.CapsuleCollides(low_free, high, kR));
      EXPECT_TRUE(box.CapsuleCollides(low_hit, high, kR));
    } else {
      EXPECT_FALSE(box.CapsuleCollides(high, low_free, kR));
      EXPECT_TRUE(box.CapsuleCollides(high, low_hit, kR));
    }
  }
  // Horizontal capsules over the top face at every heading, short enough to
  // stay over the face: the cylinder part must be at the right height.
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * kPi * k / 16;
    const Vec3 half = 0.2 * Vec3(std::cos(a), std::sin(a), 0);
    const Vec3 free_mid = top + Vec3(0, 0, kR + kGap);
    const Vec3 hit_mid = top + Vec3(0, 0, kR - kGap);
    EXPECT_FALSE(box.CapsuleCollides(free_mid - half, free_mid + half, kR))
        << k;
    EXPECT_TRUE(box.CapsuleCollides(hit_mid - half, hit_mid + half, kR)) << k;
  }
}

TEST(CollisionChecker, ZeroLengthCapsuleIsTheSphere) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  const Vec3 free(0.5, 0.5, 1 + kR + kGap), hit(0.5, 0.5, 1 + kR - kGap);
  EXPECT_FALSE(box.CapsuleCollides(free, free, kR));
  EXPECT_TRUE(box.CapsuleCollides(hit, hit, kR));
}

TEST(CollisionChecker, NonFinitePositionCountsAsColliding) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(box.SphereCollides(Vec3(nan, 5, 5), kR));
  EXPECT_TRUE(box.CapsuleCollides(Vec3(5, 5, 5), Vec3(5, nan, 5), kR));
  EXPECT_EQ(box.Clearance(Vec3(5, 5, nan), 10.0), 0.0);
}

// --- Clearance ---

TEST(CollisionChecker,
     ClearanceMatchesAnalyticDistancesToFacesEdgesAndCorners) {
  for (const Vec3& lo : {Vec3(0, 0, 0), Vec3(250, -300, 40)}) {
    const CollisionChecker box(Cube(lo, 1.0));
    struct Case {
      Vec3 p;
      double distance;
    };
    const Case cases[] = {
        {Vec3(0.5, 0.5, 3.0), 2.0},             // above a face
        {Vec3(0.3, -0.75, 0.6), 0.75},          // beside a face
        {Vec3(2.0, 0.5, 2.0), std::sqrt(2.0)},  // off an edge
        {Vec3(-1.0, 3.0, 0.5), std::sqrt(5.0)},
        {Vec3(2.0, 2.0, 2.0), std::sqrt(3.0)},  // off a corner
        {Vec3(-0.5, -1.0, 3.0), std::sqrt(0.25 + 1.0 + 4.0)},
        {Vec3(0.5, 0.5, 0.5), 0.5},  // inside the shell
        {Vec3(0.5, 0.2, 0.6), 0.2},
        {Vec3(0.3, 0.4, 1.0 + 1e-6), 1e-6},  // just off a face
    };
    for (const Case& c : cases) {
      const double got = box.Clearance(lo + c.p, 100.0);
      EXPECT_NEAR(got, c.distance, 1e-9 * c.distance + 1e-12)
          << "lo " << lo.transpose() << " p " << c.p.transpose();
    }
  }
}

TEST(CollisionChecker, ClearanceOfPointsOnTheSurfaceIsZero) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  EXPECT_EQ(box.Clearance(Vec3(0.3, 0.4, 1.0), 10.0), 0.0);  // face
  EXPECT_EQ(box.Clearance(Vec3(0.5, 0.5, 1.0), 10.0), 0.0);  // face diagonal
  EXPECT_EQ(box.Clearance(Vec3(1.0, 0.5, 1.0), 10.0), 0.0);  // edge
  EXPECT_EQ(box.Clearance(Vec3(1.0, 1.0, 1.0), 10.0), 0.0);  // vertex
}

TEST(CollisionChecker, ClearanceReturnsMaxDistanceWhenNothingIsNearer) {
  const CollisionChecker box(Cube(Vec3(0, 0, 0), 1.0));
  EXPECT_EQ(box.Clearance(Vec3(0.5, 0.5, 10.0), 3.0), 3.0);
  EXPECT_EQ(box.Clearance(Vec3(0.5, 0.5, 10.0), 0.0), 0.0);
  EXPECT_DOUBLE_EQ(box.Clearance(Vec3(0.5, 0.5, 10.0),
                                 std::numeric_limits<double>::infinity()),
                   9.0);
  EXPECT_DOUBLE_EQ(box.Clearance(Vec3(0.5, 0.5, 10.0), 9.5), 9.0);
}

TEST(CollisionChecker, EmptyMeshTouchesNothing) {
  const CollisionChecker none{TriangleMesh()};
  EXPECT_FALSE(none.SphereCollides(Vec3::Zero(), 5.0));
  EXPECT_FALSE(none.CapsuleCollides(Vec3::Zero(), Vec3::Ones(), 5.0));
  EXPECT_EQ(none.Clearance(Vec3::Zero(), 4.0), 4.0);
}

TEST(CollisionChecker, ConstructorRejectsVertexIndexOutOfRange) {
  TriangleMesh mesh = Cube(Vec3(0, 0, 0), 1.0);
  mesh.triangles.push_back({0, 1, -1});
  EXPECT_THROW(CollisionChecker checker(mesh), InputError);
}

// --- Against brute force on the 960-triangle sphere ---

TEST(CollisionChecker, ClearanceAndSphereTestsMatchBruteForceOnSphereMesh) {
  const TriangleMesh mesh = UvSphere(5.0);
  const CollisionChecker checker(mesh);
  std::mt19937 rng(31337);
  std::uniform_real_distribution<double> coord(-8.0, 8.0);
  std::uniform_real_distribution<double> radius(0.1, 2.0);
  int collisions = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    const double exact = PointMeshDistance(mesh, p);
    EXPECT_NEAR(checker.Clearance(p, 100.0), exact, 1e-9 * exact)
        << p.transpose();
    EXPECT_EQ(checker.Clearance(p, 0.5 * exact), 0.5 * exact);
    const double r = radius(rng);
    if (std::abs(exact - r) > 1e-6) {
      const bool collides = exact < r;
      EXPECT_EQ(checker.SphereCollides(p, r), collides)
          << p.transpose() << " r " << r;
      collisions += collides;
    }
  }
  EXPECT_GT(collisions, 20);
}

TEST(CollisionChecker, CapsuleTestsMatchBruteForceOnSphereMesh) {
  const TriangleMesh mesh = UvSphere(5.0);
  const CollisionChecker checker(mesh);
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> coord(-9.0, 9.0);
  std::uniform_real_distribution<double> radius(0.2, 1.5);
  int collisions = 0, tested = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 a(coord(rng), coord(rng), coord(rng));
    const Vec3 b(coord(rng), coord(rng), coord(rng));
    const double exact = SegmentMeshDistance(mesh, a, b);
    const double r = radius(rng);
    if (std::abs(exact - r) < 1e-5) continue;
    ++tested;
    const bool collides = exact < r;
    EXPECT_EQ(checker.CapsuleCollides(a, b, r), collides)
        << a.transpose() << " -> " << b.transpose() << " r " << r
        << " distance " << exact;
    collisions += collides;
  }
  // Random long segments mostly cross the sphere; some must not.
  EXPECT_GT(collisions, 20);
  EXPECT_LT(collisions, tested - 20);
}

TEST(CollisionChecker, ConcurrentQueriesGiveTheSameAnswers) {
  const CollisionChecker checker(UvSphere(5.0));
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> coord(-9.0, 9.0);
  std::vector<Vec3> a, b;
  for (int i = 0; i < 600; ++i) {
    a.emplace_back(coord(rng), coord(rng), coord(rng));
    b.emplace_back(coord(rng), coord(rng), coord(rng));
  }
  auto run = [&](std::vector<double>* out) {
    out->clear();
    for (size_t i = 0; i < a.size(); ++i) {
      out->push_back(checker.CapsuleCollides(a[i], b[i], 0.7) ? 1.0 : 0.0);
      out->push_back(checker.SphereCollides(a[i], 1.3) ? 1.0 : 0.0);
      out->push_back(checker.Clearance(a[i], 4.0));
    }
  };
  std::vector<double> expected;
  run(&expected);
  constexpr int kThreads = 4;
  std::vector<std::vector<double>> got(kThreads);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) threads.emplace_back(run, &got[k]);
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k)
    EXPECT_EQ(got[k], expected) << "thread " << k;
}

// --- Vehicle model ---

TEST(VehicleModel, ArcYawIsTheHeadingOfTheHorizontalDisplacement) {
  EXPECT_DOUBLE_EQ(ArcYaw(Vec3(0, 0, 0), Vec3(1, 1, 5), 0.3), kPi / 4);
  EXPECT_DOUBLE_EQ(ArcYaw(Vec3(1, 1, 0), Vec3(0, 1, -2), 0.3), kPi);
  EXPECT_DOUBLE_EQ(ArcYaw(Vec3(0, 0, 0), Vec3(0, -2, 0), 0.3), -kPi / 2);
}

TEST(VehicleModel, VerticalArcKeepsTheGivenYaw) {
  EXPECT_EQ(ArcYaw(Vec3(1, 2, 3), Vec3(1, 2, -7), 0.75), 0.75);
  EXPECT_EQ(ArcYaw(Vec3(1, 2, 3), Vec3(1 + 1e-12, 2, -7), -1.5), -1.5);
}

TEST(VehicleModel, CspaceBoxValidation) {
  CspaceBox cspace;
  cspace.box = Aabb(Vec3(-10, -10, -5), Vec3(10, 10, 0));
  std::string error;
  EXPECT_TRUE(cspace.IsValid(&error)) << error;
  EXPECT_TRUE(cspace.IsValid(nullptr));

  CspaceBox flat = cspace;  // a fixed depth is a legitimate box
  flat.box.max.z() = flat.box.min.z();
  EXPECT_TRUE(flat.IsValid(&error)) << error;

  CspaceBox bad = cspace;
  bad.box = Aabb();
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("CspaceBox.box"), std::string::npos) << error;

  bad = cspace;
  bad.box.min.x() = 11;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("min <= max"), std::string::npos) << error;

  bad = cspace;
  bad.box.max.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("finite"), std::string::npos) << error;

  bad = cspace;
  bad.min_pitch = -2.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("min_pitch"), std::string::npos) << error;
  EXPECT_NE(error.find("[-pi/2, pi/2]"), std::string::npos) << error;

  bad = cspace;
  bad.max_pitch = 1.6;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("max_pitch"), std::string::npos) << error;

  bad = cspace;
  bad.min_pitch = 0.5;
  bad.max_pitch = 0.2;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("min_pitch <= max_pitch"), std::string::npos) << error;

  bad = cspace;
  bad.max_pitch = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(bad.IsValid(&error));
}

TEST(VehicleModel, VehicleRadiusMustBePositiveAndFinite) {
  VehicleOptions vehicle;
  std::string error;
  EXPECT_TRUE(vehicle.IsValid(&error)) << error;
  for (double r : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()}) {
    vehicle.radius = r;
    EXPECT_FALSE(vehicle.IsValid(&error)) << r;
    EXPECT_NE(error.find("VehicleOptions.radius"), std::string::npos) << error;
    EXPECT_NE(error.find("> 0"), std::string::npos) << error;
  }
}

// --- Motion validator ---

class MotionValidatorTest : public ::testing::Test {
 protected:
  MotionValidatorTest() : box_(Cube(Vec3(0, 0, 0), 1.0)) {
    cspace_.box = Aabb(Vec3(-5, -5, -5), Vec3(5, 5, 5));
    cspace_.min_pitch = -0.5;
    cspace_.max_pitch = 1.0;
    vehicle_.radius = kR;
  }
  static Configuration Q(const Vec3& p, double pitch = 0.0) {
    Configuration q;
    q.position = p;
    q.pitch = pitch;
    return q;
  }
  CollisionChecker box_;
  CspaceBox cspace_;
  VehicleOptions vehicle_;
};

TEST_F(MotionValidatorTest, FreeConfigurationInsideTheBoxIsFree) {
  const MotionValidator validator(box_, cspace_, vehicle_);
  EXPECT_TRUE(validator.IsFree(Q(Vec3(0.5, 0.5, 1 + kR + kGap))));
  EXPECT_FALSE(validator.IsFree(Q(Vec3(0.5, 0.5, 1 + kR - kGap))));
  // Closed bounds: the faces of the C-space box and the pitch limits belong.
  EXPECT_TRUE(validator.IsFree(Q(Vec3(5, -5, 5), 1.0)));
  EXPECT_TRUE(validator.IsFree(Q(Vec3(-5, 5, -5), -0.5)));
}

TEST_F(MotionValidatorTest, RejectsEndpointsOutsideTheBox) {
  const MotionValidator validator(box_, cspace_, vehicle_);
  const Configuration inside = Q(Vec3(4, 4, 4));
  const Configuration outside = Q(Vec3(4, 4, 5.01));
  ASSERT_TRUE(validator.IsFree(inside));
  EXPECT_FALSE(validator.IsFree(outside));
  EXPECT_FALSE(validator.IsMoveFree(inside, outside));
  EXPECT_FALSE(validator.IsMoveFree(outside, inside));
}

TEST_F(MotionValidatorTest, RejectsPitchOutOfRange) {
  const MotionValidator validator(box_, cspace_, vehicle_);
  const Configuration ok = Q(Vec3(4, 4, 4), 0.2);
  const Configuration too_high = Q(Vec3(-4, 4, 4), 1.01);
  const Configuration too_low = Q(Vec3(-4, 4, 4), -0.51);
  ASSERT_TRUE(validator.IsFree(ok));
  EXPECT_FALSE(validator.IsFree(too_high));
  EXPECT_FALSE(validator.IsFree(too_low));
  EXPECT_FALSE(validator.IsMoveFree(ok, too_high));
  EXPECT_FALSE(validator.IsMoveFree(too_low, ok));
  EXPECT_TRUE(validator.IsMoveFree(ok, Q(Vec3(-4, 4, 4), 1.0)));
}

TEST_F(MotionValidatorTest, RejectsMoveWhoseCapsuleCrossesTheStructure) {
  const MotionValidator validator(box_, cspace_, vehicle_);
  const Configuration a = Q(Vec3(-3, 0.5, 0.5)), b = Q(Vec3(4, 0.5, 0.5));
  ASSERT_TRUE(validator.IsFree(a));
  ASSERT_TRUE(validator.IsFree(b));
  EXPECT_FALSE(validator.IsMoveFree(a, b));
  EXPECT_TRUE(validator.IsMoveFree(Q(Vec3(-3, 0.5, 1 + kR + kGap)),
                                   Q(Vec3(4, 0.5, 1 + kR + kGap))));
}

TEST_F(MotionValidatorTest, ConstructorRejectsInvalidOptions) {
  VehicleOptions no_radius = vehicle_;
  no_radius.radius = 0.0;
  EXPECT_THROW({ MotionValidator v(box_, cspace_, no_radius); }, InputError);
  CspaceBox bad = cspace_;
  bad.max_pitch = 2.0;
  EXPECT_THROW({ MotionValidator v(box_, bad, vehicle_); }, InputError);
}

}  // namespace
}  // namespace coverwalk
