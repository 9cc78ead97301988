// Facts about the profiling-sonar model on hand-placed nodes with known
// answers (DESIGN.md, "Vehicle and sensor model").
#include "core/sonar_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"

namespace coverwalk {
namespace {

constexpr double kDown = -kPi / 2.0;  // sonar pitched straight down

// A unit-free plate of two triangles in the plane z = `z`, over
// [x0, x1] x [y0, y1].
TriangleMesh Plate(double x0, double x1, double y0, double y1, double z) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(x0, y0, z), Vec3(x1, y0, z), Vec3(x1, y1, z),
                   Vec3(x0, y1, z)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

// A structure of loose nodes (no triangles), each with an upward normal
// unless told otherwise, and the sonar over them.
class SonarFixture {
 public:
  SonarFixture(std::vector<Vec3> positions, const TriangleMesh& occluders,
               const SonarOptions& options = SonarOptions(),
               std::vector<Vec3> normals = {}) {
    for (size_t i = 0; i < positions.size(); ++i) {
      structure_.nodes.push_back(
          {positions[i], normals.empty() ? Vec3(0, 0, 1) : normals[i], -1});
    }
    index_ = std::make_unique<NodeIndex>(positions);
    rays_ = std::make_unique<RayCaster>(occluders);
    sonar_ = std::make_unique<SonarModel>(options, structure_, *index_, *rays_);
  }
  const SonarModel& sonar() const { return *sonar_; }

 private:
  Structure structure_;
  std::unique_ptr<NodeIndex> index_;
  std::unique_ptr<RayCaster> rays_;
  std::unique_ptr<SonarModel> sonar_;
};

// Occluders far away from every test, so that nothing blocks a sight line.
TriangleMesh FarAway() { return Plate(1000, 1001, 1000, 1001, 1000); }

Configuration At(double x, double y, double z, double pitch) {
  return Configuration{Vec3(x, y, z), pitch};
}

std::vector<int32_t> Ids(std::initializer_list<int32_t> ids) { return ids; }

TEST(SonarFrame, IsRightHandedAndOrthonormal) {
  for (double yaw : {-3.0, -1.0, 0.0, 0.7, 2.5}) {
    for (double pitch : {-1.5, -0.4, 0.0, 0.9, 1.5}) {
      const SonarFrame f = SonarFrame::FromYawPitch(yaw, pitch);
      EXPECT_NEAR(f.forward.norm(), 1.0, 1e-12);
      EXPECT_NEAR(f.lateral.norm(), 1.0, 1e-12);
      EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
      EXPECT_NEAR(f.forward.dot(f.lateral), 0.0, 1e-12);
      EXPECT_NEAR(f.normal.dot(f.forward.cross(f.lateral)), 1.0, 1e-12);
    }
  }
}

TEST(SonarFrame, LooksDownWithAVerticalFanAcrossTheTrackAtPitchMinus90) {
  const SonarFrame f = SonarFrame::FromYawPitch(0.0, kDown);
  EXPECT_NEAR((f.forward - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.lateral - Vec3(0, 1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((f.normal - Vec3(1, 0, 0)).norm(), 0.0, 1e-12);
}

// Arc along +x looking down: the fan plane x = p.x crosses the node at
// (4, 0, -5) at t* = 4 / 10, 5 m below the sensor.
TEST(SonarModel, ObservesNodeCrossedByFanPlaneAtTheAnalyticTime) {
  SonarFixture f({Vec3(4, 0, -5)}, FarAway());
  EXPECT_EQ(f.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)), Ids({0}));
  // The arc ends just before t* = 0.4 (x = 4): not crossed yet.
  EXPECT_TRUE(f.sonar().ObserveArc(At(0, 0, 0, 0), At(3.999, 0, 0, kDown)).empty());
  // ... and just after it: crossed.
  EXPECT_EQ(f.sonar().ObserveArc(At(0, 0, 0, 0), At(4.001, 0, 0, kDown)), Ids({0}));
  // Starting just past the crossing: t* < 0.
  EXPECT_TRUE(f.sonar().ObserveArc(At(4.001, 0, 0, 0), At(10, 0, 0, kDown)).empty());
}

TEST(SonarModel, DoesNotObserveNodeBehindTheStartOrPastTheEnd) {
  SonarFixture f({Vec3(-1, 0, -5), Vec3(11, 0, -5), Vec3(5, 0, -5)}, FarAway());
  EXPECT_EQ(f.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)), Ids({2}));
}

TEST(SonarModel, DoesNotObserveNodesOutOfRange) {
  // 0.5 m below (min range 1 m), 10.5 m below (max range 10 m), and the
  // limits themselves, which are in range.
  SonarFixture f({Vec3(5, 0, -0.5), Vec3(5, 0, -10.5), Vec3(5, 0, -1.0),
                  Vec3(5, 0, -10.0)},
                 FarAway());
  EXPECT_EQ(f.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)),
            Ids({2, 3}));
}

TEST(SonarModel, DoesNotObserveNodesOutsideTheFieldOfView) {
  // 5 m below and 1 m (11.3 deg) or 3 m (31.0 deg) to the side; the fan is
  // 30 deg wide (15 deg each side).
  SonarFixture f({Vec3(5, 1, -5), Vec3(5, 3, -5), Vec3(5, -1, -5),
                  Vec3(5, -3, -5)},
                 FarAway());
  EXPECT_EQ(f.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)),
            Ids({0, 2}));
  SonarOptions wide;
  wide.field_of_view_deg = 64.0;  // 32 deg each side
  SonarFixture g({Vec3(5, 1, -5), Vec3(5, 3, -5)}, FarAway(), wide);
  EXPECT_EQ(g.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)),
            Ids({0, 1}));
}

TEST(SonarModel, DoesNotObserveNodesBehindTheSonar) {
  // Looking down: a node above the track is in the fan plane's line but
  // behind the transducer (f.d < 0).
  SonarFixture f({Vec3(5, 0, 5)}, FarAway());
  EXPECT_TRUE(f.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)).empty());
}

TEST(SonarModel, MotionParallelToTheFanPlaneObservesNothingWithZeroThickness) {
  // Pitch 0: the fan is horizontal (normal +z); a horizontal move lies in it.
  SonarFixture f({Vec3(5, 0, 0), Vec3(8, 1, 0)}, FarAway());
  EXPECT_TRUE(f.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, 0)).empty());
  // A thick beam sweeps the same move: both nodes lie in its slab.
  SonarOptions thick;
  thick.beam_thickness = 0.2;
  SonarFixture g({Vec3(5, 0, 0), Vec3(8, 1, 0), Vec3(8, 0, 0.5)}, FarAway(),
                 thick);
  EXPECT_EQ(g.sonar().ObserveArc(At(0, 0, 0, 0), At(1, 0, 0, 0)), Ids({0, 1}));
}

TEST(SonarModel, HeaveSweepsAHorizontalFan) {
  // Pitch 0, yaw 0: fan plane z = p.z; rising from z = -3 to z = 3 crosses
  // the node at z = 1 at t* = 2/3 while it sits 6 m ahead.
  SonarFixture f({Vec3(6, 0, 1), Vec3(-6, 0, 1)}, FarAway());
  EXPECT_EQ(f.sonar().ObserveArc(At(0, 0, -3, 0), At(0, 0, 3, 0), 0.0),
            Ids({0}));
  // The same vertical arc created with yaw pi looks the other way.
  EXPECT_EQ(f.sonar().ObserveArc(At(0, 0, -3, 0), At(0, 0, 3, 0), kPi),
            Ids({1}));
}

TEST(SonarModel, OccludingPlateBlocksTheNode) {
  const std::vector<Vec3> nodes = {Vec3(4, 0, -5), Vec3(4, 5, -5)};
  SonarFixture clear(nodes, FarAway());
  // A plate at z = -2.5 over x in [3, 5], y in [-1, 1] lies between the
  // sensor and node 0 when the fan crosses it. Node 1 is 45 deg off the fan
  // axis from the first track; a track 5 m to the side sees it past the plate.
  SonarFixture blocked(nodes, Plate(3, 5, -1, 1, -2.5));
  EXPECT_EQ(clear.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)), Ids({0}));
  EXPECT_TRUE(blocked.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)).empty());
  EXPECT_EQ(blocked.sonar().ObserveArc(At(0, 5, 0, 0), At(10, 5, 0, kDown)), Ids({1}));
}

TEST(SonarModel, ReversedArcsObserveDifferentSets) {
  // Pitch -45 deg looking ahead and down. Forward along +x, the fan crosses
  // (8, 0, -5) at t* = 0.3; travelled backwards (yaw pi) the fan looks the
  // other way and crosses it "before" the start (t* = -0.3).
  const double pitch = -kPi / 4.0;
  SonarFixture f({Vec3(8, 0, -5), Vec3(2, 0, -5)}, FarAway());
  EXPECT_EQ(f.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, pitch)), Ids({0}));
  EXPECT_EQ(f.sonar().ObserveArc(At(10, 0, 0, 0), At(0, 0, 0, pitch)), Ids({1}));
}

TEST(SonarModel, IncidenceLimitRejectsGrazingAndBackFacingViews) {
  // Node 0 faces the sensor, node 1 faces away, node 2 is seen at 80 deg.
  const Vec3 grazing = Vec3(std::sin(DegToRad(80)), 0, std::cos(DegToRad(80)));
  const std::vector<Vec3> nodes = {Vec3(5, 0, -5), Vec3(6, 0, -5), Vec3(7, 0, -5)};
  const std::vector<Vec3> normals = {Vec3(0, 0, 1), Vec3(0, 0, -1), grazing};
  SonarFixture off(nodes, FarAway(), SonarOptions(), normals);
  EXPECT_EQ(off.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)),
            Ids({0, 1, 2}));
  SonarOptions limited;
  limited.limit_incidence = true;
  limited.max_incidence_deg = 75.0;
  SonarFixture on(nodes, FarAway(), limited, normals);
  EXPECT_EQ(on.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown)), Ids({0}));
}

TEST(SonarModel, StaticFanTestMatchesTheDefinition) {
  SonarFixture f({Vec3(0, 0, -5), Vec3(0, 2, -5), Vec3(0.01, 0, -5)},
                 Plate(-1, 1, -0.5, 0.5, -2));
  const SonarPose pose{Vec3::Zero(), 0.0, kDown};
  EXPECT_TRUE(f.sonar().InFan(pose, 0));
  EXPECT_FALSE(f.sonar().InFan(pose, 1));  // 21.8 deg off the fan's axis
  EXPECT_FALSE(f.sonar().InFan(pose, 2));  // 1 cm out of the fan plane
  EXPECT_FALSE(f.sonar().Sees(pose, 0));   // behind the plate at z = -2
}

TEST(SonarModel, CountsCandidatesRaysAndObservations) {
  // Two nodes under the track and a cluster of 40 nodes 50 m away.
  std::vector<Vec3> nodes = {Vec3(4, 0, -5), Vec3(4, 3, -5)};
  for (int i = 0; i < 40; ++i) nodes.emplace_back(50 + 0.1 * i, 0, 0);
  SonarFixture f(nodes, Plate(3, 5, -0.5, 0.5, -2.5));
  ObserveStats stats;
  const auto seen =
      f.sonar().ObserveArc(At(0, 0, 0, 0), At(10, 0, 0, kDown), &stats);
  EXPECT_TRUE(seen.empty());
  EXPECT_EQ(stats.arcs, 1);
  // The tree prunes the far cluster but for at most the one leaf
  // (NodeIndex's default size) that shares bounds with the near nodes.
  EXPECT_GE(stats.candidates, 2);
  EXPECT_LE(stats.candidates, 2 + NodeIndex::kDefaultLeafSize);
  EXPECT_EQ(stats.in_fan, 1);      // node 1 is outside the field of view
  EXPECT_EQ(stats.rays, 1);
  EXPECT_EQ(stats.observed, 0);    // and the plate hides node 0
}

TEST(SonarOptions, RejectsValuesOutsideTheirRanges) {
  std::string error;
  EXPECT_TRUE(SonarOptions().IsValid(&error)) << error;
  SonarOptions bad;
  bad.max_range = 0.5;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("max_range"), std::string::npos) << error;
  bad = SonarOptions();
  bad.field_of_view_deg = 180.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("field_of_view_deg"), std::string::npos) << error;
  bad = SonarOptions();
  bad.beam_thickness = -1.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("beam_thickness"), std::string::npos) << error;
}

}  // namespace
}  // namespace coverwalk
