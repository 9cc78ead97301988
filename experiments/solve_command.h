// `coverwalk solve <graph.cwg | instance.txt> --out DIR [--mode
//  exact|approx|both] [--lp ipopt|clp] [--time-limit S] [--gap G] [--quiet]`:
// solves the postman problem on a saved coverage graph (build-graph) or a
// plain-text coverage instance (solvers/coverage_instance.h; the file type
// is recognised by its first bytes) and writes into DIR
//   summary.json        cost, bound, gap, status, times and counts per mode;
//   walk_approx.csv     one row per waypoint of the approximate walk,
//   walk_exact.csv      and of the exact walk (WalkCsv, walk_csv.h).
// Files are written atomically; a mode without a walk writes no walk file.
// Progress lines of the branch-and-cut go to stderr unless --quiet.
#pragma once

#include <iosfwd>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "experiments/command.h"
#include "experiments/walk_csv.h"  // WalkCsv, the walk files written
#include "solvers/postman_solver.h"
#include "solvers/walk.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

struct SolveArgs {
  std::string input;
  std::string out;            // output directory
  std::string mode = "both";  // exact | approx | both
  std::string lp = "clp";     // ipopt | clp
  double time_limit = 60.0;   // s per mode's branch-and-cut, > 0
  double gap = 1e-6;          // relative gap at which to stop, [0, 1)
  // solver.key=value overrides (experiment_config.h's solver section),
  // applied before --lp, --time-limit and --gap.
  std::vector<std::string> overrides;
  // Threads for the parallel parts of the search (Cgl's generators); the
  // results do not depend on it. 0 = all cores.
  int threads = 0;
  bool quiet = false;
};

void RegisterSolveCommand(CLI::App& app, CommandAction* action);
int RunSolve(const SolveArgs& args, std::ostream& out);

// The solver options of `args` (mode, --set overrides, --lp, --time-limit,
// --gap, --threads, --quiet), checked: InputError naming the flag and the
// value. `input` and `out` are not looked at.
PostmanSolverOptions SolveOptions(const SolveArgs& args);

// Loads a .cwg graph (by its "CWGRAPH" magic) or a coverage instance.
CoverageGraph LoadGraphOrInstance(const std::string& path);

// The per-mode block of summary.json: an object of the solve's fields, in
// the summary's order (plan appends its verification after them).
nlohmann::ordered_json PostmanSolutionJson(const PostmanSolution& s);

}  // namespace coverwalk
