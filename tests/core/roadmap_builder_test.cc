// Facts about BUILD_GRAPH on the paper's sphere, the random cubes and a node
// sealed inside a closed box.
#include "core/roadmap_builder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/errors.h"
#include "core/inspection_problem.h"
#include "core/interrupt.h"
#include "core/procedural_structures.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

std::unique_ptr<InspectionProblem> Problem(std::vector<ScenePart> parts,
                                           double spacing) {
  return test::MakeProblem(std::move(parts), spacing);
}

std::vector<ScenePart> OnePart(TriangleMesh mesh) {
  std::vector<ScenePart> parts(1);
  parts[0].name = "structure";
  parts[0].mesh = std::move(mesh);
  return parts;
}

RoadmapOptions Quiet(uint64_t seed, int threads = 0) {
  RoadmapOptions options;
  options.seed = seed;
  options.threads = threads;
  options.progress = false;
  return options;
}

// q0 above the structure, clear of it.
Configuration Above(const InspectionProblem& p) {
  const Aabb bounds = p.scene().Bounds();
  return Configuration{Vec3(bounds.Center().x(), bounds.Center().y(),
                            bounds.max.z() + 3.0),
                       -kPi / 2};
}

void ExpectArcsAreFreeAndTheirSetsAreFresh(const InspectionProblem& p,
                                           const CoverageGraph& g) {
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    const GraphArc& arc = g.arcs[a];
    const Configuration& u = g.nodes[arc.tail];
    const Configuration& v = g.nodes[arc.head];
    ASSERT_TRUE(p.validator().IsMoveFree(u, v)) << "arc " << a;
    const std::vector<int32_t> fresh = p.sonar().ObserveArc(u, v, arc.yaw);
    const auto stored = g.Observations(a);
    ASSERT_EQ(fresh, std::vector<int32_t>(stored.begin(), stored.end()))
        << "arc " << a;
    EXPECT_NEAR(arc.cost, (v.position - u.position).norm(), 1e-12);
  }
}

TEST(RoadmapBuilder, PaperSphereReachesFullCoverageForSeveralSeeds) {
  const auto p = Problem(OnePart(MakeUvSphere(UvSphereOptions())), 0.0);
  for (uint64_t seed : {1u, 2u, 3u}) {
    const RoadmapResult r =
        RoadmapBuilder(Quiet(seed), p->sonar(), p->validator()).Build(Above(*p));
    EXPECT_EQ(r.status, RoadmapResult::Status::kComplete) << r.FullReport();
    EXPECT_EQ(r.graph.CountObservedTargets(), 482);
    EXPECT_TRUE(r.graph.unobservable.empty());
    EXPECT_GE(r.seconds_to_100, r.seconds_to_95);
    EXPECT_EQ(r.graph.depot, 0);
    ExpectArcsAreFreeAndTheirSetsAreFresh(*p, r.graph);
  }
}

TEST(RoadmapBuilder, RandomCubesReachFullCoverageForSeveralSeeds) {
  const auto p = Problem(OnePart(MakeRandomCubes(RandomCubesOptions())), 0.0);
  for (uint64_t seed : {1u, 2u, 3u}) {
    const RoadmapResult r =
        RoadmapBuilder(Quiet(seed), p->sonar(), p->validator()).Build(Above(*p));
    EXPECT_EQ(r.status, RoadmapResult::Status::kComplete) << r.FullReport();
    EXPECT_EQ(r.graph.CountObservedTargets(), p->structure().size());
    ExpectArcsAreFreeAndTheirSetsAreFresh(*p, r.graph);
  }
}

TEST(RoadmapBuilder, CoverageTraceIsMonotoneAndEndsAtTheResult) {
  const auto p = Problem(OnePart(MakeUvSphere(UvSphereOptions())), 0.0);
  const RoadmapResult r =
      RoadmapBuilder(Quiet(4), p->sonar(), p->validator()).Build(Above(*p));
  ASSERT_FALSE(r.trace.empty());
  for (size_t i = 1; i < r.trace.size(); ++i) {
    EXPECT_GE(r.trace[i].coverage, r.trace[i - 1].coverage);
    EXPECT_GE(r.trace[i].nodes, r.trace[i - 1].nodes);
    EXPECT_GE(r.trace[i].samples, r.trace[i - 1].samples);
    EXPECT_GE(r.trace[i].seconds, r.trace[i - 1].seconds);
  }
  EXPECT_DOUBLE_EQ(r.trace.back().coverage, r.coverage());
  EXPECT_EQ(r.trace.back().nodes, r.graph.num_nodes());
}

std::string Bytes(const CoverageGraph& g, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("coverwalk_roadmap_" + std::to_string(::getpid()) + name);
  SaveCoverageGraph(g, path.string());
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  std::filesystem::remove(path);
  return bytes.str();
}

TEST(RoadmapBuilder, StopRequestEndsTheBuildWithWhatItHas) {
  const auto p = Problem(OnePart(MakeUvSphere(UvSphereOptions())), 0.0);
  RequestStop();
  const RoadmapResult r =
      RoadmapBuilder(Quiet(1), p->sonar(), p->validator()).Build(Above(*p));
  ClearStopRequest();
  EXPECT_EQ(r.status, RoadmapResult::Status::kInterrupted) << r.FullReport();
  EXPECT_STREQ(RoadmapStatusName(r.status), "interrupted");
  EXPECT_EQ(r.graph.num_nodes(), 1);  // the start, before the first batch
  ASSERT_EQ(static_cast<int32_t>(r.graph.unobservable.size()),
            r.graph.num_targets);
  EXPECT_EQ(r.graph.unobservable.front().reason,
            "not reached before the run was interrupted");
}
TEST(RoadmapBuilder, OneAndTwoThreadsGiveByteIdenticalGraphs) {
  const auto p = Problem(OnePart(MakeUvSphere(UvSphereOptions())), 0.0);
  for (uint64_t seed : {1u, 7u}) {
    const RoadmapResult one =
        RoadmapBuilder(Quiet(seed, 1), p->sonar(), p->validator()).Build(Above(*p));
    const RoadmapResult two =
        RoadmapBuilder(Quiet(seed, 2), p->sonar(), p->validator()).Build(Above(*p));
    EXPECT_GT(one.graph.num_arcs(), 0);
    EXPECT_EQ(Bytes(one.graph, "a.cwg"), Bytes(two.graph, "b.cwg"));
  }
}

// A closed 4 m box (obstacle) around a small inspected plate: the vehicle
// fits inside (the box is a shell) but nothing inside connects to the
// roadmap outside. A sphere outside keeps the rest of the task ordinary.
TEST(RoadmapBuilder, NodeSealedInsideAClosedBoxIsReportedUnobservable) {
  std::vector<ScenePart> parts(3);
  parts[0].name = "sphere";
  UvSphereOptions sphere;
  sphere.center = Vec3(12, 0, 0);
  sphere.radius = 3.0;
  sphere.segments = 12;
  sphere.rings = 8;
  parts[0].mesh = MakeUvSphere(sphere);
  parts[1].name = "box";
  parts[1].role = PartRole::kObstacle;
  RandomCubesOptions box;
  box.count = 1;
  box.edge = 4.0;
  box.region = Aabb(Vec3::Zero(), Vec3::Zero());
  parts[1].mesh = MakeRandomCubes(box);
  parts[2].name = "sealed plate";
  parts[2].mesh.vertices = {Vec3(-0.3, -0.3, 0), Vec3(0.3, -0.3, 0), Vec3(0, 0.3, 0)};
  parts[2].mesh.triangles = {{0, 1, 2}};
  const auto p = Problem(std::move(parts), 0.0);
  RoadmapOptions options = Quiet(1);
  options.view_tries = 10;
  options.time_limit = 60.0;
  const Configuration q0{Vec3(12, 0, 6), -kPi / 2};
  const RoadmapResult r =
      RoadmapBuilder(options, p->sonar(), p->validator()).Build(q0);
  EXPECT_EQ(r.status, RoadmapResult::Status::kUnobservable) << r.FullReport();
  ASSERT_EQ(r.graph.unobservable.size(), 3u) << r.FullReport();
  for (const UnobservableNode& u : r.graph.unobservable) {
    EXPECT_LT(u.position.norm(), 0.5);
    EXPECT_FALSE(u.reason.empty());
  }
  EXPECT_EQ(r.graph.CountObservedTargets(), p->structure().size() - 3);
  EXPECT_LT(r.seconds, options.time_limit);
}

TEST(RoadmapBuilder, StartInCollisionOrOutsideTheBoxIsAnInputError) {
  const auto p = Problem(OnePart(MakeUvSphere(UvSphereOptions())), 0.0);
  const RoadmapBuilder builder(Quiet(1), p->sonar(), p->validator());
  EXPECT_THROW(builder.Build(Configuration{Vec3(4.5, 0, 0), 0.0}), InputError);
  EXPECT_THROW(builder.Build(Configuration{Vec3(100, 0, 0), 0.0}), InputError);
}

TEST(RoadmapOptions, RejectsValuesOutsideTheirRanges) {
  std::string error;
  EXPECT_TRUE(RoadmapOptions().IsValid(&error)) << error;
  RoadmapOptions bad;
  bad.k = 0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("k must be"), std::string::npos) << error;
  bad = RoadmapOptions();
  bad.missing_view_fraction = 1.5;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("missing_view_fraction"), std::string::npos) << error;
}

}  // namespace
}  // namespace coverwalk
