// Running the `coverwalk` executable from end-to-end tests: stdout and
// stderr captured through temp files, the exit code kept. For suites built
// with COVERWALK_BINARY defined (tests/CMakeLists.txt).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/test_support.h"

#ifndef COVERWALK_BINARY
#error "cli_support.h needs COVERWALK_BINARY (the coverwalk executable)"
#endif

namespace coverwalk::test {

struct RunResult {
  int exit_code = -1;  // -1 when the command did not exit normally
  std::string out;
  std::string err;
};

inline std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `s` in single quotes for /bin/sh.
inline std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// Runs `<prefix> coverwalk <args>` through /bin/sh (args already
// shell-quoted as needed); Coverwalk and CoverwalkIn below.
inline RunResult RunCoverwalkCommand(const std::string& prefix,
                                     const std::string& args) {
  TempDir dir;
  const std::filesystem::path out = dir.path() / "stdout";
  const std::filesystem::path err = dir.path() / "stderr";
  const std::string command = (prefix.empty() ? "" : prefix + " ") +
                              ShellQuote(COVERWALK_BINARY) + " " + args +
                              " > " + ShellQuote(out.string()) + " 2> " +
                              ShellQuote(err.string());
  const int status = std::system(command.c_str());
  RunResult run;
  if (status != -1 && WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  run.out = ReadAll(out);
  run.err = ReadAll(err);
  return run;
}

// Runs `coverwalk <args>` (args already shell-quoted as needed), with the
// environment assignments `env` ("NAME=value ...", quoted) when given.
inline RunResult Coverwalk(const std::string& args,
                           const std::string& env = "") {
  return RunCoverwalkCommand(env, args);
}

// Runs `coverwalk <args>` with `dir` as the working folder, so that relative
// paths in `args` (and the ones coverwalk records) are relative to it.
inline RunResult CoverwalkIn(const std::filesystem::path& dir,
                             const std::string& args) {
  return RunCoverwalkCommand("cd " + ShellQuote(dir.string()) + " &&", args);
}

// For failure messages: the exit code and both streams.
inline std::string Describe(const RunResult& run) {
  return "exit " + std::to_string(run.exit_code) + "\n--- stdout\n" + run.out +
         "--- stderr\n" + run.err;
}

// A source-tree path, shell-quoted.
inline std::string SourcePath(const std::string& relative) {
  return ShellQuote(std::string(COVERWALK_SOURCE_DIR) + "/" + relative);
}

}  // namespace coverwalk::test
