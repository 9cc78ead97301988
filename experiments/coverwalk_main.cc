// The `coverwalk` command line: one subcommand per verb (see command.h).
// Adding a verb: write xxx_command.{h,cc} with RegisterXxxCommand and call it
// below.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "experiments/build_graph_command.h"
#include "experiments/command.h"
#include "experiments/config_reader.h"
#include "experiments/mesh_info_command.h"
#include "experiments/plan_command.h"
#include "experiments/plot_command.h"
#include "experiments/solve_command.h"
#include "experiments/sweep_command.h"
#include "experiments/table_command.h"
#include "experiments/verify_command.h"
#include "experiments/view_command.h"

#ifndef COVERWALK_VERSION
#define COVERWALK_VERSION "unknown"
#endif

namespace {

// The verbs' names, in the order they were registered.
std::vector<std::string> VerbNames(CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    names.push_back(sub->get_name());
  }
  return names;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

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
  RegisterViewCommand(app, &action);

  // The first word is the verb. CLI11 answers a missing or unknown one with
  // "A subcommand is required"; name the word and list the verbs instead.
  // `coverwalk help [verb]` is `coverwalk [verb] --help`.
  const std::vector<std::string> verbs = VerbNames(app);
  std::vector<std::string> words(argv, argv + argc);
  if (words.size() >= 2 && words[1] == "help") {
    words.erase(words.begin() + 1);
    words.insert(words.begin() + (words.size() >= 2 ? 2 : 1), "--help");
  }
  const std::string accepted =
      " (commands: " + JoinNames(verbs) + ", help; run coverwalk --help)";
  if (words.size() < 2) {
    std::cerr << "error: a command is required" << accepted << "\n";
    return kExitBadInput;
  }
  if (!words[1].starts_with("-") &&
      std::find(verbs.begin(), verbs.end(), words[1]) == verbs.end()) {
    std::cerr << "error: unknown command '" << words[1] << "'"
              << DidYouMean(words[1], verbs) << accepted << "\n";
    return kExitBadInput;
  }
  std::vector<char*> word_pointers;
  for (std::string& word : words) word_pointers.push_back(word.data());

  try {
    app.parse(static_cast<int>(word_pointers.size()), word_pointers.data());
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
