// The `coverwalk` command line: one subcommand per verb (see command.h).
// Adding a verb: write xxx_command.{h,cc} with RegisterXxxCommand and call it
// below.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "core/errors.h"
#include "experiments/build_graph_command.h"
#include "experiments/command.h"
#include "experiments/mesh_info_command.h"
#include "experiments/plan_command.h"
#include "experiments/plot_command.h"
#include "experiments/solve_command.h"
#include "experiments/sweep_command.h"
#include "experiments/table_command.h"
#include "experiments/verify_command.h"

#ifndef COVERWALK_VERSION
#define COVERWALK_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace coverwalk;
  CLI::App app(
      "coverwalk: inspection paths with full sonar coverage of 3D marine "
      "structures for a hovering AUV (Englot & Hover, IROS 2010, and beyond)",
      "coverwalk");
  app.set_version_flag("--version",
                       std::string("coverwalk ") + COVERWALK_VERSION);
  app.require_subcommand(1);
  // Set before the subcommands are added: they copy it.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "error: " + std::string(e.what()) +
           "\nRun with --help for more information.\n";
  });

  CommandAction action;
  RegisterMeshInfoCommand(app, &action);
  RegisterBuildGraphCommand(app, &action);
  RegisterSolveCommand(app, &action);
  RegisterVerifyCommand(app, &action);
  RegisterTableCommand(app, &action);
  RegisterSweepCommand(app, &action);
  RegisterPlanCommand(app, &action);
  RegisterPlotCommand(app, &action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0.
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  if (!action) {
    std::cerr << "error: no command to run\n";
    return kExitBadInput;
  }
  try {
    return action();
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: unexpected failure: " << e.what() << "\n";
    return kExitFailure;
  } catch (...) {
    std::cerr << "error: unexpected failure (unknown exception)\n";
    return kExitFailure;
  }
}
