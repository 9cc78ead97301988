// `coverwalk plan <config.yaml | mesh file> --out DIR [--set key=value ...]
//  [--seed N] [--threads N] [--mode both|exact|approx] [--no-figures]
//  [--view | --no-view] [--quiet]`: the whole experiment of one config, end to
//  end:
//
//   config or mesh file (LoadExperimentInput, with --set and --seed)
//          -> scene + structure (BuildScene, InspectionProblem)
//          -> start q0 (config start: or InspectionProblem::DefaultStart)
//          -> roadmap (RoadmapBuilder with config.planner)
//          -> approximate and/or exact postman walk on that one graph
//             (config.solver; exact starts from the approximate walk)
//          -> VerifyWalk on every walk (re-simulated, nothing cached trusted)
//          -> DIR: graph.cwg, walks, CSV tables and PLY/OBJ exports
//             (experiments/result_exports.h), figures/, summary.json.
//
// The output folder is a contract shared with `table`, `sweep` and the figure
// script: file names, CSV headers and summary.json keys (in order) are those
// of the plan contract (issue 4/4), repeated in RunPlan's comment below.
//
// Bad input (config, --set, a missing mesh, a start in collision, outside
// the C-space box or enclosed by the structure) throws InputError before DIR
// is created or touched. DIR may be new, empty, or hold an earlier run's
// files: those are removed first (experiments/result_folder.h), and a
// folder holding any other file is refused (InputError naming it, nothing
// removed). Every file is written atomically, the figures before
// summary.json and summary.json last, so "DIR/summary.json exists" means
// "the run finished"; while it runs, DIR/.coverwalk-run lists its files so
// that the next run can clean up after a killed one. A mode that finds no
// walk is not an error: its status says so (exit 0).
//
// stdout: the Table-I summary (the roadmap block of build-graph, then one
// block per mode with cost, bound, gap, steps and the verification verdict),
// then "results in DIR" and "figures in DIR/figures" (or "figures skipped:
// <why>"). stderr: one line per stage and, unless --quiet, the progress lines
// of the roadmap builder and of the branch-and-cut.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/buried_nodes.h"
#include "core/inspection_problem.h"
#include "core/roadmap_builder.h"
#include "experiments/command.h"
#include "experiments/experiment_config.h"
#include "experiments/walk_verifier.h"
#include "solvers/postman_solver.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

struct PlanArgs {
  std::string input;                   // config (.yaml, .yml) or mesh file
  std::string out;                     // output directory
  std::vector<std::string> overrides;  // --set key=value (LoadExperimentInput)
  std::optional<uint64_t> seed;        // replaces the config's seed
  int threads = 0;                     // 0 = all cores (results do not
                                       // depend on it, only times)
  std::string mode = "both";           // both | exact | approx
  bool figures = true;  // run experiments/scripts/plot_results.py
  // Write DIR/viewer.html (view_command.h); default: as `figures`.
  std::optional<bool> view;
  bool quiet = false;   // no builder / solver progress lines
  // Called after every roadmap batch with its trace point (language
  // bindings' progress callbacks); may be empty.
  std::function<void(const CoverageTracePoint&)> on_roadmap_batch;
};

// One mode's solve and the verification of its walk.
struct PlanModeRun {
  PostmanSolution solution;
  std::optional<WalkVerifyResult> verification;  // when there is a walk
};

// Everything one plan computes, as objects.
struct PlanOutcome {
  std::string name;             // the input's file stem
  ExperimentConfig experiment;  // input, --set and --seed applied
                                // (DIR/config.yaml)
  std::unique_ptr<InspectionProblem> problem;
  Configuration q0;
  int32_t triangles = 0;  // inspected triangles
  int32_t parts = 0;      // config parts
  BuriedNodes buried;
  RoadmapResult roadmap;              // its graph is the plan's graph.cwg
  std::optional<PlanModeRun> approx;  // the modes run
  std::optional<PlanModeRun> exact;
  bool interrupted = false;  // a stop request (core/interrupt.h) ended it
  std::string summary_json;  // summary.json's text ("files" empty when
                             // nothing was written)
  std::string figures_line;  // "figures in DIR/figures" or why not
  std::string viewer_line;   // "viewer DIR/viewer.html" or why not
};

void RegisterPlanCommand(CLI::App& app, CommandAction* action);

// Runs the experiment; the summary goes to `out`, stage lines to `err`.
//
// DIR contents:
//   summary.json        {"format": "coverwalk-plan-summary", "version": 1,
//                        "name", "config", "seed", "overrides", "structure",
//                        "roadmap", "approx", "exact", "comparison",
//                        "seconds", "files"}; a mode not run is absent,
//                        unknown numbers are null; "files" lists every file
//                        the run wrote (relative paths, figures included,
//                        summary.json last);
//   graph.cwg           SaveCoverageGraph;
//   config.yaml         the experiment run (input, --set and --seed applied)
//                       as ExperimentConfigYaml writes it: every value
//                       resolved, mesh paths absolute; loading it gives the
//                       same ExperimentConfig (`verify DIR` reads it);
//   walk.csv            the exact walk (the approximate one when exact has
//                       none), walk_approx.csv, walk_exact.csv (WalkCsv);
//   walk_arcs.csv, coverage.csv, structure_nodes.csv, roadmap_nodes.csv,
//   roadmap_edges.csv, structure.ply, mesh.obj, roadmap.ply,
//   walk_approx.ply, walk_exact.ply (experiments/result_exports.h);
//   viewer.html         the interactive 3D viewer (view_command.h), unless
//                       --no-figures or --no-view (--view with --no-figures
//                       writes it), and not after a stop request;
//   figures/            by plot_results.py when python3 and matplotlib are
//                       available (a note on stdout otherwise), drawn from
//                       the files above and summary.draft.json (the summary
//                       before "files" is final; removed afterwards).
int RunPlan(const PlanArgs& args, std::ostream& out, std::ostream& err);

// RunPlan's work without its interrupt handler and without stdout: stage
// lines go to `err`, a stop request (RequestStop, a caller's handler) ends
// the stage running and skips the others. With args.out empty nothing is
// written (no folder, no figures); otherwise DIR as RunPlan writes it. Same
// InputErrors as RunPlan, before anything is written.
PlanOutcome ExecutePlan(const PlanArgs& args, std::ostream& err);

}  // namespace coverwalk
