#include "experiments/solve_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <utility>

#include "core/errors.h"
#include "core/interrupt.h"
#include "experiments/experiment_config.h"
#include "experiments/json_files.h"
#include "experiments/result_files.h"
#include "solvers/coverage_instance.h"

namespace coverwalk {

CoverageGraph LoadGraphOrInstance(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    throw InputError(path + ": cannot open the file (it is missing or not "
                            "readable)");
  }
  char magic[8] = {};
  file.read(magic, sizeof magic);
  if (file.gcount() == 8 && std::string(magic, 7) == "CWGRAPH") {
    return LoadCoverageGraph(path);
  }
  return ReadCoverageInstance(path);
}

nlohmann::ordered_json PostmanSolutionJson(const PostmanSolution& s) {
  using Json = nlohmann::ordered_json;
  const double nan = std::nan("");
  Json j;
  j["mode"] = PostmanModeName(s.mode);
  j["lp"] = LpBackendKindName(s.lp);
  j["status"] = PostmanStatusName(s.status);
  j["message"] = s.message;
  j["cost"] = s.has_walk() ? s.cost : nan;
  j["bound"] = s.bound;
  j["gap"] = s.has_walk() ? s.gap : nan;
  j["ip1_objective"] = s.ip1_objective;
  j["subtours"] = s.subtours;
  j["steps_in_subtours"] = s.subtour_steps;
  j["steps_in_path"] = s.total_steps;
  j["subtour_cost"] = s.subtour_cost;
  j["connecting_cost"] = s.connecting_cost;
  j["observable_targets"] = s.observable_targets;
  j["covered_targets"] = s.covered_targets;
  j["seconds"] = s.seconds;
  if (s.mode == PostmanMode::kExact) {
    // How the exact mode's time was split (its own IP (1) stage, the exact
    // branch-and-cut).
    j["time_split"] = {{"ip1_stage_seconds", s.ip1_stage_seconds},
                       {"search_seconds", s.search_seconds}};
  }
  Json& presolve = j["presolve"];
  presolve["status"] = PostmanPresolveStatusName(s.presolve.status);
  presolve["usable_arcs"] = s.presolve.num_usable_arcs;
  presolve["usable_nodes"] = s.presolve.num_usable_nodes;
  presolve["rows"] = static_cast<int64_t>(s.presolve.rows.size());
  presolve["merged_rows"] = s.presolve.num_merged_rows;
  presolve["dominated_rows"] = s.presolve.num_dominated_rows;
  presolve["unreachable_targets"] =
      static_cast<int64_t>(s.presolve.unreachable_targets.size());
  presolve["seconds"] = s.presolve_seconds;
  const BranchAndCutResult& r = s.search;
  Json search;
  search["status"] = BranchAndCutStatusName(r.status);
  search["objective"] = r.objective;
  search["bound"] = r.bound;
  search["root_lp_bound"] = r.root_lp_bound;
  search["root_bound"] = r.root_bound;
  search["nodes"] = r.nodes;
  search["open_nodes"] = r.open_nodes;
  search["lp_solves"] = r.lp_solves;
  search["lp_iterations"] = r.lp_iterations;
  search["lp_failures"] = r.lp_failures;
  search["cut_rounds"] = r.cut_rounds;
  search["cuts_added"] = r.cuts_added;
  search["heuristic_solutions"] = r.heuristic_solutions;
  search["seconds"] = r.seconds;
  search["lp_seconds"] = r.lp_seconds;
  search["separation_seconds"] = r.separation_seconds;
  search["heuristic_seconds"] = r.heuristic_seconds;
  Json separators = Json::array();
  for (const SeparatorReport& sep : r.separators) {
    separators.push_back({{"name", sep.name},
                          {"calls", sep.calls},
                          {"cuts_returned", sep.cuts_returned},
                          {"cuts_added", sep.cuts_added},
                          {"seconds", sep.seconds}});
  }
  search["separators"] = std::move(separators);
  if (s.cgl.rounds > 0) {
    Json cgl;
    cgl["rounds"] = s.cgl.rounds;
    cgl["setup_seconds"] = s.cgl.setup_seconds;
    cgl["resolve_pivots"] = s.cgl.resolve_pivots;
    cgl["cuts_generated"] = s.cgl.cuts_generated;
    cgl["cuts_rejected"] = s.cgl.cuts_rejected;
    for (int g = 0; g < kCglGenerators; ++g) {
      const size_t i = static_cast<size_t>(g);
      cgl[CglGeneratorName(g)] = {{"seconds", s.cgl.generator_seconds[i]},
                                  {"cuts", s.cgl.generator_cuts[i]}};
    }
    search["cgl"] = std::move(cgl);
  }
  j["search"] = std::move(search);
  return j;
}

namespace {
std::string FormatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// The mode's stdout line: its BriefReport and, for a mode without a walk,
// why (e.g. the presolve's targets that no closed walk through the depot can
// see, the first ones and their count), as summary.json's message says.
std::string ModeLine(const PostmanSolution& s) {
  std::string line = s.BriefReport();
  if (!s.has_walk() && !s.message.empty()) line += "; " + s.message;
  return line;
}
}  // namespace

PostmanSolverOptions SolveOptions(const SolveArgs& args) {
  if (args.mode != "exact" && args.mode != "approx" && args.mode != "both") {
    throw InputError("--mode: '" + args.mode +
                     "' is not a mode (accepted: exact, approx, both)");
  }
  for (const std::string& o : args.overrides) {
    for (const auto& [key, flag] :
         {std::pair<const char*, const char*>{"solver.lp=", "--lp"},
          {"solver.time_limit=", "--time-limit"},
          {"solver.relative_gap=", "--gap"}}) {
      if (o.rfind(key, 0) == 0) {
        throw InputError("--set " + o + ": solve sets this with " + flag);
      }
    }
  }
  PostmanSolverOptions options = SolverOptionsFromOverrides(args.overrides);
  try {
    options.lp = ParseLpBackendKind(args.lp);
  } catch (const InputError& e) {
    throw InputError(std::string("--lp: ") + e.what());
  }
  if (!(args.time_limit > 0.0)) {
    throw InputError("--time-limit: " + FormatNumber(args.time_limit) +
                     " is out of range (accepted: seconds > 0)");
  }
  if (!(args.gap >= 0.0 && args.gap < 1.0)) {
    throw InputError("--gap: " + FormatNumber(args.gap) +
                     " is out of range (accepted: 0 <= gap < 1, e.g. 0.01 "
                     "for 1%)");
  }
  if (args.threads < 0) {
    throw InputError("--threads: " + std::to_string(args.threads) +
                     " is out of range (accepted: threads >= 0, 0 = all "
                     "cores)");
  }
  options.SetThreads(args.threads);
  options.search.time_limit_seconds = args.time_limit;
  options.search.relative_gap = args.gap;
  options.search.verbosity = args.quiet ? 0 : 1;
  return options;
}

int RunSolve(const SolveArgs& args, std::ostream& out) {
  const PostmanSolverOptions options = SolveOptions(args);
  const CoverageGraph graph = LoadGraphOrInstance(args.input);
  EnsureDirectory(args.out);
  // SIGINT / SIGTERM: the searches stop at their next safe point and what
  // they found is written (exit 5); a second signal ends the process.
  const InterruptHandler interrupt_handler;

  std::vector<PostmanSolution> solutions;
  const bool want_approx = args.mode != "exact";
  const bool want_exact = args.mode != "approx";
  // --mode both: each mode gets the time limit, the exact one reusing the
  // approximate walk and bound; --mode exact: SolveExactPostman runs its own
  // capped IP (1) stage inside the one limit.
  PostmanSolution approx;
  if (want_approx) {
    approx = SolveApproximatePostman(graph, options);
    out << ModeLine(approx) << "\n";
    solutions.push_back(approx);
  }
  if (want_exact && !StopRequested()) {
    PostmanSolution exact =
        SolveExactPostman(graph, options, want_approx ? &approx : nullptr);
    out << ModeLine(exact) << "\n";
    solutions.push_back(std::move(exact));
  }

  for (const PostmanSolution& s : solutions) {
    if (!s.has_walk()) continue;
    const std::string path =
        args.out + "/walk_" + PostmanModeName(s.mode) + ".csv";
    WriteFileAtomically(path, WalkCsv(graph, s.walk));
  }
  nlohmann::ordered_json json;
  json["format"] = "coverwalk-solve-summary";
  json["version"] = int64_t{1};
  json["input"] = args.input;
  const bool interrupted = StopRequested();
  json["status"] = interrupted ? "interrupted" : "complete";
  if (interrupted) json["stopped_by"] = StopSignalName(StopSignal());
  json["graph"] = {{"nodes", graph.num_nodes()},
                   {"arcs", graph.num_arcs()},
                   {"targets", graph.num_targets},
                   {"observable_targets", graph.CountObservedTargets()},
                   {"depot", graph.depot}};
  json["options"] = {{"lp", args.lp},
                     {"time_limit_seconds", args.time_limit},
                     {"relative_gap", args.gap}};
  for (const PostmanSolution& s : solutions) {
    json[PostmanModeName(s.mode)] = PostmanSolutionJson(s);
  }
  WriteJsonAtomically(args.out + "/summary.json", json);
  out << "results written to " << args.out << "/summary.json\n";
  if (interrupted) {
    out << "interrupted by " << StopSignalName(StopSignal())
        << ": the results are the best found so far\n";
  }
  out.flush();
  return interrupted ? kExitInterrupted : kExitOk;
}

void RegisterSolveCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* sub = app.add_subcommand(
      "solve",
      "Solve the postman problem (approximate: IP (1) + Algorithm 5; exact: "
      "branch-and-cut with connectivity cuts) on a coverage graph or "
      "instance");
  sub->add_option("input", args->input,
                  "Coverage graph (.cwg) or coverage instance (text)")
      ->required();
  sub->add_option("-o,--out", args->out, "Output directory")->required();
  sub->add_option("--mode", args->mode, "exact, approx or both")
      ->capture_default_str();
  sub->add_option("--lp", args->lp, "LP backend: ipopt or clp")
      ->capture_default_str();
  sub->add_option("--time-limit", args->time_limit,
                  "Seconds per mode's branch-and-cut")
      ->capture_default_str();
  sub->add_option("--gap", args->gap,
                  "Relative gap at which the search stops (0.01 = 1%)")
      ->capture_default_str();
  sub->add_option(
      "--set", args->overrides,
      "Override a solver option, e.g. --set solver.parity_cuts=false "
      "(repeatable; the solver: section of a config)");
  sub->add_option("--threads", args->threads,
                  "Threads for the search's parallel parts (0 = all cores; "
                  "results do not depend on it)")
      ->capture_default_str();
  sub->add_flag("-q,--quiet", args->quiet, "No progress lines on stderr");
  sub->callback([args, action] {
    *action = [args] { return RunSolve(*args, std::cout); };
  });
}

}  // namespace coverwalk
