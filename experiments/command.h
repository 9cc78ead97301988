// The verbs of the `coverwalk` command line.
//
// Each verb lives in its own xxx_command.{h,cc} and offers
//   void RegisterXxxCommand(CLI::App& app, CommandAction* action);
// which adds its CLI11 subcommand to `app`. When the subcommand is chosen,
// its parse callback stores in *action what to run; coverwalk_main.cc parses,
// runs the action and maps the outcome to an exit code:
//   0  success
//   1  unexpected failure (a bug or an environment problem)
//   2  bad input: a command-line error or an InputError (message on stderr,
//      starting with "error: "; nothing that looks like a result on stdout)
//   3  the verb ran to the end but its verdict is negative: `verify` found a
//      walk that fails a check (the report on stdout names the problems).
//      Distinct from 1 and 2 so that scripts can tell "bad walk" from "bad
//      input" and from a crash.
//   4  `sweep` ran but the sweep is incomplete: some cells failed (each one's
//      error.txt says why) or, with --merge, are missing from every folder
//      given; the reports are written all the same (results.csv gives each
//      cell's status). Distinct from 1 so that a script or a dependent
//      cluster job can tell "some cells need a rerun" from a crash.
//   5  interrupted: SIGINT or SIGTERM stopped `plan`, `solve` or `sweep`
//      at a safe point; what was found is written (summary.json "status":
//      "interrupted", the best walks with their bounds and gaps). A second
//      signal ends the process at once, dying of that signal.
#pragma once

#include <functional>

namespace coverwalk {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,
  kExitBadInput = 2,
  kExitVerificationFailed = 3,
  kExitSweepIncomplete = 4,
  kExitInterrupted = 5,
};

// Runs the chosen verb and returns its exit code. Throws InputError for bad
// input; any other exception is an unexpected failure.
using CommandAction = std::function<int()>;

}  // namespace coverwalk
