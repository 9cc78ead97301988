// `coverwalk verify <config.yaml> --graph G.cwg --walk WALK.csv
//  [--set key=value ...] [--threads N] [--quiet]`: rebuilds the config's
// InspectionProblem exactly as build-graph does (same config reader, same
// --set overrides, same BuildScene), loads the coverage graph, reads a walk
// CSV written by `solve` or `plan` (walk_csv.h) and hands its rows to
// VerifyWaypoints (walk_verifier.h): every row is checked against the graph
// within the stated tolerances, and what the rows say is re-simulated.
// Prints the verifier's FullReport (--quiet: its one-line BriefReport).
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

}  // namespace coverwalk
