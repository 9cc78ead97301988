// The branch-and-cut's global cut pool (solvers/cut_pool.h) on a tiny LP
// solved by Clp: exact dedup, the violation filter, the LP row <-> pool id
// mapping, aging of slack rows out of the LP and their return when
// violated, and the counters.
#include "solvers/cut_pool.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/errors.h"
#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"

namespace coverwalk {
namespace {

// min x0 + 2 x1 + 3 x2  s.t.  x0 + x1 + x2 >= 1,  0 <= x <= 10: the unique
// optimum is x = (1, 0, 0), so a cut like x0 <= 5 is slack (dual 0) there
// and a cut like x0 + x1 >= 1 is tight.
constexpr int32_t kCols = 3;
constexpr int32_t kBaseRows = 1;

LpModel TinyLp() {
  LpModel m;
  m.AddColumn(1, 0, 10);
  m.AddColumn(2, 0, 10);
  m.AddColumn(3, 0, 10);
  m.AddRow(1, kLpInfinity, {{0, 1.0}, {1, 1.0}, {2, 1.0}});
  return m;
}

class CutPoolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    backend_ = MakeLpBackend(LpBackendKind::kClp);
    backend_->Load(TinyLp());
  }
  CutPool MakePool(int32_t age_limit = 20) {
    return CutPool(kCols, kBaseRows, CutPoolOptions{1e-6, age_limit});
  }
  // One cut, offered at point x.
  int32_t Offer(CutPool* pool, const LpRow& cut, std::vector<double> x) {
    std::vector<LpRow> cuts = {cut};
    return pool->AddCuts(&cuts, x, backend_.get());
  }
  // Solves the LP and ages the pool's rows by the result.
  void SolveAndAge(CutPool* pool) {
    const LpResult lp = backend_->Solve();
    ASSERT_TRUE(lp.optimal()) << lp.BriefReport();
    pool->AgeLpRows(lp, backend_.get());
  }

  std::unique_ptr<LpBackend> backend_;
};

const LpRow kSlackCut{-kLpInfinity, 5.0, {{0, 1.0}}};           // x0 <= 5
const LpRow kTightCut{1.0, kLpInfinity, {{0, 1.0}, {1, 1.0}}};  // x0+x1 >= 1
const std::vector<double> kViolatesSlackCut = {6, 0, 0};
const std::vector<double> kViolatesTightCut = {0, 0, 1};

TEST_F(CutPoolTest, ViolatedCutEntersThePoolAndTheLpAfterTheBaseRows) {
  CutPool pool = MakePool();
  EXPECT_EQ(Offer(&pool, kTightCut, kViolatesTightCut), 1);
  EXPECT_EQ(pool.size(), 1);
  EXPECT_TRUE(pool.in_lp(0));
  EXPECT_EQ(pool.num_lp_rows(), 1);
  EXPECT_EQ(backend_->num_rows(), kBaseRows + 1);
  EXPECT_EQ(pool.CutOfLpRow(kBaseRows), 0);
  EXPECT_EQ(pool.AgeOfLpRow(kBaseRows), 0);
  EXPECT_EQ(backend_->model().row_lo(kBaseRows), 1.0);
  EXPECT_EQ(pool.stats().added, 1);
  EXPECT_EQ(pool.stats().from_pool, 0);
}

TEST_F(CutPoolTest, CutThePointSatisfiesWithinTheToleranceIsDropped) {
  CutPool pool = MakePool();
  // x0 >= 0.5 + 1e-7 at x0 = 0.5: violated by 1e-7 <= 1e-6.
  const LpRow barely{0.5 + 1e-7, kLpInfinity, {{0, 1.0}}};
  EXPECT_EQ(Offer(&pool, barely, {0.5, 0, 0}), 0);
  EXPECT_EQ(Offer(&pool, kTightCut, {1, 0, 0}), 0);  // satisfied exactly
  EXPECT_EQ(pool.size(), 0);
  EXPECT_EQ(backend_->num_rows(), kBaseRows);
  EXPECT_EQ(pool.stats().added, 0);
}

TEST_F(CutPoolTest, NeverHoldsARowTwice) {
  CutPool pool = MakePool();
  // The same row three times in one call, and again written with its terms
  // out of order and an explicit zero (normalised to the same row).
  std::vector<LpRow> cuts = {kTightCut, kTightCut, kTightCut};
  EXPECT_EQ(pool.AddCuts(&cuts, kViolatesTightCut, backend_.get()), 1);
  const LpRow shuffled{1.0, kLpInfinity, {{1, 1.0}, {2, 0.0}, {0, 1.0}}};
  EXPECT_EQ(Offer(&pool, shuffled, kViolatesTightCut), 0);
  EXPECT_EQ(pool.size(), 1);
  EXPECT_EQ(pool.num_lp_rows(), 1);
  EXPECT_EQ(backend_->num_rows(), kBaseRows + 1);
  EXPECT_EQ(pool.stats().added, 1);
  EXPECT_EQ(pool.stats().from_pool, 0);
}

TEST_F(CutPoolTest, RowsThatDifferOnlyInABoundAreDistinct) {
  CutPool pool = MakePool();
  LpRow stronger = kTightCut;
  stronger.lo = 1.5;
  EXPECT_EQ(Offer(&pool, kTightCut, kViolatesTightCut), 1);
  EXPECT_EQ(Offer(&pool, stronger, kViolatesTightCut), 1);
  EXPECT_EQ(pool.size(), 2);
  EXPECT_EQ(pool.cut(1).lo, 1.5);
}

TEST_F(CutPoolTest, AddCutsClearsItsInputAndKeepsTheNormalisedRow) {
  CutPool pool = MakePool();
  std::vector<LpRow> cuts = {
      LpRow{1.0, kLpInfinity, {{1, 1.0}, {2, 0.0}, {0, 1.0}}}};
  pool.AddCuts(&cuts, kViolatesTightCut, backend_.get());
  EXPECT_TRUE(cuts.empty());
  ASSERT_EQ(pool.cut(0).terms.size(), 2u);
  EXPECT_EQ(pool.cut(0).terms[0].index, 0);
  EXPECT_EQ(pool.cut(0).terms[1].index, 1);
}

TEST_F(CutPoolTest, InvalidCutThrowsNamingTheBranchAndCut) {
  CutPool pool = MakePool();
  const LpRow bad{1.0, kLpInfinity, {{kCols, 1.0}}};  // no such column
  try {
    Offer(&pool, bad, {0, 0, 0});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("BranchAndCut: cut"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(backend_->num_rows(), kBaseRows);
}

TEST_F(CutPoolTest, SlackRowLeavesTheLpAfterAgeLimitSlackSolves) {
  CutPool pool = MakePool(/*age_limit=*/3);
  ASSERT_EQ(Offer(&pool, kSlackCut, kViolatesSlackCut), 1);
  SolveAndAge(&pool);
  SolveAndAge(&pool);
  EXPECT_EQ(pool.AgeOfLpRow(kBaseRows), 2);
  EXPECT_EQ(backend_->num_rows(), kBaseRows + 1);
  SolveAndAge(&pool);  // third slack solve
  EXPECT_EQ(backend_->num_rows(), kBaseRows);
  EXPECT_EQ(pool.num_lp_rows(), 0);
  EXPECT_EQ(pool.size(), 1);  // still in the pool
  EXPECT_FALSE(pool.in_lp(0));
  EXPECT_EQ(pool.stats().removed, 1);
}

TEST_F(CutPoolTest, TightRowStaysInTheLpAtAgeZero) {
  CutPool pool = MakePool(/*age_limit=*/1);
  ASSERT_EQ(Offer(&pool, kTightCut, kViolatesTightCut), 1);
  for (int k = 0; k < 5; ++k) SolveAndAge(&pool);
  EXPECT_EQ(pool.num_lp_rows(), 1);
  EXPECT_EQ(pool.AgeOfLpRow(kBaseRows), 0);
  EXPECT_EQ(pool.stats().removed, 0);
}

TEST_F(CutPoolTest, AgingOutOneRowRenumbersTheRowsAfterIt) {
  CutPool pool = MakePool(/*age_limit=*/2);
  ASSERT_EQ(Offer(&pool, kSlackCut, kViolatesSlackCut), 1);  // id 0, row 1
  ASSERT_EQ(Offer(&pool, kTightCut, kViolatesTightCut), 1);  // id 1, row 2
  SolveAndAge(&pool);
  SolveAndAge(&pool);
  ASSERT_EQ(pool.num_lp_rows(), 1);
  EXPECT_EQ(pool.CutOfLpRow(kBaseRows), 1);
  EXPECT_EQ(backend_->model().row_lo(kBaseRows), kTightCut.lo);
  EXPECT_FALSE(pool.in_lp(0));
  EXPECT_TRUE(pool.in_lp(1));
}

TEST_F(CutPoolTest, AgedOutCutIsReaddedWhenViolatedAgain) {
  CutPool pool = MakePool(/*age_limit=*/1);
  ASSERT_EQ(Offer(&pool, kSlackCut, kViolatesSlackCut), 1);
  SolveAndAge(&pool);
  ASSERT_FALSE(pool.in_lp(0));
  EXPECT_EQ(
      pool.AddViolatedPoolCuts(std::vector<double>{4, 0, 0}, backend_.get()),
      0);  // satisfied: stays out
  EXPECT_EQ(pool.AddViolatedPoolCuts(kViolatesSlackCut, backend_.get()), 1);
  EXPECT_TRUE(pool.in_lp(0));
  EXPECT_EQ(backend_->num_rows(), kBaseRows + 1);
  EXPECT_EQ(pool.CutOfLpRow(kBaseRows), 0);
  EXPECT_EQ(pool.AgeOfLpRow(kBaseRows), 0);
  EXPECT_EQ(pool.stats().from_pool, 1);
  EXPECT_EQ(pool.stats().added, 1);
  // Already in the LP: not added a second time.
  EXPECT_EQ(pool.AddViolatedPoolCuts(kViolatesSlackCut, backend_.get()), 0);
}

TEST_F(CutPoolTest, SeparatingAnAgedOutCutAgainReusesItsPoolEntry) {
  CutPool pool = MakePool(/*age_limit=*/1);
  ASSERT_EQ(Offer(&pool, kSlackCut, kViolatesSlackCut), 1);
  SolveAndAge(&pool);
  ASSERT_FALSE(pool.in_lp(0));
  EXPECT_EQ(Offer(&pool, kSlackCut, kViolatesSlackCut), 1);
  EXPECT_EQ(pool.size(), 1);
  EXPECT_TRUE(pool.in_lp(0));
  EXPECT_EQ(pool.stats().added, 1);
  EXPECT_EQ(pool.stats().from_pool, 1);
}

}  // namespace
}  // namespace coverwalk
