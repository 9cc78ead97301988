// `cmake --install` into a temporary prefix, then the installed binary run
// from there: `coverwalk --version` and `plot` with the installed plot
// script.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/experiments/cli_support.h"
#include "tests/test_support.h"

#if !defined(COVERWALK_CMAKE_COMMAND) || !defined(COVERWALK_BUILD_DIR)
#error "install_test needs COVERWALK_CMAKE_COMMAND and COVERWALK_BUILD_DIR"
#endif

namespace {

using coverwalk::test::Contains;
using coverwalk::test::Describe;
using coverwalk::test::ReadAll;
using coverwalk::test::RunResult;
using coverwalk::test::ShellQuote;
using coverwalk::test::TempDir;

namespace fs = std::filesystem;

// Runs `command` under /bin/sh, stdout and stderr captured.
RunResult Shell(const std::string& command) {
  TempDir dir;
  const fs::path out = dir.path() / "stdout";
  const fs::path err = dir.path() / "stderr";
  const std::string line = "(" + command + ") > " + ShellQuote(out.string()) +
                           " 2> " + ShellQuote(err.string());
  const int status = std::system(line.c_str());
  RunResult run;
  if (status != -1 && WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  run.out = ReadAll(out);
  run.err = ReadAll(err);
  return run;
}

// The build installed into `prefix`.
RunResult Install(const fs::path& prefix) {
  return Shell(ShellQuote(COVERWALK_CMAKE_COMMAND) + " --install " +
               ShellQuote(COVERWALK_BUILD_DIR) + " --prefix " +
               ShellQuote(prefix.string()));
}

std::string Source(const std::string& relative) {
  return std::string(COVERWALK_SOURCE_DIR) + "/" + relative;
}

TEST(Install, PutsCoverwalkInPrefixBinAndThePlotScriptInPrefixShare) {
  TempDir prefix;
  const RunResult install = Install(prefix.path());
  ASSERT_EQ(install.exit_code, 0) << Describe(install);
  const fs::path binary = prefix.path() / "bin" / "coverwalk";
  const fs::path script =
      prefix.path() / "share" / "coverwalk" / "plot_results.py";
  ASSERT_TRUE(fs::is_regular_file(binary)) << Describe(install);
  EXPECT_EQ(ReadAll(script),
            ReadAll(Source("experiments/scripts/plot_results.py")));
  const RunResult version =
      Shell(ShellQuote(binary.string()) + " --version");
  EXPECT_EQ(version.exit_code, 0) << Describe(version);
  EXPECT_TRUE(Contains(version.out, "coverwalk ")) << Describe(version);
}

TEST(Install, InstalledPlotRunsTheInstalledScriptNotTheSourceTreesCopy) {
  TempDir prefix;
  const RunResult install = Install(prefix.path());
  ASSERT_EQ(install.exit_code, 0) << Describe(install);
  // The installed script replaced by one that says where it ran from, and
  // a Python that passes plot's matplotlib probe without matplotlib.
  const fs::path script =
      prefix.path() / "share" / "coverwalk" / "plot_results.py";
  {
    std::ofstream stub(script, std::ios::trunc);
    stub << "import os, sys\n"
            "open(os.path.join(sys.argv[1], 'ran.txt'), 'w')"
            ".write(os.path.abspath(__file__))\n";
  }
  TempDir work;
  const std::string python = work.Write(
      "python", "#!/bin/sh\n[ \"$1\" = -c ] && exit 0\nexec python3 \"$@\"\n");
  fs::permissions(python, fs::perms::owner_all);
  fs::create_directories(work.path() / "run");
  const RunResult plot = Shell(
      "env -u COVERWALK_PLOT_SCRIPT COVERWALK_PYTHON=" + ShellQuote(python) +
      " " + ShellQuote((prefix.path() / "bin" / "coverwalk").string()) +
      " plot " + ShellQuote(work.File("run")));
  EXPECT_EQ(plot.exit_code, 0) << Describe(plot);
  EXPECT_EQ(ReadAll(work.path() / "run" / "ran.txt"), script.string())
      << Describe(plot);
}

TEST(Install, InstalledPlotDrawsFigures) {
  TempDir prefix;
  const RunResult install = Install(prefix.path());
  ASSERT_EQ(install.exit_code, 0) << Describe(install);
  TempDir run;
  run.Write("coverage.csv",
            "seconds,samples,graph_nodes,covered,fraction\n"
            "0,0,1,0,0\n0.1,2,2,2,0.5\n0.2,4,3,3,0.75\n");
  const RunResult plot = Shell(
      "env -u COVERWALK_PLOT_SCRIPT -u COVERWALK_PYTHON " +
      ShellQuote((prefix.path() / "bin" / "coverwalk").string()) + " plot " +
      ShellQuote(run.path().string()));
  if (plot.exit_code == 1 && Contains(plot.err, "is not installed")) {
    GTEST_SKIP() << plot.err;
  }
  EXPECT_EQ(plot.exit_code, 0) << Describe(plot);
  const std::string png = ReadAll(run.path() / "figures" / "coverage.png");
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8))
      << Describe(plot);
}

}  // namespace
