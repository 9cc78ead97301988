// `coverwalk build-graph <config.yaml | mesh file> --out graph.cwg
//  [--seed N] [--threads N] [--set key=value ...] [--quiet]`: builds the
// scene and the structure of a config (LoadExperimentInput), grows the
// roadmap to full coverage (core/roadmap_builder.h), saves the CoverageGraph
// and prints a summary in the shape of Table I of the paper. Progress lines
// go to stderr unless --quiet. The graph is written only after the build
// ends (atomically), so an interrupted run leaves no file that looks whole.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "core/roadmap_builder.h"
#include "experiments/command.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

struct BuildGraphArgs {
  std::string config;                   // config (.yaml, .yml) or mesh file
  std::string out;                      // graph file to write
  std::optional<uint64_t> seed;         // replaces the config's seed
  int threads = 0;                      // 0 = all cores
  std::vector<std::string> overrides;   // --set key=value
  bool quiet = false;
};

void RegisterBuildGraphCommand(CLI::App& app, CommandAction* action);

int RunBuildGraph(const BuildGraphArgs& args, std::ostream& out);

// Table-I-shaped lines for one roadmap build.
std::string FormatRoadmapSummary(int32_t structure_nodes,
                                 int32_t structure_triangles,
                                 const RoadmapResult& result);

}  // namespace coverwalk
