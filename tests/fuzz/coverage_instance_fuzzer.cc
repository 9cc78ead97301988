// `coverwalk solve instance.txt`: the plain-text coverage instance
// (solvers/coverage_instance.h) as solve reads it, LoadGraphOrInstance on
// the file, then what solve does with it before any LP (SolvePreparation).
// An instance it accepts must also survive the format's promised round
// trip: written with WriteCoverageInstance and parsed again, it writes the
// same text.
#include <sstream>
#include <string>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "experiments/solve_command.h"
#include "solvers/coverage_instance.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace coverwalk;
  static const fuzz::InputFile file("instance.txt");
  file.Write(data, size);
  CoverageGraph graph;
  try {
    graph = LoadGraphOrInstance(file.path());
  } catch (const InputError&) {
    return 0;
  }
  // Outside the try: an InputError from here on is a finding (the graph was
  // accepted, so it is valid and must write and read back).
  std::ostringstream first;
  WriteCoverageInstance(graph, first);
  std::istringstream in(first.str());
  const CoverageGraph again = ParseCoverageInstance(in, "round trip");
  std::ostringstream second;
  WriteCoverageInstance(again, second);
  if (first.str() != second.str()) {
    fuzz::Fail("coverage instance round trip changed the text:\n" +
               first.str() + "\n--- became ---\n" + second.str());
  }
  fuzz::SolvePreparation(graph);
  return 0;
}
