// End-to-end tests of `coverwalk plan`: run the executable on the fastest
// configs (cubes, sphere) and on a bare mesh file, and check the output
// folder against the plan contract (plan_command.h): every file, the
// summary's keys and verdicts, the walk files, the exports, determinism, and
// that bad input exits 2 without leaving a summary.json.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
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
using coverwalk::test::JsonKeys;
using coverwalk::test::ParseJsonOrFail;
using coverwalk::test::TempDir;

namespace fs = std::filesystem;

// `coverwalk plan <input> --out <dir> --no-figures --quiet <extra>`.
RunResult Plan(const std::string& input, const fs::path& dir,
               const std::string& extra = "") {
  return Coverwalk("plan " + input + " --out " + ShellQuote(dir.string()) +
                   " --no-figures --quiet " + extra);
}

// The value at a dotted key path of the summary's text, e.g.
// "exact.verification.verified", as compact JSON: a number, true/false/null
// or a quoted string; "<missing PATH>" when absent.
std::string JsonField(const std::string& json, const std::string& path) {
  const nlohmann::ordered_json doc = ParseJsonOrFail(json);
  const nlohmann::ordered_json* v = JsonAt(doc, path);
  return v == nullptr ? "<missing " + path + ">" : v->dump();
}

double JsonNumber(const std::string& json, const std::string& path) {
  const nlohmann::ordered_json doc = ParseJsonOrFail(json);
  const nlohmann::ordered_json* v = JsonAt(doc, path);
  if (v == nullptr || !v->is_number()) {
    ADD_FAILURE() << path << " is not a number: "
                  << (v == nullptr ? "missing" : v->dump());
    return 0.0;
  }
  return v->get<double>();
}

// Data lines of a CSV file (all lines but the header).
long CsvRows(const fs::path& path) {
  std::istringstream lines(ReadAll(path));
  std::string line;
  long rows = -1;
  while (std::getline(lines, line)) {
    if (!line.empty()) ++rows;
  }
  return rows;
}

// The count of "element <name> N" in a PLY header (-1 when absent).
long PlyElementCount(const std::string& ply, const std::string& name) {
  std::istringstream lines(ply);
  std::string line;
  while (std::getline(lines, line) && line != "end_header") {
    std::istringstream words(line);
    std::string element, element_name;
    long count = -1;
    if (words >> element >> element_name >> count && element == "element" &&
        element_name == name) {
      return count;
    }
  }
  return -1;
}

// Lines after end_header.
long PlyBodyLines(const std::string& ply) {
  const size_t at = ply.find("end_header\n");
  if (at == std::string::npos) return -1;
  std::istringstream lines(ply.substr(at + 11));
  std::string line;
  long count = 0;
  while (std::getline(lines, line)) ++count;
  return count;
}

const char* const kContractFiles[] = {
    "summary.json",      "graph.cwg",           "walk.csv",
    "walk_approx.csv",   "walk_exact.csv",      "walk_arcs.csv",
    "coverage.csv",      "structure_nodes.csv", "roadmap_nodes.csv",
    "roadmap_edges.csv", "structure.ply",       "mesh.obj",
    "roadmap.ply",       "walk_exact.ply",      "walk_approx.ply",
    "config.yaml"};

TEST(PlanCli, WritesEveryContractFileAndAVerifiedSummary) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "cubes";
  const RunResult run = Plan(SourcePath("configs/cubes.yaml"), dir);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  for (const char* name : kContractFiles) {
    EXPECT_TRUE(fs::is_regular_file(dir / name)) << name;
  }
  EXPECT_TRUE(Contains(run.out, "roadmap (complete)")) << run.out;
  EXPECT_TRUE(Contains(run.out, "results in " + dir.string())) << run.out;
  EXPECT_TRUE(Contains(run.out, "figures skipped: --no-figures")) << run.out;

  const std::string json = ReadAll(dir / "summary.json");
  EXPECT_EQ(JsonField(json, "format"), "\"coverwalk-plan-summary\"");
  EXPECT_EQ(JsonField(json, "version"), "1");
  EXPECT_EQ(JsonField(json, "name"), "\"cubes\"");
  EXPECT_EQ(JsonField(json, "seed"), "1");
  EXPECT_EQ(JsonField(json, "structure.nodes"), "84");
  EXPECT_EQ(JsonField(json, "roadmap.status"), "\"complete\"");
  EXPECT_EQ(JsonField(json, "approx.verification.verified"), "true");
  EXPECT_EQ(JsonField(json, "exact.verification.verified"), "true");
  const double approx_cost = JsonNumber(json, "comparison.approx_cost");
  const double exact_cost = JsonNumber(json, "comparison.exact_cost");
  EXPECT_GT(exact_cost, 0.0);
  EXPECT_LE(exact_cost, approx_cost * (1.0 + 1e-9));
  EXPECT_DOUBLE_EQ(JsonNumber(json, "approx.cost"), approx_cost);
  EXPECT_DOUBLE_EQ(JsonNumber(json, "exact.cost"), exact_cost);
  // The keys of the contract, in order.
  EXPECT_EQ(JsonKeys(ParseJsonOrFail(json)),
            (std::vector<std::string>{"format", "version", "name", "config",
                                      "status", "seed", "overrides",
                                      "structure", "roadmap", "approx", "exact",
                                      "comparison", "seconds", "files"}));

  // walk.csv is the exact walk: a depot row plus one row per step.
  const long exact_steps =
      static_cast<long>(JsonNumber(json, "exact.steps_in_path"));
  const long approx_steps =
      static_cast<long>(JsonNumber(json, "approx.steps_in_path"));
  EXPECT_EQ(CsvRows(dir / "walk.csv"), exact_steps + 1);
  EXPECT_EQ(ReadAll(dir / "walk.csv"), ReadAll(dir / "walk_exact.csv"));
  EXPECT_EQ(CsvRows(dir / "walk_approx.csv"), approx_steps + 1);
  // walk_arcs.csv: both walks; the approximate one has connecting arcs
  // exactly when it has more steps than its subtours.
  EXPECT_EQ(CsvRows(dir / "walk_arcs.csv"), approx_steps + exact_steps);
  const std::string arcs = ReadAll(dir / "walk_arcs.csv");
  EXPECT_EQ(arcs.rfind("mode,step,arc,tail,head,kind\n", 0), 0u);
  const long approx_subtour_steps =
      static_cast<long>(JsonNumber(json, "approx.steps_in_subtours"));
  EXPECT_EQ(Contains(arcs, ",connecting\n"),
            approx_subtour_steps < approx_steps)
      << arcs;
  // The arcs marked connecting are Algorithm 5's paths: their costs (from
  // roadmap_edges.csv) add up to the summary's connecting_cost.
  std::vector<double> arc_cost;
  {
    std::istringstream edge_lines(ReadAll(dir / "roadmap_edges.csv"));
    std::string edge_line;
    std::getline(edge_lines, edge_line);  // header
    while (std::getline(edge_lines, edge_line)) {
      arc_cost.push_back(std::stod(edge_line.substr(edge_line.rfind(',') + 1)));
    }
  }
  double connecting_cost = 0.0;
  {
    std::istringstream lines(arcs);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.rfind("approx,", 0) != 0 || !Contains(line, ",connecting")) {
        continue;
      }
      std::istringstream fields(line);
      std::string mode, step, arc;
      std::getline(fields, mode, ',');
      std::getline(fields, step, ',');
      std::getline(fields, arc, ',');
      connecting_cost += arc_cost.at(static_cast<size_t>(std::stol(arc)));
    }
  }
  EXPECT_NEAR(connecting_cost, JsonNumber(json, "approx.connecting_cost"),
              1e-6);
  // The exact walk is one connected walk: no connecting arcs.
  std::istringstream arc_lines(arcs);
  std::string arc_line;
  while (std::getline(arc_lines, arc_line)) {
    if (arc_line.rfind("exact,", 0) == 0) {
      EXPECT_TRUE(Contains(arc_line, ",subtour")) << arc_line;
    }
  }
  EXPECT_EQ(CsvRows(dir / "structure_nodes.csv"), 84);
  EXPECT_EQ(CsvRows(dir / "roadmap_nodes.csv"),
            static_cast<long>(JsonNumber(json, "roadmap.graph_nodes")));
  EXPECT_EQ(CsvRows(dir / "roadmap_edges.csv"),
            static_cast<long>(JsonNumber(json, "roadmap.arcs")));
  EXPECT_EQ(ReadAll(dir / "coverage.csv")
                .rfind("seconds,samples,graph_nodes,covered,fraction\n", 0),
            0u);

  // The saved graph and walk pass `coverwalk verify` on their own.
  const RunResult verify =
      Coverwalk("verify " + SourcePath("configs/cubes.yaml") + " --graph " +
                ShellQuote((dir / "graph.cwg").string()) + " --walk " +
                ShellQuote((dir / "walk.csv").string()) + " --quiet");
  EXPECT_EQ(verify.exit_code, 0) << Describe(verify);
}

TEST(PlanCli, PlyFilesDeclareTheirVertexAndEdgeCounts) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "sphere";
  const RunResult run = Plan(SourcePath("configs/sphere.yaml"), dir);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  const std::string json = ReadAll(dir / "summary.json");

  const std::string structure = ReadAll(dir / "structure.ply");
  EXPECT_EQ(structure.rfind("ply\n", 0), 0u);
  EXPECT_EQ(PlyElementCount(structure, "vertex"), 482);
  EXPECT_EQ(PlyBodyLines(structure), 482);

  const std::string roadmap = ReadAll(dir / "roadmap.ply");
  EXPECT_EQ(roadmap.rfind("ply\n", 0), 0u);
  EXPECT_EQ(PlyElementCount(roadmap, "vertex"),
            static_cast<long>(JsonNumber(json, "roadmap.graph_nodes")));
  EXPECT_EQ(PlyElementCount(roadmap, "edge"),
            static_cast<long>(JsonNumber(json, "roadmap.graph_edges")));
  EXPECT_EQ(PlyBodyLines(roadmap), PlyElementCount(roadmap, "vertex") +
                                       PlyElementCount(roadmap, "edge"));

  for (const char* mode : {"approx", "exact"}) {
    const std::string walk =
        ReadAll(dir / (std::string("walk_") + mode + ".ply"));
    const long steps = static_cast<long>(
        JsonNumber(json, std::string(mode) + ".steps_in_path"));
    EXPECT_EQ(walk.rfind("ply\n", 0), 0u) << mode;
    EXPECT_EQ(PlyElementCount(walk, "vertex"), steps + 1) << mode;
    EXPECT_EQ(PlyElementCount(walk, "edge"), steps) << mode;
  }

  // mesh.obj: the sphere's 482 vertices and 960 triangles, all inspected.
  const std::string obj = ReadAll(dir / "mesh.obj");
  std::istringstream lines(obj);
  std::string line;
  long vertices = 0, faces = 0;
  while (std::getline(lines, line)) {
    vertices += line.rfind("v ", 0) == 0;
    faces += line.rfind("f ", 0) == 0;
  }
  EXPECT_EQ(vertices, 482);
  EXPECT_EQ(faces, 960);
  EXPECT_TRUE(Contains(obj, "\ng inspected\n"));
  EXPECT_FALSE(Contains(obj, "\ng obstacle\n"));
}

TEST(PlanCli, SameConfigAndSeedGiveIdenticalResults) {
  TempDir tmp;
  const fs::path a = tmp.path() / "a";
  const fs::path b = tmp.path() / "b";
  const RunResult run_a =
      Plan(SourcePath("configs/sphere.yaml"), a, "--seed 3 --threads 1");
  const RunResult run_b =
      Plan(SourcePath("configs/sphere.yaml"), b, "--seed 3 --threads 2");
  ASSERT_EQ(run_a.exit_code, 0) << Describe(run_a);
  ASSERT_EQ(run_b.exit_code, 0) << Describe(run_b);
  for (const char* name :
       {"walk.csv", "walk_approx.csv", "walk_arcs.csv", "graph.cwg",
        "roadmap_edges.csv", "structure_nodes.csv", "roadmap.ply"}) {
    EXPECT_EQ(ReadAll(a / name), ReadAll(b / name)) << name;
  }
  const std::string json_a = ReadAll(a / "summary.json");
  const std::string json_b = ReadAll(b / "summary.json");
  EXPECT_EQ(JsonField(json_a, "seed"), "3");
  for (const char* key :
       {"roadmap.graph_nodes", "roadmap.arcs", "roadmap.samples", "approx.cost",
        "approx.steps_in_path", "exact.cost", "exact.bound",
        "exact.steps_in_path", "comparison.saving"}) {
    EXPECT_EQ(JsonField(json_a, key), JsonField(json_b, key)) << key;
  }
}

TEST(PlanCli, SeedPlacesTheCubesUnlessThePartGivesItsOwn) {
  TempDir tmp;
  auto nodes = [&](const std::string& name, const std::string& extra) {
    const fs::path dir = tmp.path() / name;
    const RunResult run = Plan(SourcePath("configs/cubes.yaml"), dir,
                               "--mode approx " + extra);
    EXPECT_EQ(run.exit_code, 0) << Describe(run);
    return ReadAll(dir / "structure_nodes.csv");
  };
  const std::string seed1 = nodes("seed1", "--seed 1");
  const std::string seed2 = nodes("seed2", "--seed 2");
  EXPECT_NE(seed1, seed2);  // new cubes for a new seed
  // A part seed wins over the run's.
  EXPECT_EQ(nodes("own", "--seed 2 --set structure.parts[0].seed=1"), seed1);
}

TEST(PlanCli, BareMeshFilePlansWithDefaults) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "cube";
  const RunResult run = Plan(SourcePath("tests/data/cube_ascii.stl"), dir);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  const std::string json = ReadAll(dir / "summary.json");
  EXPECT_EQ(JsonField(json, "name"), "\"cube_ascii\"");
  EXPECT_EQ(JsonField(json, "exact.verification.verified"), "true");
  EXPECT_EQ(JsonField(json, "structure.parts"), "1");
}

TEST(PlanCli, ModeApproxLeavesTheExactModeOut) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "approx";
  const RunResult run =
      Plan(SourcePath("configs/cubes.yaml"), dir, "--mode approx");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  const std::string json = ReadAll(dir / "summary.json");
  EXPECT_EQ(JsonField(json, "exact"), "<missing exact>") << json;
  EXPECT_EQ(JsonField(json, "approx.verification.verified"), "true");
  EXPECT_EQ(JsonField(json, "comparison.exact_cost"), "null");
  // walk.csv falls back to the approximate walk.
  EXPECT_EQ(ReadAll(dir / "walk.csv"), ReadAll(dir / "walk_approx.csv"));
  EXPECT_FALSE(fs::exists(dir / "walk_exact.csv"));
}

TEST(PlanCli, MissingMeshExitsTwoWithoutSummary) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "missing";
  const RunResult run =
      Plan(ShellQuote((tmp.path() / "nowhere.stl").string()), dir);
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "nowhere.stl")) << run.err;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  EXPECT_FALSE(fs::exists(dir));  // created only once the inputs are good
}

TEST(PlanCli, UnknownOverrideKeyExitsTwo) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "bad_key";
  const RunResult run =
      Plan(SourcePath("configs/cubes.yaml"), dir, "--set bad.key=1");
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "bad")) << run.err;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST(PlanCli, MisspeltOverrideKeyGetsADidYouMean) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "kk";
  const RunResult run =
      Plan(SourcePath("configs/cubes.yaml"), dir, "--set planner.kk=5");
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(
      run.err, "planner.kk: unknown key; did you mean 'k'? (accepted: "))
      << run.err;
  EXPECT_TRUE(Contains(run.err, "[from override 'planner.kk=5']")) << run.err;
  EXPECT_FALSE(fs::exists(dir));
}

TEST(PlanCli, OverrideOnABareMeshIsApplied) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "mesh_set";
  const RunResult run = Plan(SourcePath("tests/data/cube_ascii.stl"), dir,
                             "--set structure.spacing=0.4");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(ReadAll(dir / "config.yaml"), "\n  spacing: 0.4\n"));
  const RunResult bad = Plan(SourcePath("tests/data/cube_ascii.stl"),
                             tmp.path() / "bad", "--set planner.kk=5");
  EXPECT_EQ(bad.exit_code, 2) << Describe(bad);
  EXPECT_TRUE(Contains(bad.err, "did you mean 'k'?")) << bad.err;
}

// `coverwalk <args>` run from `cwd`.
RunResult CoverwalkIn(const fs::path& cwd, const std::string& args) {
  const fs::path before = fs::current_path();
  fs::current_path(cwd);
  RunResult run = Coverwalk(args);
  fs::current_path(before);
  return run;
}

TEST(PlanCli, VerifyOnThePlanFolderReadsItsConfigGraphAndExactWalk) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "cubes";
  ASSERT_EQ(
      Plan(SourcePath("configs/cubes.yaml"), dir, "--seed 2 --set planner.k=8")
          .exit_code,
      0);
  const RunResult run = Coverwalk("verify " + ShellQuote(dir.string()));
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(
      Contains(run.out, "verify: walk " + (dir / "walk_exact.csv").string() +
                            " on graph " + (dir / "graph.cwg").string() +
                            " (config " + (dir / "config.yaml").string() + ")"))
      << Describe(run);
  EXPECT_TRUE(Contains(run.out, "status:                  verified"))
      << Describe(run);
  // An explicit --walk still chooses.
  const RunResult approx =
      Coverwalk("verify " + ShellQuote(dir.string()) + " --walk " +
                ShellQuote((dir / "walk_approx.csv").string()));
  EXPECT_EQ(approx.exit_code, 0) << Describe(approx);
  EXPECT_TRUE(Contains(approx.out, "walk_approx.csv on graph"))
      << Describe(approx);
  // An edited walk in the folder fails.
  std::string csv = ReadAll(dir / "walk_exact.csv");
  csv.replace(csv.find("\n1,") + 1, 2, "7,");
  std::ofstream(dir / "walk_exact.csv") << csv;
  const RunResult edited = Coverwalk("verify " + ShellQuote(dir.string()));
  EXPECT_EQ(edited.exit_code, 3) << Describe(edited);
  EXPECT_TRUE(Contains(edited.out, "step 1: the row's step column says 7"))
      << Describe(edited);
}

TEST(PlanCli, BareMeshPlanIsVerifiedFromItsFolderAnywhere) {
  TempDir tmp;
  // Planned from the source folder with a relative mesh path, verified from
  // elsewhere: config.yaml holds the mesh's absolute path.
  const fs::path dir = tmp.path() / "cube";
  const RunResult plan = CoverwalkIn(
      COVERWALK_SOURCE_DIR,
      "plan tests/data/cube_ascii.stl --out " + ShellQuote(dir.string()) +
          " --no-figures --quiet --set structure.spacing=0.4");
  ASSERT_EQ(plan.exit_code, 0) << Describe(plan);
  const RunResult run = CoverwalkIn(tmp.path(), "verify cube --quiet");
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(run.out.starts_with("verify: verified,")) << Describe(run);
}

TEST(PlanCli, RunningThePlanFoldersConfigRepeatsTheExperiment) {
  TempDir tmp;
  const fs::path first = tmp.path() / "first";
  const fs::path again = tmp.path() / "again";
  ASSERT_EQ(Plan(SourcePath("configs/cubes.yaml"), first,
                 "--seed 4 --set planner.k=7 --set sonar.max_range=9")
                .exit_code,
            0);
  const RunResult run =
      Plan(ShellQuote((first / "config.yaml").string()), again);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  for (const char* name : {"graph.cwg", "walk_exact.csv", "walk_approx.csv",
                           "structure_nodes.csv"}) {
    EXPECT_EQ(ReadAll(first / name), ReadAll(again / name)) << name;
  }
  const std::string json = ReadAll(again / "summary.json");
  EXPECT_EQ(JsonField(json, "seed"), "4");
}

TEST(PlanCli, VerifyOnAFolderWithoutConfigYamlNamesIt) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "old";
  fs::create_directories(dir);
  const RunResult run = Coverwalk("verify " + ShellQuote(dir.string()));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(run.err.starts_with("error: " + dir.string() +
                                  ": a plan folder without config.yaml"))
      << Describe(run);
  EXPECT_TRUE(run.out.empty()) << Describe(run);
}

TEST(PlanCli, StartInsideTheStructureExitsTwoNamingTheStart) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "inside";
  // The sphere's centre: 5 m from every triangle, so the vehicle sphere
  // touches nothing, but it is enclosed.
  const RunResult run = Plan(SourcePath("configs/sphere.yaml"), dir,
                             "--set 'start.position=[0,0,0]'");
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "start.position")) << run.err;
  EXPECT_TRUE(Contains(run.err, "inside the structure")) << run.err;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST(PlanCli, AStartGivingOnlyThePositionPlansTheAutomaticStartsWalk) {
  TempDir tmp;
  const fs::path automatic = tmp.path() / "automatic";
  const fs::path given = tmp.path() / "given";
  const RunResult run_a = Plan(SourcePath("configs/sphere.yaml"), automatic);
  ASSERT_EQ(run_a.exit_code, 0) << Describe(run_a);
  // The automatic start on the sphere: above its top, (0, 0, 6.5).
  ASSERT_TRUE(Contains(run_a.err, "start (0, 0, 6.5)")) << run_a.err;
  const RunResult run_b = Plan(SourcePath("configs/sphere.yaml"), given,
                               "--set 'start.position=[0,0,6.5]'");
  ASSERT_EQ(run_b.exit_code, 0) << Describe(run_b);
  // Same pitch (straight down), same walk.
  EXPECT_EQ(ReadAll(given / "walk.csv"), ReadAll(automatic / "walk.csv"));
  EXPECT_EQ(JsonField(ReadAll(given / "summary.json"), "exact.cost"),
            JsonField(ReadAll(automatic / "summary.json"), "exact.cost"));
}

TEST(PlanCli, StartInCollisionExitsTwoNamingTheStart) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "collision";
  // On the sphere's surface (radius 5 m): the vehicle sphere cuts it.
  const RunResult run = Plan(SourcePath("configs/sphere.yaml"), dir,
                             "--set 'start.position=[5.3,0,0]'");
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "start.position")) << run.err;
  EXPECT_TRUE(Contains(run.err, "in collision")) << run.err;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

}  // namespace

namespace {

TEST(PlanCli, SceneHundredsOfMetresAcrossWarnsAboutUnits) {
  TempDir dir;
  // A 600 m cube (a 1 m mesh scaled as a millimetre mesh read as metres
  // would be), vertices as nodes, budgets small: the run itself is quick.
  const std::string config = dir.Write(
      "big.yaml",
      "structure:\n  spacing: 0\n  parts:\n    - mesh: " +
          std::string(COVERWALK_SOURCE_DIR) +
          "/tests/data/cube_ascii.stl\n      scale: 600\n"
          "planner: {max_samples: 200, view_tries: 0, time_limit: 5}\n");
  const RunResult run = Plan(ShellQuote(config), dir.path() / "out");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "warning: the scene is 600 m across"))
      << run.err;
  EXPECT_TRUE(Contains(run.err, "scale")) << run.err;
  // A paper-sized structure gives no such warning.
  const RunResult cubes =
      Plan(SourcePath("configs/cubes.yaml"), dir.path() / "cubes");
  ASSERT_EQ(cubes.exit_code, 0) << Describe(cubes);
  EXPECT_FALSE(Contains(cubes.err, "warning: the scene")) << cubes.err;
}

}  // namespace

// ------------------------------------------------ the output folder's files

namespace {

// Every file under `dir`, relative, sorted (folders not listed).
std::vector<std::string> FilesUnder(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_directory()) {
      files.push_back(entry.path().lexically_relative(dir).generic_string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The strings of the summary's "files" array, sorted.
std::vector<std::string> SummaryFiles(const std::string& json) {
  const nlohmann::ordered_json doc = ParseJsonOrFail(json);
  const nlohmann::ordered_json* list = JsonAt(doc, "files");
  if (list == nullptr || !list->is_array()) {
    ADD_FAILURE() << "no \"files\" array in\n" << json;
    return {};
  }
  std::vector<std::string> files = list->get<std::vector<std::string>>();
  std::sort(files.begin(), files.end());
  return files;
}

TEST(PlanCliFolder, SummaryListsExactlyTheFilesOfTheRun) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "cubes";
  const RunResult run = Plan(SourcePath("configs/cubes.yaml"), dir);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  const std::vector<std::string> listed =
      SummaryFiles(ReadAll(dir / "summary.json"));
  EXPECT_EQ(listed, FilesUnder(dir));
  for (const char* name : kContractFiles) {
    EXPECT_TRUE(std::find(listed.begin(), listed.end(), name) != listed.end())
        << name;
  }
  // The run's bookkeeping is gone once summary.json is written.
  EXPECT_FALSE(fs::exists(dir / ".coverwalk-run"));
  EXPECT_FALSE(fs::exists(dir / "summary.draft.json"));
}

TEST(PlanCliFolder, ALaterApproxRunRemovesTheEarlierExactWalkAndFigures) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "cubes";
  const RunResult both = Plan(SourcePath("configs/cubes.yaml"), dir);
  ASSERT_EQ(both.exit_code, 0) << Describe(both);
  ASSERT_TRUE(fs::exists(dir / "walk_exact.csv"));
  // Figures as `coverwalk plot DIR` leaves them after a --no-figures run.
  tmp.Write("cubes/figures/walk.png", "an earlier walk\n");
  const RunResult approx =
      Plan(SourcePath("configs/cubes.yaml"), dir, "--mode approx");
  ASSERT_EQ(approx.exit_code, 0) << Describe(approx);
  EXPECT_TRUE(Contains(approx.err, "removed the")) << approx.err;
  EXPECT_FALSE(fs::exists(dir / "walk_exact.csv"));
  EXPECT_FALSE(fs::exists(dir / "walk_exact.ply"));
  EXPECT_FALSE(fs::exists(dir / "figures"));
  EXPECT_TRUE(fs::exists(dir / "walk_approx.csv"));
  EXPECT_EQ(SummaryFiles(ReadAll(dir / "summary.json")), FilesUnder(dir));
}

TEST(PlanCliFolder, AnEarlierSummaryWithoutAFileListStandsForThePlanFiles) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "old";
  // A folder from before summary.json listed its files.
  tmp.Write("old/summary.json",
            "{\"format\": \"coverwalk-plan-summary\", \"version\": 1}\n");
  tmp.Write("old/walk_exact.csv", "step,arc,x,y,z,yaw_deg,pitch_deg,length_m\n");
  tmp.Write("old/figures/walk.png", "stale\n");
  const RunResult run =
      Plan(SourcePath("configs/cubes.yaml"), dir, "--mode approx");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_FALSE(fs::exists(dir / "walk_exact.csv"));
  EXPECT_FALSE(fs::exists(dir / "figures"));
}

TEST(PlanCliFolder, AFolderWithAFileCoverwalkDidNotWriteIsRefused) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "mine";
  tmp.Write("mine/notes.txt", "my notes\n");
  const RunResult run = Plan(SourcePath("configs/cubes.yaml"), dir);
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "error: --out " + dir.string())) << run.err;
  EXPECT_TRUE(Contains(run.err, "notes.txt")) << run.err;
  EXPECT_EQ(FilesUnder(dir), std::vector<std::string>{"notes.txt"});
  EXPECT_EQ(ReadAll(dir / "notes.txt"), "my notes\n");

  // Next to an earlier run's files too: nothing is removed.
  const fs::path run_dir = tmp.path() / "run";
  ASSERT_EQ(Plan(SourcePath("configs/cubes.yaml"), run_dir).exit_code, 0);
  const std::vector<std::string> before = FilesUnder(run_dir);
  tmp.Write("run/figures/my_figure.png", "mine\n");
  const RunResult again = Plan(SourcePath("configs/cubes.yaml"), run_dir);
  EXPECT_EQ(again.exit_code, 2) << Describe(again);
  EXPECT_TRUE(Contains(again.err, "figures/my_figure.png")) << again.err;
  fs::remove(run_dir / "figures" / "my_figure.png");
  EXPECT_EQ(FilesUnder(run_dir), before);
}

TEST(PlanCliFolder, ASweepCellsLogIsKept) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "cell";
  const std::string log =
      "# coverwalk sweep: attempt 2026-01-01 00:00:00: coverwalk plan ...\n";
  tmp.Write("cell/log.txt", log);
  const RunResult run = Plan(SourcePath("configs/cubes.yaml"), dir);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_EQ(ReadAll(dir / "log.txt"), log);
  const std::vector<std::string> listed =
      SummaryFiles(ReadAll(dir / "summary.json"));
  EXPECT_TRUE(std::find(listed.begin(), listed.end(), "log.txt") ==
              listed.end());
}

TEST(PlanCliFolder, ARunKilledWhileDrawingHasNoSummaryAndTheNextCleansUp) {
  TempDir tmp;
  const fs::path dir = tmp.path() / "killed";
  // A "plot script" that kills plan (its parent) while the figures are
  // drawn, after writing one figure.
  const std::string script = tmp.Write(
      "kill_plan.py",
      "import os, signal, sys\n"
      "folder = sys.argv[1]\n"
      "os.makedirs(os.path.join(folder, 'figures'), exist_ok=True)\n"
      "open(os.path.join(folder, 'figures', 'structure.png'), 'w').close()\n"
      "os.kill(os.getppid(), signal.SIGKILL)\n");
  const RunResult killed = Coverwalk(
      "plan " + SourcePath("configs/cubes.yaml") + " --out " +
      ShellQuote(dir.string()) + " --quiet",
      "COVERWALK_PLOT_SCRIPT=" + ShellQuote(script));
  if (killed.exit_code == 0 && Contains(killed.out, "figures skipped")) {
    GTEST_SKIP() << "no Python with matplotlib: " << killed.out;
  }
  ASSERT_NE(killed.exit_code, 0) << Describe(killed);
  // Killed while drawing: the folder does not look finished (a sweep
  // reruns it), and the marker lists what the run wrote.
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  ASSERT_TRUE(fs::exists(dir / ".coverwalk-run"));
  const std::string marker = ReadAll(dir / ".coverwalk-run");
  EXPECT_TRUE(Contains(marker, "\ngraph.cwg\n")) << marker;
  EXPECT_TRUE(Contains(marker, "\nfigures/structure.png\n")) << marker;

  const RunResult rerun = Plan(SourcePath("configs/cubes.yaml"), dir);
  ASSERT_EQ(rerun.exit_code, 0) << Describe(rerun);
  EXPECT_FALSE(fs::exists(dir / "figures"));
  EXPECT_EQ(SummaryFiles(ReadAll(dir / "summary.json")), FilesUnder(dir));
}

// summary.json with every time replaced by "T": every number under a key
// that contains "seconds" (the "seconds" object's included); `replaced`
// counts them.
std::string WithoutTimes(const std::string& json, int* replaced) {
  std::function<void(nlohmann::ordered_json*, bool)> strip =
      [&](nlohmann::ordered_json* v, bool time) {
        if (v->is_object()) {
          for (auto& [key, value] : v->items()) {
            strip(&value, time || key.find("seconds") != std::string::npos);
          }
        } else if (v->is_array()) {
          for (nlohmann::ordered_json& e : *v) strip(&e, time);
        } else if (time && v->is_number()) {
          *v = "T";
          ++*replaced;
        }
      };
  nlohmann::ordered_json doc = ParseJsonOrFail(json);
  strip(&doc, false);
  return doc.dump(2);
}

// coverage.csv without its first column (seconds).
std::string WithoutFirstColumn(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(line.find(',')) + "\n";
  return out;
}

TEST(PlanCli, OneAndTwoThreadsGiveTheSameFolderApartFromTimings) {
  // The whole folder of a plan whose exact search branches (tubes seed 2:
  // Cgl, connectivity and parity cuts, restricted-search runs in the
  // background with two threads): every file byte-identical, summary.json
  // and coverage.csv apart from their times.
  TempDir tmp;
  const fs::path a = tmp.path() / "one";
  const fs::path b = tmp.path() / "two";
  const RunResult run_a =
      Plan(SourcePath("configs/tubes.yaml"), a, "--seed 2 --threads 1");
  const RunResult run_b =
      Plan(SourcePath("configs/tubes.yaml"), b, "--seed 2 --threads 2");
  ASSERT_EQ(run_a.exit_code, 0) << Describe(run_a);
  ASSERT_EQ(run_b.exit_code, 0) << Describe(run_b);
  const std::vector<std::string> files = FilesUnder(a);
  ASSERT_EQ(files, FilesUnder(b));
  EXPECT_GE(files.size(), 14u);
  for (const std::string& f : files) {
    const std::string text_a = ReadAll(a / f);
    const std::string text_b = ReadAll(b / f);
    if (f == "summary.json") {
      int replaced = 0;
      EXPECT_EQ(WithoutTimes(text_a, &replaced),
                WithoutTimes(text_b, &replaced));
      EXPECT_GT(replaced, 0);  // times were replaced
    } else if (f == "coverage.csv") {
      EXPECT_EQ(WithoutFirstColumn(text_a), WithoutFirstColumn(text_b));
    } else {
      EXPECT_EQ(text_a, text_b) << f;
    }
  }
  EXPECT_EQ(JsonField(ReadAll(a / "summary.json"), "exact.status"),
            "\"optimal\"");
}

// ------------------------------------------------- interrupts and SIGKILL

// Starts `coverwalk <args>` with stdout and stderr to files; returns its pid.
pid_t StartCoverwalk(const std::vector<std::string>& args,
                     const fs::path& out, const fs::path& err) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    std::vector<std::string> text = {COVERWALK_BINARY};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(COVERWALK_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

// Waits up to `seconds` for `pid`; true and its status when it ended.
bool WaitFor(pid_t pid, double seconds, int* status) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (waitpid(pid, status, WNOHANG) == pid) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(PlanInterrupt, SigintInTheExactSearchWritesAVerifiedWalkAndExits5) {
  // The ship stern's exact search runs for the whole 120 s limit: SIGINT
  // once it has started must end it at the next safe point. One thread:
  // with two (restricted-search runs in the background) one CI run on a
  // heavily loaded machine did not stop within 60 s; not reproduced yet
  // (README "Known shortfalls").
  TempDir tmp;
  const fs::path dir = tmp.path() / "stopped";
  const pid_t pid = StartCoverwalk(
      {"plan", std::string(COVERWALK_SOURCE_DIR) + "/configs/ship_stern.yaml",
       "--out", dir.string(), "--mode", "exact", "--no-figures", "--threads",
       "1", "--set", "solver.time_limit=120"},
      tmp.path() / "out.txt", tmp.path() / "err.txt");
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool ended = false;
  while (!Contains(ReadAll(tmp.path() / "err.txt"), "[exact] heuristic") &&
         std::chrono::steady_clock::now() < deadline) {
    if ((ended = waitpid(pid, &status, WNOHANG) == pid)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(ended) << "plan ended before its exact search:\n"
                      << ReadAll(tmp.path() / "err.txt");
  kill(pid, SIGINT);
  const auto signalled = std::chrono::steady_clock::now();
  ended = WaitFor(pid, 60.0, &status);
  if (!ended) kill(pid, SIGKILL);
  ASSERT_TRUE(ended) << "plan did not stop within 60 s of SIGINT";
  const double seconds = std::chrono::duration<double>(
                             std::chrono::steady_clock::now() - signalled)
                             .count();
  const std::string out = ReadAll(tmp.path() / "out.txt");
  const std::string err = ReadAll(tmp.path() / "err.txt");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 5)
      << "status " << status << "\n" << out << err;
  // Stopped at a safe point well before the limit, with the line that says
  // how to stop at once.
  EXPECT_LT(seconds, 30.0);
  EXPECT_TRUE(Contains(err, "SIGINT: stopping at the next safe point")) << err;
  EXPECT_TRUE(Contains(out, "interrupted by SIGINT")) << out;
  EXPECT_TRUE(Contains(out, "figures skipped: interrupted")) << out;
  const std::string summary = ReadAll(dir / "summary.json");
  EXPECT_EQ(JsonField(summary, "status"), "\"interrupted\"");
  EXPECT_EQ(JsonField(summary, "stopped_by"), "\"SIGINT\"");
  EXPECT_EQ(JsonField(summary, "exact.status"), "\"feasible\"");
  EXPECT_EQ(JsonField(summary, "exact.search.status"), "\"interrupted\"");
  EXPECT_EQ(SummaryFiles(summary), FilesUnder(dir));
  // The walk it kept is a verified covering walk with a bound below it.
  const RunResult verify = Coverwalk("verify " + ShellQuote(dir.string()));
  EXPECT_EQ(verify.exit_code, 0) << Describe(verify);
  const double cost = std::stod(JsonField(summary, "exact.cost"));
  const double bound = std::stod(JsonField(summary, "exact.bound"));
  EXPECT_LT(bound, cost);
}

TEST(PlanInterrupt, SigkillAtRandomPointsLeavesNoFolderThatLooksComplete) {
  // Eight runs of the cubes plan (figures included) killed at seeded random
  // times over a whole run's duration: each folder either has summary.json
  // and every file it lists, or no summary.json.
  TempDir tmp;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult whole = Coverwalk("plan " + SourcePath("configs/cubes.yaml") +
                                    " --out " +
                                    ShellQuote((tmp.path() / "whole").string()) +
                                    " --quiet");
  ASSERT_EQ(whole.exit_code, 0) << Describe(whole);
  const double full = std::chrono::duration<double>(
                          std::chrono::steady_clock::now() - t0)
                          .count();
  std::mt19937_64 rng(20261218);
  int complete = 0, unfinished = 0, killed_running = 0;
  for (int run = 0; run < 8; ++run) {
    const fs::path dir = tmp.path() / ("killed_" + std::to_string(run));
    const double at =
        std::uniform_real_distribution<double>(0.0, full)(rng);
    const pid_t pid = StartCoverwalk(
        {"plan", std::string(COVERWALK_SOURCE_DIR) + "/configs/cubes.yaml",
         "--out", dir.string(), "--quiet"},
        tmp.path() / "out.txt", tmp.path() / "err.txt");
    int status = 0;
    const bool ended = WaitFor(pid, at, &status);
    if (!ended) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
    }
    SCOPED_TRACE("run " + std::to_string(run) + " killed at " +
                 std::to_string(at) + " s");
    if (ended) {
      EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
          << "status " << status << ": " << ReadAll(tmp.path() / "err.txt");
    } else {
      killed_running += fs::exists(dir / "graph.cwg") ? 1 : 0;
    }
    if (fs::exists(dir / "summary.json")) {
      ++complete;
      const std::string summary = ReadAll(dir / "summary.json");
      EXPECT_EQ(JsonField(summary, "status"), "\"complete\"");
      for (const std::string& f : SummaryFiles(summary)) {
        EXPECT_TRUE(fs::exists(dir / f)) << f << " listed but missing";
        EXPECT_GT(fs::file_size(dir / f), 0u) << f;
      }
    } else {
      ++unfinished;
    }
  }
  // Not vacuous: some kills came before summary.json, some of them after
  // the result files had started (graph.cwg is the first).
  EXPECT_GT(unfinished, 0);
  EXPECT_GT(killed_running, 0);
}

}  // namespace

TEST(PlanCliFolder, AViewerThatViewWroteAfterTheRunIsAnEarlierRunsFile) {
  // `coverwalk view DIR` adds viewer.html to a finished folder, which the
  // summary does not list: the next run removes it like plot's figures.
  TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  ASSERT_EQ(
      Plan(SourcePath("configs/cubes.yaml"), dir, "--no-figures").exit_code, 0);
  ASSERT_FALSE(fs::exists(dir / "viewer.html"));
  const RunResult view = Coverwalk("view " + dir.string());
  ASSERT_EQ(view.exit_code, 0) << Describe(view);
  ASSERT_TRUE(fs::exists(dir / "viewer.html"));
  const RunResult again =
      Plan(SourcePath("configs/cubes.yaml"), dir, "--no-figures");
  ASSERT_EQ(again.exit_code, 0) << Describe(again);
  EXPECT_FALSE(fs::exists(dir / "viewer.html"));
  EXPECT_EQ(SummaryFiles(ReadAll(dir / "summary.json")), FilesUnder(dir));
}

TEST(PlanCliFolder, TheViewerIsWrittenAndListedUnlessNoFigures) {
  TempDir tmp;
  const fs::path with = tmp.path() / "with";
  const RunResult run =
      Plan(SourcePath("configs/cubes.yaml"), with, "--no-figures --view");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "viewer in " + (with / "viewer.html").string()))
      << run.out;
  const std::vector<std::string> listed =
      SummaryFiles(ReadAll(with / "summary.json"));
  EXPECT_TRUE(std::find(listed.begin(), listed.end(), "viewer.html") !=
              listed.end());
  const fs::path without = tmp.path() / "without";
  const RunResult none =
      Plan(SourcePath("configs/cubes.yaml"), without, "--no-figures");
  ASSERT_EQ(none.exit_code, 0) << Describe(none);
  EXPECT_TRUE(Contains(none.out, "viewer skipped: --no-figures")) << none.out;
  EXPECT_FALSE(fs::exists(without / "viewer.html"));
}
