#include "experiments/verify_command.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>
#include <utility>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "core/inspection_problem.h"
#include "experiments/experiment_config.h"
#include "experiments/scene_builder.h"
#include "experiments/walk_csv.h"
#include "experiments/walk_verifier.h"

namespace coverwalk {

VerifyInputs ResolveVerifyInputs(const VerifyArgs& args) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(args.input, ec)) {
    throw InputError(args.input +
                     ": no such file or folder (expected a plan folder, a "
                     "config (.yaml) or a mesh file)");
  }
  VerifyInputs in;
  if (!fs::is_directory(args.input, ec)) {
    for (const auto& [name, value] :
         {std::pair{"--graph", &args.graph}, std::pair{"--walk", &args.walk}}) {
      if (value->empty()) {
        throw InputError(std::string(name) +
                         ": required with a config or mesh file such as " +
                         args.input +
                         " (or give a plan folder: coverwalk verify DIR)");
      }
    }
    return VerifyInputs{args.input, args.graph, args.walk};
  }
  const fs::path dir(args.input);
  in.config = (dir / "config.yaml").string();
  if (!fs::exists(in.config, ec)) {
    throw InputError(args.input +
                     ": a plan folder without config.yaml (plan writes it); "
                     "give the config it was planned with: "
                     "coverwalk verify CONFIG --graph " +
                     (dir / "graph.cwg").string() + " --walk " +
                     (dir / "walk.csv").string());
  }
  in.graph = args.graph.empty() ? (dir / "graph.cwg").string() : args.graph;
  in.walk = args.walk;
  if (in.walk.empty()) {
    for (const char* name : {"walk_exact.csv", "walk.csv"}) {
      if (fs::exists(dir / name, ec)) {
        in.walk = (dir / name).string();
        break;
      }
    }
  }
  if (in.walk.empty()) {
    throw InputError(args.input +
                     ": no walk_exact.csv or walk.csv in the plan folder (did "
                     "the plan find no walk?); give one with --walk");
  }
  return in;
}

int RunVerify(const VerifyArgs& args, std::ostream& out) {
  WalkVerifyOptions options;
  if (args.threads < 0) {
    throw InputError("--threads: " + std::to_string(args.threads) +
                     " is out of range (accepted: threads >= 0, 0 = all "
                     "cores)");
  }
  options.threads = args.threads;
  const VerifyInputs in = ResolveVerifyInputs(args);

  // Cheap inputs first, so that a bad path fails before the scene is built.
  const std::vector<WalkWaypoint> rows = ReadWalkCsv(in.walk);
  const CoverageGraph graph = LoadCoverageGraph(in.graph);

  // The problem exactly as build-graph builds it.
  const ExperimentConfig config =
      LoadExperimentInput(in.config, args.overrides);
  BuiltScene built = BuildScene(config);
  const std::unique_ptr<InspectionProblem> problem =
      MakeInspectionProblem(config, std::move(built));

  const WalkVerifyResult result =
      VerifyWaypoints(*problem, graph, rows, options);
  if (args.quiet) {
    out << result.BriefReport() << "\n";
  } else {
    out << "verify: walk " << in.walk << " on graph " << in.graph << " (config "
        << in.config << ")\n"
        << result.FullReport();
  }
  out.flush();
  return result.verified() ? kExitOk : kExitVerificationFailed;
}

void RegisterVerifyCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* sub = app.add_subcommand(
      "verify",
      "Check a walk CSV written by solve or plan against its graph and "
      "re-simulate it with its config's sonar and motion models (exit 0: "
      "verified, 3: failed a check)");
  sub->add_option("input", args->input,
                  "Plan folder (reads DIR/config.yaml, DIR/graph.cwg and "
                  "DIR/walk_exact.csv, else DIR/walk.csv), or the config "
                  "(.yaml) or mesh file the graph was built from")
      ->required();
  sub->add_option("-g,--graph", args->graph,
                  "Coverage graph (.cwg) written by build-graph or plan "
                  "(default for a plan folder: DIR/graph.cwg)");
  sub->add_option("-w,--walk", args->walk,
                  "Walk CSV written by solve or plan (walk_exact.csv, "
                  "walk_approx.csv, walk.csv)");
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
