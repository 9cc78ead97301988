// `cmake --install` into a temporary prefix, then the installed binary run
// from there: `coverwalk --version`, `plot` with the installed plot script,
// and the Slurm template (experiments/slurm/sweep_array.sbatch) run under
// bash as an array task, finding the binary on PATH or in the submit
// folder's build tree, and refusing an array other than 0-<N-1> unless
// SHARDS gives N.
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
  const RunResult version = Shell(ShellQuote(binary.string()) + " --version");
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
  const RunResult plot =
      Shell("env -u COVERWALK_PLOT_SCRIPT -u COVERWALK_PYTHON " +
            ShellQuote((prefix.path() / "bin" / "coverwalk").string()) +
            " plot " + ShellQuote(run.path().string()));
  if (plot.exit_code == 1 && Contains(plot.err, "is not installed")) {
    GTEST_SKIP() << plot.err;
  }
  EXPECT_EQ(plot.exit_code, 0) << Describe(plot);
  const std::string png = ReadAll(run.path() / "figures" / "coverage.png");
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8))
      << Describe(plot);
}

// ----------------------------------------------------------- Slurm template

// A two-cell sweep over configs/cubes.yaml in `dir`.
std::string WriteTwoCellSweep(const TempDir& dir) {
  return dir.Write("sweep.yaml", "config: " + Source("configs/cubes.yaml") +
                                     "\nparameters:\n  seed: [1, 2]\n"
                                     "plan_args: [--no-figures, --quiet]\n");
}

// The template run under bash as task 1 of `--array=0-1`, with the array's
// variables as Slurm sets them, then `environment` (VAR=value words,
// shell-quoted, which may override them), and nothing else from Slurm.
RunResult RunTemplate(const std::string& sweep, const std::string& dir,
                      const std::string& environment) {
  return Shell("env -u COVERWALK -u SHARDS -u JOBS SWEEP=" + ShellQuote(sweep) +
               " DIR=" + ShellQuote(dir) +
               " SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2"
               " SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=1 " +
               environment + " bash " +
               ShellQuote(Source("experiments/slurm/sweep_array.sbatch")));
}

TEST(SlurmTemplate, RunsItsTasksShardWithTheCoverwalkFoundOnPath) {
  TempDir prefix;
  const RunResult install = Install(prefix.path());
  ASSERT_EQ(install.exit_code, 0) << Describe(install);
  TempDir dir;
  const std::string sweep = WriteTwoCellSweep(dir);
  const std::string bin = (prefix.path() / "bin").string();
  // An empty submit folder: no build tree to fall back on.
  fs::create_directories(dir.path() / "submit");
  const RunResult run =
      RunTemplate(sweep, dir.File("out"),
                  "PATH=" + ShellQuote(bin + ":/usr/bin:/bin") +
                      " SLURM_SUBMIT_DIR=" + ShellQuote(dir.File("submit")));
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "shard 1/2 of " + sweep + " into " +
                                    dir.File("out") + " with " + bin +
                                    "/coverwalk"))
      << Describe(run);
  EXPECT_TRUE(Contains(run.out, "shard 1/2: 1 cells run, 0 failed"))
      << Describe(run);
  // Shard 1 of 2 is cell 001 only, run by the installed binary.
  const fs::path cells = dir.path() / "out" / "cells";
  EXPECT_TRUE(fs::exists(cells / "001" / "summary.json"));
  EXPECT_FALSE(fs::exists(cells / "000"));
  EXPECT_TRUE(Contains(ReadAll(cells / "001" / "log.txt"),
                       ": " + bin + "/coverwalk plan "))
      << ReadAll(cells / "001" / "log.txt");
}

TEST(SlurmTemplate,
     FallsBackOnTheBuildTreeOfTheSubmitFolderThenSaysWhatIsMissing) {
  TempDir dir;
  const std::string sweep = WriteTwoCellSweep(dir);
  // A checkout's build tree in the submit folder, no coverwalk on PATH.
  const fs::path build = dir.path() / "checkout" / "build" / "experiments";
  fs::create_directories(build);
  fs::create_symlink(COVERWALK_BINARY, build / "coverwalk");
  const RunResult run = RunTemplate(sweep, dir.File("out"),
                                    "PATH=/usr/bin:/bin SLURM_SUBMIT_DIR=" +
                                        ShellQuote(dir.File("checkout")));
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "with " + (build / "coverwalk").string()))
      << Describe(run);
  EXPECT_TRUE(
      fs::exists(dir.path() / "out" / "cells" / "001" / "summary.json"));

  fs::create_directories(dir.path() / "empty");
  const RunResult missing = RunTemplate(
      sweep, dir.File("out2"),
      "PATH=/usr/bin:/bin SLURM_SUBMIT_DIR=" + ShellQuote(dir.File("empty")));
  EXPECT_EQ(missing.exit_code, 2) << Describe(missing);
  EXPECT_TRUE(Contains(missing.err, "no coverwalk binary at " +
                                        dir.File("empty") +
                                        "/build/experiments/coverwalk"))
      << Describe(missing);
  EXPECT_FALSE(fs::exists(dir.path() / "out2"));
}

TEST(SlurmTemplate, RefusesAnArrayOtherThanZeroToNMinusOneUnlessShardsGivesN) {
  TempDir dir;
  const std::string sweep = WriteTwoCellSweep(dir);
  // Task 1 of `--array=1`: Slurm counts 1 task, from 1 to 1.
  const std::string alone = "COVERWALK=" + ShellQuote(COVERWALK_BINARY) +
                            " SLURM_ARRAY_TASK_COUNT=1 SLURM_ARRAY_TASK_MIN=1";
  const RunResult refused = RunTemplate(sweep, dir.File("out"), alone);
  EXPECT_EQ(refused.exit_code, 2) << Describe(refused);
  EXPECT_TRUE(Contains(refused.err, "1 tasks run from 1 to 1, not 0 to 0"))
      << Describe(refused);
  EXPECT_FALSE(fs::exists(dir.path() / "out"));

  // The same task resubmitting shard 1 of 2.
  const RunResult run =
      RunTemplate(sweep, dir.File("out"), alone + " SHARDS=2");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "shard 1/2 of " + sweep)) << Describe(run);
  const fs::path cells = dir.path() / "out" / "cells";
  EXPECT_TRUE(fs::exists(cells / "001" / "summary.json"));
  EXPECT_FALSE(fs::exists(cells / "000"));
}

}  // namespace
