// Facts about the generalised winding number and the buried-node
// classification (core/winding_number.h, core/buried_nodes.h) on composite
// scenes whose answer is known from their geometry: two overlapping boxes, a
// cylinder through a plate, blades pushed into a closed and into an open
// hub, a single open sheet; and about the roadmap that leaves buried nodes
// out.
#include "core/buried_nodes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "core/errors.h"
#include "core/inspection_problem.h"
#include "core/procedural_structures.h"
#include "core/roadmap_builder.h"
#include "core/winding_number.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

std::unique_ptr<InspectionProblem> Problem(std::vector<ScenePart> parts,
                                           double spacing) {
  return test::MakeProblem(std::move(parts), spacing);
}

ScenePart Part(const std::string& name, TriangleMesh mesh) {
  ScenePart part;
  part.name = name;
  part.mesh = std::move(mesh);
  return part;
}

// A prism of `segments` sides around the z axis (radius to the corners),
// from z0 to z1, wound outwards; with caps or open at both ends.
TriangleMesh Cylinder(double radius, double z0, double z1, int segments,
                      bool caps) {
  TriangleMesh m;
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * kPi * i / segments;
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z0);
    m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z1);
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.push_back({2 * i, 2 * j, 2 * j + 1});
    m.triangles.push_back({2 * i, 2 * j + 1, 2 * i + 1});
  }
  if (caps) {
    const int bottom = m.num_vertices();
    m.vertices.emplace_back(0, 0, z0);
    m.vertices.emplace_back(0, 0, z1);
    for (int i = 0; i < segments; ++i) {
      const int j = (i + 1) % segments;
      m.triangles.push_back({bottom, 2 * j, 2 * i});
      m.triangles.push_back({bottom + 1, 2 * i + 1, 2 * j + 1});
    }
  }
  return m;
}

// The square [-h, h]^2 at z = 0, normal +z.
TriangleMesh Sheet(double h) {
  TriangleMesh m;
  m.vertices = {Vec3(-h, -h, 0), Vec3(h, -h, 0), Vec3(h, h, 0), Vec3(-h, h, 0)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// Signed depth of p inside the box: > 0 inside, < 0 outside.
double Depth(const Aabb& box, const Vec3& p) {
  const Vec3 in = (p - box.min).cwiseMin(box.max - p);
  if ((in.array() >= 0.0).all()) return in.minCoeff();
  return -(p - p.cwiseMax(box.min).cwiseMin(box.max)).norm();
}

int32_t Part(const InspectionProblem& p, int32_t node) {
  return p.scene().triangle_part()[p.structure().nodes[node].triangle];
}

BuriedNodes Classify(const InspectionProblem& p, int threads = 0) {
  return ClassifyBuriedNodes(p, BuriedNodeOptions(), threads);
}

TEST(WindingNumber, IsOneInsideAClosedBoxZeroOutsideAndAddsUpOverParts) {
  TriangleMesh m = MakeBox(Aabb(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  EXPECT_NEAR(WindingNumber(m, Vec3(1, 1, 1)), 1.0, 1e-12);
  EXPECT_NEAR(WindingNumber(m, Vec3(0.01, 1.9, 0.5)), 1.0, 1e-12);
  EXPECT_NEAR(WindingNumber(m, Vec3(3, 1, 1)), 0.0, 1e-12);
  EXPECT_NEAR(WindingNumber(m, Vec3(-0.01, 1, 1)), 0.0, 1e-12);
  m.Append(MakeBox(Aabb(Vec3(1, 1, 1), Vec3(3, 3, 3))));
  EXPECT_NEAR(WindingNumber(m, Vec3(1.5, 1.5, 1.5)), 2.0, 1e-12);
  EXPECT_NEAR(WindingNumber(m, Vec3(2.5, 2.5, 2.5)), 1.0, 1e-12);
  // Inside out: -1.
  TriangleMesh inverted = MakeBox(Aabb(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  for (Triangle& t : inverted.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(WindingNumber(inverted, Vec3(1, 1, 1)), -1.0, 1e-12);
}

// A rectangle a x b seen from height d above its centre subtends
// 4 asin(ab / sqrt((a^2 + 4 d^2)(b^2 + 4 d^2))): w is that over 4 pi, positive
// on the side its normal points away from, and jumps by 1 across it.
TEST(WindingNumber, OfAnOpenSheetIsItsSolidAngleOverFourPi) {
  const TriangleMesh sheet = Sheet(1.0);  // a = b = 2
  for (double d : {0.01, 0.5, 1.0, 3.0}) {
    const double expected =
        std::asin(4.0 / (4.0 + 4.0 * d * d)) / kPi;  // 4 asin(.) / (4 pi)
    EXPECT_NEAR(WindingNumber(sheet, Vec3(0, 0, -d)), expected, 1e-12) << d;
    EXPECT_NEAR(WindingNumber(sheet, Vec3(0, 0, d)), -expected, 1e-12) << d;
  }
  EXPECT_NEAR(WindingNumber(sheet, Vec3(0, 0, -1e-9)) -
                  WindingNumber(sheet, Vec3(0, 0, 1e-9)),
              1.0, 1e-6);
}

TEST(WindingNumber, OverListedTrianglesSumsOnlyThose) {
  TriangleMesh m = MakeBox(Aabb(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  m.Append(MakeBox(Aabb(Vec3(1, 1, 1), Vec3(3, 3, 3))));
  std::vector<int32_t> second(12);
  for (int32_t t = 0; t < 12; ++t) second[t] = 12 + t;
  EXPECT_NEAR(WindingNumber(m, second, Vec3(1.5, 1.5, 1.5)), 1.0, 1e-12);
  EXPECT_NEAR(WindingNumber(m, second, Vec3(0.5, 0.5, 0.5)), 0.0, 1e-12);
  EXPECT_EQ(WindingNumber(m, std::vector<int32_t>{}, Vec3(1.5, 1.5, 1.5)), 0.0);
}

// Two closed boxes overlapping in [1, 2]^3, never merged (two parts): the
// nodes of each box's faces inside the other box are buried, the rest not.
TEST(BuriedNodes, FacesOfTwoOverlappingBoxesInsideEachOtherAreBuried) {
  const Aabb boxes[2] = {Aabb(Vec3(0, 0, 0), Vec3(2, 2, 2)),
                         Aabb(Vec3(1, 1, 1), Vec3(3, 3, 3))};
  std::vector<ScenePart> parts;
  parts.push_back(Part("a", MakeBox(boxes[0])));
  parts.push_back(Part("b", MakeBox(boxes[1])));
  const auto p = Problem(std::move(parts), 0.2);
  const BuriedNodes b = Classify(*p);
  ASSERT_EQ(b.buried.size(), static_cast<size_t>(p->structure().size()));
  int inside = 0;
  for (int32_t k = 0; k < p->structure().size(); ++k) {
    const Aabb& other = boxes[1 - Part(*p, k)];
    const double depth = Depth(other, p->structure().nodes[k].position);
    if (depth > 1e-6) {
      ++inside;
      EXPECT_EQ(b.buried[k], 1) << "node " << k << " depth " << depth;
      EXPECT_EQ(b.holder[k], 1 - Part(*p, k)) << k;  // component = part here
    } else if (depth < -1e-6) {
      EXPECT_EQ(b.buried[k], 0) << "node " << k << " depth " << depth;
    }
  }
  EXPECT_GT(inside, 20);
  EXPECT_GE(b.count, inside);
  EXPECT_GE(b.candidates, b.count);
  EXPECT_EQ(b.closed_components, 2);
  ASSERT_EQ(b.components.size(), 2u);
  EXPECT_EQ(b.components[0].triangles, 12);
  for (int32_t k = 0; k < p->structure().size(); ++k) {
    if (!b.buried[k]) continue;
    EXPECT_EQ(b.Reason(k),
              std::string("buried inside the closed solid of part '") +
                  (Part(*p, k) == 0 ? "b" : "a") + "' (component " +
                  std::to_string(1 - Part(*p, k)) + ", 12 triangles)");
  }
  EXPECT_NE(b.OneLine().find(std::to_string(b.count) + " of "),
            std::string::npos)
      << b.OneLine();
}

// A closed cylinder (radius 0.5) through a 0.5 m plate: the cylinder's wall
// inside the plate and the plate's faces inside the cylinder are buried.
TEST(BuriedNodes, CylinderThroughAPlateBuriesWhatEachHasInsideTheOther) {
  const double half = 0.25;
  const Aabb plate(Vec3(-2, -2, -half), Vec3(2, 2, half));
  const int segments = 32;
  const double radius = 0.5;
  const double inscribed = radius * std::cos(kPi / segments);
  std::vector<ScenePart> parts;
  parts.push_back(Part("plate", MakeBox(plate)));
  parts.push_back(
      Part("cylinder", Cylinder(radius, -1.5, 1.5, segments, /*caps=*/true)));
  const auto p = Problem(std::move(parts), 0.1);
  const BuriedNodes b = Classify(*p);
  int plate_inside = 0;
  int cylinder_inside = 0;
  for (int32_t k = 0; k < p->structure().size(); ++k) {
    const Vec3& x = p->structure().nodes[k].position;
    const double r = std::hypot(x.x(), x.y());
    if (Part(*p, k) == 0) {  // plate
      if (r < inscribed - 1e-3) {
        ++plate_inside;
        EXPECT_EQ(b.buried[k], 1) << "plate node " << k << " r " << r;
      } else if (r > radius + 1e-3) {
        EXPECT_EQ(b.buried[k], 0) << "plate node " << k << " r " << r;
      }
    } else {  // cylinder
      if (std::abs(x.z()) < half - 1e-3) {
        ++cylinder_inside;
        EXPECT_EQ(b.buried[k], 1) << "cylinder node " << k << " z " << x.z();
      } else if (std::abs(x.z()) > half + 1e-3) {
        EXPECT_EQ(b.buried[k], 0) << "cylinder node " << k << " z " << x.z();
      }
    }
  }
  EXPECT_GT(plate_inside, 10);
  EXPECT_GT(cylinder_inside, 30);
}

// Three closed blades (0.8 x 0.1 x 2.7 m boxes) pushed radially into a hub
// of radius 1 along x, 2 m long. The hub's faces inside a blade are buried
// either way. With the hub closed by caps, the blade roots inside it are
// buried too; with the hub open at both ends, sight lines leave through the
// ends (a viewer in front of them sees the roots), and none is.
std::unique_ptr<InspectionProblem> BladesInHub(bool caps) {
  TriangleMesh hub = Cylinder(1.0, -1.0, 1.0, 48, caps);
  // Cylinder() is along z: turn it onto x.
  const Eigen::Isometry3d to_x(
      Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix());
  hub.Transform(to_x);
  std::vector<ScenePart> parts;
  parts.push_back(Part("hub", std::move(hub)));
  for (int i = 0; i < 3; ++i) {
    TriangleMesh blade =
        MakeBox(Aabb(Vec3(-0.4, -0.05, 0.3), Vec3(0.4, 0.05, 3.0)));
    blade.Transform(
        Eigen::Isometry3d(Eigen::AngleAxisd(2.0 * kPi * i / 3, Vec3::UnitX())
                              .toRotationMatrix()));
    parts.push_back(Part("blade", std::move(blade)));
  }
  return Problem(std::move(parts), 0.1);
}

// Whether x lies inside blade i (0.8 x 0.1 x 2.7 box turned by 120 i deg).
double BladeDepth(int i, const Vec3& x) {
  const Vec3 local =
      Eigen::AngleAxisd(-2.0 * kPi * i / 3, Vec3::UnitX()).toRotationMatrix() *
      x;
  return Depth(Aabb(Vec3(-0.4, -0.05, 0.3), Vec3(0.4, 0.05, 3.0)), local);
}

void ExpectHubFacesInsideBladesBuried(const InspectionProblem& p,
                                      const BuriedNodes& b, int* count) {
  for (int32_t k = 0; k < p.structure().size(); ++k) {
    if (Part(p, k) != 0) continue;
    const Vec3& x = p.structure().nodes[k].position;
    for (int i = 0; i < 3; ++i) {
      const double depth = BladeDepth(i, x);
      if (depth > 1e-3) {
        ++*count;
        EXPECT_EQ(b.buried[k], 1) << "hub node " << k << " in blade " << i;
      }
    }
  }
}

TEST(BuriedNodes, BladeRootsInsideAClosedHubAreBuried) {
  const auto p = BladesInHub(/*caps=*/true);
  const BuriedNodes b = Classify(*p);
  const double inscribed = std::cos(kPi / 48);
  int roots = 0;
  int hub_faces = 0;
  for (int32_t k = 0; k < p->structure().size(); ++k) {
    if (Part(*p, k) == 0) continue;
    const Vec3& x = p->structure().nodes[k].position;
    const double r = std::hypot(x.y(), x.z());
    if (r < inscribed - 1e-3) {
      ++roots;
      EXPECT_EQ(b.buried[k], 1) << "blade node " << k << " r " << r;
    } else if (r > 1.0 + 1e-3) {
      EXPECT_EQ(b.buried[k], 0) << "blade node " << k << " r " << r;
    }
  }
  ExpectHubFacesInsideBladesBuried(*p, b, &hub_faces);
  EXPECT_GT(roots, 100);
  EXPECT_GT(hub_faces, 10);
}

TEST(BuriedNodes, BladeRootsInsideAnOpenHubSeeOutThroughItsEnds) {
  const auto p = BladesInHub(/*caps=*/false);
  const BuriedNodes b = Classify(*p);
  int hub_faces = 0;
  for (int32_t k = 0; k < p->structure().size(); ++k) {
    if (Part(*p, k) == 0) continue;
    EXPECT_EQ(b.buried[k], 0) << "blade node " << k;
  }
  ExpectHubFacesInsideBladesBuried(*p, b, &hub_faces);
  EXPECT_GT(hub_faces, 10);
  EXPECT_EQ(b.count, hub_faces);
}

TEST(BuriedNodes, NothingOfASingleOpenSheetIsBuried) {
  std::vector<ScenePart> parts;
  parts.push_back(Part("sheet", Sheet(2.0)));
  const auto p = Problem(std::move(parts), 0.2);
  const BuriedNodes b = Classify(*p);
  EXPECT_EQ(b.closed_components, 0);
  EXPECT_EQ(b.count, 0);
  for (uint8_t x : b.buried) EXPECT_EQ(x, 0);
}

TEST(BuriedNodes, TheClassificationIsTheSameOnAnyThreadCount) {
  const auto p = BladesInHub(/*caps=*/true);
  const BuriedNodes one = Classify(*p, 1);
  const BuriedNodes three = Classify(*p, 3);
  EXPECT_GT(one.count, 0);
  EXPECT_EQ(one.buried, three.buried);
  EXPECT_EQ(one.holder, three.holder);
  EXPECT_EQ(one.candidates, three.candidates);
}

TEST(BuriedNodes, OffClassifiesNothing) {
  const auto p = BladesInHub(/*caps=*/true);
  BuriedNodeOptions off;
  off.exclude = false;
  const BuriedNodes b = ClassifyBuriedNodes(*p, off, 0);
  EXPECT_EQ(b.count, 0);
  EXPECT_EQ(b.candidates, 0);
  EXPECT_EQ(b.buried.size(), static_cast<size_t>(p->structure().size()));
  for (uint8_t x : b.buried) EXPECT_EQ(x, 0);
}

// A closed hub with a hole cut in its cap (an open part): the blade roots
// inside could be seen through the hole, so none is buried; the hub's faces
// inside the closed blades still are.
TEST(BuriedNodes, NothingInsideAPartWithAHoleIsBuried) {
  TriangleMesh hub = Cylinder(1.0, -1.0, 1.0, 48, /*caps=*/true);
  hub.triangles.pop_back();  // one cap triangle gone: a hole
  const Eigen::Isometry3d to_x(
      Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()).toRotationMatrix());
  hub.Transform(to_x);
  std::vector<ScenePart> parts;
  parts.push_back(Part("hub", std::move(hub)));
  parts.push_back(Part(
      "blade", MakeBox(Aabb(Vec3(-0.4, -0.05, 0.3), Vec3(0.4, 0.05, 3.0)))));
  const auto p = Problem(std::move(parts), 0.1);
  const BuriedNodes b = Classify(*p);
  EXPECT_EQ(b.closed_components, 1);
  int hub_faces = 0;
  for (int32_t k = 0; k < p->structure().size(); ++k) {
    if (Part(*p, k) == 1) {
      EXPECT_EQ(b.buried[k], 0) << "blade node " << k;
    } else if (BladeDepth(0, p->structure().nodes[k].position) > 1e-3) {
      ++hub_faces;
      EXPECT_EQ(b.buried[k], 1) << "hub node " << k;
    }
  }
  EXPECT_GT(hub_faces, 5);
}

RoadmapOptions Quiet() {
  RoadmapOptions options;
  options.seed = 3;
  options.progress = false;
  options.view_tries = 10;
  options.time_limit = 120.0;
  return options;
}

// The roadmap leaves the buried nodes out: it completes on the exposed ones,
// reports the buried ones unobservable with their reason, and every one of
// them is also unobservable to the roadmap that still has them as targets.
TEST(BuriedNodes, TheRoadmapCompletesOnTheExposedNodesAndListsTheBuried) {
  const auto p = BladesInHub(/*caps=*/true);
  const BuriedNodes buried = Classify(*p);
  ASSERT_GT(buried.count, 0);
  const RoadmapBuilder builder(Quiet(), p->sonar(), p->validator());
  const Configuration q0{Vec3(0, 0, 6), -kPi / 2};
  const RoadmapResult with = builder.Build(q0, &buried);
  EXPECT_EQ(with.status, RoadmapResult::Status::kComplete) << with.FullReport();
  EXPECT_EQ(with.buried, buried.count);
  EXPECT_EQ(with.buried_observed, 0);
  EXPECT_DOUBLE_EQ(with.exposed_coverage(), 1.0);
  EXPECT_NEAR(with.coverage(),
              1.0 - static_cast<double>(buried.count) / p->structure().size(),
              1e-12);
  ASSERT_EQ(with.graph.unobservable.size(), static_cast<size_t>(buried.count));
  for (const UnobservableNode& u : with.graph.unobservable) {
    EXPECT_EQ(buried.buried[u.node], 1) << u.node;
    EXPECT_EQ(u.reason, buried.Reason(u.node));
  }
  EXPECT_NE(with.OneLine().find(std::to_string(buried.count) + " buried"),
            std::string::npos)
      << with.OneLine();

  const RoadmapResult without = builder.Build(q0);
  std::vector<uint8_t> unobservable(buried.buried.size(), 0);
  for (const UnobservableNode& u : without.graph.unobservable) {
    unobservable[u.node] = 1;
  }
  for (size_t k = 0; k < buried.buried.size(); ++k) {
    if (buried.buried[k]) {
      EXPECT_EQ(unobservable[k], 1) << "node " << k;
    }
  }
  EXPECT_EQ(without.buried, 0);
  EXPECT_GT(without.view_searches, with.view_searches);
}

}  // namespace
}  // namespace coverwalk
