#include "experiments/build_graph_command.h"

#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "core/buried_nodes.h"
#include "core/errors.h"
#include "core/inspection_problem.h"
#include "experiments/experiment_config.h"
#include "experiments/scene_builder.h"

namespace coverwalk {
namespace {

void Row(std::ostringstream& out, const std::string& name,
         const std::string& value) {
  out << "  " << std::left << std::setw(30) << name << value << "\n";
}

std::string Seconds(double s) {
  if (s < 0.0) return "not reached";
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << s;
  return out.str();
}

}  // namespace

std::string FormatRoadmapSummary(int32_t structure_nodes,
                                 int32_t structure_triangles,
                                 const RoadmapResult& result) {
  std::ostringstream out;
  out << "roadmap (" << RoadmapStatusName(result.status) << ")\n";
  Row(out, "Structure nodes", std::to_string(structure_nodes));
  Row(out, "Structure triangles", std::to_string(structure_triangles));
  Row(out, "Graph nodes", std::to_string(result.graph.num_nodes()));
  Row(out, "Graph edges", std::to_string(result.graph.num_arcs() / 2));
  Row(out, "95% coverage time [s]", Seconds(result.seconds_to_95));
  Row(out, "100% coverage time [s]", Seconds(result.seconds_to_100));
  std::ostringstream coverage;
  coverage << std::fixed << std::setprecision(2) << 100.0 * result.coverage()
           << "% (" << result.graph.unobservable.size() << " unobservable)";
  Row(out, "Coverage", coverage.str());
  if (result.buried > 0) {
    std::ostringstream exposed;
    exposed << std::fixed << std::setprecision(2)
            << 100.0 * result.exposed_coverage() << "% of "
            << result.graph.num_targets - result.buried << " nodes ("
            << result.buried << " buried inside the structure's solid)";
    Row(out, "Coverage of exposed nodes", exposed.str());
  }
  Row(out, "Samples / view searches",
      std::to_string(result.samples) + " / " +
          std::to_string(result.view_searches));
  for (const UnobservableNode& u : result.graph.unobservable) {
    if (u.reason.rfind("buried", 0) == 0) continue;  // counted above
    std::ostringstream line;
    line << "node " << u.node << " at (" << u.position.x() << ", "
         << u.position.y() << ", " << u.position.z() << "): " << u.reason;
    Row(out, "Unobservable", line.str());
  }
  return out.str();
}

int RunBuildGraph(const BuildGraphArgs& args, std::ostream& out) {
  ExperimentConfig config = LoadExperimentInput(args.config, args.overrides);
  if (args.seed) {
    config.seed = *args.seed;
    config.planner.seed = *args.seed;
  }
  if (args.threads < 0) {
    throw InputError("--threads: " + std::to_string(args.threads) +
                     " is out of range (accepted: threads >= 0, 0 = all cores)");
  }
  config.planner.threads = args.threads;
  config.planner.progress = !args.quiet;

  BuiltScene built = BuildScene(config);
  const int32_t triangles = built.scene->num_inspected_triangles();
  const std::unique_ptr<InspectionProblem> problem_ptr =
      MakeInspectionProblem(config, std::move(built));
  const InspectionProblem& problem = *problem_ptr;
  const Configuration q0 = StartConfiguration(config, problem);
  const BuriedNodes buried =
      ClassifyBuriedNodes(problem, config.buried, config.planner.threads);
  const RoadmapBuilder builder(config.planner, problem.sonar(),
                               problem.validator());
  const RoadmapResult result = builder.Build(q0, &buried);
  SaveCoverageGraph(result.graph, args.out);
  out << FormatRoadmapSummary(problem.structure().size(), triangles, result)
      << "  graph written to " << args.out << "\n";
  out.flush();
  return kExitOk;
}

void RegisterBuildGraphCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<BuildGraphArgs>();
  auto seed = std::make_shared<uint64_t>(0);
  CLI::App* sub = app.add_subcommand(
      "build-graph",
      "Grow the roadmap of a config to full coverage (Algorithms 1-4) and "
      "save it as a coverage graph");
  sub->add_option("config", args->config,
                  "Experiment config (.yaml, .yml) or mesh file (one "
                  "inspected part, every default)")
      ->required();
  sub->add_option("-o,--out", args->out, "Graph file to write (.cwg)")
      ->required();
  CLI::Option* seed_option =
      sub->add_option("--seed", *seed, "Replaces the config's seed");
  sub->add_option("--threads", args->threads,
                  "Threads for the edge evaluation (0 = all cores); the "
                  "graph does not depend on it");
  sub->add_option("--set", args->overrides,
                  "Override a config key, e.g. --set planner.k=20 (repeatable)");
  sub->add_flag("-q,--quiet", args->quiet, "No progress lines on stderr");
  sub->callback([args, seed, seed_option, action] {
    if (seed_option->count() > 0) args->seed = *seed;
    *action = [args] { return RunBuildGraph(*args, std::cout); };
  });
}

}  // namespace coverwalk
