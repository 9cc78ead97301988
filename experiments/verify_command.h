// `coverwalk verify <config.yaml> --graph G.cwg --walk WALK.csv
//  [--set key=value ...] [--threads N] [--quiet]`: rebuilds the config's
// InspectionProblem exactly as build-graph does (same config reader, same
// --set overrides, same BuildScene), loads the coverage graph, reads a walk
// written by `solve` (WalkCsv in solve_command.h) and re-simulates it with
// VerifyWalk (walk_verifier.h). Prints the verifier's FullReport (--quiet:
// its one-line BriefReport).
//
// Exit codes (command.h): 0 when the walk is verified, kExitVerificationFailed
// (3) when everything ran but the walk failed a check (the report lists the
// problems), 2 for bad input (config, graph, CSV, options, or a graph that
// does not belong to the config's problem).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "experiments/command.h"
#include "solvers/walk.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

struct VerifyArgs {
  std::string config;
  std::string graph;                   // .cwg written by build-graph
  std::string walk;                    // walk CSV written by solve
  std::vector<std::string> overrides;  // --set key=value, as for build-graph
  int threads = 0;                     // verifier threads, 0 = all cores
  bool quiet = false;                  // one-line report only
};

void RegisterVerifyCommand(CLI::App& app, CommandAction* action);

// Returns kExitOk or kExitVerificationFailed; InputError for bad input.
int RunVerify(const VerifyArgs& args, std::ostream& out);

// Reads the walk CSV of WalkCsv (solve_command.h):
//   step,arc,x,y,z,yaw_deg,pitch_deg,length_m
// The header must be exactly that line; then row 0 with arc -1, then one row
// per walk arc with its id (>= 0). Every row has 8 fields: step and arc
// integers, the others finite numbers. The walk's arcs are the arc ids of
// rows 1.., in file order; walk.cost is the length_m of the last row (the
// cumulative cost the solver reported; 0 with row 0 alone), so that
// VerifyWalk checks the reported cost against the re-measured length. The
// step, position and angle columns are informational and not checked
// against the graph (VerifyWalk judges the arcs only); in particular a
// missing row is a broken chain for the verifier to report, not a CSV
// error. Blank lines are ignored; a trailing '\r' is stripped.
//
// InputError "<source>, line <L>: <what was found and what was expected>"
// for a malformed file; "<path>: cannot open ..." for a missing one.
Walk ReadWalkCsv(const std::string& path);
Walk ParseWalkCsv(std::istream& in, const std::string& source_name);

}  // namespace coverwalk
