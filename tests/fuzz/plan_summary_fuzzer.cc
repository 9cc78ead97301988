// A plan folder's summary.json as `table` and `sweep` read it (their input
// may come from another machine or an older coverwalk): ReadPlanSummary on
// the file, which parses it strictly (experiments/json_files.h) and reads
// the figures the reports use. A document that parses must also survive the
// writer's round trip: JsonText of it parses back to an equal value.
#include <string>

#include "core/errors.h"
#include "experiments/json_files.h"
#include "experiments/plan_summary.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace coverwalk;
  static const fuzz::InputFile file("summary.json");
  file.Write(data, size);
  nlohmann::ordered_json parsed;
  try {
    parsed = ReadJsonFile(file.path());
  } catch (const InputError&) {
    return 0;
  }
  // Outside the try: the writer's text of a document the reader accepted
  // must be accepted and mean the same.
  const std::string text = JsonText(parsed);
  if (ParseJson(text, "round trip") != parsed) {
    fuzz::Fail("summary JSON round trip changed the document:\n" + text);
  }
  try {
    (void)ReadPlanSummary(file.path());
  } catch (const InputError&) {
  }
  return 0;
}
