// A fixed small problem and its roadmap, for the walk verifier's tests, the
// walk-CSV fuzz harness and its seed writer (so that the seed walks are
// walks of this very graph): a sphere (radius 3 m, 12 x 8 segments, nodes
// at the 98 mesh vertices) and the roadmap grown around it from
// q0 = (0, 0, 6), pitch -90 deg, with seed 3.
#pragma once

#include <memory>

#include "core/coverage_graph.h"
#include "core/inspection_problem.h"

namespace coverwalk::test {

struct WalkWorld {
  std::unique_ptr<InspectionProblem> problem;
  CoverageGraph graph;
};

// Built on first use, on one thread (the roadmap does not depend on the
// thread count). Throws std::runtime_error with the roadmap's report if it
// is not complete.
const WalkWorld& TheWalkWorld();

}  // namespace coverwalk::test
