// The procedural stand-ins for the paper's structures: counts, closedness,
// outward winding, exact geometry, reproducible random placement, the weave's
// clearance and input errors.
#include "core/procedural_structures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"

namespace coverwalk {
namespace {

// Closed and consistently wound: every directed edge of triangles
// [first, last) appears once and its reverse once, so every undirected edge
// is used by exactly two triangles with opposite orientations. (Local helper:
// the topology module is developed separately.)
::testing::AssertionResult IsClosedAndConsistent(const TriangleMesh& mesh,
                                                 int32_t first = 0,
                                                 int32_t last = -1) {
  if (last < 0) last = mesh.num_triangles();
  std::map<std::pair<int32_t, int32_t>, int> directed;
  for (int32_t t = first; t < last; ++t) {
    const Triangle& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) ++directed[{tri[k], tri[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    if (edge.first == edge.second) {
      return ::testing::AssertionFailure() << "degenerate edge " << edge.first;
    }
    const auto reverse = directed.find({edge.second, edge.first});
    const int reverse_count = reverse == directed.end() ? 0 : reverse->second;
    if (count != 1 || reverse_count != 1) {
      return ::testing::AssertionFailure()
             << "edge (" << edge.first << ", " << edge.second << ") used "
             << count << " times, reverse " << reverse_count << " times";
    }
  }
  return ::testing::AssertionSuccess();
}

// Signed volume by the divergence theorem: positive for outward winding.
double SignedVolume(const TriangleMesh& mesh, int32_t first = 0,
                    int32_t last = -1) {
  if (last < 0) last = mesh.num_triangles();
  double volume = 0.0;
  for (int32_t t = first; t < last; ++t) {
    volume += mesh.Corner(t, 0).dot(mesh.Corner(t, 1).cross(mesh.Corner(t, 2)));
  }
  return volume / 6.0;
}

// ---------------------------------------------------------------- sphere --

TEST(UvSphere, DefaultsHave482VerticesAnd960Triangles) {
  const TriangleMesh sphere = MakeUvSphere(UvSphereOptions());
  EXPECT_EQ(sphere.num_vertices(), 482);
  EXPECT_EQ(sphere.num_triangles(), 960);
}

TEST(UvSphere, CountsAreSegmentsTimesRingsPlusPoles) {
  UvSphereOptions options;
  options.segments = 7;
  options.rings = 3;
  const TriangleMesh sphere = MakeUvSphere(options);
  EXPECT_EQ(sphere.num_vertices(), 7 * 3 + 2);
  EXPECT_EQ(sphere.num_triangles(), 2 * 7 * 3);
  EXPECT_TRUE(IsClosedAndConsistent(sphere));
}

TEST(UvSphere, EveryVertexIsRadiusFromTheCenter) {
  UvSphereOptions options;
  options.radius = 7.5;
  options.center = Vec3(10, -3, 2);
  const TriangleMesh sphere = MakeUvSphere(options);
  for (const Vec3& v : sphere.vertices) {
    EXPECT_NEAR((v - options.center).norm(), 7.5, 1e-12);
  }
  EXPECT_EQ(sphere.vertices.front(), options.center + Vec3(0, 0, 7.5));
  EXPECT_EQ(sphere.vertices.back(), options.center - Vec3(0, 0, 7.5));
}

TEST(UvSphere, IsClosedAndWoundOutward) {
  UvSphereOptions options;
  options.center = Vec3(1, 2, 3);
  const TriangleMesh sphere = MakeUvSphere(options);
  EXPECT_TRUE(IsClosedAndConsistent(sphere));
  const double ball = 4.0 / 3.0 * kPi * std::pow(options.radius, 3);
  const double volume = SignedVolume(sphere);
  EXPECT_GT(volume, 0.95 * ball);
  EXPECT_LT(volume, ball);  // inscribed polyhedron
  for (int32_t t = 0; t < sphere.num_triangles(); ++t) {
    const Vec3 centroid =
        (sphere.Corner(t, 0) + sphere.Corner(t, 1) + sphere.Corner(t, 2)) / 3.0;
    EXPECT_GT(
        sphere.TriangleNormal(t).dot((centroid - options.center).normalized()),
        0.9)
        << "triangle " << t;
    EXPECT_GT(sphere.TriangleArea(t), 0.0);
  }
}

TEST(UvSphere, InvalidOptionsThrowInputErrorNamingTheField) {
  struct Case {
    UvSphereOptions options;
    const char* field;
  };
  std::vector<Case> cases(5);
  cases[0].options.radius = 0.0;
  cases[0].field = "radius";
  cases[1].options.radius = std::numeric_limits<double>::quiet_NaN();
  cases[1].field = "radius";
  cases[2].options.segments = 2;
  cases[2].field = "segments";
  cases[3].options.rings = 0;
  cases[3].field = "rings";
  cases[4].options.center.x() = std::numeric_limits<double>::infinity();
  cases[4].field = "center";
  for (const Case& c : cases) {
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error));
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    EXPECT_THROW(MakeUvSphere(c.options), InputError) << c.field;
  }
  EXPECT_TRUE(UvSphereOptions().IsValid(nullptr));
}

// ----------------------------------------------------------------- cubes --

// Bounds of cube c (its 14 vertices).
Aabb CubeBounds(const TriangleMesh& mesh, int c) {
  Aabb box;
  for (int v = 0; v < 14; ++v) box.Extend(mesh.vertices[14 * c + v]);
  return box;
}

double BoxDistance(const Aabb& a, const Aabb& b) {
  double d2 = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double g =
        std::max(a.min[axis] - b.max[axis], b.min[axis] - a.max[axis]);
    if (g > 0.0) d2 += g * g;
  }
  return std::sqrt(d2);
}

TEST(RandomCubes, SixCubesHave84VerticesAnd144Triangles) {
  const TriangleMesh cubes = MakeRandomCubes(RandomCubesOptions());
  EXPECT_EQ(cubes.num_vertices(), 84);
  EXPECT_EQ(cubes.num_triangles(), 144);
}

TEST(RandomCubes, EachCubeIsClosedOutwardAndAxisAligned) {
  RandomCubesOptions options;
  options.edge = 1.5;
  options.min_gap = 0.5;
  const TriangleMesh cubes = MakeRandomCubes(options);
  EXPECT_TRUE(IsClosedAndConsistent(cubes));
  for (int c = 0; c < options.count; ++c) {
    EXPECT_TRUE(IsClosedAndConsistent(cubes, 24 * c, 24 * c + 24)) << c;
    EXPECT_NEAR(SignedVolume(cubes, 24 * c, 24 * c + 24), std::pow(1.5, 3),
                1e-9);
    const Aabb box = CubeBounds(cubes, c);
    EXPECT_NEAR((box.Size() - Vec3::Constant(1.5)).norm(), 0.0, 1e-12);
    // Every vertex is a corner or a face centre of that box.
    std::set<std::vector<double>> distinct;
    for (int v = 0; v < 14; ++v) {
      const Vec3 rel = (cubes.vertices[14 * c + v] - box.Center()) / 0.75;
      const Vec3 mag = rel.cwiseAbs();
      const double sum = mag.sum();
      EXPECT_TRUE(std::abs(sum - 3.0) < 1e-9 || std::abs(sum - 1.0) < 1e-9)
          << sum;
      distinct.insert({rel.x(), rel.y(), rel.z()});
    }
    EXPECT_EQ(distinct.size(), 14u);
    // Outward: every triangle's normal points away from the cube centre.
    for (int32_t t = 24 * c; t < 24 * c + 24; ++t) {
      const Vec3 centroid =
          (cubes.Corner(t, 0) + cubes.Corner(t, 1) + cubes.Corner(t, 2)) / 3.0;
      EXPECT_GT(cubes.TriangleNormal(t).dot(centroid - box.Center()), 0.0);
    }
  }
}

TEST(RandomCubes, EachFaceIsFourTrianglesAroundItsCentre) {
  const TriangleMesh cubes = MakeRandomCubes(RandomCubesOptions());
  for (int32_t t = 0; t < cubes.num_triangles(); ++t) {
    const int c = t / 24;
    const int32_t centre = cubes.triangles[t][0];
    EXPECT_GE(centre, 14 * c + 8);
    EXPECT_LT(centre, 14 * c + 14);
    // The centre is the mean of the face's corners.
    const int32_t face_first = t - t % 4;
    Vec3 mean = Vec3::Zero();
    for (int q = 0; q < 4; ++q) {
      EXPECT_EQ(cubes.triangles[face_first + q][0], centre);
      mean += cubes.vertices[cubes.triangles[face_first + q][1]];
    }
    EXPECT_NEAR((mean / 4.0 - cubes.vertices[centre]).norm(), 0.0, 1e-12);
  }
}

TEST(RandomCubes, CubesKeepMinGapAndCentresStayInTheRegionForManySeeds) {
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    RandomCubesOptions options;
    options.seed = seed;
    options.count = 8;
    options.min_gap = 1.2;
    const TriangleMesh cubes = MakeRandomCubes(options);
    ASSERT_EQ(cubes.num_triangles(), 24 * 8);
    for (int a = 0; a < options.count; ++a) {
      const Aabb box_a = CubeBounds(cubes, a);
      EXPECT_TRUE(options.region.Contains(box_a.Center())) << seed;
      for (int b = a + 1; b < options.count; ++b) {
        EXPECT_GE(BoxDistance(box_a, CubeBounds(cubes, b)), 1.2 - 1e-12)
            << "seed " << seed << " cubes " << a << ", " << b;
      }
    }
  }
}

TEST(RandomCubes, ZeroMinGapStillKeepsCubesApart) {
  RandomCubesOptions options;
  options.count = 40;
  options.edge = 1.0;
  options.min_gap = 0.0;
  options.region = Aabb(Vec3(-3, -3, -3), Vec3(3, 3, 3));
  const TriangleMesh cubes = MakeRandomCubes(options);
  for (int a = 0; a < options.count; ++a) {
    for (int b = a + 1; b < options.count; ++b) {
      EXPECT_GT(BoxDistance(CubeBounds(cubes, a), CubeBounds(cubes, b)), 0.0);
    }
  }
}

TEST(RandomCubes, SameSeedGivesTheIdenticalMesh) {
  RandomCubesOptions options;
  options.seed = 12345;
  const TriangleMesh a = MakeRandomCubes(options);
  const TriangleMesh b = MakeRandomCubes(options);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(RandomCubes, DifferentSeedsGiveDifferentPlacements) {
  std::vector<TriangleMesh> meshes;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    RandomCubesOptions options;
    options.seed = seed;
    meshes.push_back(MakeRandomCubes(options));
  }
  for (size_t i = 0; i < meshes.size(); ++i) {
    for (size_t j = i + 1; j < meshes.size(); ++j) {
      EXPECT_NE(meshes[i].vertices, meshes[j].vertices)
          << i + 1 << " vs " << j + 1;
      EXPECT_EQ(meshes[i].triangles, meshes[j].triangles);  // same topology
    }
  }
}

// The placement is a documented function of the seed (mt19937_64 and an
// explicit 53-bit mapping), so it is pinned here for every platform.
TEST(RandomCubes, SeedOnePlacementIsPinned) {
  const TriangleMesh cubes = MakeRandomCubes(RandomCubesOptions());
  const Vec3 expected[2] = {
      Vec3(-3.6612335598746739, -3.6359296363380276, -0.48785096155461893),
      Vec3(-4.7897577158327298, -1.4910188621708054, 4.1135804791117678)};
  for (int c = 0; c < 2; ++c) {
    EXPECT_NEAR((CubeBounds(cubes, c).Center() - expected[c]).norm(), 0.0,
                1e-12)
        << c;
  }
}

TEST(RandomCubes, CentresSpreadOverTheWholeRegionAcrossSeeds) {
  // 600 centres from 100 seeds: each octant of the region expects 75.
  std::vector<int> octant(8, 0);
  for (uint64_t seed = 100; seed < 200; ++seed) {
    RandomCubesOptions options;
    options.seed = seed;
    const TriangleMesh cubes = MakeRandomCubes(options);
    for (int c = 0; c < options.count; ++c) {
      const Vec3 p = CubeBounds(cubes, c).Center();
      ++octant[(p.x() > 0) + 2 * (p.y() > 0) + 4 * (p.z() > 0)];
    }
  }
  for (int o = 0; o < 8; ++o) {
    EXPECT_GT(octant[o], 45) << o;
    EXPECT_LT(octant[o], 105) << o;
  }
}

TEST(RandomCubes, ImpossiblePlacementThrowsInputErrorAfterMaxTries) {
  RandomCubesOptions options;
  options.count = 30;
  options.edge = 3.0;
  options.region = Aabb(Vec3::Zero(), Vec3::Ones());
  options.max_tries = 500;
  try {
    MakeRandomCubes(options);
    FAIL() << "30 cubes of 3 m in a 1 m box were placed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_tries"), std::string::npos)
        << e.what();
  }
}

TEST(RandomCubes, InvalidOptionsThrowInputErrorNamingTheField) {
  struct Case {
    RandomCubesOptions options;
    const char* field;
  };
  std::vector<Case> cases(6);
  cases[0].options.count = 0;
  cases[0].field = "count";
  cases[1].options.edge = -1.0;
  cases[1].field = "edge";
  cases[2].options.region = Aabb();
  cases[2].field = "region";
  cases[3].options.min_gap = -0.5;
  cases[3].field = "min_gap";
  cases[4].options.max_tries = 0;
  cases[4].field = "max_tries";
  cases[5].options.edge = std::numeric_limits<double>::infinity();
  cases[5].field = "edge";
  for (const Case& c : cases) {
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error));
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    EXPECT_THROW(MakeRandomCubes(c.options), InputError) << c.field;
  }
  EXPECT_TRUE(RandomCubesOptions().IsValid(nullptr));
}

// ----------------------------------------------------------------- tubes --

// Ring centres of tube t: the mean of each ring's vertices (a regular polygon
// around the centre line).
std::vector<Vec3> CentrePolyline(const TriangleMesh& mesh,
                                 const InterwovenTubesOptions& o, int t) {
  std::vector<Vec3> centres(o.along, Vec3::Zero());
  for (int k = 0; k < o.along; ++k) {
    for (int l = 0; l < o.around; ++l) {
      centres[k] += mesh.vertices[(t * o.along + k) * o.around + l];
    }
    centres[k] /= o.around;
  }
  return centres;
}

// Distance between segments: golden-section search over the first segment's
// parameter of the (convex) distance to the second segment.
double SegmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                       const Vec3& q1) {
  auto f = [&](double s) {
    return PointSegmentDistance(p0 + s * (p1 - p0), q0, q1);
  };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = 0.0, hi = 1.0;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 80; ++it) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({f(0.0), f(1.0), f(0.5 * (lo + hi))});
}

double PolylineDistance(const std::vector<Vec3>& p,
                        const std::vector<Vec3>& q) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.size(); ++i) {
    for (size_t j = 0; j < q.size(); ++j) {
      best = std::min(best, SegmentDistance(p[i], p[(i + 1) % p.size()], q[j],
                                            q[(j + 1) % q.size()]));
    }
  }
  return best;
}

std::vector<InterwovenTubesOptions> TubeVariants() {
  std::vector<InterwovenTubesOptions> variants(6);
  variants[1].tubes = 2;
  variants[2].tubes = 3;
  variants[2].waves = 3;
  variants[2].tube_radius = 0.6;
  variants[3].tubes = 5;
  variants[3].tube_radius = 0.4;
  variants[3].along = 60;
  variants[4].waves = 1;
  variants[4].around = 5;
  variants[5].size = 30.0;
  variants[5].tube_radius = 1.2;
  variants[5].scale = 0.5;
  return variants;
}

TEST(InterwovenTubes, DefaultsHave1280VerticesAnd2560Triangles) {
  const InterwovenTubesOptions options;
  const TriangleMesh tubes = MakeInterwovenTubes(options);
  EXPECT_EQ(tubes.num_vertices(), 4 * 8 * 40);
  EXPECT_EQ(tubes.num_vertices(), 1280);
  EXPECT_EQ(tubes.num_triangles(), 2560);
}

TEST(InterwovenTubes, EveryTubeIsClosedAndWoundOutward) {
  for (const InterwovenTubesOptions& o : TubeVariants()) {
    const TriangleMesh tubes = MakeInterwovenTubes(o);
    const int32_t per_tube = 2 * o.around * o.along;
    ASSERT_EQ(tubes.num_triangles(), per_tube * o.tubes);
    ASSERT_EQ(tubes.num_vertices(), o.around * o.along * o.tubes);
    EXPECT_TRUE(IsClosedAndConsistent(tubes));
    const double r = o.tube_radius * o.scale;
    // Prism cross-section area of the `around`-gon inscribed in the circle.
    const double section =
        0.5 * o.around * r * r * std::sin(2.0 * kPi / o.around);
    for (int t = 0; t < o.tubes; ++t) {
      EXPECT_TRUE(
          IsClosedAndConsistent(tubes, per_tube * t, per_tube * (t + 1)));
      const std::vector<Vec3> centres = CentrePolyline(tubes, o, t);
      double length = 0.0;
      for (int k = 0; k < o.along; ++k) {
        length += (centres[(k + 1) % o.along] - centres[k]).norm();
      }
      const double volume =
          SignedVolume(tubes, per_tube * t, per_tube * (t + 1));
      EXPECT_GT(volume, 0.9 * section * length) << "tube " << t;
      EXPECT_LT(volume, 1.1 * section * length) << "tube " << t;
    }
  }
}

TEST(InterwovenTubes, RingsAreCirclesOfTubeRadiusAroundTheCentreLine) {
  for (const InterwovenTubesOptions& o : TubeVariants()) {
    const TriangleMesh tubes = MakeInterwovenTubes(o);
    const double r = o.tube_radius * o.scale;
    for (int t = 0; t < o.tubes; ++t) {
      const std::vector<Vec3> centres = CentrePolyline(tubes, o, t);
      for (int k = 0; k < o.along; ++k) {
        for (int l = 0; l < o.around; ++l) {
          const Vec3& v = tubes.vertices[(t * o.along + k) * o.around + l];
          EXPECT_NEAR((v - centres[k]).norm(), r, 1e-9 * o.size * o.scale);
        }
      }
    }
  }
}

TEST(InterwovenTubes, CentreLinesOfDifferentTubesStayMoreThanTwoRadiiApart) {
  for (const InterwovenTubesOptions& o : TubeVariants()) {
    const TriangleMesh tubes = MakeInterwovenTubes(o);
    double closest = std::numeric_limits<double>::infinity();
    std::vector<std::vector<Vec3>> centres;
    for (int t = 0; t < o.tubes; ++t)
      centres.push_back(CentrePolyline(tubes, o, t));
    for (int a = 0; a < o.tubes; ++a) {
      for (int b = a + 1; b < o.tubes; ++b) {
        closest = std::min(closest, PolylineDistance(centres[a], centres[b]));
      }
    }
    EXPECT_GT(closest, 2.0 * o.tube_radius * o.scale)
        << o.tubes << " tubes, " << o.waves << " waves";
    EXPECT_NEAR(closest, InterwovenTubesClearance(o), 1e-6 * o.size * o.scale);
  }
  // The defaults leave a gap of about half a metre between tube surfaces.
  EXPECT_GT(InterwovenTubesClearance(InterwovenTubesOptions()), 1.4);
}

TEST(InterwovenTubes, ATubeStaysAwayFromItselfAwayFromABend) {
  for (const InterwovenTubesOptions& o : TubeVariants()) {
    const TriangleMesh tubes = MakeInterwovenTubes(o);
    const std::vector<Vec3> c = CentrePolyline(tubes, o, 0);
    const double r = o.tube_radius * o.scale;
    std::vector<double> arc(o.along + 1, 0.0);
    for (int k = 0; k < o.along; ++k) {
      arc[k + 1] = arc[k] + (c[(k + 1) % o.along] - c[k]).norm();
    }
    const double total = arc[o.along];
    for (int i = 0; i < o.along; ++i) {
      for (int j = i + 1; j < o.along; ++j) {
        const double apart =
            std::min(arc[j] - arc[i + 1], total - arc[j + 1] + arc[i]);
        if (apart < 4.0 * r) continue;
        EXPECT_GT(SegmentDistance(c[i], c[(i + 1) % o.along], c[j],
                                  c[(j + 1) % o.along]),
                  2.0 * r);
      }
    }
  }
}

// Where the ray from the z axis at polar angle phi meets a closed polyline
// that winds once around the axis: plan radius and height there.
std::pair<double, double> RadiusAndHeightAt(const std::vector<Vec3>& line,
                                            double phi) {
  const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
  for (size_t i = 0; i < line.size(); ++i) {
    const Vec3& a = line[i];
    const Vec3& b = line[(i + 1) % line.size()];
    // a + w (b - a) on the ray: cross(dir, point) = 0, dot(dir, point) > 0.
    const Eigen::Vector2d pa = a.head<2>(), pb = b.head<2>();
    const double ca = dir.x() * pa.y() - dir.y() * pa.x();
    const double cb = dir.x() * pb.y() - dir.y() * pb.x();
    if ((ca > 0.0 && cb > 0.0) || (ca < 0.0 && cb < 0.0) || ca == cb) continue;
    const double w = ca / (ca - cb);
    const Eigen::Vector2d p = pa + w * (pb - pa);
    if (p.dot(dir) <= 0.0) continue;
    return {p.norm(), a.z() + w * (b.z() - a.z())};
  }
  ADD_FAILURE() << "no intersection at angle " << phi;
  return {0.0, 0.0};
}

// In plan view every pair of tubes crosses 2 * waves times, and the upper
// tube alternates from one crossing to the next: a weave, not a stack.
TEST(InterwovenTubes, PairsCrossTwiceAWaveAlternatelyOverAndUnder) {
  for (const InterwovenTubesOptions& o : TubeVariants()) {
    const TriangleMesh tubes = MakeInterwovenTubes(o);
    const std::vector<Vec3> p = CentrePolyline(tubes, o, 0);
    const int samples = 8 * o.along;
    for (int t = 1; t < o.tubes; ++t) {
      const std::vector<Vec3> q = CentrePolyline(tubes, o, t);
      // Sign changes of the plan-radius difference around the axis, and the
      // height difference where each happens.
      std::vector<double> dr(samples), dz(samples);
      for (int k = 0; k < samples; ++k) {
        const double phi = 2.0 * kPi * (k + 0.5) / samples;
        const auto [r0, z0] = RadiusAndHeightAt(p, phi);
        const auto [r1, z1] = RadiusAndHeightAt(q, phi);
        dr[k] = r0 - r1;
        dz[k] = z0 - z1;
      }
      std::vector<double> crossing_dz;
      for (int k = 0; k < samples; ++k) {
        const int next = (k + 1) % samples;
        if ((dr[k] < 0.0) != (dr[next] < 0.0)) {
          const double w = dr[k] / (dr[k] - dr[next]);
          crossing_dz.push_back(dz[k] + w * (dz[next] - dz[k]));
        }
      }
      ASSERT_EQ(crossing_dz.size(), static_cast<size_t>(2 * o.waves))
          << o.tubes << " tubes, pair (0, " << t << ")";
      for (size_t k = 0; k < crossing_dz.size(); ++k) {
        const double next = crossing_dz[(k + 1) % crossing_dz.size()];
        EXPECT_GT(std::abs(crossing_dz[k]), 2.0 * o.tube_radius * o.scale);
        EXPECT_LT(crossing_dz[k] * next, 0.0) << "crossing " << k;
      }
    }
  }
}

TEST(InterwovenTubes, ScaleMultipliesEveryCoordinate) {
  InterwovenTubesOptions one;
  InterwovenTubesOptions two;
  two.scale = 2.0;
  const TriangleMesh a = MakeInterwovenTubes(one);
  const TriangleMesh b = MakeInterwovenTubes(two);
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  for (int32_t v = 0; v < a.num_vertices(); ++v) {
    EXPECT_EQ(b.vertices[v], 2.0 * a.vertices[v]);
  }
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(InterwovenTubes, CentreLinesFitInADiscOfDiameterSize) {
  InterwovenTubesOptions o;
  o.size = 20.0;
  o.tube_radius = 1.0;
  const TriangleMesh tubes = MakeInterwovenTubes(o);
  double widest = 0.0;
  for (int t = 0; t < o.tubes; ++t) {
    for (const Vec3& c : CentrePolyline(tubes, o, t)) {
      widest = std::max(widest, c.head<2>().norm());
    }
  }
  EXPECT_LE(widest, 10.0 + 1e-9);
  EXPECT_GT(widest, 9.5);
  const Aabb box = tubes.Bounds();
  EXPECT_LE(box.Size().x(), 22.0 + 1e-9);
  EXPECT_LE(box.Size().y(), 22.0 + 1e-9);
}

TEST(InterwovenTubes, TouchingTubesAreRejectedWithTheAcceptedRange) {
  InterwovenTubesOptions o;
  o.tube_radius = 0.9;  // centre lines about 1.5 m apart
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("tube_radius"), std::string::npos) << error;
  EXPECT_NE(error.find("accepted"), std::string::npos) << error;
  EXPECT_THROW(MakeInterwovenTubes(o), InputError);
  // Just below half the clearance is accepted.
  o.tube_radius = 0.499 * InterwovenTubesClearance(o);
  EXPECT_TRUE(o.IsValid(&error)) << error;
}

TEST(InterwovenTubes, InvalidOptionsThrowInputErrorNamingTheField) {
  struct Case {
    InterwovenTubesOptions options;
    const char* field;
  };
  std::vector<Case> cases(9);
  cases[0].options.tubes = 1;
  cases[0].field = "tubes";
  cases[1].options.size = 0.0;
  cases[1].field = "size";
  cases[2].options.tube_radius = -0.5;
  cases[2].field = "tube_radius";
  cases[3].options.around = 2;
  cases[3].field = "around";
  cases[4].options.along = 7;
  cases[4].field = "along";
  cases[5].options.waves = 0;
  cases[5].field = "waves";
  cases[6].options.waves = 3;
  cases[6].options.along = 10;  // fewer than 4 segments a wave
  cases[6].field = "along";
  cases[7].options.scale = 0.0;
  cases[7].field = "scale";
  cases[8].options.size = std::numeric_limits<double>::quiet_NaN();
  cases[8].field = "size";
  for (const Case& c : cases) {
    std::string error;
    EXPECT_FALSE(c.options.IsValid(&error));
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    EXPECT_THROW(MakeInterwovenTubes(c.options), InputError) << c.field;
  }
  EXPECT_TRUE(InterwovenTubesOptions().IsValid(nullptr));
}

}  // namespace
}  // namespace coverwalk
