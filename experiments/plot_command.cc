#include "experiments/plot_command.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include "core/errors.h"

#if !defined(COVERWALK_SOURCE_DIR) || !defined(COVERWALK_SHARE_FROM_BIN)
// Set on coverwalk_experiments in experiments/CMakeLists.txt.
#error "COVERWALK_SOURCE_DIR or COVERWALK_SHARE_FROM_BIN is not defined"
#endif

extern char** environ;

namespace coverwalk {
namespace {

constexpr const char* kInstallHint =
    "python3-matplotlib is not installed: apt-get install python3-matplotlib";

struct SpawnOutcome {
  bool started = false;  // false: the program could not be run (errno_value)
  int errno_value = 0;
  int exit_code = -1;    // the exit status, or -1 when killed by a signal
};

// Runs `argv` (argv[0] looked up on PATH) and waits for it. With `silent`,
// its stdout and stderr go to /dev/null.
SpawnOutcome Spawn(const std::vector<std::string>& argv, bool silent,
                   bool stdout_to_stderr = false) {
  std::vector<char*> pointers;
  pointers.reserve(argv.size() + 1);
  for (const std::string& a : argv) {
    pointers.push_back(const_cast<char*>(a.c_str()));
  }
  pointers.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  if (posix_spawn_file_actions_init(&actions) != 0) {
    throw std::runtime_error("posix_spawn_file_actions_init failed");
  }
  if (stdout_to_stderr && !silent &&
      posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO,
                                       STDOUT_FILENO) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    throw std::runtime_error("posix_spawn_file_actions_adddup2 failed");
  }
  if (silent) {
    for (int fd : {STDOUT_FILENO, STDERR_FILENO}) {
      if (posix_spawn_file_actions_addopen(&actions, fd, "/dev/null", O_WRONLY,
                                           0) != 0) {
        posix_spawn_file_actions_destroy(&actions);
        throw std::runtime_error("posix_spawn_file_actions_addopen failed");
      }
    }
  }
  // Whatever we printed must come before the child's output.
  std::cout.flush();
  std::cerr.flush();
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, pointers[0], &actions, nullptr,
                              pointers.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  SpawnOutcome outcome;
  if (rc != 0) {
    outcome.errno_value = rc;
    return outcome;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) == -1) {
    if (errno != EINTR) {
      throw std::runtime_error(std::string("waitpid failed: ") +
                               std::strerror(errno));
    }
  }
  outcome.started = true;
  // glibc's posix_spawnp reports exec failures as exit status 127.
  if (WIFEXITED(status)) {
    outcome.exit_code = WEXITSTATUS(status);
    if (outcome.exit_code == 127) {
      outcome.started = false;
      outcome.errno_value = ENOENT;
    }
  }
  return outcome;
}

std::string Environment(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

}  // namespace

const std::vector<std::string>& PlanFigureFiles() {
  static const std::vector<std::string> files = {
      "figures/structure.png", "figures/roadmap.png", "figures/walk.png",
      "figures/coverage.png"};
  return files;
}

std::string FindPlotScript() {
  const std::string overridden = Environment("COVERWALK_PLOT_SCRIPT");
  if (!overridden.empty()) return overridden;
  std::error_code ec;
  const std::filesystem::path binary =
      std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed =
        (binary.parent_path() / COVERWALK_SHARE_FROM_BIN / "plot_results.py")
            .lexically_normal();
    if (std::filesystem::is_regular_file(installed, ec)) {
      return installed.string();
    }
  }
  return std::string(COVERWALK_SOURCE_DIR) +
         "/experiments/scripts/plot_results.py";
}

std::string FindPlotPython(std::string* error) {
  std::vector<std::string> candidates;
  const std::string overridden = Environment("COVERWALK_PYTHON");
  if (!overridden.empty()) {
    candidates.push_back(overridden);
  } else {
    candidates = {"python3", "/usr/bin/python3"};
  }
  std::string found_without;  // a Python that lacks matplotlib
  for (const std::string& python : candidates) {
    const SpawnOutcome probe =
        Spawn({python, "-c", "import matplotlib, numpy"}, /*silent=*/true);
    if (probe.started && probe.exit_code == 0) return python;
    if (probe.started && found_without.empty()) found_without = python;
  }
  if (found_without.empty()) {
    *error = (overridden.empty() ? std::string("python3")
                                 : "COVERWALK_PYTHON=" + overridden) +
             " cannot be run: python3 is not installed (apt-get install "
             "python3 python3-matplotlib)";
  } else {
    *error = std::string(kInstallHint) + " (" + found_without +
             " cannot import matplotlib)";
  }
  return "";
}

int RunPlot(const PlotArgs& args, std::ostream& err) {
  std::error_code ec;
  if (!std::filesystem::is_directory(args.dir, ec)) {
    throw InputError(args.dir + ": no such folder (expected a result folder "
                                "written by plan, or a sweep folder)");
  }
  const std::string script = FindPlotScript();
  if (!std::filesystem::is_regular_file(script, ec)) {
    err << "error: plot script not found at " << script
        << " (set COVERWALK_PLOT_SCRIPT to its path)\n";
    return kExitFailure;
  }
  std::string error;
  const std::string python = FindPlotPython(&error);
  if (python.empty()) {
    err << "error: " << error << "\n";
    return kExitFailure;
  }
  std::vector<std::string> argv = {python, script, args.dir};
  if (!args.out.empty()) {
    argv.push_back("--out");
    argv.push_back(args.out);
  }
  if (!args.summary.empty()) {
    argv.push_back("--summary");
    argv.push_back(args.summary);
  }
  const SpawnOutcome run =
      Spawn(argv, /*silent=*/false, args.script_stdout_to_stderr);
  if (!run.started) {
    err << "error: cannot run " << python << ": "
        << std::strerror(run.errno_value) << "\n";
    return kExitFailure;
  }
  if (run.exit_code == kExitOk || run.exit_code == kExitBadInput) {
    return run.exit_code;
  }
  err << "error: " << script << " failed ("
      << (run.exit_code < 0 ? std::string("killed by a signal")
                            : "exit code " + std::to_string(run.exit_code))
      << ")\n";
  return kExitFailure;
}

void RegisterPlotCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* sub = app.add_subcommand(
      "plot",
      "Draw the figures of a result folder (plan output or sweep) from its "
      "CSV/JSON files (needs python3-matplotlib)");
  sub->add_option("dir", args->dir,
                  "Result folder (written by plan, or a sweep folder with "
                  "results.csv)")
      ->required();
  sub->add_option("-o,--out", args->out,
                  "Folder for the PNG figures (default DIR/figures)");
  sub->callback([args, action] {
    *action = [args] { return RunPlot(*args, std::cerr); };
  });
}

}  // namespace coverwalk
