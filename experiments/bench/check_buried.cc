// Checks the buried-node classification (core/buried_nodes.h) against the
// planner, config by config (experiments/buried_check.h): a node the
// roadmap observes with every node a target must never be classified
// buried; then the roadmap is grown again with the buried nodes left out.
//
//   check_buried CONFIG... [--set key=value]... [--seed N] [--threads N]
//                [--no-rebuild]
//
// Prints per config: structure nodes, candidate and buried counts, how many
// buried nodes the old roadmap observes (must be 0), its unobservable count
// and how many of those are buried, both roadmaps' times (the new one with
// the classification) and view searches. Exit status 1 when any buried node
// was observed, 2 for bad input.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "experiments/buried_check.h"
#include "experiments/experiment_config.h"

int main(int argc, char** argv) {
  using namespace coverwalk;
  CLI::App app(
      "Checks that no node the planner observes is classified buried, and "
      "measures the roadmap with buried nodes left out",
      "check_buried");
  std::vector<std::string> configs;
  std::vector<std::string> overrides;
  uint64_t seed = 1;
  int threads = 0;
  bool no_rebuild = false;
  app.add_option("configs", configs, "configs or mesh files")->required();
  app.add_option("--set", overrides, "key=value override (repeatable)");
  app.add_option("--seed", seed, "planner seed");
  app.add_option("--threads", threads, "threads (0 = all cores)");
  app.add_flag("--no-rebuild", no_rebuild,
               "skip the second roadmap (buried nodes left out)");
  CLI11_PARSE(app, argc, argv);

  bool observed_buried = false;
  try {
    std::printf("%-28s %7s %8s %6s %8s %6s %7s %7s %7s %8s %8s\n", "config",
                "nodes", "candidat", "buried", "observed", "unobs", "of_them",
                "old_s", "new_s", "old_vs", "new_vs");
    for (const std::string& path : configs) {
      ExperimentConfig config = LoadExperimentInput(path, overrides);
      config.seed = seed;
      config.planner.seed = seed;
      config.planner.threads = threads;
      config.planner.progress = false;
      const BuriedCheck c = CheckBuriedAgainstRoadmap(config, !no_rebuild);
      for (int32_t k : c.observed_buried) {
        std::fprintf(stderr,
                     "%s: node %d is classified buried but the roadmap "
                     "observes it\n",
                     path.c_str(), k);
      }
      observed_buried = observed_buried || !c.observed_buried.empty();
      std::printf("%-28s %7d %8d %6d %8zu %6d %7d %7.2f %7.2f %7lld %8lld\n",
                  path.c_str(), c.nodes, c.candidates, c.buried,
                  c.observed_buried.size(), c.unobservable,
                  c.buried_unobservable, c.old_seconds, c.new_seconds,
                  static_cast<long long>(c.old_view_searches),
                  static_cast<long long>(c.new_view_searches));
      std::fflush(stdout);
    }
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return observed_buried ? 1 : 0;
}
