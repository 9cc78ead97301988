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

void WritePostmanSolutionJson(const PostmanSolution& s, JsonWriter* json) {
  json->BeginObject();
  WritePostmanSolutionFields(s, json);
  json->EndObject();
}

void WritePostmanSolutionFields(const PostmanSolution& s, JsonWriter* json) {
  JsonWriter& j = *json;
  j.Field("mode", PostmanModeName(s.mode));
  j.Field("lp", LpBackendKindName(s.lp));
  j.Field("status", PostmanStatusName(s.status));
  j.Field("message", s.message);
  j.Field("cost", s.has_walk() ? s.cost : std::nan(""));
  j.Field("bound", s.bound);
  j.Field("gap", s.has_walk() ? s.gap : std::nan(""));
  j.Field("ip1_objective", s.ip1_objective);
  j.Field("subtours", s.subtours);
  j.Field("steps_in_subtours", s.subtour_steps);
  j.Field("steps_in_path", s.total_steps);
  j.Field("subtour_cost", s.subtour_cost);
  j.Field("connecting_cost", s.connecting_cost);
  j.Field("observable_targets", s.observable_targets);
  j.Field("covered_targets", s.covered_targets);
  j.Field("seconds", s.seconds);
  if (s.mode == PostmanMode::kExact) {
    // How the exact mode's time was split (its own IP (1) stage, the exact
    // branch-and-cut).
    j.Key("time_split").BeginObject();
    j.Field("ip1_stage_seconds", s.ip1_stage_seconds);
    j.Field("search_seconds", s.search_seconds);
    j.EndObject();
  }
  j.Key("presolve").BeginObject();
  j.Field("status", PostmanPresolveStatusName(s.presolve.status));
  j.Field("usable_arcs", s.presolve.num_usable_arcs);
  j.Field("usable_nodes", s.presolve.num_usable_nodes);
  j.Field("rows", static_cast<int64_t>(s.presolve.rows.size()));
  j.Field("merged_rows", s.presolve.num_merged_rows);
  j.Field("dominated_rows", s.presolve.num_dominated_rows);
  j.Field("unreachable_targets",
          static_cast<int64_t>(s.presolve.unreachable_targets.size()));
  j.Field("seconds", s.presolve_seconds);
  j.EndObject();
  const BranchAndCutResult& r = s.search;
  j.Key("search").BeginObject();
  j.Field("status", BranchAndCutStatusName(r.status));
  j.Field("objective", r.objective);
  j.Field("bound", r.bound);
  j.Field("root_lp_bound", r.root_lp_bound);
  j.Field("root_bound", r.root_bound);
  j.Field("nodes", r.nodes);
  j.Field("open_nodes", r.open_nodes);
  j.Field("lp_solves", r.lp_solves);
  j.Field("lp_iterations", r.lp_iterations);
  j.Field("lp_failures", r.lp_failures);
  j.Field("cut_rounds", r.cut_rounds);
  j.Field("cuts_added", r.cuts_added);
  j.Field("heuristic_solutions", r.heuristic_solutions);
  j.Field("seconds", r.seconds);
  j.Field("lp_seconds", r.lp_seconds);
  j.Field("separation_seconds", r.separation_seconds);
  j.Field("heuristic_seconds", r.heuristic_seconds);
  j.Key("separators").BeginArray();
  for (const SeparatorReport& sep : r.separators) {
    j.BeginObject();
    j.Field("name", sep.name);
    j.Field("calls", sep.calls);
    j.Field("cuts_returned", sep.cuts_returned);
    j.Field("cuts_added", sep.cuts_added);
    j.Field("seconds", sep.seconds);
    j.EndObject();
  }
  j.EndArray();
  if (s.cgl.rounds > 0) {
    j.Key("cgl").BeginObject();
    j.Field("rounds", s.cgl.rounds);
    j.Field("setup_seconds", s.cgl.setup_seconds);
    j.Field("resolve_pivots", s.cgl.resolve_pivots);
    j.Field("cuts_generated", s.cgl.cuts_generated);
    j.Field("cuts_rejected", s.cgl.cuts_rejected);
    for (int g = 0; g < kCglGenerators; ++g) {
      j.Key(CglGeneratorName(g)).BeginObject();
      j.Field("seconds", s.cgl.generator_seconds[static_cast<size_t>(g)]);
      j.Field("cuts", s.cgl.generator_cuts[static_cast<size_t>(g)]);
      j.EndObject();
    }
    j.EndObject();
  }
  j.EndObject();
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

int RunSolve(const SolveArgs& args, std::ostream& out) {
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
  options.cgl.threads = args.threads;
  options.connectivity.threads = args.threads;
  options.restricted_search.threads = args.threads;
  options.search.time_limit_seconds = args.time_limit;
  options.search.relative_gap = args.gap;
  options.search.verbosity = args.quiet ? 0 : 1;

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
  JsonWriter json;
  json.BeginObject();
  json.Field("format", "coverwalk-solve-summary");
  json.Field("version", int64_t{1});
  json.Field("input", args.input);
  const bool interrupted = StopRequested();
  json.Field("status", interrupted ? "interrupted" : "complete");
  if (interrupted) json.Field("stopped_by", StopSignalName(StopSignal()));
  json.Key("graph").BeginObject();
  json.Field("nodes", graph.num_nodes());
  json.Field("arcs", graph.num_arcs());
  json.Field("targets", graph.num_targets);
  json.Field("observable_targets", graph.CountObservedTargets());
  json.Field("depot", graph.depot);
  json.EndObject();
  json.Key("options").BeginObject();
  json.Field("lp", args.lp);
  json.Field("time_limit_seconds", args.time_limit);
  json.Field("relative_gap", args.gap);
  json.EndObject();
  for (const PostmanSolution& s : solutions) {
    json.Key(PostmanModeName(s.mode));
    WritePostmanSolutionJson(s, &json);
  }
  json.EndObject();
  WriteFileAtomically(args.out + "/summary.json", json.Finish());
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
