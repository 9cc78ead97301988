// Shared by the separator tests: IP (1)'s LP relaxation solved by an LP
// backend and kept alive for a SeparationContext (solvers/cut_separator.h),
// and the activity of a cut at a point.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <span>

#include "core/coverage_graph.h"
#include "solvers/cut_separator.h"
#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"
#include "solvers/postman_model.h"

namespace coverwalk::test {

inline double Activity(const LpRow& row, std::span<const double> x) {
  double sum = 0.0;
  for (const LpTerm& t : row.terms) {
    sum += t.value * x[static_cast<size_t>(t.index)];
  }
  return sum;
}

struct SolvedRelaxation {
  PostmanModel model;
  std::unique_ptr<LpBackend> backend;
  LpResult result;

  SeparationContext Context() const {
    SeparationContext c;
    c.x = result.x;
    c.lp = &backend->model();
    c.lp_result = &result;
    c.backend = backend.get();
    c.integer = model.integer;
    return c;
  }
};

inline std::unique_ptr<SolvedRelaxation> SolveRelaxation(
    const CoverageGraph& graph, LpBackendKind kind = LpBackendKind::kClp) {
  auto s = std::make_unique<SolvedRelaxation>();
  s->model = BuildPostmanModel(graph);
  s->backend = MakeLpBackend(kind);
  s->backend->Load(s->model.lp);
  s->result = s->backend->Solve();
  EXPECT_TRUE(s->result.optimal()) << s->result.BriefReport();
  return s;
}

}  // namespace coverwalk::test
