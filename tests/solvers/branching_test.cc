// Branching of the branch-and-cut (solvers/branching.h): pseudocost means
// and reliability, the candidates of the highest priority class, strong
// branching on a tiny LP whose child bounds are known by hand, and the
// children with their implied bounds.
#include "solvers/branching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"
#include "solvers/node_queue.h"
#include "tests/solvers/lp_catalogue.h"

namespace coverwalk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTol = 1e-9;

// --- Pseudocosts -------------------------------------------------------------

TEST(Pseudocosts, AverageIsOneBeforeTheFirstObservation) {
  const Pseudocosts pc(3);
  EXPECT_EQ(pc.Average(), 1.0);
  EXPECT_EQ(pc.Estimate(0, false), 1.0);
  EXPECT_EQ(pc.Estimate(2, true), 1.0);
  EXPECT_EQ(pc.Observations(1, true), 0);
}

TEST(Pseudocosts, EstimateIsTheMeanOfTheColumnsObservationsInThatDirection) {
  Pseudocosts pc(3);
  pc.Record(2, true, 3.0);
  pc.Record(2, true, 5.0);
  pc.Record(2, false, 10.0);
  EXPECT_EQ(pc.Estimate(2, true), 4.0);
  EXPECT_EQ(pc.Estimate(2, false), 10.0);
  EXPECT_EQ(pc.Observations(2, true), 2);
  EXPECT_EQ(pc.Observations(2, false), 1);
}

TEST(Pseudocosts, DirectionWithoutHistoryUsesTheMeanOfAllObservations) {
  Pseudocosts pc(3);
  pc.Record(0, false, 1.0);
  pc.Record(1, true, 2.0);
  pc.Record(1, true, 6.0);
  EXPECT_EQ(pc.Average(), 3.0);           // (1 + 2 + 6) / 3
  EXPECT_EQ(pc.Estimate(0, true), 3.0);   // column 0 has no up history
  EXPECT_EQ(pc.Estimate(2, false), 3.0);  // column 2 has none at all
  EXPECT_EQ(pc.Estimate(1, true), 4.0);
}

TEST(Pseudocosts, ReliableNeedsTheThresholdInBothDirections) {
  Pseudocosts pc(1);
  EXPECT_TRUE(pc.Reliable(0, 0));  // threshold 0: always reliable
  EXPECT_FALSE(pc.Reliable(0, 1));
  pc.Record(0, true, 1.0);
  pc.Record(0, true, 1.0);
  EXPECT_FALSE(pc.Reliable(0, 1));  // no down observation yet
  pc.Record(0, false, 1.0);
  EXPECT_TRUE(pc.Reliable(0, 1));
  EXPECT_FALSE(pc.Reliable(0, 2));
  pc.Record(0, false, 1.0);
  EXPECT_TRUE(pc.Reliable(0, 2));
}

TEST(RecordNodeGain, RecordsTheBoundGainPerUnitOfTheBranching) {
  Pseudocosts pc(2);
  BranchAndBoundNode node;
  node.bound = 10.0;  // the parent's
  node.branched_col = 1;
  node.branched_up = true;
  node.branched_fraction = 0.25;
  RecordNodeGain(node, 12.0, &pc);
  EXPECT_EQ(pc.Observations(1, true), 1);
  EXPECT_EQ(pc.Estimate(1, true), 8.0);  // (12 - 10) / 0.25
  RecordNodeGain(node, 9.0, &pc);        // a lower child bound gains 0
  EXPECT_EQ(pc.Estimate(1, true), 4.0);
}

TEST(RecordNodeGain, RootAndInfiniteBoundsRecordNothing) {
  Pseudocosts pc(2);
  BranchAndBoundNode root;
  root.bound = 1.0;
  RecordNodeGain(root, 2.0, &pc);
  BranchAndBoundNode child;
  child.branched_col = 0;
  child.branched_fraction = 0.5;
  child.bound = -kInf;  // parent without a finite bound
  RecordNodeGain(child, 2.0, &pc);
  child.bound = 1.0;
  RecordNodeGain(child, kInf, &pc);
  EXPECT_EQ(pc.Observations(0, false) + pc.Observations(0, true) +
                pc.Observations(1, false) + pc.Observations(1, true),
            0);
}

// --- Candidates --------------------------------------------------------------

TEST(ReliabilityBranching, CandidatesAreFractionalIntegersOfTheHighestClass) {
  //                                  0    1    2    3    4    5
  const std::vector<uint8_t> integer = {1, 1, 1, 1, 0, 1};
  const std::vector<int32_t> priority = {0, 1, 9, 1, 5, 1};
  const std::vector<double> x = {0.5, 0.3, 1.0, 2.7, 0.5, 4.0 + 1e-7};
  const ReliabilityBranching branching(integer, priority, {});
  const std::vector<BranchCandidate> c = branching.Candidates(x);
  // 2 is integral (its class does not count), 4 continuous, 5 integral
  // within the tolerance, 0 of a lower class.
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].col, 1);
  EXPECT_EQ(c[1].col, 3);
  EXPECT_NEAR(c[0].fraction, 0.3, kTol);
  EXPECT_NEAR(c[1].fraction, 0.7, kTol);
}

TEST(ReliabilityBranching, PseudocostScoreIsTheProductOfBothEstimatedGains) {
  const std::vector<uint8_t> integer = {1, 1};
  const std::vector<int32_t> priority = {0, 0};
  ReliabilityBranching branching(integer, priority, {});
  // Without history both estimates are 1: f (1 - f).
  std::vector<BranchCandidate> c = branching.Candidates({{0.3, 0.5}});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(c[0].score, 0.3 * 0.7, kTol);
  EXPECT_NEAR(c[1].score, 0.25, kTol);
  EXPECT_FALSE(c[0].reliable);
  branching.pseudocosts().Record(0, false, 2.0);
  branching.pseudocosts().Record(0, true, 4.0);
  c = branching.Candidates({{0.3, 0.5}});
  EXPECT_NEAR(c[0].score, (2.0 * 0.3) * (4.0 * 0.7), kTol);
  EXPECT_TRUE(c[0].reliable);
}

// --- Strong branching --------------------------------------------------------

// Two independent blocks, all columns in [0, 1]:
//   A: min -3 x0 -  2 x1  s.t. x0 + x1 <= 1.5    LP: x0 = 1, x1 = 0.5, -4
//   B: min -12 x2 - 8 x3  s.t. x2 + x3 <= 1.25   LP: x2 = 1, x3 = 0.25, -14
// Root bound -18. Children (by hand):
//   x1 <= 0: A = -3    (gain 1);   x1 >= 1: x0 = 0.5, A = -3.5 (gain 0.5)
//   x3 <= 0: B = -12   (gain 2);   x3 >= 1: x2 = 0.25, B = -11 (gain 3)
// Strong scores: x1 1 * 0.5 = 0.5, x3 2 * 3 = 6; pseudocost scores without
// history: x1 0.5 * 0.5 = 0.25, x3 0.25 * 0.75 = 0.1875.
LpModel TwoBlockLp() {
  LpModel m;
  m.AddColumn(-3, 0, 1);
  m.AddColumn(-2, 0, 1);
  m.AddColumn(-12, 0, 1);
  m.AddColumn(-8, 0, 1);
  m.AddRow(-kLpInfinity, 1.5, {{0, 1.0}, {1, 1.0}});
  m.AddRow(-kLpInfinity, 1.25, {{2, 1.0}, {3, 1.0}});
  return m;
}

class StrongBranchingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    backend_ = MakeLpBackend(LpBackendKind::kClp);
    backend_->Load(TwoBlockLp());
    root_ = backend_->Solve();
    ASSERT_TRUE(root_.optimal());
    ASSERT_NEAR(root_.objective, -18.0, kTol);
    base_ = backend_->SaveWarmStart();
    lp_.backend = backend_.get();
    lp_.bound = [](const LpResult& r) { return r.objective; };
  }

  std::unique_ptr<LpBackend> backend_;
  LpResult root_;
  LpWarmStart base_;
  ProbeLp lp_;
  StrongBranchingStats stats_;
  const std::vector<uint8_t> integer_ = {1, 1, 1, 1};
  const std::vector<int32_t> priority_ = {0, 0, 0, 0};
};

TEST_F(StrongBranchingTest, ProbeBoundsAreTheHandComputedChildBounds) {
  EXPECT_NEAR(ProbeBound(lp_, 1, -kInf, 0.0, base_, &stats_), -17.0, kTol);
  EXPECT_NEAR(ProbeBound(lp_, 1, 1.0, kInf, base_, &stats_), -17.5, kTol);
  EXPECT_NEAR(ProbeBound(lp_, 3, -kInf, 0.0, base_, &stats_), -16.0, kTol);
  EXPECT_NEAR(ProbeBound(lp_, 3, 1.0, kInf, base_, &stats_), -15.0, kTol);
  EXPECT_EQ(stats_.lps, 4);
}

TEST_F(StrongBranchingTest, ProbeRestoresTheColumnBounds) {
  ProbeBound(lp_, 1, 1.0, kInf, base_, &stats_);
  EXPECT_EQ(backend_->model().col_lo(1), 0.0);
  EXPECT_EQ(backend_->model().col_hi(1), 1.0);
  const LpResult again = backend_->Solve();
  EXPECT_NEAR(again.objective, -18.0, kTol);
}

TEST_F(StrongBranchingTest, EmptyChildIntervalIsInfiniteWithoutASolve) {
  EXPECT_EQ(ProbeBound(lp_, 0, 2.0, kInf, base_, &stats_), kInf);
  EXPECT_EQ(stats_.lps, 0);
}

TEST_F(StrongBranchingTest, InfeasibleChildIsInfinite) {
  backend_->AddRows(
      std::vector<LpRow>{LpRow{1.5, kLpInfinity, {{0, 1.0}, {1, 1.0}}}});
  // Now x0 + x1 = 1.5 with x0 <= 1: x1 <= 0 is infeasible.
  EXPECT_EQ(ProbeBound(lp_, 1, -kInf, 0.0, {}, &stats_), kInf);
  EXPECT_EQ(stats_.lps, 1);
}

TEST_F(StrongBranchingTest, StrongBranchingPicksTheBestMeasuredScore) {
  ReliabilityBranching branching(integer_, priority_, {});
  const int32_t col = branching.SelectColumn(
      root_.x, -18.0, base_, lp_, [] { return false; }, &stats_);
  EXPECT_EQ(col, 3);  // strong score 6 against 0.5
  EXPECT_EQ(stats_.lps, 4);
  // The probes initialise the pseudocosts: gain / distance moved.
  const Pseudocosts& pc = branching.pseudocosts();
  EXPECT_NEAR(pc.Estimate(1, false), 1.0 / 0.5, kTol);
  EXPECT_NEAR(pc.Estimate(1, true), 0.5 / 0.5, kTol);
  EXPECT_NEAR(pc.Estimate(3, false), 2.0 / 0.25, kTol);
  EXPECT_NEAR(pc.Estimate(3, true), 3.0 / 0.75, kTol);
}

TEST_F(StrongBranchingTest, WithoutStrongBranchingTheMostFractionalWins) {
  ReliabilityBranchingOptions options;
  options.strong_branching_candidates = 0;
  ReliabilityBranching branching(integer_, priority_, options);
  const int32_t col = branching.SelectColumn(
      root_.x, -18.0, base_, lp_, [] { return false; }, &stats_);
  EXPECT_EQ(col, 1);  // pseudocost score 0.25 against 0.1875
  EXPECT_EQ(stats_.lps, 0);
}

TEST_F(StrongBranchingTest, ReliableCandidatesAreNotProbedAgain) {
  ReliabilityBranching branching(integer_, priority_, {});  // reliability 1
  branching.SelectColumn(
      root_.x, -18.0, base_, lp_, [] { return false; }, &stats_);
  ASSERT_EQ(stats_.lps, 4);
  StrongBranchingStats second;
  const int32_t col = branching.SelectColumn(
      root_.x, -18.0, base_, lp_, [] { return false; }, &second);
  EXPECT_EQ(second.lps, 0);
  // Pseudocost scores now: x1 (2 * 0.5) (1 * 0.5) = 0.5, x3 (8 * 0.25)
  // (4 * 0.75) = 6.
  EXPECT_EQ(col, 3);
}

TEST_F(StrongBranchingTest, OutOfTimeStopsTheProbes) {
  ReliabilityBranching branching(integer_, priority_, {});
  const int32_t col = branching.SelectColumn(
      root_.x, -18.0, base_, lp_, [] { return true; }, &stats_);
  EXPECT_EQ(stats_.lps, 0);
  EXPECT_EQ(col, 1);  // by pseudocost score
}

TEST_F(StrongBranchingTest, ProbesOnTheirOwnBackendGiveTheHandComputedBounds) {
  EXPECT_NEAR(ProbeBoundOnOwnBackend(lp_, 1, -kInf, 0.0, base_, 0, &stats_),
              -17.0, kTol);
  EXPECT_NEAR(ProbeBoundOnOwnBackend(lp_, 1, 1.0, kInf, base_, 0, &stats_),
              -17.5, kTol);
  EXPECT_NEAR(ProbeBoundOnOwnBackend(lp_, 3, -kInf, 0.0, base_, 0, &stats_),
              -16.0, kTol);
  EXPECT_NEAR(ProbeBoundOnOwnBackend(lp_, 3, 1.0, kInf, base_, 0, &stats_),
              -15.0, kTol);
  EXPECT_EQ(stats_.lps, 4);
  EXPECT_EQ(ProbeBoundOnOwnBackend(lp_, 0, 2.0, kInf, base_, 0, &stats_), kInf);
  EXPECT_EQ(stats_.lps, 4);  // an empty child needs no solve
}

TEST_F(StrongBranchingTest, ProbesOnTheirOwnBackendLeaveTheNodeBackendAlone) {
  const int64_t solves = backend_->stats().solves;
  ProbeBoundOnOwnBackend(lp_, 1, 1.0, kInf, base_, 0, &stats_);
  EXPECT_EQ(backend_->stats().solves, solves);
  EXPECT_EQ(backend_->model().col_lo(1), 0.0);
  EXPECT_EQ(backend_->model().col_hi(1), 1.0);
  // Its basis is the root's still: solving again takes no pivot.
  const LpResult again = backend_->Solve();
  EXPECT_NEAR(again.objective, -18.0, kTol);
  EXPECT_EQ(again.iterations, 0);
}

TEST_F(StrongBranchingTest, TwoThreadsPickTheSameColumnAndPseudocosts) {
  for (int32_t threads : {1, 2, 0}) {
    SCOPED_TRACE(threads);
    ReliabilityBranchingOptions options;
    options.threads = threads;
    ReliabilityBranching branching(integer_, priority_, options);
    StrongBranchingStats stats;
    EXPECT_EQ(branching.SelectColumn(
                  root_.x, -18.0, base_, lp_, [] { return false; }, &stats),
              3);
    EXPECT_EQ(stats.lps, 4);
    const Pseudocosts& pc = branching.pseudocosts();
    EXPECT_NEAR(pc.Estimate(1, false), 1.0 / 0.5, kTol);
    EXPECT_NEAR(pc.Estimate(1, true), 0.5 / 0.5, kTol);
    EXPECT_NEAR(pc.Estimate(3, false), 2.0 / 0.25, kTol);
    EXPECT_NEAR(pc.Estimate(3, true), 3.0 / 0.75, kTol);
  }
}

// A covering LP whose children need several dual simplex pivots: `cols`
// columns in [0, 1] with costs in [1, 10], `rows` rows "at least 1" over
// random triples of columns.
LpModel RandomCoverLp(uint64_t seed, int32_t rows, int32_t cols) {
  testing::LpRng rng(seed);
  LpModel m;
  for (int32_t j = 0; j < cols; ++j) m.AddColumn(1 + rng.Index(10), 0, 1);
  for (int32_t i = 0; i < rows; ++i) {
    std::vector<LpTerm> terms;
    while (terms.size() < 3) {
      const int32_t j = rng.Index(cols);
      bool seen = false;
      for (const LpTerm& t : terms) seen = seen || t.index == j;
      if (!seen) terms.push_back({j, 1.0});
    }
    m.AddRow(1, kLpInfinity, terms);
  }
  return m;
}

TEST(StrongBranchingIterationLimit, ACappedProbeBoundsTheChildFromBelow) {
  // Over 5 seeds and every fractional column, both directions: a probe
  // stopped after one pivot gives a value between the parent bound and the
  // child's LP optimum (dual simplex stays dual feasible, so its objective
  // only rises towards the optimum).
  int64_t capped_below_optimum = 0;
  for (uint64_t seed : {1, 2, 3, 4, 5}) {
    SCOPED_TRACE(seed);
    std::unique_ptr<LpBackend> backend = MakeLpBackend(LpBackendKind::kClp);
    backend->Load(RandomCoverLp(seed, 40, 30));
    const LpResult root = backend->Solve();
    ASSERT_TRUE(root.optimal());
    const LpWarmStart base = backend->SaveWarmStart();
    ProbeLp lp{backend.get(), [](const LpResult& r) { return r.objective; }};
    StrongBranchingStats stats;
    for (int32_t j = 0; j < 30; ++j) {
      const double v = root.x[j];
      if (v - std::floor(v) < 1e-6 || std::ceil(v) - v < 1e-6) continue;
      for (const auto& [lo, hi] :
           {std::pair{-kInf, std::floor(v)}, std::pair{std::ceil(v), kInf}}) {
        const double full =
            ProbeBoundOnOwnBackend(lp, j, lo, hi, base, 0, &stats);
        const double capped =
            ProbeBoundOnOwnBackend(lp, j, lo, hi, base, 1, &stats);
        ASSERT_FALSE(std::isnan(full));
        ASSERT_FALSE(std::isnan(capped));
        EXPECT_GE(capped, root.objective - 1e-7) << "column " << j;
        EXPECT_LE(capped, full + 1e-7) << "column " << j;
        capped_below_optimum += capped < full - 1e-7;
      }
    }
  }
  // The cap did stop some probes short of their optimum.
  EXPECT_GT(capped_below_optimum, 0);
}

TEST_F(StrongBranchingTest, IntegralPointHasNoBranchColumn) {
  ReliabilityBranching branching(integer_, priority_, {});
  EXPECT_EQ(branching.SelectColumn(
                std::vector<double>{1, 0, 1, 0}, -18.0, base_, lp_,
                [] { return false; }, &stats_),
            -1);
}

// --- Children ----------------------------------------------------------------

TEST(CreateChildren, ChildrenSplitTheBranchedColumnAtTheValue) {
  NodeQueue queue;
  BranchAndBoundNode* parent = queue.NewNode();
  parent->depth = 2;
  parent->bound = 7.5;
  parent->changes = {{0, 0.0, 2.0}};
  const BranchImplications none(4, {});
  const NodeChildren c = CreateChildren(*parent, 2, 1.25, none, &queue);
  // f = 0.25 < 0.5: the down child is preferred, and created first.
  const BranchAndBoundNode* down = c.preferred;
  const BranchAndBoundNode* up = c.other;
  EXPECT_LT(down->id, up->id);
  EXPECT_FALSE(down->branched_up);
  EXPECT_TRUE(up->branched_up);
  for (const BranchAndBoundNode* child : {down, up}) {
    EXPECT_EQ(child->depth, 3);
    EXPECT_EQ(child->bound, 7.5);
    EXPECT_EQ(child->branched_col, 2);
    ASSERT_EQ(child->changes.size(), 2u);
    EXPECT_EQ(child->changes[0].col, 0);  // the parent's change, kept
    EXPECT_EQ(child->changes[0].hi, 2.0);
    EXPECT_EQ(child->changes[1].col, 2);
  }
  EXPECT_EQ(down->changes[1].hi, 1.0);
  EXPECT_EQ(down->changes[1].lo, -kInf);
  EXPECT_EQ(up->changes[1].lo, 2.0);
  EXPECT_EQ(up->changes[1].hi, kInf);
  EXPECT_DOUBLE_EQ(down->branched_fraction, 0.25);
  EXPECT_DOUBLE_EQ(up->branched_fraction, 0.75);
  EXPECT_TRUE(queue.empty());  // created, not opened
}

TEST(CreateChildren, UpChildIsPreferredFromOneHalf) {
  NodeQueue queue;
  BranchAndBoundNode* parent = queue.NewNode();
  const BranchImplications none(2, {});
  EXPECT_TRUE(
      CreateChildren(*parent, 1, 0.5, none, &queue).preferred->branched_up);
  EXPECT_FALSE(
      CreateChildren(*parent, 1, 0.49, none, &queue).preferred->branched_up);
}

TEST(CreateChildren, UpOnABinaryAlsoSetsItsImpliedColumnsToAtLeastOne) {
  NodeQueue queue;
  BranchAndBoundNode* parent = queue.NewNode();
  const std::vector<std::pair<int32_t, int32_t>> pairs = {{0, 3}, {0, 2}};
  const BranchImplications implications(4, pairs);
  // f = 0.2, but column 0 implies others: the up child is preferred.
  const NodeChildren c = CreateChildren(*parent, 0, 0.2, implications, &queue);
  ASSERT_TRUE(c.preferred->branched_up);
  const std::vector<BoundChange>& up = c.preferred->changes;
  ASSERT_EQ(up.size(), 3u);
  EXPECT_EQ(up[0].col, 0);
  EXPECT_EQ(up[0].lo, 1.0);
  EXPECT_EQ(up[1].col, 2);
  EXPECT_EQ(up[1].lo, 1.0);
  EXPECT_EQ(up[2].col, 3);
  EXPECT_EQ(up[2].lo, 1.0);
  ASSERT_EQ(c.other->changes.size(), 1u);  // down: x0 <= 0 only
  EXPECT_EQ(c.other->changes[0].hi, 0.0);
}

TEST(CreateChildren, DownToZeroOnAnImpliedColumnAlsoSetsItsBinariesToZero) {
  NodeQueue queue;
  BranchAndBoundNode* parent = queue.NewNode();
  const std::vector<std::pair<int32_t, int32_t>> pairs = {{0, 3}, {1, 3}};
  const BranchImplications implications(4, pairs);
  NodeChildren c = CreateChildren(*parent, 3, 0.4, implications, &queue);
  const std::vector<BoundChange>& down = c.preferred->changes;
  ASSERT_FALSE(c.preferred->branched_up);
  ASSERT_EQ(down.size(), 3u);
  for (const BoundChange& change : down) EXPECT_EQ(change.hi, 0.0);
  EXPECT_EQ(c.other->changes.size(), 1u);  // up: x3 >= 1 implies nothing
  // Down to 1 (not 0) implies nothing either.
  c = CreateChildren(*parent, 3, 1.4, implications, &queue);
  EXPECT_EQ(c.preferred->changes.size(), 1u);
}

TEST(BranchImplications, ListsImpliedColumnsBothWays) {
  const std::vector<std::pair<int32_t, int32_t>> pairs = {
      {0, 3}, {1, 3}, {0, 2}};
  const BranchImplications implications(4, pairs);
  EXPECT_EQ(implications.ImpliedByUp(0), (std::vector<int32_t>{3, 2}));
  EXPECT_EQ(implications.ImpliedByDown(3), (std::vector<int32_t>{0, 1}));
  EXPECT_TRUE(implications.ImpliedByUp(3).empty());
}

}  // namespace
}  // namespace coverwalk
