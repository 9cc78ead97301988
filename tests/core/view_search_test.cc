// Facts about the missing-view search (DESIGN.md, ADD_MISSING_VIEW): the
// residual derivatives, what a found pose guarantees (checked here
// independently of the search), how often a random start finds a view, and
// that bounds and sealed targets are respected.
#include "core/view_search.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "core/inspection_problem.h"
#include "core/procedural_structures.h"
#include "core/scene.h"
#include "core/structure.h"

namespace coverwalk {
namespace {

using Status = ViewSearchResult::Status;

// Uniform in [lo, hi) from a raw 64-bit draw (platform-independent, unlike
// the std distributions).
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + u * (hi - lo);
}

Vec3 UniformIn(std::mt19937_64& rng, const Aabb& box) {
  return Vec3(Uniform(rng, box.min.x(), box.max.x()),
              Uniform(rng, box.min.y(), box.max.y()),
              Uniform(rng, box.min.z(), box.max.z()));
}

// A closed axis-aligned box [lo, hi], 12 triangles, CCW seen from outside.
TriangleMesh Box(const Vec3& lo, const Vec3& hi) {
  TriangleMesh mesh;
  for (int k = 0; k < 8; ++k) {
    mesh.vertices.push_back(Vec3((k & 1) ? hi.x() : lo.x(),
                                 (k & 2) ? hi.y() : lo.y(),
                                 (k & 4) ? hi.z() : lo.z()));
  }
  mesh.triangles = {{0, 2, 3}, {0, 3, 1},   // -z
                    {4, 5, 7}, {4, 7, 6},   // +z
                    {0, 1, 5}, {0, 5, 4},   // -y
                    {2, 6, 7}, {2, 7, 3},   // +y
                    {0, 4, 6}, {0, 6, 2},   // -x
                    {1, 3, 7}, {1, 7, 5}};  // +x
  return mesh;
}

// A horizontal plate over [-half, half]^2 at height z, normal +z.
TriangleMesh Plate(double half, double z) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(-half, -half, z), Vec3(half, -half, z),
                   Vec3(half, half, z), Vec3(-half, half, z)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

ScenePart Part(const char* name, PartRole role, TriangleMesh mesh) {
  ScenePart part;
  part.name = name;
  part.role = role;
  part.mesh = std::move(mesh);
  return part;
}

// Everything a ViewSearch refers to. An empty `cspace.box` means the scene
// bounds grown by 10 m.
class World {
 public:
  World(std::vector<ScenePart> parts, CspaceBox cspace = CspaceBox(),
        const ViewSearchOptions& search = ViewSearchOptions()) {
    std::optional<CspaceBox> box;
    if (!cspace.box.IsEmpty()) box = cspace;
    // Spacing 0.5 m, default sonar, vehicle radius 1 m; the default box is
    // the scene bounds grown by the sonar's 10 m range.
    problem_ = std::make_unique<InspectionProblem>(
        std::move(parts), StructureOptions{0.5}, SonarOptions(),
        VehicleOptions{1.0}, box);
    search_ = std::make_unique<ViewSearch>(search, problem_->sonar(),
                                           problem_->validator());
  }

  const Scene& scene() const { return problem_->scene(); }
  const Structure& structure() const { return problem_->structure(); }
  const SonarModel& sonar() const { return problem_->sonar(); }
  const MotionValidator& validator() const { return problem_->validator(); }
  const ViewSearch& search() const { return *search_; }
  const CspaceBox& cspace() const { return problem_->cspace(); }

  SonarPose RandomStart(std::mt19937_64& rng) const {
    SonarPose start;
    start.position = UniformIn(rng, cspace().box);
    start.yaw = Uniform(rng, -kPi, kPi);
    start.pitch = Uniform(rng, cspace().min_pitch, cspace().max_pitch);
    return start;
  }

  // The node nearest to `p`.
  int32_t NearestNode(const Vec3& p) const {
    int32_t best = 0;
    for (int32_t i = 1; i < structure().size(); ++i) {
      if ((structure().nodes[i].position - p).norm() <
          (structure().nodes[best].position - p).norm()) {
        best = i;
      }
    }
    return best;
  }

 private:
  std::unique_ptr<InspectionProblem> problem_;
  std::unique_ptr<ViewSearch> search_;
};

// The paper's sphere (radius 5 m) at spacing 0.5 m, box = bounds + 10 m.
const World& SphereWorld() {
  static const World* world = [] {
    std::vector<ScenePart> parts;
    parts.push_back(
        Part("sphere", PartRole::kInspect, MakeUvSphere(UvSphereOptions())));
    return new World(std::move(parts));
  }();
  return *world;
}

std::vector<ScenePart> PlateParts() {
  std::vector<ScenePart> parts;
  parts.push_back(Part("plate", PartRole::kInspect, Plate(2.0, 0.0)));
  return parts;
}

// The fan frame straight from DESIGN.md, independent of SonarFrame.
struct Frame {
  Vec3 f, l, n;
};
Frame FrameOf(double yaw, double pitch) {
  const Vec3 f(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
               std::sin(pitch));
  const Vec3 l(-std::sin(yaw), std::cos(yaw), 0.0);
  return Frame{f, l, f.cross(l)};
}

bool InBounds(const CspaceBox& cspace, const SonarPose& pose) {
  return cspace.box.Contains(pose.position) && pose.pitch >= cspace.min_pitch &&
         pose.pitch <= cspace.max_pitch;
}

Eigen::Matrix<double, 5, 1> ToVector(const SonarPose& pose) {
  Eigen::Matrix<double, 5, 1> x;
  x << pose.position, pose.yaw, pose.pitch;
  return x;
}
SonarPose ToPose(const Eigen::Matrix<double, 5, 1>& x) {
  return SonarPose{x.head<3>(), x(3), x(4)};
}

// Residuals and Jacobian by Ceres' autodiff against the formulas of
// view_search.h and against central differences, at random poses around
// random sphere nodes, with the front term on and off.
void CheckJacobians(const ViewSearch& search, const World& world,
                    uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double range = search.preferred_range();
  const double half_fov =
      0.5 * DegToRad(world.sonar().options().field_of_view_deg);
  const double cos_front =
      std::cos(DegToRad(search.options().max_front_angle_deg));
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int32_t target = static_cast<int32_t>(
        Uniform(rng, 0.0, static_cast<double>(world.structure().size())));
    const StructureNode& node = world.structure().nodes[target];
    Vec3 offset(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
    if (offset.norm() < 1e-3) continue;
    offset *= Uniform(rng, 1.0, 15.0) / offset.norm();
    const SonarPose pose{node.position - offset, Uniform(rng, -kPi, kPi),
                         Uniform(rng, -kPi / 2, kPi / 2)};
    const Frame fr = FrameOf(pose.yaw, pose.pitch);
    const Vec3 d = node.position - pose.position;
    const double angle = std::atan2(fr.l.dot(d), fr.f.dot(d));
    const double g = cos_front + node.normal.dot(d) / d.norm();
    // Stay off the two kinks: the atan2 branch cut behind the sensor and
    // the hinge of r_front.
    if (std::abs(angle) > kPi - 1e-3 || std::abs(g) < 1e-3) continue;

    Eigen::Vector4d r;
    Eigen::Matrix<double, 4, 5> jac;
    ASSERT_TRUE(search.EvaluateResiduals(target, pose, &r, &jac));
    const double front = search.options().view_from_front && g > 0.0
                             ? search.options().front_weight * g
                             : 0.0;
    const Eigen::Vector4d expected(fr.n.dot(d) / range, angle / half_fov,
                                   (d.norm() - range) / range, front);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(r(i), expected(i), 1e-12 * std::max(1.0, std::abs(r(i))))
          << "residual " << i << " seed " << seed;
    }

    const Eigen::Matrix<double, 5, 1> x = ToVector(pose);
    Eigen::Matrix<double, 4, 5> fd;
    for (int j = 0; j < 5; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
      Eigen::Matrix<double, 5, 1> xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      Eigen::Vector4d rp, rm;
      ASSERT_TRUE(search.EvaluateResiduals(target, ToPose(xp), &rp, nullptr));
      ASSERT_TRUE(search.EvaluateResiduals(target, ToPose(xm), &rm, nullptr));
      fd.col(j) = (rp - rm) / (xp(j) - xm(j));
    }
    for (int i = 0; i < 4; ++i) {
      // Relative to the row's size: entries of one residual share a scale.
      const double scale = std::max(jac.row(i).cwiseAbs().maxCoeff(), 1e-12);
      for (int j = 0; j < 5; ++j) {
        EXPECT_LE(std::abs(jac(i, j) - fd(i, j)), 1e-6 * scale)
            << "d r" << i << " / d x" << j << ": autodiff " << jac(i, j)
            << ", central difference " << fd(i, j) << ", seed " << seed
            << ", trial " << trial;
      }
    }
    if (!search.options().view_from_front || g <= 0.0) {
      EXPECT_EQ(jac.row(3).cwiseAbs().maxCoeff(), 0.0);
    }
    ++checked;
  }
  EXPECT_GE(checked, 50) << "too many random points near a kink";
}

TEST(ViewSearch, ResidualJacobiansMatchFiniteDifferences) {
  const World& world = SphereWorld();
  for (uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    CheckJacobians(world.search(), world, seed);
  }
  ViewSearchOptions no_front;
  no_front.view_from_front = false;
  no_front.preferred_range = 3.0;
  const ViewSearch search(no_front, world.sonar(), world.validator());
  for (uint64_t seed : {6u, 7u}) CheckJacobians(search, world, seed);
}

// Everything a found pose promises, checked without the search's code.
void ExpectSees(const World& world, int32_t target, const SonarPose& pose) {
  const SonarOptions& so = world.sonar().options();
  const Vec3 s = world.structure().nodes[target].position;
  const Frame fr = FrameOf(pose.yaw, pose.pitch);
  const Vec3 d = s - pose.position;
  EXPECT_GE(d.norm(), so.min_range);
  EXPECT_LE(d.norm(), so.max_range);
  EXPECT_LE(std::abs(std::atan2(fr.l.dot(d), fr.f.dot(d))),
            0.5 * DegToRad(so.field_of_view_deg));
  EXPECT_LE(std::abs(fr.n.dot(d)), 1e-9 * d.norm());
  EXPECT_FALSE(world.scene().rays().Occluded(pose.position, s));
  EXPECT_TRUE(world.cspace().Contains({pose.position, pose.pitch}));
  EXPECT_FALSE(world.scene().collisions().SphereCollides(
      pose.position, world.validator().vehicle().radius));
}

// Runs `starts` random starts for each of `targets` random nodes per seed,
// checks every result's bounds and every found pose independently, and
// counts.
struct Survey {
  int targets = 0;            // targets tried, over all seeds
  int targets_found = 0;      // ... found from at least one start
  int min_targets_found = 0;  // the smallest count of one seed
  int64_t solves = 0, found = 0;
  double seconds = 0.0;  // in FindView
};
Survey RunSurvey(const World& world, const ViewSearch& search,
                 std::initializer_list<uint64_t> seeds, int targets,
                 int starts) {
  Survey survey;
  survey.min_targets_found = targets;
  for (uint64_t seed : seeds) {
    std::mt19937_64 rng(seed);
    int targets_found = 0;
    for (int t = 0; t < targets; ++t) {
      const int32_t target = static_cast<int32_t>(
          Uniform(rng, 0.0, static_cast<double>(world.structure().size())));
      bool any = false;
      for (int k = 0; k < starts; ++k) {
        const SonarPose start = world.RandomStart(rng);
        const auto t0 = std::chrono::steady_clock::now();
        const ViewSearchResult result = search.FindView(target, start);
        survey.seconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                .count();
        ++survey.solves;
        EXPECT_TRUE(InBounds(world.cspace(), result.pose))
            << result.BriefReport();
        EXPECT_FALSE(result.message.empty());
        if (result.status != Status::kFound) continue;
        ++survey.found;
        any = true;
        ExpectSees(world, target, result.pose);
      }
      targets_found += any ? 1 : 0;
    }
    survey.targets += targets;
    survey.targets_found += targets_found;
    survey.min_targets_found =
        std::min(survey.min_targets_found, targets_found);
  }
  return survey;
}

double FoundPerStart(const Survey& survey) {
  return static_cast<double>(survey.found) / static_cast<double>(survey.solves);
}

// Informational (timings are not asserted: the machines are shared).
void Print(const char* name, const Survey& survey) {
  std::printf(
      "[ view search ] %s: targets found %d / %d, found per start "
      "%.3f (%lld / %lld), mean %.1f us per FindView\n",
      name, survey.targets_found, survey.targets, FoundPerStart(survey),
      static_cast<long long>(survey.found),
      static_cast<long long>(survey.solves),
      1e6 * survey.seconds / static_cast<double>(survey.solves));
}

// Every sphere node is observable from outside (a convex structure), and
// each start converges to a view unless it ends in a local minimum; measured
// here (3 seeds x 100 targets x 8 starts): every start found a view
// (2400 / 2400). Asserted: every target within 8 starts, and at least 95%
// of the starts, which leaves room for libm differences across platforms
// but catches a solver that stalls (plain pitch bounds gave 92%).
TEST(ViewSearch, FoundPosePutsTargetInRangeInFieldOfViewAndInLineOfSight) {
  const World& world = SphereWorld();
  const Survey survey =
      RunSurvey(world, world.search(), {11u, 12u, 13u}, 100, 8);
  Print("sphere", survey);
  EXPECT_EQ(survey.min_targets_found, 100);
  EXPECT_GE(FoundPerStart(survey), 0.95);
}

// One-sided pitch ranges fold into their own interval (see view_search.h):
// a sonar that may only look down, or only up, never returns a pitch
// outside its range (checked on every result), and still finds views of
// most nodes. Measured (50 targets x 4 starts): 50, 50, 47 and 49 targets
// found. With pitch <= 0 every point in the fan is at or below the sensor,
// so nodes near the south pole are only seen at grazing angles; with the
// narrow ranges some are not seen at all.
TEST(ViewSearch, OneSidedPitchRangesAreRespectedAndStillFindViews) {
  struct Case {
    double lo, hi;
    int min_targets_found;
  };
  for (const Case& c : {Case{-kPi / 2, 0.0, 45}, Case{0.0, kPi / 2, 45},
                        Case{-kPi / 2, -0.5, 40}, Case{0.3, kPi / 2, 40}}) {
    CspaceBox cspace;
    cspace.min_pitch = c.lo;
    cspace.max_pitch = c.hi;
    std::vector<ScenePart> parts;
    parts.push_back(
        Part("sphere", PartRole::kInspect, MakeUvSphere(UvSphereOptions())));
    const World world(std::move(parts), cspace);
    const Survey survey = RunSurvey(world, world.search(), {51u}, 50, 4);
    char name[64];
    std::snprintf(name, sizeof(name), "sphere, pitch [%.2f, %.2f]", c.lo, c.hi);
    Print(name, survey);
    EXPECT_GE(survey.targets_found, c.min_targets_found) << name;
  }
}

// A start on the target itself leaves the residuals undefined (d = 0): an
// outcome, not an error.
TEST(ViewSearch, StartOnTheTargetIsReportedAsNotInFan) {
  const World& world = SphereWorld();
  const int32_t target = 7;
  const SonarPose start{world.structure().nodes[target].position, 0.0, 0.0};
  Eigen::Vector4d r;
  Eigen::Matrix<double, 4, 5> jac;
  EXPECT_FALSE(world.search().EvaluateResiduals(target, start, &r, &jac));
  const ViewSearchResult result = world.search().FindView(target, start);
  EXPECT_EQ(result.status, Status::kNotInFan);
  EXPECT_NE(result.message.find("start on the target"), std::string::npos)
      << result.message;
}

// A plate sealed in a closed cube too small for the vehicle: no free pose
// inside sees it, and from outside the cube blocks every sight line.
TEST(ViewSearch, TargetSealedInAClosedBoxIsNeverFound) {
  std::vector<ScenePart> parts;
  parts.push_back(Part("cube", PartRole::kObstacle,
                       Box(Vec3(-1.5, -1.5, -1.5), Vec3(1.5, 1.5, 1.5))));
  parts.push_back(Part("plate", PartRole::kInspect, Plate(0.5, 0.0)));
  const World world(std::move(parts));
  ASSERT_GT(world.structure().size(), 0);
  std::mt19937_64 rng(21);
  int occluded = 0;
  for (int32_t target = 0; target < world.structure().size(); ++target) {
    for (int k = 0; k < 20; ++k) {
      const ViewSearchResult result =
          world.search().FindView(target, world.RandomStart(rng));
      EXPECT_TRUE(result.status == Status::kOccluded ||
                  result.status == Status::kInCollision ||
                  result.status == Status::kNotInFan)
          << result.BriefReport();
      occluded += result.status == Status::kOccluded ? 1 : 0;
    }
  }
  // The solver does reach poses with the target in the fan: the sight-line
  // check is what rejects them.
  EXPECT_GT(occluded, 0);
}

// The unconstrained optimum (5.5 m from the target, plate node at the
// origin) lies below z = 8: with the box z in [8, 9] and pitch within
// +-0.2 rad no pose leaves the bounds, and no pose can put the target in a
// fan tilted by at most 0.2 rad from horizontal.
TEST(ViewSearch, ReturnedPoseRespectsPitchAndBoxBounds) {
  // Unconstrained (bounds far away): the optimum is below z = 8.
  const World wide(PlateParts());
  const int32_t target = wide.NearestNode(Vec3::Zero());
  ASSERT_LT(wide.structure().nodes[target].position.norm(), 1e-12);
  std::mt19937_64 rng(31);
  const ViewSearchResult free_result =
      wide.search().FindView(target, SonarPose{Vec3(1, 2, 8.5), 0.3, -1.0});
  ASSERT_EQ(free_result.status, Status::kFound) << free_result.BriefReport();
  EXPECT_LT(free_result.pose.position.z(), 8.0);
  EXPECT_NEAR(free_result.pose.position.norm(), wide.search().preferred_range(),
              1e-6);

  CspaceBox tight;
  tight.box = Aabb(Vec3(-1, -1, 8), Vec3(1, 1, 9));
  tight.min_pitch = -0.2;
  tight.max_pitch = 0.2;
  const World bounded(PlateParts(), tight);
  for (int k = 0; k < 30; ++k) {
    // Starts from a larger region: some outside the box and the pitch range.
    SonarPose start{UniformIn(rng, Aabb(Vec3(-4, -4, 5), Vec3(4, 4, 12))),
                    Uniform(rng, -kPi, kPi), Uniform(rng, -1.5, 1.5)};
    const ViewSearchResult result = bounded.search().FindView(target, start);
    EXPECT_TRUE(InBounds(tight, result.pose)) << result.BriefReport();
    EXPECT_EQ(result.status, Status::kNotInFan) << result.BriefReport();
  }

  // Box bound active at the solution: the nearest reachable range is 8 m,
  // straight above the target, and that pose sees it.
  CspaceBox high;
  high.box = Aabb(Vec3(-3, -3, 8), Vec3(3, 3, 9));
  const World above(PlateParts(), high);
  for (int k = 0; k < 10; ++k) {
    const ViewSearchResult result =
        above.search().FindView(target, above.RandomStart(rng));
    EXPECT_TRUE(InBounds(high, result.pose));
    ASSERT_EQ(result.status, Status::kFound) << result.BriefReport();
    EXPECT_NEAR(result.pose.position.z(), 8.0, 1e-9);
    EXPECT_NEAR(result.pose.position.head<2>().norm(), 0.0, 1e-4);
    ExpectSees(above, target, result.pose);
  }
}

TEST(ViewSearch, ResultsDoNotDependOnTheThread) {
  const World& world = SphereWorld();
  std::mt19937_64 rng(41);
  std::vector<int32_t> targets;
  std::vector<SonarPose> starts;
  for (int i = 0; i < 64; ++i) {
    targets.push_back(static_cast<int32_t>(
        Uniform(rng, 0.0, static_cast<double>(world.structure().size()))));
    starts.push_back(world.RandomStart(rng));
  }
  std::vector<ViewSearchResult> serial, parallel(targets.size());
  for (size_t i = 0; i < targets.size(); ++i) {
    serial.push_back(world.search().FindView(targets[i], starts[i]));
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (size_t i = t; i < targets.size(); i += 4) {
        parallel[i] = world.search().FindView(targets[i], starts[i]);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (size_t i = 0; i < targets.size(); ++i) {
    EXPECT_EQ(parallel[i].status, serial[i].status);
    EXPECT_EQ(parallel[i].pose.position, serial[i].pose.position);
    EXPECT_EQ(parallel[i].pose.yaw, serial[i].pose.yaw);
    EXPECT_EQ(parallel[i].pose.pitch, serial[i].pose.pitch);
  }
}

// InputError whose message names `field`.
void ExpectInputErrorNaming(const ViewSearchOptions& options,
                            const World& world, const std::string& field) {
  try {
    const ViewSearch search(options, world.sonar(), world.validator());
    ADD_FAILURE() << "no InputError for " << field;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos)
        << error.what();
  }
  std::string error;
  if (field != "preferred_range") {
    EXPECT_FALSE(options.IsValid(&error));
    EXPECT_NE(error.find(field), std::string::npos) << error;
  }
}

TEST(ViewSearch, InvalidOptionsThrowInputErrorNamingTheField) {
  const World& world = SphereWorld();
  const double nan = std::nan("");
  std::string error;
  EXPECT_TRUE(ViewSearchOptions().IsValid(&error)) << error;
  for (double value : {-1.0, nan, 20.0, 0.5}) {  // 20, 0.5: outside [1, 10]
    ViewSearchOptions o;
    o.preferred_range = value;
    ExpectInputErrorNaming(o, world, "preferred_range");
  }
  for (double value : {0.0, -5.0, 90.5, nan}) {
    ViewSearchOptions o;
    o.max_front_angle_deg = value;
    ExpectInputErrorNaming(o, world, "max_front_angle_deg");
  }
  for (double value : {-0.1, nan}) {
    ViewSearchOptions o;
    o.front_weight = value;
    ExpectInputErrorNaming(o, world, "front_weight");
  }
  ViewSearchOptions o;
  o.max_iterations = 0;
  ExpectInputErrorNaming(o, world, "max_iterations");

  EXPECT_THROW(world.search().FindView(-1, SonarPose()), InputError);
  EXPECT_THROW(world.search().FindView(world.structure().size(), SonarPose()),
               InputError);
  EXPECT_THROW(world.search().FindView(0, SonarPose{Vec3(nan, 0, 0), 0, 0}),
               InputError);
}

TEST(ViewSearch, StatusNames) {
  EXPECT_STREQ(ViewSearchStatusName(Status::kFound), "found");
  EXPECT_STREQ(ViewSearchStatusName(Status::kNotInFan), "not_in_fan");
  EXPECT_STREQ(ViewSearchStatusName(Status::kOccluded), "occluded");
  EXPECT_STREQ(ViewSearchStatusName(Status::kInCollision), "in_collision");
}

}  // namespace
}  // namespace coverwalk
