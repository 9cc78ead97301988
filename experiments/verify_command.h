// `coverwalk verify DIR | <config.yaml | mesh file> [--graph G.cwg]
//  [--walk WALK.csv] [--set key=value ...] [--threads N] [--quiet]`:
// rebuilds the InspectionProblem exactly as build-graph does (same
// LoadExperimentInput, same --set overrides, same BuildScene), loads the
// coverage graph, reads a walk CSV written by `solve` or `plan`
// (walk_csv.h) and hands its rows to VerifyWaypoints (walk_verifier.h):
// every row is checked against the graph within the stated tolerances, and
// what the rows say is re-simulated. DIR is a plan folder: its config.yaml
// (the resolved config plan ran), graph.cwg and walk_exact.csv (walk.csv
// when there is no exact walk) are the defaults, --graph and --walk replace
// them; with a config or mesh file, --graph and --walk are required. Prints
// the files it verifies and the verifier's FullReport (--quiet: its
// one-line BriefReport only).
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
  std::string input;                   // plan folder, config or mesh file
  std::string graph;                   // .cwg (build-graph, plan); optional
                                       // for a plan folder
  std::string walk;                    // walk CSV (solve, plan); ditto
  std::vector<std::string> overrides;  // --set key=value, as for build-graph
  int threads = 0;                     // verifier threads, 0 = all cores
  bool quiet = false;                  // one-line report only
};

void RegisterVerifyCommand(CLI::App& app, CommandAction* action);

// The three files verify reads.
struct VerifyInputs {
  std::string config;  // config (.yaml) or mesh file
  std::string graph;
  std::string walk;
};
// For a plan folder, its files (see the header comment) unless --graph /
// --walk are given; otherwise args.input, --graph and --walk. InputError
// naming what is missing (the input itself, a plan folder's config.yaml or
// walk, --graph or --walk for a config) and what would be accepted.
VerifyInputs ResolveVerifyInputs(const VerifyArgs& args);

// Returns kExitOk or kExitVerificationFailed; InputError for bad input.
int RunVerify(const VerifyArgs& args, std::ostream& out);

}  // namespace coverwalk
