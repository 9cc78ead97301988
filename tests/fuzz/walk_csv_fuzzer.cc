// Walk CSVs (experiments/walk_csv.h) as `verify` reads and checks them:
// ReadWalkCsv on the file, then VerifyWaypoints on a fixed problem and its
// graph (walk_world.h) with verify's default options, and both reports.
// Every row is input: arc ids, poses, yaws and lengths reach the checks and
// the re-simulation (sonar model, collision checker). Bad walks are
// problems in the result, never errors; an InputError is expected only
// from the reader.
#include <string>
#include <vector>

#include "core/errors.h"
#include "experiments/walk_csv.h"
#include "experiments/walk_verifier.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/walk_world.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace coverwalk;
  static const test::WalkWorld& world = test::TheWalkWorld();
  static const fuzz::InputFile file("walk.csv");
  file.Write(data, size);
  std::vector<WalkWaypoint> rows;
  try {
    rows = ReadWalkCsv(file.path());
  } catch (const InputError&) {
    return 0;
  }
  WalkVerifyOptions options;
  options.threads = 1;  // results do not depend on it (walk_verifier.h)
  const WalkVerifyResult result =
      VerifyWaypoints(*world.problem, world.graph, rows, options);
  (void)result.BriefReport();
  (void)result.FullReport();
  return 0;
}
