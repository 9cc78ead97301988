// The fixed problem the walk-CSV harness verifies walks on, shared with the
// seed writer so that its seed walks are walks of this very graph: a small
// sphere (radius 3 m, 12 x 8 segments, nodes at the 98 mesh vertices) and
// the roadmap BUILD_GRAPH grows around it from q0 = (0, 0, 6), pitch -90
// deg, with seed 3 (as tests/experiments/walk_verifier_test.cc).
#pragma once

#include <memory>

#include "core/coverage_graph.h"
#include "core/inspection_problem.h"

namespace coverwalk::fuzz {

struct WalkWorld {
  std::unique_ptr<InspectionProblem> problem;
  CoverageGraph graph;
};

// Built on first use (single-threaded: the result does not depend on it).
const WalkWorld& TheWalkWorld();

}  // namespace coverwalk::fuzz
