// YAML experiment configs (experiments/experiment_config.h) as plan,
// build-graph, verify and mesh-info read them: LoadExperimentInput on a
// .yaml file with the `--set key=value` overrides, then every check of the
// config reader and each options struct's IsValid. Nothing is built: mesh
// files are only named, not read.
//
// Overrides travel inside the YAML as comment lines, so that every config
// is an input as it is and the mutator can add, change and drop them:
//   #set planner.k=5
// (a line starting with "#set ", the rest of the line being the override).
// The same overrides also go to SolverOptionsFromOverrides, what `solve
// --set` reads.
//
// A config that loads must survive the round trip `plan` relies on for
// DIR/config.yaml: ExperimentConfigYaml written, loaded again and written
// again gives the same text.
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "experiments/experiment_config.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

std::vector<std::string> Overrides(std::string_view text) {
  constexpr std::string_view kPrefix = "#set ";
  std::vector<std::string> overrides;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(begin, end - begin);
    if (line.starts_with(kPrefix)) {
      overrides.emplace_back(line.substr(kPrefix.size()));
    }
    begin = end + 1;
  }
  return overrides;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace coverwalk;
  static const fuzz::InputFile file("config.yaml");
  static const fuzz::InputFile written("written.yaml");
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> overrides = Overrides(text);
  try {
    (void)SolverOptionsFromOverrides(overrides);
  } catch (const InputError&) {
  }
  file.Write(data, size);
  ExperimentConfig config;
  try {
    config = LoadExperimentInput(file.path(), overrides);
  } catch (const InputError&) {
    return 0;
  }
  // Accepted: what plan writes as DIR/config.yaml must load (an InputError
  // from here on is a finding) and write back the same text.
  const std::string first = ExperimentConfigYaml(config);
  written.Write(first);
  const std::string second =
      ExperimentConfigYaml(LoadExperimentInput(written.path()));
  if (first != second) {
    fuzz::Fail("config round trip changed the YAML:\n" + first +
               "\n--- became ---\n" + second);
  }
  return 0;
}
