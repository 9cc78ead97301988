#include "experiments/verify_command.h"

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <utility>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "core/inspection_problem.h"
#include "experiments/experiment_config.h"
#include "experiments/scene_builder.h"
#include "experiments/walk_csv.h"
#include "experiments/walk_verifier.h"

namespace coverwalk {
int RunVerify(const VerifyArgs& args, std::ostream& out) {
  WalkVerifyOptions options;
  if (args.threads < 0) {
    throw InputError("--threads: " + std::to_string(args.threads) +
                     " is out of range (accepted: threads >= 0, 0 = all "
                     "cores)");
  }
  options.threads = args.threads;

  // Cheap inputs first, so that a bad path fails before the scene is built.
  const std::vector<WalkWaypoint> rows = ReadWalkCsv(args.walk);
  const CoverageGraph graph = LoadCoverageGraph(args.graph);

  // The problem exactly as build-graph builds it.
  const ExperimentConfig config =
      LoadExperimentConfig(args.config, args.overrides);
  BuiltScene built = BuildScene(config);
  const std::unique_ptr<InspectionProblem> problem =
      MakeInspectionProblem(config, std::move(built));

  const WalkVerifyResult result =
      VerifyWaypoints(*problem, graph, rows, options);
  out << (args.quiet ? result.BriefReport() + "\n" : result.FullReport());
  out.flush();
  return result.verified() ? kExitOk : kExitVerificationFailed;
}

void RegisterVerifyCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* sub = app.add_subcommand(
      "verify",
      "Re-simulate a walk written by solve against its config's sonar and "
      "motion models (exit 0: verified, 3: failed a check)");
  sub->add_option("config", args->config,
                  "Experiment config (.yaml) the graph was built from")
      ->required();
  sub->add_option("-g,--graph", args->graph,
                  "Coverage graph (.cwg) written by build-graph")
      ->required();
  sub->add_option("-w,--walk", args->walk,
                  "Walk CSV written by solve (walk_exact.csv, "
                  "walk_approx.csv)")
      ->required();
  sub->add_option("--set", args->overrides,
                  "Override a config key as given to build-graph, e.g. --set "
                  "structure.spacing=0.5 (repeatable)");
  sub->add_option("--threads", args->threads,
                  "Threads for the re-simulation (0 = all cores); the result "
                  "does not depend on it");
  sub->add_flag("-q,--quiet", args->quiet,
                "Print the one-line report instead of the full one");
  sub->callback([args, action] {
    *action = [args] { return RunVerify(*args, std::cout); };
  });
}

}  // namespace coverwalk
