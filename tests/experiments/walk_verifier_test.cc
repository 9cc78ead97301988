// Facts about `verify` on a small sphere (98 vertex nodes) and the roadmap
// BUILD_GRAPH grows around it with a fixed seed.
#include "experiments/walk_verifier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "core/inspection_problem.h"
#include "core/procedural_structures.h"
#include "core/roadmap_builder.h"
#include "experiments/walk_csv.h"
#include "solvers/cbc_reference.h"
#include "solvers/walk.h"
#include "tests/test_support.h"
#include "tests/walk_world.h"

namespace coverwalk {
namespace {

using test::Contains;
using test::ErrorOf;

// The sphere problem and its roadmap (tests/walk_world.h), built once.
const InspectionProblem& P() { return *test::TheWalkWorld().problem; }
const CoverageGraph& G() { return test::TheWalkWorld().graph; }

// The Euler walk from the depot travelling every arc once (the roadmap has
// both arcs of every edge and is connected, so all-ones is balanced).
Walk EveryArcWalk(const CoverageGraph& g) {
  return ExtractWalk(g, std::vector<int32_t>(g.arcs.size(), 1));
}

// Appends arc tail -> head with the model's yaw and its re-simulated set.
int32_t AddModelArc(CoverageGraph& g, int32_t tail, int32_t head) {
  const Configuration& u = g.nodes[tail];
  const Configuration& v = g.nodes[head];
  const double yaw = ArcYaw(u.position, v.position, 0.0);
  return g.AddArc(tail, head, yaw, P().sonar().ObserveArc(u, v, yaw));
}

// Appends the closed detour depot -> ... -> depot through `arcs` to `walk`.
void Append(const CoverageGraph& g, Walk* walk,
            const std::vector<int32_t>& arcs) {
  for (int32_t a : arcs) {
    walk->arcs.push_back(a);
    walk->cost += g.arcs[a].cost;
  }
}

// `g` with arc `arc`'s cached set replaced by `observed`.
CoverageGraph WithObservations(const CoverageGraph& g, int32_t arc,
                               const std::vector<int32_t>& observed) {
  CoverageGraph out = g;
  out.observation_ids.clear();
  out.observation_offsets = {0};
  for (int32_t a = 0; a < g.num_arcs(); ++a) {
    if (a == arc) {
      out.observation_ids.insert(out.observation_ids.end(), observed.begin(),
                                 observed.end());
    } else {
      const auto set = g.Observations(a);
      out.observation_ids.insert(out.observation_ids.end(), set.begin(),
                                 set.end());
    }
    out.observation_offsets.push_back(
        static_cast<int64_t>(out.observation_ids.size()));
  }
  return out;
}

bool AnyContains(const std::vector<std::string>& texts,
                 const std::string& part) {
  return std::any_of(texts.begin(), texts.end(),
                     [&](const std::string& t) { return Contains(t, part); });
}

TEST(VerifyWalk, EulerWalkOverEveryRoadmapArcIsVerified) {
  const Walk walk = EveryArcWalk(G());
  const WalkVerifyResult r = VerifyWalk(P(), G(), walk);
  EXPECT_TRUE(r.verified()) << r.FullReport();
  EXPECT_EQ(r.message, "walk verified");
  EXPECT_EQ(r.num_problems, 0);
  EXPECT_TRUE(r.closed_at_depot);
  EXPECT_TRUE(r.arcs_consistent);
  EXPECT_EQ(r.collision_arcs, 0);
  EXPECT_EQ(r.outside_cspace_arcs, 0);
  EXPECT_EQ(r.num_targets, 98);
  EXPECT_EQ(r.observable_targets, 98);
  EXPECT_EQ(r.covered_targets, 98);
  EXPECT_TRUE(r.uncovered_targets.empty());
  EXPECT_DOUBLE_EQ(r.coverage(), 1.0);
  EXPECT_NEAR(r.length, walk.cost, 1e-9 * walk.cost);
  EXPECT_TRUE(Contains(r.BriefReport(), "verify: verified")) << r.BriefReport();
}

TEST(VerifyWalk, ResimulatedSetsEqualTheRoadmapBuildersCachedSets) {
  const WalkVerifyResult r = VerifyWalk(P(), G(), EveryArcWalk(G()));
  EXPECT_EQ(r.distinct_arcs, G().num_arcs());
  EXPECT_EQ(r.arcs_with_set_mismatch, 0);
  EXPECT_EQ(r.cached_only_observations, 0);
  EXPECT_EQ(r.simulated_only_observations, 0);
  EXPECT_EQ(r.num_warnings, 0);
  EXPECT_EQ(r.observe.arcs, G().num_arcs());
  EXPECT_EQ(r.observe.observed,
            static_cast<int64_t>(G().observation_ids.size()));
}

TEST(VerifyWalk, GraphSavedAndLoadedAgainVerifiesTheSameWalk) {
  const test::TempDir dir("coverwalk_verify");
  SaveCoverageGraph(G(), dir.File("sphere.cwg"));
  const CoverageGraph loaded = LoadCoverageGraph(dir.File("sphere.cwg"));
  const WalkVerifyResult r = VerifyWalk(P(), loaded, EveryArcWalk(loaded));
  EXPECT_TRUE(r.verified()) << r.FullReport();
  EXPECT_EQ(r.arcs_with_set_mismatch, 0);
}

TEST(VerifyWalk, CbcPostmanOptimumJoinedByConnectSubtoursIsVerified) {
  const CbcReferenceResult ip = SolvePostmanIpWithCbc(G());
  ASSERT_EQ(ip.status, CbcReferenceStatus::kOptimal) << ip.message;
  const ConnectSubtoursResult joined =
      ConnectSubtours(G(), SplitSubtours(G(), ArcUse(G(), ip)));
  ASSERT_EQ(joined.status, ConnectSubtoursStatus::kConnected);
  const WalkVerifyResult r = VerifyWalk(P(), G(), joined.walk);
  EXPECT_TRUE(r.verified()) << r.FullReport();
  EXPECT_EQ(r.covered_targets, 98);
  EXPECT_LT(r.distinct_arcs, G().num_arcs());
}

TEST(VerifyWalk, WalkWithoutEveryArcThatSeesATargetLeavesItUncovered) {
  // The target seen by the fewest arcs, and a walk without those arcs.
  std::vector<std::vector<int32_t>> seers(98);
  for (int32_t a = 0; a < G().num_arcs(); ++a) {
    for (int32_t k : G().Observations(a)) seers[k].push_back(a);
  }
  int32_t target = 0;
  for (int32_t k = 1; k < 98; ++k) {
    if (seers[k].size() < seers[target].size()) target = k;
  }
  Walk walk = EveryArcWalk(G());
  std::erase_if(walk.arcs, [&](int32_t a) {
    return std::find(seers[target].begin(), seers[target].end(), a) !=
           seers[target].end();
  });
  walk.cost = WalkCost(G(), walk.arcs);
  const WalkVerifyResult r = VerifyWalk(P(), G(), walk);
  EXPECT_FALSE(r.verified());
  EXPECT_NE(
      std::find(r.uncovered_targets.begin(), r.uncovered_targets.end(), target),
      r.uncovered_targets.end())
      << r.FullReport();
  EXPECT_TRUE(
      std::is_sorted(r.uncovered_targets.begin(), r.uncovered_targets.end()));
  EXPECT_EQ(
      r.covered_targets + static_cast<int32_t>(r.uncovered_targets.size()), 98);
  EXPECT_TRUE(AnyContains(r.problems, "not observed by the walk"))
      << r.FullReport();
}

TEST(VerifyWalk, ClosedWalkThatStartsAwayFromTheDepotIsNotClosedAtQ0) {
  Walk walk = EveryArcWalk(G());
  size_t i = 1;
  while (G().arcs[walk.arcs[i]].tail == G().depot) ++i;
  std::rotate(walk.arcs.begin(), walk.arcs.begin() + i, walk.arcs.end());
  const WalkVerifyResult r = VerifyWalk(P(), G(), walk);
  EXPECT_FALSE(r.verified());
  EXPECT_FALSE(r.closed_at_depot);
  EXPECT_TRUE(r.arcs_consistent);  // still a closed chain, elsewhere
  EXPECT_EQ(r.num_problems, 2) << r.FullReport();
  EXPECT_TRUE(AnyContains(r.problems, "does not start at the depot"));
  EXPECT_TRUE(AnyContains(r.problems, "does not end at the depot"));
  EXPECT_EQ(r.covered_targets, 98);
}

TEST(VerifyWalk, MissingArcBreaksTheChainAtTheNamedSteps) {
  Walk walk = EveryArcWalk(G());
  const int32_t removed = walk.arcs[3];
  walk.arcs.erase(walk.arcs.begin() + 3);
  walk.cost = WalkCost(G(), walk.arcs);
  const WalkVerifyResult r = VerifyWalk(P(), G(), walk);
  EXPECT_FALSE(r.verified());
  EXPECT_FALSE(r.arcs_consistent);
  EXPECT_EQ(r.breaks, 1);
  EXPECT_TRUE(AnyContains(
      // Steps count from 1, as the walk CSV's rows do.
      r.problems, "steps 3 -> 4: arc " + std::to_string(walk.arcs[2]) +
                      " ends at node " +
                      std::to_string(G().arcs[removed].tail)))
      << r.FullReport();
}

TEST(VerifyWalk, ArcThroughTheSphereIsReportedAsACollision) {
  CoverageGraph g = G();
  const int32_t east = g.AddNode(Configuration{Vec3(7, 0, 0), 0.0});
  const int32_t west = g.AddNode(Configuration{Vec3(-7, 0, 0), 0.0});
  const int32_t out = AddModelArc(g, g.depot, east);  // passes 4.5 m off centre
  const int32_t through = AddModelArc(g, east, west);
  const int32_t back = AddModelArc(g, west, east);
  const int32_t home = AddModelArc(g, east, g.depot);
  Walk walk = EveryArcWalk(G());
  Append(g, &walk, {out, through, back, home});
  const WalkVerifyResult r = VerifyWalk(P(), g, walk);
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.collision_arcs, 2) << r.FullReport();
  EXPECT_EQ(r.num_problems, 2) << r.FullReport();
  EXPECT_TRUE(AnyContains(r.problems, "arc " + std::to_string(through) +
                                          " (node " + std::to_string(east) +
                                          " -> node " + std::to_string(west) +
                                          ") collides"))
      << r.FullReport();
  EXPECT_TRUE(r.closed_at_depot);
  EXPECT_EQ(r.covered_targets, 98);

  WalkVerifyOptions unchecked;
  unchecked.check_collisions = false;
  EXPECT_TRUE(VerifyWalk(P(), g, walk, unchecked).verified());
}

TEST(VerifyWalk, ArcLeavingTheCspaceBoxIsReported) {
  CoverageGraph g = G();
  const double top = P().cspace().box.max.z();
  const int32_t high = g.AddNode(Configuration{Vec3(0, 0, top + 5), 0.0});
  const int32_t up = g.AddArc(g.depot, high, 0.0, {});
  const int32_t down = g.AddArc(high, g.depot, 0.0, {});
  Walk walk = EveryArcWalk(G());
  Append(g, &walk, {up, down});
  const WalkVerifyResult r = VerifyWalk(P(), g, walk);
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.outside_cspace_arcs, 2);
  EXPECT_EQ(r.collision_arcs, 0);
  EXPECT_TRUE(AnyContains(
      r.problems, "leaves the C-space box: node " + std::to_string(high)))
      << r.FullReport();

  WalkVerifyOptions unchecked;
  unchecked.check_cspace = false;
  const WalkVerifyResult free = VerifyWalk(P(), g, walk, unchecked);
  EXPECT_TRUE(free.verified()) << free.FullReport();
}

TEST(VerifyWalk, ArcIdsOutOfRangeAreProblemsNotCrashes) {
  const int32_t n = G().num_arcs();
  const WalkVerifyResult r = VerifyWalk(P(), G(), Walk{{-1, n, n + 5}, 0.0});
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.invalid_arc_ids, 3);
  EXPECT_EQ(r.distinct_arcs, 0);
  EXPECT_FALSE(r.arcs_consistent);
  EXPECT_FALSE(r.closed_at_depot);
  EXPECT_TRUE(AnyContains(
      r.problems, "step 2: arc id " + std::to_string(n) + " is out of range"))
      << r.FullReport();

  Walk walk = EveryArcWalk(G());
  walk.arcs[5] = n + 1;
  const WalkVerifyResult one = VerifyWalk(P(), G(), walk);
  EXPECT_EQ(one.invalid_arc_ids, 1);
  EXPECT_TRUE(one.closed_at_depot);
  EXPECT_FALSE(one.verified());
}

TEST(VerifyWalk, EmptyWalkIsClosedButCoversNothing) {
  const WalkVerifyResult r = VerifyWalk(P(), G(), Walk{});
  EXPECT_FALSE(r.verified());
  EXPECT_TRUE(r.closed_at_depot);
  EXPECT_TRUE(r.arcs_consistent);
  EXPECT_EQ(r.covered_targets, 0);
  EXPECT_EQ(r.uncovered_targets.size(), 98u);
  EXPECT_EQ(r.num_problems, 1);
  EXPECT_TRUE(Contains(r.message, "98 of 98 observable targets")) << r.message;
}

TEST(VerifyWalk, TargetsListedUnobservableAreNotRequired) {
  // A two-arc round trip from the depot and its reverse arc.
  const int32_t out = [] {
    for (int32_t a = 0; a < G().num_arcs(); ++a) {
      if (G().arcs[a].tail == G().depot) return a;
    }
    return -1;
  }();
  ASSERT_GE(out, 0);
  int32_t back = -1;
  for (int32_t a = 0; a < G().num_arcs(); ++a) {
    if (G().arcs[a].tail == G().arcs[out].head &&
        G().arcs[a].head == G().depot) {
      back = a;
    }
  }
  ASSERT_GE(back, 0);
  Walk trip;
  Append(G(), &trip, {out, back});
  const WalkVerifyResult partial = VerifyWalk(P(), G(), trip);
  ASSERT_FALSE(partial.verified());
  // List every target the trip misses as unobservable.
  CoverageGraph g = G();
  for (int32_t k : partial.uncovered_targets) {
    g.unobservable.push_back(
        UnobservableNode{k, P().structure().nodes[k].position, "test"});
  }
  const WalkVerifyResult r = VerifyWalk(P(), g, trip);
  EXPECT_TRUE(r.verified()) << r.FullReport();
  EXPECT_EQ(r.unobservable_targets,
            static_cast<int32_t>(partial.uncovered_targets.size()));
  EXPECT_EQ(r.observable_targets, partial.covered_targets);
  EXPECT_EQ(r.covered_unobservable, 0);
}

TEST(VerifyWalk, StaleCachedSetIsAWarningUnlessFailOnSetMismatch) {
  int32_t arc = 0;
  while (G().Observations(arc).empty()) ++arc;
  const auto set = G().Observations(arc);
  const CoverageGraph g = WithObservations(
      G(), arc, std::vector<int32_t>(set.begin() + 1, set.end()));
  const Walk walk = EveryArcWalk(g);
  const WalkVerifyResult r = VerifyWalk(P(), g, walk);
  EXPECT_TRUE(r.verified()) << r.FullReport();
  EXPECT_EQ(r.arcs_with_set_mismatch, 1);
  EXPECT_EQ(r.simulated_only_observations, 1);
  EXPECT_EQ(r.cached_only_observations, 0);
  EXPECT_EQ(r.num_warnings, 1);
  EXPECT_TRUE(AnyContains(r.warnings, "arc " + std::to_string(arc) + " ("))
      << r.FullReport();

  WalkVerifyOptions strict;
  strict.fail_on_set_mismatch = true;
  const WalkVerifyResult s = VerifyWalk(P(), g, walk, strict);
  EXPECT_FALSE(s.verified());
  EXPECT_EQ(s.num_problems, 1);
}

TEST(VerifyWalk, StoredYawThatIsNotTheArcsHeadingIsAProblem) {
  CoverageGraph g = G();
  int32_t arc = 0;
  while (
      (g.nodes[g.arcs[arc].head].position - g.nodes[g.arcs[arc].tail].position)
          .head<2>()
          .norm() < 1e-3) {
    ++arc;
  }
  g.arcs[arc].yaw += 0.5;
  const WalkVerifyResult r = VerifyWalk(P(), g, EveryArcWalk(g));
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.yaw_mismatch_arcs, 1);
  // The re-simulation uses the heading, so the cached set still matches.
  EXPECT_EQ(r.arcs_with_set_mismatch, 0);
  EXPECT_TRUE(AnyContains(r.problems, "stores yaw")) << r.FullReport();
}

TEST(VerifyWalk, WalkCostThatIsNotTheTravelledLengthIsAProblem) {
  Walk walk = EveryArcWalk(G());
  walk.cost += 1.0;
  const WalkVerifyResult r = VerifyWalk(P(), G(), walk);
  EXPECT_FALSE(r.verified());
  EXPECT_NEAR(r.cost_mismatch, 1.0, 1e-6);
  EXPECT_TRUE(Contains(r.message, "walk cost")) << r.message;
}

TEST(VerifyWalk, ProblemListIsCappedButEveryProblemIsCounted) {
  WalkVerifyOptions options;
  options.max_messages = 5;
  const Walk walk{std::vector<int32_t>(30, -7), 0.0};
  const WalkVerifyResult r = VerifyWalk(P(), G(), walk, options);
  EXPECT_EQ(r.problems.size(), 5u);
  EXPECT_EQ(r.invalid_arc_ids, 30);
  // 30 ids, start, end, coverage.
  EXPECT_EQ(r.num_problems, 33);
  EXPECT_TRUE(Contains(r.FullReport(), "... and 28 more")) << r.FullReport();
}

TEST(VerifyWalk, ResultsDoNotDependOnTheThreadCount) {
  CoverageGraph g = G();
  const int32_t east = g.AddNode(Configuration{Vec3(7, 0, 0), 0.0});
  const int32_t west = g.AddNode(Configuration{Vec3(-7, 0, 0), 0.0});
  Walk walk = EveryArcWalk(G());
  walk.arcs.erase(walk.arcs.begin() + 10, walk.arcs.begin() + 40);
  Append(g, &walk,
         {AddModelArc(g, g.depot, east), AddModelArc(g, east, west),
          AddModelArc(g, west, east), AddModelArc(g, east, g.depot)});
  WalkVerifyOptions one;
  one.threads = 1;
  WalkVerifyOptions two;
  two.threads = 2;
  const WalkVerifyResult a = VerifyWalk(P(), g, walk, one);
  const WalkVerifyResult b = VerifyWalk(P(), g, walk, two);
  EXPECT_FALSE(a.verified());
  EXPECT_EQ(a.problems, b.problems);
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(a.uncovered_targets, b.uncovered_targets);
  EXPECT_EQ(a.collision_arcs, b.collision_arcs);
  EXPECT_EQ(a.observe.rays, b.observe.rays);
  EXPECT_EQ(a.length, b.length);
}

TEST(VerifyWalk, GraphOfAnotherProblemIsAnInputError) {
  CoverageGraph more = G();
  more.num_targets = 99;
  EXPECT_TRUE(Contains(ErrorOf([&] { VerifyWalk(P(), more, Walk{}); }),
                       "num_targets = 99 but the problem has 98"));
  CoverageGraph moved = G();
  moved.unobservable.push_back(UnobservableNode{4, Vec3(50, 0, 0), "test"});
  EXPECT_TRUE(Contains(ErrorOf([&] { VerifyWalk(P(), moved, Walk{}); }),
                       "unobservable node 4"));
  CoverageGraph broken = G();
  broken.depot = broken.num_nodes();
  EXPECT_TRUE(Contains(ErrorOf([&] { VerifyWalk(P(), broken, Walk{}); }),
                       "verify: graph"));
}

// --- Walk CSV rows (VerifyWaypoints) ---------------------------------------

// The rows of the Euler walk, as `solve` and `plan` write them.
std::vector<WalkWaypoint> EveryArcRows() {
  return WalkWaypoints(G(), EveryArcWalk(G()));
}

TEST(VerifyWaypoints, RowsAsWrittenAndReadBackAreVerified) {
  const Walk walk = EveryArcWalk(G());
  std::istringstream csv(WalkCsv(G(), walk));
  const std::vector<WalkWaypoint> rows = ParseWalkCsv(csv, "<test>");
  ASSERT_EQ(rows.size(), walk.arcs.size() + 1);
  const WalkVerifyResult r = VerifyWaypoints(P(), G(), rows);
  EXPECT_TRUE(r.verified()) << r.FullReport();
  EXPECT_EQ(r.waypoints, static_cast<int64_t>(rows.size()));
  EXPECT_EQ(r.mismatched_rows, 0);
  EXPECT_EQ(r.length_mismatch_rows, 0);
  EXPECT_EQ(r.covered_targets, 98);
  // Twelve significant digits leave the rows well inside the tolerances.
  const std::vector<WalkWaypoint> exact = WalkWaypoints(G(), walk);
  for (size_t k = 0; k < rows.size(); ++k) {
    EXPECT_LT((rows[k].pose.position - exact[k].pose.position).norm(), 1e-9);
    EXPECT_NEAR(rows[k].yaw, exact[k].yaw, 1e-10);
  }
}

TEST(VerifyWaypoints, WaypointMovedThreeMetresFailsNamingItsStep) {
  std::vector<WalkWaypoint> rows = EveryArcRows();
  rows[5].pose.position.x() += 3.0;
  const WalkVerifyResult r = VerifyWaypoints(P(), G(), rows);
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.mismatched_rows, 1);
  EXPECT_TRUE(AnyContains(
      r.problems, "step 5 (arc " + std::to_string(rows[5].arc) + ", node "))
      << r.FullReport();
  EXPECT_TRUE(AnyContains(r.problems, " m is 3 m from node "))
      << r.FullReport();
  // VerifyWalk, which flies the graph's nodes, knows nothing of the rows.
  EXPECT_TRUE(VerifyWalk(P(), G(), WalkOfWaypoints(rows)).verified());
}

TEST(VerifyWaypoints, WaypointMovedIntoTheSphereIsOffTheGraphAndCollides) {
  std::vector<WalkWaypoint> rows = EveryArcRows();
  rows[5].pose.position = Vec3::Zero();  // the sphere's centre
  const WalkVerifyResult r = VerifyWaypoints(P(), G(), rows);
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.mismatched_rows, 1);
  // Steps 5 and 6 are flown through the rows: both cross the surface.
  EXPECT_EQ(r.collision_arcs, 2) << r.FullReport();
  EXPECT_TRUE(AnyContains(r.problems, "step 5: arc ")) << r.FullReport();
  EXPECT_TRUE(AnyContains(r.problems, "step 6: arc ")) << r.FullReport();
}

TEST(VerifyWaypoints, LegsAreFlownBetweenTheRowsNotTheGraphNodes) {
  WalkVerifyOptions loose;
  loose.waypoint_position_tolerance = std::numeric_limits<double>::infinity();
  std::vector<WalkWaypoint> rows = EveryArcRows();
  rows[5].pose.position = Vec3::Zero();
  const WalkVerifyResult r = VerifyWaypoints(P(), G(), rows, loose);
  EXPECT_EQ(r.mismatched_rows, 0);
  EXPECT_EQ(r.collision_arcs, 2) << r.FullReport();
  EXPECT_FALSE(r.verified());

  // The sonar is simulated with the rows' yaw too: turned a quarter, the
  // fans see other nodes than the graph's cached sets.
  loose.waypoint_angle_tolerance = std::numeric_limits<double>::infinity();
  std::vector<WalkWaypoint> turned = EveryArcRows();
  for (WalkWaypoint& w : turned) w.yaw += kPi / 2;
  const WalkVerifyResult t = VerifyWaypoints(P(), G(), turned, loose);
  EXPECT_EQ(t.mismatched_rows, 0);
  EXPECT_GT(t.arcs_with_set_mismatch, 0) << t.FullReport();
}

TEST(VerifyWaypoints, YawTurnedNinetyDegreesFailsNamingItsStep) {
  std::vector<WalkWaypoint> rows = EveryArcRows();
  rows[5].yaw += kPi / 2;
  const WalkVerifyResult r = VerifyWaypoints(P(), G(), rows);
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.mismatched_rows, 1);
  EXPECT_TRUE(AnyContains(r.problems, "step 5 (arc ")) << r.FullReport();
  EXPECT_TRUE(AnyContains(r.problems, "yaw ")) << r.FullReport();
}

TEST(VerifyWaypoints, PitchOffTheNodeFailsNamingItsStep) {
  std::vector<WalkWaypoint> rows = EveryArcRows();
  rows[7].pose.pitch += 0.1;
  const WalkVerifyResult r = VerifyWaypoints(P(), G(), rows);
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.mismatched_rows, 1);
  EXPECT_TRUE(AnyContains(r.problems, "step 7 (arc ")) << r.FullReport();
  EXPECT_TRUE(AnyContains(r.problems, "pitch ")) << r.FullReport();
}

TEST(VerifyWaypoints, FirstRowAwayFromQ0FailsAsStepZero) {
  std::vector<WalkWaypoint> rows = EveryArcRows();
  rows[0].pose.position.z() += 1.0;
  const WalkVerifyResult r = VerifyWaypoints(P(), G(), rows);
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.mismatched_rows, 1);
  EXPECT_TRUE(AnyContains(r.problems, "step 0 (q0, the depot node " +
                                          std::to_string(G().depot) + ")"))
      << r.FullReport();
}

TEST(VerifyWaypoints, WrongLengthNamesTheFirstRowAndCountsTheRest) {
  std::vector<WalkWaypoint> rows = EveryArcRows();
  rows[4].length += 1.0;  // one cell
  const WalkVerifyResult one = VerifyWaypoints(P(), G(), rows);
  EXPECT_FALSE(one.verified());
  EXPECT_EQ(one.length_mismatch_rows, 1);
  EXPECT_EQ(one.num_problems, 1) << one.FullReport();
  EXPECT_TRUE(AnyContains(one.problems, "step 4: length_m "))
      << one.FullReport();

  rows = EveryArcRows();
  for (size_t k = 10; k < rows.size(); ++k) rows[k].length += 2.0;
  const WalkVerifyResult drift = VerifyWaypoints(P(), G(), rows);
  EXPECT_EQ(drift.length_mismatch_rows, static_cast<int64_t>(rows.size()) - 10);
  EXPECT_EQ(drift.num_problems, 1) << drift.FullReport();
  EXPECT_TRUE(AnyContains(drift.problems, "step 10: length_m "))
      << drift.FullReport();
}

TEST(VerifyWaypoints, MissingRowIsABreakAndMisnumberedSteps) {
  std::vector<WalkWaypoint> rows = EveryArcRows();
  rows.erase(rows.begin() + 3);
  const WalkVerifyResult r = VerifyWaypoints(P(), G(), rows);
  EXPECT_FALSE(r.verified());
  EXPECT_EQ(r.breaks, 1);
  EXPECT_EQ(r.misnumbered_rows, static_cast<int64_t>(rows.size()) - 3);
  EXPECT_TRUE(AnyContains(r.problems,
                          "step 3: the row's step column says 4, expected 3"))
      << r.FullReport();
}

TEST(VerifyWaypoints, NoRowsIsAnInputError) {
  EXPECT_TRUE(Contains(ErrorOf([&] { VerifyWaypoints(P(), G(), {}); }),
                       "no waypoints"));
}

TEST(WalkVerifyOptions, RejectValuesOutsideTheirRanges) {
  std::string error;
  EXPECT_TRUE(WalkVerifyOptions().IsValid(&error)) << error;
  WalkVerifyOptions bad;
  bad.cost_tolerance = -1.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_TRUE(Contains(error, "cost_tolerance")) << error;
  bad = WalkVerifyOptions();
  bad.yaw_tolerance = std::nan("");
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_TRUE(Contains(error, "yaw_tolerance")) << error;
  bad = WalkVerifyOptions();
  bad.waypoint_position_tolerance = -1e-6;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_TRUE(Contains(error, "waypoint_position_tolerance")) << error;
  bad = WalkVerifyOptions();
  bad.waypoint_angle_tolerance = std::nan("");
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_TRUE(Contains(error, "waypoint_angle_tolerance")) << error;
  bad = WalkVerifyOptions();
  bad.max_messages = -1;
  EXPECT_FALSE(bad.IsValid(&error));
  bad = WalkVerifyOptions();
  bad.threads = -2;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_TRUE(Contains(ErrorOf([&] { VerifyWalk(P(), G(), Walk{}, bad); }),
                       "verify: threads"));
}

}  // namespace
}  // namespace coverwalk
