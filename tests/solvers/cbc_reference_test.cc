// The CBC reference's time limit and the statistics it reports. Its optima
// are checked against the hand-made catalogue in postman_catalogue_test.cc.
#include "solvers/cbc_reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "solvers/instance_generators.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using test::Contains;
using test::ErrorOf;

TEST(CbcReference, TimeLimitStopsTheSearchWithTheTimeLimitStatus) {
  // The compact connected model of a 61-node rural postman instance: CBC
  // does not prove it within 5 s here, so it cannot within 0.5 s.
  const CoverageGraph g = RandomUndirectedRppInstance(1).graph;
  CbcReferenceOptions options;
  options.time_limit_seconds = 0.5;
  const CbcReferenceResult r = SolveConnectedPostmanWithCbc(g, options);
  ASSERT_EQ(r.status, CbcReferenceStatus::kTimeLimit) << r.message;
  EXPECT_STREQ(CbcReferenceStatusName(r.status), "time_limit");
  EXPECT_TRUE(Contains(r.message, "time limit of 0.5 s")) << r.message;
  EXPECT_TRUE(r.solution.empty());
  EXPECT_EQ(r.objective, 0.0);
  // Whatever it found is bracketed by its bound.
  if (std::isfinite(r.best_objective)) {
    EXPECT_LE(r.best_bound, r.best_objective + 1e-6);
  }
}

// CBC 2.10 reports its preprocessing cut short by the time limit as
// "infeasible" (on this machine: this instance at 0.3 s). Whatever the
// limit, a feasible IP (1) must never come back infeasible.
TEST(CbcReference, ShortTimeLimitsNeverReportAFeasibleModelInfeasible) {
  GeometricInstanceOptions o;
  o.num_nodes = 200;
  o.num_targets = 600;
  const CoverageGraph g = RandomGeometricCoverageInstance(1, o).graph;
  for (const double limit : {0.1, 0.3, 0.5}) {
    SCOPED_TRACE(limit);
    CbcReferenceOptions options;
    options.time_limit_seconds = limit;
    const CbcReferenceResult r = SolvePostmanIpWithCbc(g, options);
    EXPECT_TRUE(r.status == CbcReferenceStatus::kTimeLimit ||
                r.status == CbcReferenceStatus::kOptimal)
        << CbcReferenceStatusName(r.status) << ": " << r.message;
  }
}

TEST(CbcReference, OptimalSolveReportsRootBoundsBelowTheOptimum) {
  RppInstanceOptions o;
  o.min_nodes = o.max_nodes = 12;
  const CoverageGraph g = RandomUndirectedRppInstance(2, o).graph;
  CbcReferenceOptions options;
  options.time_limit_seconds = 60.0;  // finite: the limit path, not hit
  const CbcReferenceResult r = SolvePostmanIpWithCbc(g, options);
  ASSERT_EQ(r.status, CbcReferenceStatus::kOptimal) << r.message;
  const double tol = 1e-6 * r.objective;
  EXPECT_NEAR(r.best_objective, r.objective, tol);
  EXPECT_LE(r.best_bound, r.objective + tol);
  ASSERT_FALSE(std::isnan(r.root_lp_bound));
  ASSERT_FALSE(std::isnan(r.root_bound));
  EXPECT_LE(r.root_lp_bound, r.root_bound + tol);
  EXPECT_LE(r.root_bound, r.objective + tol);
  EXPECT_GE(r.nodes, 0);
  EXPECT_GT(r.seconds, 0.0);
}

TEST(CbcReference, NonPositiveOrNanTimeLimitIsAnErrorNamingTheField) {
  const CoverageGraph g = RandomUndirectedRppInstance(3).graph;
  for (const double bad :
       {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    CbcReferenceOptions options;
    options.time_limit_seconds = bad;
    std::string error;
    EXPECT_FALSE(options.IsValid(&error));
    EXPECT_TRUE(Contains(ErrorOf([&] { SolvePostmanIpWithCbc(g, options); }),
                         "CbcReferenceOptions: time_limit_seconds"))
        << bad;
  }
  EXPECT_TRUE(CbcReferenceOptions{}.IsValid(nullptr));
}

}  // namespace
}  // namespace coverwalk
