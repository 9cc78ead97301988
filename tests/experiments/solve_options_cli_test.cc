// `coverwalk solve` and its solver options end to end: --set for the
// solver: section, the exact mode keeping to --time-limit on the ship stern
// (its IP (1) stage capped, the split reported), and progress lines that show
// no bound before one is proven.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/experiments/cli_support.h"
#include "tests/experiments/json_support.h"
#include "tests/test_support.h"

namespace {

using coverwalk::test::Contains;
using coverwalk::test::Coverwalk;
using coverwalk::test::Describe;
using coverwalk::test::JsonAt;
using coverwalk::test::ParseJsonOrFail;
using coverwalk::test::ReadAll;
using coverwalk::test::RunResult;
using coverwalk::test::ShellQuote;
using coverwalk::test::SourcePath;
using coverwalk::test::TempDir;

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

// The number at the dotted key path `path` of the summary's text; nullopt
// when absent or not a number.
std::optional<double> Number(const std::string& json, const std::string& path) {
  const nlohmann::ordered_json doc = ParseJsonOrFail(json);
  const nlohmann::ordered_json* v = JsonAt(doc, path);
  if (v == nullptr || !v->is_number()) return std::nullopt;
  return v->get<double>();
}

// The names of the exact mode's separators, in the summary's order.
std::vector<std::string> SeparatorNames(const std::string& json) {
  const nlohmann::ordered_json doc = ParseJsonOrFail(json);
  std::vector<std::string> names;
  const nlohmann::ordered_json* list = JsonAt(doc, "exact.search.separators");
  if (list == nullptr || !list->is_array()) return names;
  for (const nlohmann::ordered_json& s : *list) {
    names.push_back(s.value("name", "?"));
  }
  return names;
}

bool Has(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// A cubes graph (small: every solve is fast).
std::string CubesGraph(const TempDir& dir) {
  const std::string graph = dir.File("cubes.cwg");
  const RunResult build = Coverwalk("build-graph " + SourcePath("configs/cubes.yaml") +
                                    " --out " + ShellQuote(graph) + " --quiet");
  EXPECT_EQ(build.exit_code, kExitOk) << Describe(build);
  return graph;
}

TEST(SolveOptionsCli, SetTurnsASeparatorOffAndTheSummaryListsTheOthers) {
  TempDir dir;
  const std::string graph = CubesGraph(dir);
  const RunResult on = Coverwalk("solve " + ShellQuote(graph) + " --out " +
                                 ShellQuote(dir.File("on")) + " --mode exact --quiet");
  ASSERT_EQ(on.exit_code, kExitOk) << Describe(on);
  const std::string json_on = ReadAll(dir.File("on") + "/summary.json");
  EXPECT_TRUE(Has(SeparatorNames(json_on), "parity")) << json_on;
  EXPECT_TRUE(Has(SeparatorNames(json_on), "connectivity")) << json_on;

  const RunResult off = Coverwalk(
      "solve " + ShellQuote(graph) + " --out " + ShellQuote(dir.File("off")) +
      " --mode exact --quiet --set solver.parity_cuts=false --set solver.cgl_cuts=false");
  ASSERT_EQ(off.exit_code, kExitOk) << Describe(off);
  const std::string json_off = ReadAll(dir.File("off") + "/summary.json");
  EXPECT_FALSE(Has(SeparatorNames(json_off), "parity")) << json_off;
  EXPECT_FALSE(Has(SeparatorNames(json_off), "cgl")) << json_off;
  EXPECT_TRUE(Has(SeparatorNames(json_off), "connectivity")) << json_off;
  // Both prove the same optimum.
  EXPECT_TRUE(Contains(on.out, "exact (clp): optimal")) << on.out;
  EXPECT_TRUE(Contains(off.out, "exact (clp): optimal")) << off.out;
  const std::optional<double> a = Number(json_on, "exact.cost");
  const std::optional<double> b = Number(json_off, "exact.cost");
  ASSERT_TRUE(a && b) << json_on << json_off;
  EXPECT_NEAR(*a, *b, 1e-6);
}

TEST(SolveOptionsCli, SetRejectsKeysOutsideTheSolverAndThoseWithTheirOwnFlag) {
  TempDir dir;
  const std::string graph = CubesGraph(dir);
  const RunResult planner = Coverwalk("solve " + ShellQuote(graph) + " --out " +
                                      ShellQuote(dir.File("a")) + " --set planner.k=5");
  EXPECT_EQ(planner.exit_code, kExitBadInput) << Describe(planner);
  EXPECT_TRUE(Contains(planner.err, "planner")) << planner.err;
  const RunResult limit = Coverwalk("solve " + ShellQuote(graph) + " --out " +
                                    ShellQuote(dir.File("b")) + " --set solver.time_limit=5");
  EXPECT_EQ(limit.exit_code, kExitBadInput) << Describe(limit);
  EXPECT_TRUE(Contains(limit.err, "--time-limit")) << limit.err;
  const RunResult typo = Coverwalk("solve " + ShellQuote(graph) + " --out " +
                                   ShellQuote(dir.File("c")) + " --set solver.parity_cut=false");
  EXPECT_EQ(typo.exit_code, kExitBadInput) << Describe(typo);
  EXPECT_TRUE(Contains(typo.err, "parity_cut")) << typo.err;
}

TEST(SolveOptionsCli, StartLineShowsTheIpOneBoundNotTheIncumbentAndDoneHasNoOpenNodes) {
  TempDir dir;
  const std::string graph = CubesGraph(dir);
  const RunResult run = Coverwalk("solve " + ShellQuote(graph) + " --out " +
                                  ShellQuote(dir.File("out")) + " --mode exact");
  ASSERT_EQ(run.exit_code, kExitOk) << Describe(run);
  std::istringstream lines(run.err);
  std::string line, start, done;
  while (std::getline(lines, line)) {
    if (line.starts_with("[exact] start")) start = line;
    if (line.starts_with("[exact] done")) done = line;
  }
  ASSERT_FALSE(start.empty()) << run.err;
  // The start line's bound is IP (1)'s, below the incumbent: its gap is
  // positive (the cubes' exact optimum is above IP (1)'s).
  EXPECT_FALSE(Contains(start, "gap 0%")) << start;
  ASSERT_FALSE(done.empty()) << run.err;
  EXPECT_TRUE(Contains(done, " open 0 ")) << done;
  EXPECT_TRUE(Contains(done, "gap 0%")) << done;
}

// The ship stern's exact model is not proven in a few seconds (BENCHMARKS.md):
// the limit, not the search, ends the run.
TEST(SolveOptionsCli, ExactModeOnTheShipSternEndsWithinItsTimeLimit) {
  TempDir dir;
  const std::string graph = dir.File("ship.cwg");
  const RunResult build = Coverwalk("build-graph " + SourcePath("configs/ship_stern.yaml") +
                                    " --out " + ShellQuote(graph) + " --quiet");
  ASSERT_EQ(build.exit_code, kExitOk) << Describe(build);
  const double limit = 4.0;
  const RunResult run = Coverwalk("solve " + ShellQuote(graph) + " --out " +
                                  ShellQuote(dir.File("out")) +
                                  " --mode exact --quiet --time-limit 4");
  ASSERT_EQ(run.exit_code, kExitOk) << Describe(run);
  const std::string json = ReadAll(dir.File("out") + "/summary.json");
  const std::optional<double> seconds = Number(json, "exact.seconds");
  const std::optional<double> stage =
      Number(json, "exact.time_split.ip1_stage_seconds");
  const std::optional<double> search =
      Number(json, "exact.time_split.search_seconds");
  ASSERT_TRUE(seconds && stage && search) << json;
  // Within the limit plus one LP's or heuristic call's overrun (a
  // generous margin on a shared machine).
  EXPECT_LE(*seconds, limit + 2.0) << json;
  // The IP (1) stage kept to its share (10% by default).
  EXPECT_LE(*stage, 0.1 * limit + 1.0) << json;
  EXPECT_LE(*stage + *search, *seconds + 1e-6) << json;
  EXPECT_TRUE(Contains(run.out, "exact (clp): feasible")) << run.out;
}

}  // namespace
