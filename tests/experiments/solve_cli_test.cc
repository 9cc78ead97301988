// End-to-end tests of `coverwalk solve` and `coverwalk verify`: run the
// executable, check exit codes, summary.json, the walk CSVs and the verifier's
// verdict on them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/experiments/cli_support.h"
#include "tests/experiments/json_support.h"
#include "tests/test_support.h"

namespace {

using coverwalk::test::Coverwalk;
using coverwalk::test::Describe;
using coverwalk::test::ReadAll;
using coverwalk::test::RunResult;
using coverwalk::test::ShellQuote;
using coverwalk::test::SourcePath;

using coverwalk::test::Contains;
using coverwalk::test::JsonAt;
using coverwalk::test::ParseJsonOrFail;
using coverwalk::test::TempDir;

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitVerificationFailed = 3;

constexpr char kWalkHeader[] = "step,arc,x,y,z,yaw_deg,pitch_deg,length_m";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// The value of `key` in the top-level object `block` ("approx", "exact") of
// the summary's text: a string's text, or the compact JSON of another value
// (a number, true/false/null); nullopt when absent.
std::optional<std::string> JsonField(const std::string& json,
                                     const std::string& block,
                                     const std::string& key) {
  const nlohmann::ordered_json doc = ParseJsonOrFail(json);
  const nlohmann::ordered_json* v = JsonAt(doc, block + "." + key);
  if (v == nullptr) return std::nullopt;
  return v->is_string() ? v->get<std::string>() : v->dump();
}

// The number at `block`.`key`; nullopt when absent or not a number.
std::optional<double> JsonNumber(const std::string& json,
                                 const std::string& block,
                                 const std::string& key) {
  const nlohmann::ordered_json doc = ParseJsonOrFail(json);
  const nlohmann::ordered_json* v = JsonAt(doc, block + "." + key);
  if (v == nullptr || !v->is_number()) return std::nullopt;
  return v->get<double>();
}

// Config the graph is built from: cubes is the quickest bundled config to
// grow to full coverage.
std::string ConfigPath() {
  return std::string(COVERWALK_SOURCE_DIR) + "/configs/cubes.yaml";
}

// One graph build and one `solve --mode both` shared by the suite (the
// build is the slow part).
class SolveAndVerifyCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("coverwalk_solve_cli");
    graph_ = dir_->File("cubes.cwg");
    out_ = dir_->File("solve");
    build_ =
        new RunResult(Coverwalk("build-graph " + ShellQuote(ConfigPath()) +
                                " --out " + ShellQuote(graph_) + " --quiet"));
    if (build_->exit_code == kExitOk) {
      solve_ =
          new RunResult(Coverwalk("solve " + ShellQuote(graph_) + " --out " +
                                  ShellQuote(out_) + " --mode both --quiet"));
    }
  }
  static void TearDownTestSuite() {
    delete solve_;
    delete build_;
    delete dir_;
    solve_ = build_ = nullptr;
    dir_ = nullptr;
  }
  void SetUp() override {
    ASSERT_EQ(build_->exit_code, kExitOk) << Describe(*build_);
    ASSERT_NE(solve_, nullptr);
    ASSERT_EQ(solve_->exit_code, kExitOk) << Describe(*solve_);
  }

  static std::string Walk(const std::string& mode) {
    return out_ + "/walk_" + mode + ".csv";
  }
  static RunResult Verify(const std::string& walk) {
    return Coverwalk("verify " + ShellQuote(ConfigPath()) + " --graph " +
                     ShellQuote(graph_) + " --walk " + ShellQuote(walk));
  }

  static TempDir* dir_;
  static std::string graph_;
  static std::string out_;
  static RunResult* build_;
  static RunResult* solve_;
};

TempDir* SolveAndVerifyCli::dir_ = nullptr;
std::string SolveAndVerifyCli::graph_;
std::string SolveAndVerifyCli::out_;
RunResult* SolveAndVerifyCli::build_ = nullptr;
RunResult* SolveAndVerifyCli::solve_ = nullptr;

TEST_F(SolveAndVerifyCli, BothModesAreOptimalAndExactCostsNoMoreThanApprox) {
  const std::string json = ReadAll(out_ + "/summary.json");
  ASSERT_FALSE(json.empty()) << "no summary.json\n" << Describe(*solve_);
  EXPECT_EQ(JsonField(json, "approx", "status"), "optimal") << json;
  EXPECT_EQ(JsonField(json, "exact", "status"), "optimal") << json;
  const std::optional<double> approx = JsonNumber(json, "approx", "cost");
  const std::optional<double> exact = JsonNumber(json, "exact", "cost");
  ASSERT_TRUE(approx.has_value()) << json;
  ASSERT_TRUE(exact.has_value()) << json;
  EXPECT_GT(*exact, 0.0) << json;
  EXPECT_LE(*exact, *approx * (1.0 + 1e-9)) << json;
  EXPECT_TRUE(Contains(solve_->out, "summary.json")) << Describe(*solve_);
}

TEST_F(SolveAndVerifyCli, WalkFilesHaveTheHeaderAndOneRowPerStepPlusTheDepot) {
  const std::string json = ReadAll(out_ + "/summary.json");
  for (const char* mode : {"approx", "exact"}) {
    SCOPED_TRACE(mode);
    const std::vector<std::string> lines = Lines(ReadAll(Walk(mode)));
    ASSERT_FALSE(lines.empty()) << Walk(mode);
    EXPECT_EQ(lines[0], kWalkHeader);
    const std::optional<double> steps = JsonNumber(json, mode, "steps_in_path");
    ASSERT_TRUE(steps.has_value()) << json;
    ASSERT_GT(*steps, 0.0) << json;
    EXPECT_EQ(static_cast<double>(lines.size() - 1), *steps + 1.0);
    ASSERT_GE(lines.size(), 2u);
    EXPECT_TRUE(lines[1].starts_with("0,-1,")) << lines[1];
  }
}

TEST_F(SolveAndVerifyCli, VerifyAcceptsBothSolvedWalks) {
  for (const char* mode : {"exact", "approx"}) {
    SCOPED_TRACE(mode);
    const RunResult run = Verify(Walk(mode));
    EXPECT_EQ(run.exit_code, kExitOk) << Describe(run);
    EXPECT_TRUE(Contains(run.out, "status:                  verified"))
        << Describe(run);
    EXPECT_TRUE(Contains(run.out, "walk verified")) << Describe(run);
    EXPECT_TRUE(Contains(run.out, "problems (0)")) << Describe(run);
  }
}

TEST_F(SolveAndVerifyCli, VerifyQuietPrintsTheOneLineReport) {
  const RunResult run = Coverwalk(
      "verify " + ShellQuote(ConfigPath()) + " --graph " + ShellQuote(graph_) +
      " --walk " + ShellQuote(Walk("exact")) + " --quiet");
  EXPECT_EQ(run.exit_code, kExitOk) << Describe(run);
  EXPECT_TRUE(run.out.starts_with("verify: verified,")) << Describe(run);
  EXPECT_EQ(Lines(run.out).size(), 1u) << Describe(run);
}

// `csv` without its line at index `line` (0 = the header).
std::string WithoutLine(const std::string& csv, size_t line) {
  std::vector<std::string> lines = Lines(csv);
  if (line < lines.size()) lines.erase(lines.begin() + static_cast<long>(line));
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

TEST_F(SolveAndVerifyCli, WalkWithoutItsFirstArcFailsWithCode3AtTheDepot) {
  const std::string csv = ReadAll(Walk("exact"));
  ASSERT_GE(Lines(csv).size(), 4u);  // header, depot row, >= 2 arcs
  const std::string walk =
      dir_->Write("no_first_arc/walk.csv", WithoutLine(csv, 2));
  const RunResult run = Verify(walk);
  EXPECT_EQ(run.exit_code, kExitVerificationFailed) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "status:                  failed"))
      << Describe(run);
  EXPECT_TRUE(Contains(run.out,
                       "message:                 walk does not "
                       "start at the depot (node "))
      << Describe(run);
  // The reported cumulative lengths still include the removed arc.
  EXPECT_TRUE(Contains(run.out, "step 1: length_m ")) << Describe(run);
  EXPECT_TRUE(Contains(run.out,
                       "differs from the cumulative length "
                       "re-measured from the graph"))
      << Describe(run);
}

TEST_F(SolveAndVerifyCli, WalkWithAMiddleRowRemovedFailsWithCode3AtTheBreak) {
  const std::string csv = ReadAll(Walk("exact"));
  ASSERT_GE(Lines(csv).size(), 5u);  // header, depot row, >= 3 arcs
  // Line 3 is step 1; without it steps 1 and 2 (the old 2 and 3) no longer
  // meet.
  const std::string walk =
      dir_->Write("no_middle_arc/walk.csv", WithoutLine(csv, 3));
  const RunResult run = Verify(walk);
  EXPECT_EQ(run.exit_code, kExitVerificationFailed) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "breaks:                  1")) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "message:                 steps 1 -> 2: arc "))
      << Describe(run);
}

// `csv` with field `field` (0 = step, ..., 7 = length_m) of the row of step
// `step` replaced by `value`.
std::string WithField(const std::string& csv, size_t step, size_t field,
                      const std::string& value) {
  std::vector<std::string> lines = Lines(csv);
  std::string text;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (i == step + 1) {
      std::vector<std::string> fields;
      std::istringstream in(lines[i]);
      std::string f;
      while (std::getline(in, f, ',')) fields.push_back(f);
      fields.at(field) = value;
      std::string row;
      for (size_t j = 0; j < fields.size(); ++j) {
        row += (j == 0 ? "" : ",") + fields[j];
      }
      lines[i] = row;
    }
    text += lines[i] + "\n";
  }
  return text;
}

// Field `field` of the row of `step`, as a number.
double FieldOf(const std::string& csv, size_t step, size_t field) {
  std::istringstream in(Lines(csv).at(step + 1));
  std::string f;
  for (size_t j = 0; j <= field; ++j) std::getline(in, f, ',');
  return std::stod(f);
}

TEST_F(SolveAndVerifyCli, EditedWaypointsFailWithCode3NamingTheStep) {
  const std::string csv = ReadAll(Walk("exact"));
  ASSERT_GE(Lines(csv).size(), 8u);  // header, depot row, >= 6 arcs
  struct Case {
    std::string name;
    std::string text;
    std::string named;  // the problem's start
  };
  const std::string x5 = std::to_string(FieldOf(csv, 5, 2) + 3.0);
  const std::string yaw5 = std::to_string(FieldOf(csv, 5, 5) + 90.0);
  const std::string z0 = std::to_string(FieldOf(csv, 0, 4) + 1.0);
  const std::vector<Case> cases = {
      {"moved_3m", WithField(csv, 5, 2, x5), "step 5 (arc "},
      {"at_origin",
       WithField(WithField(WithField(csv, 5, 2, "0"), 5, 3, "0"), 5, 4, "0"),
       "step 5 (arc "},
      {"yaw_turned", WithField(csv, 5, 5, yaw5), "step 5 (arc "},
      {"q0_moved", WithField(csv, 0, 4, z0), "step 0 (q0, the depot node "},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const RunResult run = Verify(dir_->Write(c.name + "/walk.csv", c.text));
    EXPECT_EQ(run.exit_code, kExitVerificationFailed) << Describe(run);
    EXPECT_TRUE(Contains(run.out, "message:                 " + c.named))
        << Describe(run);
    EXPECT_TRUE(Contains(run.out, "does not match the graph (tolerances "))
        << Describe(run);
  }
}

TEST_F(SolveAndVerifyCli, VerifyOnAMalformedWalkCsvNamesTheFileAndLine) {
  std::vector<std::string> lines = Lines(ReadAll(Walk("exact")));
  ASSERT_GE(lines.size(), 3u);
  lines[2] = "1,not-an-arc,0,0,0,0,0,0";
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  const std::string walk = dir_->Write("malformed/walk.csv", text);

  const RunResult run = Verify(walk);
  EXPECT_EQ(run.exit_code, kExitBadInput) << Describe(run);
  EXPECT_TRUE(run.err.starts_with("error: " + walk + ", line 3: "))
      << Describe(run);
  EXPECT_TRUE(Contains(run.err, "not-an-arc")) << Describe(run);
  EXPECT_TRUE(run.out.empty()) << Describe(run);
}

TEST_F(SolveAndVerifyCli, VerifyBadInputExitsWith2AndNamesIt) {
  const std::string missing = dir_->File("missing.csv");
  const RunResult no_walk = Verify(missing);
  EXPECT_EQ(no_walk.exit_code, kExitBadInput) << Describe(no_walk);
  EXPECT_TRUE(no_walk.err.starts_with("error: " + missing))
      << Describe(no_walk);

  const RunResult no_graph_option =
      Coverwalk("verify " + ShellQuote(ConfigPath()) + " --walk " +
                ShellQuote(Walk("exact")));
  EXPECT_EQ(no_graph_option.exit_code, kExitBadInput)
      << Describe(no_graph_option);
  EXPECT_TRUE(no_graph_option.err.starts_with("error: "))
      << Describe(no_graph_option);
  EXPECT_TRUE(Contains(no_graph_option.err, "--graph"))
      << Describe(no_graph_option);

  // A graph that does not belong to the config: the sphere has other
  // structure nodes than the cubes.
  const RunResult other_config = Coverwalk(
      "verify " +
      ShellQuote(std::string(COVERWALK_SOURCE_DIR) + "/configs/sphere.yaml") +
      " --graph " + ShellQuote(graph_) + " --walk " +
      ShellQuote(Walk("exact")));
  EXPECT_EQ(other_config.exit_code, kExitBadInput) << Describe(other_config);
  EXPECT_TRUE(other_config.err.starts_with("error: "))
      << Describe(other_config);
}

TEST(SolveCli, HelpListsTheSolveAndVerifyVerbs) {
  const RunResult run = Coverwalk("--help");
  EXPECT_EQ(run.exit_code, kExitOk) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "solve")) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "verify")) << Describe(run);
  const RunResult verify = Coverwalk("verify --help");
  EXPECT_EQ(verify.exit_code, kExitOk) << Describe(verify);
  for (const char* option : {"--graph", "--walk", "--set", "--quiet"}) {
    EXPECT_TRUE(Contains(verify.out, option)) << option << "\n"
                                              << Describe(verify);
  }
}

// Instance files for the solver alone (solvers/coverage_instance.h).
//
// Depot 0, targets 0 and 1. Target 0 is seen only by 0->1; target 1 by
// 1->2 and by the cheap loop 3->4->3, which is 10 m away from the depot.
// Covering walks through the depot: 0->1->2->0 (1 + 1 + 2 = 4 m) and
// 0->1->0->3->4->3->0 (2 + 10 + 0.2 + 10 = 22.2 m), so the exact optimum is
// 4 m in 3 steps. IP (1) ignores connectivity and takes the circulation
// {0->1, 1->0} + {3->4, 4->3} (2.2 m); Algorithm 5 joins the two subtours
// through 0->3 and 3->0: 22.2 m in 6 steps.
constexpr char kDecoyInstance[] =
    "coverwalk-instance 1\n"
    "nodes 5\n"
    "depot 0\n"
    "targets 2\n"
    "arcs 8\n"
    "0 1 1 1 0\n"     // arc 0
    "1 0 1 0\n"       // arc 1
    "1 2 1 1 1\n"     // arc 2
    "2 0 2 0\n"       // arc 3
    "0 3 10 0\n"      // arc 4
    "3 0 10 0\n"      // arc 5
    "3 4 0.1 1 1\n"   // arc 6
    "4 3 0.1 1 1\n";  // arc 7

TEST(SolveCli, ExactModeWithIpoptOnAnInstanceFindsTheHandCheckedOptimum) {
  TempDir dir;
  const std::string instance = dir.Write("decoy.txt", kDecoyInstance);
  const std::string out = dir.File("out");
  const RunResult run =
      Coverwalk("solve " + ShellQuote(instance) + " --out " + ShellQuote(out) +
                " --mode exact --lp ipopt --quiet");
  ASSERT_EQ(run.exit_code, kExitOk) << Describe(run);
  const std::string json = ReadAll(out + "/summary.json");
  EXPECT_EQ(JsonField(json, "exact", "status"), "optimal") << json;
  EXPECT_EQ(JsonField(json, "exact", "lp"), "ipopt") << json;
  const std::optional<double> cost = JsonNumber(json, "exact", "cost");
  ASSERT_TRUE(cost.has_value()) << json;
  EXPECT_NEAR(*cost, 4.0, 1e-9) << json;
  EXPECT_EQ(JsonNumber(json, "exact", "steps_in_path"), 3.0) << json;
  const nlohmann::ordered_json doc = ParseJsonOrFail(json);
  EXPECT_EQ(JsonAt(doc, "approx"), nullptr) << json;

  const std::vector<std::string> lines =
      Lines(ReadAll(out + "/walk_exact.csv"));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0], kWalkHeader);
  EXPECT_TRUE(lines[1].starts_with("0,-1,")) << lines[1];
  EXPECT_TRUE(lines[2].starts_with("1,0,")) << lines[2];
  EXPECT_TRUE(lines[3].starts_with("2,2,")) << lines[3];
  EXPECT_TRUE(lines[4].starts_with("3,3,")) << lines[4];
  EXPECT_TRUE(lines[4].ends_with(",4")) << lines[4];
  EXPECT_FALSE(fs::exists(out + "/walk_approx.csv"));
}

TEST(SolveCli, ApproxModeJoinsTheDecoySubtourAndExactBeatsIt) {
  TempDir dir;
  const std::string instance = dir.Write("decoy.txt", kDecoyInstance);
  const std::string out = dir.File("out");
  const RunResult run = Coverwalk("solve " + ShellQuote(instance) + " --out " +
                                  ShellQuote(out) + " --mode both --quiet");
  ASSERT_EQ(run.exit_code, kExitOk) << Describe(run);
  const std::string json = ReadAll(out + "/summary.json");
  EXPECT_EQ(JsonField(json, "approx", "status"), "optimal") << json;
  const std::optional<double> approx = JsonNumber(json, "approx", "cost");
  const std::optional<double> ip1 = JsonNumber(json, "approx", "ip1_objective");
  const std::optional<double> exact = JsonNumber(json, "exact", "cost");
  ASSERT_TRUE(approx && ip1 && exact) << json;
  EXPECT_NEAR(*ip1, 2.2, 1e-9) << json;
  EXPECT_NEAR(*approx, 22.2, 1e-9) << json;
  EXPECT_EQ(JsonNumber(json, "approx", "subtours"), 2.0) << json;
  EXPECT_EQ(JsonNumber(json, "approx", "steps_in_path"), 6.0) << json;
  EXPECT_NEAR(*exact, 4.0, 1e-9) << json;
  EXPECT_EQ(Lines(ReadAll(out + "/walk_approx.csv")).size(), 8u);
}

// Target 1 is seen only by 2->1, and no arc enters node 2: no closed walk
// through the depot can use that arc.
constexpr char kUnreachableTargetInstance[] =
    "coverwalk-instance 1\n"
    "nodes 3\n"
    "depot 0\n"
    "targets 2\n"
    "arcs 3\n"
    "0 1 1 1 0\n"
    "1 0 1 0\n"
    "2 1 1 1 1\n";

TEST(SolveCli, UnreachableTargetIsAnInfeasibleStatusNamingItWithNoWalkFile) {
  TempDir dir;
  const std::string instance =
      dir.Write("unreachable.txt", kUnreachableTargetInstance);
  const std::string out = dir.File("out");
  const RunResult run = Coverwalk("solve " + ShellQuote(instance) + " --out " +
                                  ShellQuote(out) + " --mode both --quiet");
  ASSERT_EQ(run.exit_code, kExitOk) << Describe(run);
  const std::string json = ReadAll(out + "/summary.json");
  for (const char* mode : {"approx", "exact"}) {
    SCOPED_TRACE(mode);
    EXPECT_EQ(JsonField(json, mode, "status"), "infeasible") << json;
    const std::optional<std::string> message = JsonField(json, mode, "message");
    ASSERT_TRUE(message.has_value()) << json;
    EXPECT_TRUE(message->ends_with("can use: 1")) << *message;
    EXPECT_EQ(JsonField(json, mode, "cost"), "null") << json;
    EXPECT_FALSE(fs::exists(out + "/walk_" + mode + ".csv"));
  }
  // stdout says it too, on each mode's line.
  for (const std::string& line : Lines(run.out)) {
    if (!line.starts_with("approx") && !line.starts_with("exact")) continue;
    EXPECT_TRUE(Contains(line, "infeasible")) << line;
    EXPECT_TRUE(Contains(line,
                         "1 target(s) observed only by arcs that no "
                         "closed walk through the depot can use: 1"))
        << Describe(run);
  }
  EXPECT_EQ(Lines(run.out).size(), 3u) << Describe(run);
}

TEST(SolveCli, BadInputExitsWith2NamesTheCulpritAndWritesNothing) {
  TempDir dir;
  const std::string instance = dir.Write("decoy.txt", kDecoyInstance);
  const std::string neither =
      dir.Write("neither.txt", "this is neither a graph nor an instance\n");
  const std::string missing = dir.File("missing.cwg");
  struct Case {
    std::string input;
    std::string options;
    std::string named;  // must appear in stderr
  };
  const std::vector<Case> cases = {
      {missing, "", missing},
      {neither, "", neither},
      {instance, "--mode wrong", "--mode"},
      {instance, "--lp wrong", "--lp"},
      {instance, "--time-limit 0", "--time-limit"},
      {instance, "--gap 1.5", "--gap"},
  };
  int k = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.input + " " + c.options);
    const std::string out = dir.File("out" + std::to_string(k++));
    const RunResult run =
        Coverwalk("solve " + ShellQuote(c.input) + " --out " + ShellQuote(out) +
                  " " + c.options + " --quiet");
    EXPECT_EQ(run.exit_code, kExitBadInput) << Describe(run);
    EXPECT_TRUE(run.err.starts_with("error: ")) << Describe(run);
    EXPECT_TRUE(Contains(run.err, c.named)) << Describe(run);
    EXPECT_FALSE(Contains(run.out, "results written")) << Describe(run);
    EXPECT_FALSE(fs::exists(out + "/summary.json"));
    EXPECT_FALSE(fs::exists(out)) << "the output directory was created";
  }
}

TEST(SolveCli, BadArcCostExitsWith2NamingTheLineAndTheValue) {
  // kDecoyInstance with arcs 4 and 5 (lines 10 and 11) given bad costs.
  std::string base = kDecoyInstance;
  const std::string arc4 = "0 3 10 0\n";
  const std::string arc5 = "3 0 10 0\n";
  ASSERT_NE(base.find(arc4), std::string::npos);
  struct Case {
    std::string cost4, cost5;
    std::string named;  // must appear in stderr after "line 10: "
  };
  const std::vector<Case> cases = {
      {"nan", "10", "cost 'nan' is not finite"},
      {"inf", "10", "cost 'inf' is not finite"},
      {"-1", "10", "cost -1: negative costs are not allowed"},
      {"1e308", "1e308", "cost 1e308 is above the maximum arc cost 1e+12"},
  };
  TempDir dir;
  int k = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.named);
    std::string text = base;
    text.replace(text.find(arc4), arc4.size(), "0 3 " + c.cost4 + " 0\n");
    text.replace(text.find(arc5), arc5.size(), "3 0 " + c.cost5 + " 0\n");
    const std::string instance =
        dir.Write("bad" + std::to_string(k) + ".txt", text);
    const std::string out = dir.File("out" + std::to_string(k++));
    const RunResult run = Coverwalk("solve " + ShellQuote(instance) +
                                    " --out " + ShellQuote(out) + " --quiet");
    EXPECT_EQ(run.exit_code, kExitBadInput) << Describe(run);
    EXPECT_TRUE(run.err.starts_with("error: ")) << Describe(run);
    EXPECT_TRUE(Contains(run.err, instance + ", line 10: " + c.named))
        << Describe(run);
    EXPECT_FALSE(fs::exists(out)) << "the output directory was created";
  }
  // At the maximum the instance solves (both arcs unused by the optimum).
  std::string text = base;
  text.replace(text.find(arc4), arc4.size(), "0 3 1e12 0\n");
  text.replace(text.find(arc5), arc5.size(), "3 0 1e12 0\n");
  const std::string instance = dir.Write("max.txt", text);
  const RunResult run =
      Coverwalk("solve " + ShellQuote(instance) + " --out " +
                ShellQuote(dir.File("max_out")) + " --mode exact --quiet");
  ASSERT_EQ(run.exit_code, kExitOk) << Describe(run);
  const std::string json = ReadAll(dir.File("max_out") + "/summary.json");
  EXPECT_EQ(JsonField(json, "exact", "status"), "optimal") << json;
  EXPECT_EQ(JsonNumber(json, "exact", "cost"), 4.0) << json;
}

}  // namespace
