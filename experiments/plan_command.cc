#include "experiments/plan_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "core/buried_nodes.h"
#include "core/check.h"
#include "core/coverage_graph.h"
#include "core/errors.h"
#include "core/geometry.h"
#include "core/inspection_problem.h"
#include "core/interrupt.h"
#include "core/roadmap_builder.h"
#include "core/winding_number.h"
#include "experiments/build_graph_command.h"
#include "experiments/config_reader.h"
#include "experiments/experiment_config.h"
#include "experiments/json_files.h"
#include "experiments/mesh_info_command.h"
#include "experiments/plot_command.h"
#include "experiments/result_exports.h"
#include "experiments/result_folder.h"
#include "experiments/scene_builder.h"
#include "experiments/solve_command.h"
#include "experiments/view_command.h"
#include "experiments/viewer_page.h"
#include "experiments/walk_verifier.h"
#include "solvers/postman_solver.h"

namespace coverwalk {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string Num(double v, int precision = 6) {
  std::ostringstream out;
  out.precision(precision);
  out << v;
  return out.str();
}

std::string Position(const Vec3& p) {
  return "(" + Num(p.x()) + ", " + Num(p.y()) + ", " + Num(p.z()) + ")";
}

void Row(std::ostream& out, const std::string& name, const std::string& value) {
  out << "  " << std::left << std::setw(30) << name << value << "\n";
}

// The roadmap builder checks q0 too, but only after DIR exists and without
// the enclosure test: a start inside a closed part passes the collision
// check (the vehicle touches no triangle) yet can never reach the outside
// surfaces it must inspect.
void CheckStart(const InspectionProblem& problem, const Configuration& q0,
                bool from_config) {
  const std::string what = from_config
                               ? "start.position " + Position(q0.position)
                               : "the automatic start " + Position(q0.position);
  const std::string fix =
      from_config ? "; give a start.position outside the structure, or leave "
                    "the start section out to have one chosen"
                  : "";
  if (!problem.cspace().Contains(q0)) {
    throw InputError(what + " (pitch " + Num(q0.pitch * 180.0 / kPi) +
                     " deg) is outside the C-space box" + fix);
  }
  if (!problem.validator().IsFree(q0)) {
    throw InputError(what + " is in collision: the vehicle sphere (radius " +
                     Num(problem.validator().vehicle().radius) +
                     " m) touches the structure" + fix);
  }
  const double winding = WindingNumber(problem.scene().mesh(), q0.position);
  if (std::abs(winding) > 0.5) {
    throw InputError(what + " is inside the structure (winding number " +
                     Num(winding, 3) +
                     " of the scene's triangles): the vehicle could never "
                     "reach the surfaces it must inspect" +
                     fix);
  }
}

// Draws the figures with `coverwalk plot`'s RunPlot, the summary read from
// `summary`; returns the stdout line that says where the figures are, or
// why there are none.
std::string DrawFigures(const std::string& dir, const std::string& summary) {
  PlotArgs plot;
  plot.dir = dir;
  plot.summary = summary;
  plot.script_stdout_to_stderr = true;
  std::ostringstream why;
  const int code = RunPlot(plot, why);
  if (code == kExitOk) return "figures in " + dir + "/figures";
  std::string reason = why.str();
  if (reason.rfind("error: ", 0) == 0) reason.erase(0, 7);
  while (!reason.empty() && reason.back() == '\n') reason.pop_back();
  if (reason.empty()) {
    reason = std::filesystem::path(FindPlotScript()).filename().string() +
             " failed (exit " + std::to_string(code) + ", see stderr)";
  }
  return "figures skipped: " + reason;
}

// DIR/viewer.html from the folder's files (the summary read from `summary`);
// returns the stdout line that says where it is, or why there is none.
std::string WriteViewer(ResultFolder* folder, const std::string& summary) {
  try {
    const ThreeJs three = FindThreeJs();
    const ViewerPage page = BuildViewerPage(
        ReadPlanViewerInput(folder->dir(), summary), ViewerOptions{}, three);
    folder->Write(kViewerFile, page.html);
    std::string line = "viewer in " + folder->Path(kViewerFile);
    for (const std::string& note : page.notes) line += " (" + note + ")";
    return line;
  } catch (const InputError& e) {
    return std::string("viewer skipped: ") + e.what();
  }
}

double NullIfNegative(double s) { return s < 0.0 ? std::nan("") : s; }

// DIR/config.yaml: `experiment` (the input with --set and --seed applied)
// with every value resolved, so that `verify DIR` and a rerun load the same
// ExperimentConfig; a comment says where it came from and, when the config
// gives no start, the q0 plan found.
std::string PlanConfigYaml(const PlanArgs& args,
                           const ExperimentConfig& experiment,
                           const Configuration& q0) {
  std::string command = "coverwalk plan " + args.input;
  for (const std::string& o : args.overrides) command += " --set " + o;
  if (args.seed) command += " --seed " + std::to_string(*args.seed);
  std::string comment =
      "The experiment of\n  " + command +
      "\nwith every value resolved (defaults included, mesh paths "
      "absolute).\n`coverwalk verify` on this folder reads it; `coverwalk "
      "plan` on it runs\nthe same experiment.";
  if (!experiment.start) {
    const Vec3& p = q0.position;
    comment += "\nThe config gives no start; plan found\n  start: {position: ";
    comment += "[" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ", " +
               FormatNumber(p.z()) + "], pitch_deg: ";
    comment += FormatNumber(RadToDeg(q0.pitch)) + "}";
  }
  return ExperimentConfigYaml(experiment, comment);
}

// The mode's block: its solve (PostmanSolutionJson) and its verification
// (null without a walk).
nlohmann::ordered_json ModeJson(const PlanModeRun& run) {
  nlohmann::ordered_json j = PostmanSolutionJson(run.solution);
  if (!run.verification) {
    j["verification"] = nullptr;
  } else {
    const WalkVerifyResult& v = *run.verification;
    j["verification"] = {{"verified", v.verified()},
                         {"covered", v.covered_targets},
                         {"observable", v.observable_targets},
                         {"collision_arcs", v.collision_arcs},
                         {"problems", v.problems}};
  }
  return j;
}

void PrintMode(std::ostream& out, const PlanModeRun& run) {
  const PostmanSolution& s = run.solution;
  out << (s.mode == PostmanMode::kApproximate ? "approximate" : "exact")
      << " walk (" << PostmanStatusName(s.status) << ", "
      << LpBackendKindName(s.lp) << ")\n";
  if (!s.has_walk()) {
    Row(out, "Message", s.message);
    return;
  }
  Row(out, "Cost [m]", Num(s.cost));
  Row(out, "Bound [m]", Num(s.bound));
  std::ostringstream gap;
  gap << std::fixed << std::setprecision(2) << 100.0 * s.gap << "%";
  Row(out, "Gap", gap.str());
  Row(out, "Steps in subtours / in path",
      std::to_string(s.subtour_steps) + " / " + std::to_string(s.total_steps));
  if (s.mode == PostmanMode::kApproximate) {
    Row(out, "Subtours", std::to_string(s.subtours));
  }
  Row(out, "Solve time [s]", Num(s.seconds, 4));
  if (run.verification) {
    const WalkVerifyResult& v = *run.verification;
    Row(out, "Verification",
        std::string(WalkVerifyStatusName(v.status)) + " (covers " +
            std::to_string(v.covered_targets) + "/" +
            std::to_string(v.observable_targets) + ", " +
            std::to_string(v.collision_arcs) + " colliding arcs, " +
            std::to_string(v.num_problems) + " problems)");
    for (const std::string& p : v.problems) Row(out, "Problem", p);
  }
}

}  // namespace

PlanOutcome ExecutePlan(const PlanArgs& args, std::ostream& err) {
  const auto start = Clock::now();
  if (args.mode != "both" && args.mode != "exact" && args.mode != "approx") {
    throw InputError("--mode: '" + args.mode +
                     "' is not a mode (accepted: both, exact, approx)");
  }
  if (args.threads < 0) {
    throw InputError("--threads: " + std::to_string(args.threads) +
                     " is out of range (accepted: threads >= 0, 0 = all "
                     "cores)");
  }
  const bool write = !args.out.empty();
  PlanOutcome outcome;

  // Config, scene, structure, start: all input errors surface here, before
  // DIR exists.
  ExperimentConfig config = LoadExperimentInput(args.input, args.overrides);
  if (args.seed) {
    config.seed = *args.seed;
    config.planner.seed = *args.seed;
  }
  outcome.experiment = config;  // DIR/config.yaml
  config.planner.threads = args.threads;
  // The solver's parallel parts (results do not depend on it).
  config.solver.SetThreads(args.threads);
  config.planner.progress = !args.quiet;
  config.planner.on_batch = args.on_roadmap_batch;
  config.solver.search.verbosity =
      args.quiet ? 0 : std::max(config.solver.search.verbosity, 1);
  outcome.name = std::filesystem::path(args.input).stem().string();
  const std::string& name = outcome.name;

  err << "plan: " << name << ": building the scene\n" << std::flush;
  BuiltScene built = BuildScene(config);
  outcome.triangles = built.scene->num_inspected_triangles();
  outcome.parts = static_cast<int32_t>(built.parts.size());
  outcome.problem = MakeInspectionProblem(config, std::move(built));
  const InspectionProblem& problem = *outcome.problem;
  outcome.q0 = StartConfiguration(config, problem);
  const Configuration& q0 = outcome.q0;
  CheckStart(problem, q0, config.start.has_value());
  const double scene_seconds = SecondsSince(start);
  {
    // Units: coverwalk works in metres; a mesh in millimetres (common for
    // CAD exports) shows up as a structure hundreds of metres across.
    const Aabb box = problem.scene().Bounds();
    const double extent = (box.max - box.min).maxCoeff();
    if (extent > 500.0) {
      err << "plan: warning: the scene is " << Num(extent, 4)
          << " m across; coverwalk works in metres: if the mesh is in "
             "millimetres, set the part's scale (e.g. --set "
             "structure.parts[0].scale=0.001 in a config)\n"
          << std::flush;
    }
  }
  err << "plan: scene: " << problem.structure().size() << " structure nodes on "
      << outcome.triangles << " inspected triangles, start "
      << Position(q0.position) << " (" << Num(scene_seconds, 3) << " s)\n"
      << std::flush;

  // An earlier run's files go now (a later --mode approx run must not leave
  // walk_exact.csv behind); a folder with files of its own is refused.
  std::optional<ResultFolder> folder;
  if (write) {
    folder.emplace(ResultFolder::Prepare(args.out));
    if (!folder->removed().empty()) {
      err << "plan: removed the " << folder->removed().size()
          << " files of an earlier run in " << args.out << "\n"
          << std::flush;
    }
  }

  // Buried nodes, then the roadmap.
  outcome.buried =
      ClassifyBuriedNodes(problem, config.buried, config.planner.threads);
  const BuriedNodes& buried = outcome.buried;
  if (config.buried.exclude) {
    err << "plan: " << buried.OneLine() << "\n" << std::flush;
  }
  const RoadmapBuilder builder(config.planner, problem.sonar(),
                               problem.validator());
  outcome.roadmap = builder.Build(q0, &buried);
  const RoadmapResult& roadmap = outcome.roadmap;
  const CoverageGraph& graph = roadmap.graph;
  err << "plan: roadmap: " << roadmap.OneLine() << "\n" << std::flush;

  // Both modes on the same graph; the exact one starts from the approximate
  // walk when solver.use_approximate_incumbent (in --mode exact from its own
  // IP (1) stage, inside its time limit).
  const bool want_approx = args.mode != "exact";
  const bool want_exact = args.mode != "approx";
  std::optional<PlanModeRun>& approx = outcome.approx;
  std::optional<PlanModeRun>& exact = outcome.exact;
  if (want_approx && !StopRequested()) {
    approx = PlanModeRun{SolveApproximatePostman(graph, config.solver),
                         std::nullopt};
    err << "plan: " << approx->solution.BriefReport() << "\n" << std::flush;
  }
  if (want_exact && !StopRequested()) {
    // --mode exact: the exact solve runs its own capped IP (1) stage within
    // its time limit.
    const PostmanSolution* incumbent =
        config.solver.use_approximate_incumbent && approx ? &approx->solution
                                                          : nullptr;
    exact = PlanModeRun{SolveExactPostman(graph, config.solver, incumbent),
                        std::nullopt};
    err << "plan: " << exact->solution.BriefReport() << "\n" << std::flush;
  }

  // Verification of every walk, re-simulated from the models.
  WalkVerifyOptions verify_options;
  verify_options.threads = args.threads;
  double verify_seconds = 0.0;
  for (std::optional<PlanModeRun>* run : {&approx, &exact}) {
    if (!*run || !(*run)->solution.has_walk()) continue;
    (*run)->verification =
        VerifyWalk(problem, graph, (*run)->solution.walk, verify_options);
    verify_seconds += (*run)->verification->seconds;
    err << "plan: " << PostmanModeName((*run)->solution.mode) << " "
        << (*run)->verification->BriefReport() << "\n"
        << std::flush;
  }

  // Files; figures, then summary.json last.
  if (write) {
    folder->Record("graph.cwg");
    SaveCoverageGraph(graph, folder->Path("graph.cwg"));
    folder->Write("config.yaml", PlanConfigYaml(args, outcome.experiment, q0));
    std::vector<LabelledWalk> walks;
    for (const std::optional<PlanModeRun>* run : {&approx, &exact}) {
      if (!*run || !(*run)->solution.has_walk()) continue;
      const PostmanSolution& s = (*run)->solution;
      const std::string mode = PostmanModeName(s.mode);
      folder->Write("walk_" + mode + ".csv", WalkCsv(graph, s.walk));
      folder->Write("walk_" + mode + ".ply", WalkPly(graph, s.walk));
      walks.push_back(LabelledWalk{mode, s.walk, s.connecting});
    }
    const PostmanSolution* main_walk =
        exact && exact->solution.has_walk()     ? &exact->solution
        : approx && approx->solution.has_walk() ? &approx->solution
                                                : nullptr;
    if (main_walk != nullptr) {
      folder->Write("walk.csv", WalkCsv(graph, main_walk->walk));
    }
    folder->Write("walk_arcs.csv", WalkArcsCsv(graph, walks));
    folder->Write("coverage.csv",
                  CoverageTraceCsv(roadmap.trace, graph.num_targets));
    folder->Write("structure_nodes.csv",
                  StructureNodesCsv(problem.structure(), graph.unobservable));
    folder->Write("roadmap_nodes.csv", RoadmapNodesCsv(graph));
    folder->Write("roadmap_edges.csv", RoadmapEdgesCsv(graph));
    folder->Write("structure.ply", StructurePly(problem.structure()));
    folder->Write("mesh.obj", SceneObj(problem.scene()));
    folder->Write("roadmap.ply", RoadmapPly(graph));
  }

  const double nan = std::nan("");
  auto cost_of = [&](const std::optional<PlanModeRun>& run) {
    return run && run->solution.has_walk() ? run->solution.cost : nan;
  };
  const double approx_cost = cost_of(approx);
  const double exact_cost = cost_of(exact);
  const double total_seconds = SecondsSince(start);
  // A stop request at any stage (the verification and the files are written
  // all the same; the figures are skipped).
  outcome.interrupted = StopRequested();
  const bool interrupted = outcome.interrupted;
  // The summary listing `files` (the last key).
  auto summary_json = [&](const std::vector<std::string>& files) {
    using Json = nlohmann::ordered_json;
    Json j;
    j["format"] = "coverwalk-plan-summary";
    j["version"] = int64_t{1};
    j["name"] = name;
    j["config"] = args.input;
    j["status"] = interrupted ? "interrupted" : "complete";
    if (interrupted) j["stopped_by"] = StopSignalName(StopSignal());
    j["seed"] = static_cast<int64_t>(config.seed);
    j["overrides"] = args.overrides;
    j["structure"] = {{"nodes", problem.structure().size()},
                      {"triangles", outcome.triangles},
                      {"parts", outcome.parts},
                      {"exclude_buried", config.buried.exclude},
                      {"buried", buried.count}};
    Json r;
    r["status"] = RoadmapStatusName(roadmap.status);
    r["graph_nodes"] = graph.num_nodes();
    r["graph_edges"] = graph.num_arcs() / 2;
    r["arcs"] = graph.num_arcs();
    r["observations"] = static_cast<int64_t>(graph.observation_ids.size());
    r["memory_bytes"] = graph.MemoryBytes();
    r["seconds_to_95"] = NullIfNegative(roadmap.seconds_to_95);
    r["seconds_to_100"] = NullIfNegative(roadmap.seconds_to_100);
    r["seconds"] = roadmap.seconds;
    r["coverage"] = roadmap.coverage();
    r["coverage_exposed"] = roadmap.exposed_coverage();
    r["buried"] = roadmap.buried;
    r["buried_observed"] = roadmap.buried_observed;
    Json unobservable = Json::array();
    for (const UnobservableNode& u : graph.unobservable) {
      unobservable.push_back(
          {{"node", u.node},
           {"position", {u.position.x(), u.position.y(), u.position.z()}},
           {"reason", u.reason}});
    }
    r["unobservable"] = std::move(unobservable);
    r["samples"] = roadmap.samples;
    r["view_searches"] = roadmap.view_searches;
    j["roadmap"] = std::move(r);
    if (approx) j["approx"] = ModeJson(*approx);
    if (exact) j["exact"] = ModeJson(*exact);
    j["comparison"] = {
        {"approx_cost", approx_cost},
        {"exact_cost", exact_cost},
        {"exact_bound", exact ? exact->solution.bound : nan},
        {"exact_gap",
         exact && exact->solution.has_walk() ? exact->solution.gap : nan},
        {"saving", approx_cost > 0.0 ? 1.0 - exact_cost / approx_cost : nan}};
    j["seconds"] = {{"scene", scene_seconds},
                    {"roadmap", roadmap.seconds},
                    {"approx", approx ? approx->solution.seconds : nan},
                    {"exact", exact ? exact->solution.seconds : nan},
                    {"verify", verify_seconds},
                    {"total", total_seconds}};
    j["files"] = files;
    return JsonText(j);
  };

  // The figures read the summary from its draft: summary.json, whose
  // presence means "finished", comes after them.
  if (!write) {
    outcome.figures_line = "figures skipped: no output folder";
    outcome.viewer_line = "viewer skipped: no output folder";
    outcome.summary_json = summary_json({});
    return outcome;
  }
  outcome.figures_line = interrupted ? "figures skipped: interrupted"
                                     : "figures skipped: --no-figures";
  const bool view = args.view.value_or(args.figures);
  outcome.viewer_line = interrupted    ? "viewer skipped: interrupted"
                        : args.figures ? "viewer skipped: --no-view"
                                       : "viewer skipped: --no-figures";
  if ((args.figures || view) && !interrupted) {
    folder->Write(ResultFolder::kSummaryDraft,
                  summary_json(folder->SummaryFiles()));
    const std::string draft = folder->Path(ResultFolder::kSummaryDraft);
    if (args.figures) {
      for (const std::string& f : PlanFigureFiles()) folder->Record(f);
      outcome.figures_line = DrawFigures(args.out, draft);
    }
    if (view) outcome.viewer_line = WriteViewer(&*folder, draft);
    folder->Remove(ResultFolder::kSummaryDraft);
  }
  outcome.summary_json = summary_json(folder->SummaryFiles());
  folder->Finish(outcome.summary_json);
  err << "plan: results written to " << args.out << " ("
      << Num(total_seconds, 3) << " s)\n"
      << std::flush;
  return outcome;
}

int RunPlan(const PlanArgs& args, std::ostream& out, std::ostream& err) {
  // SIGINT / SIGTERM: each stage stops at its next safe point, the stages
  // after it are skipped, and what was found is written with status
  // "interrupted" (exit 5); a second signal ends the process at once.
  const InterruptHandler interrupt_handler;
  if (args.out.empty()) throw InputError("--out: an output folder is needed");
  const PlanOutcome outcome = ExecutePlan(args, err);

  // Table I.
  out << FormatRoadmapSummary(outcome.problem->structure().size(),
                              outcome.triangles, outcome.roadmap);
  if (outcome.approx) PrintMode(out, *outcome.approx);
  if (outcome.exact) PrintMode(out, *outcome.exact);
  const double approx_cost =
      outcome.approx && outcome.approx->solution.has_walk()
          ? outcome.approx->solution.cost
          : std::nan("");
  const double exact_cost = outcome.exact && outcome.exact->solution.has_walk()
                                ? outcome.exact->solution.cost
                                : std::nan("");
  if (std::isfinite(approx_cost) && std::isfinite(exact_cost) &&
      approx_cost > 0.0) {
    out << "comparison\n";
    Row(out, "Exact saving vs approximate",
        Num(100.0 * (1.0 - exact_cost / approx_cost), 3) + "%");
  }
  out << "results in " << args.out << "\n"
      << outcome.figures_line << "\n"
      << outcome.viewer_line << "\n";
  if (outcome.interrupted) {
    out << "interrupted by " << StopSignalName(StopSignal())
        << ": the results are what was found so far\n";
  }
  out << std::flush;
  return outcome.interrupted ? kExitInterrupted : kExitOk;
}

void RegisterPlanCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<PlanArgs>();
  auto seed = std::make_shared<uint64_t>(0);
  auto no_figures = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "plan",
      "The whole experiment: roadmap, approximate and exact walks, "
      "verification, result files and figures in one folder");
  sub->add_option("input", args->input,
                  "Experiment config (.yaml, .yml) or mesh file (STL, OBJ, "
                  "PLY, OFF, DAE: one inspected part, every default)")
      ->required();
  sub->add_option("-o,--out", args->out, "Output folder")->required();
  sub->add_option(
      "--set", args->overrides,
      "Override a config key, e.g. --set planner.k=20 (repeatable)");
  CLI::Option* seed_option =
      sub->add_option("--seed", *seed, "Replaces the config's seed");
  sub->add_option("--threads", args->threads,
                  "Threads (0 = all cores); results do not depend on it");
  sub->add_option("--mode", args->mode, "both, exact or approx")
      ->capture_default_str();
  sub->add_flag("--no-figures", *no_figures,
                "Do not draw figures/ (nor viewer.html, unless --view)");
  auto view = std::make_shared<bool>(false);
  CLI::Option* view_option = sub->add_flag(
      "--view,!--no-view", *view,
      "Write the 3D viewer DIR/viewer.html (default: unless --no-figures)");
  sub->add_flag("-q,--quiet", args->quiet,
                "No progress lines of the roadmap builder and the solver");
  sub->callback(
      [args, seed, seed_option, no_figures, view, view_option, action] {
        if (seed_option->count() > 0) args->seed = *seed;
        args->figures = !*no_figures;
        if (view_option->count() > 0) args->view = *view;
        *action = [args] { return RunPlan(*args, std::cout, std::cerr); };
      });
}

}  // namespace coverwalk
