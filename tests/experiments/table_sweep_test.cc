// The reports built from plan runs: the summary.json reader, `coverwalk
// table` on summaries made up here, and `coverwalk sweep` (cell order,
// validation before running and at --list, reports from the cells' files, a
// failing cell, shard folders merged, children that die with the sweep,
// resume after SIGKILL, shards + merge). The end-to-end sweep tests run the
// real `plan` on configs/cubes.yaml and are skipped while the binary has no
// `plan` verb.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "experiments/json_files.h"
#include "experiments/plan_summary.h"
#include "experiments/sweep_command.h"
#include "experiments/table_command.h"
#include "tests/experiments/cli_support.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using coverwalk::test::Coverwalk;
using coverwalk::test::Describe;
using coverwalk::test::ReadAll;
using coverwalk::test::RunResult;
using coverwalk::test::ShellQuote;
using coverwalk::test::SourcePath;

using test::Contains;
using test::ErrorOf;
using test::TempDir;
namespace fs = std::filesystem;

// ----------------------------------------------------------------- helpers

std::string Source(const std::string& relative) {
  return std::string(COVERWALK_SOURCE_DIR) + "/" + relative;
}

bool BinaryHasPlan() {
  static const bool has_plan = Coverwalk("plan --help").exit_code == 0;
  return has_plan;
}

// A summary.json in the plan contract's layout with the figures given.
struct FakeRun {
  std::string name = "sphere";
  int seed = 1;
  int nodes = 482;
  int triangles = 960;
  int graph_nodes = 30;
  int graph_edges = 200;
  std::optional<double> t95 = 0.5;  // nullopt: null (never reached)
  std::optional<double> t100 = 1.5;
  double approx_cost = 100;
  double exact_cost = 90;
  double exact_gap = 0;
  int steps_sub = 20;
  int steps_path = 25;
  double total = 3;
  std::vector<std::string> overrides;  // "key=value", as plan's --set
};

nlohmann::ordered_json SummaryDocument(const FakeRun& r) {
  using Json = nlohmann::ordered_json;
  auto number_or_null = [](std::optional<double> v) {
    return v ? Json(*v) : Json(nullptr);
  };
  Json j;
  j["format"] = "coverwalk-plan-summary";
  j["version"] = 1;
  j["name"] = r.name;
  j["config"] = "configs/" + r.name + ".yaml";
  j["seed"] = r.seed;
  j["overrides"] = r.overrides;
  j["structure"] = {
      {"nodes", r.nodes}, {"triangles", r.triangles}, {"parts", 1}};
  j["roadmap"] = {{"status", "complete"},
                  {"graph_nodes", r.graph_nodes},
                  {"graph_edges", r.graph_edges},
                  {"arcs", 2 * r.graph_edges},
                  {"seconds_to_95", number_or_null(r.t95)},
                  {"seconds_to_100", number_or_null(r.t100)},
                  {"seconds", 2.0},
                  {"coverage", 1.0},
                  {"unobservable", Json::array()},
                  {"samples", 50},
                  {"view_searches", 3}};
  j["approx"] = {
      {"mode", "approx"},
      {"status", "optimal"},
      {"cost", r.approx_cost},
      {"gap", 0.0},
      {"steps_in_subtours", r.steps_sub},
      {"steps_in_path", r.steps_path},
      {"seconds", 0.5},
      {"presolve", {{"seconds", 0.1}}},
      {"search", {{"seconds", 0.3}}},
      {"verification", {{"verified", true}, {"problems", Json::array()}}}};
  j["exact"] = {{"mode", "exact"},      {"status", "optimal"},
                {"cost", r.exact_cost}, {"gap", r.exact_gap},
                {"steps_in_path", 30},  {"seconds", 1.25}};
  j["comparison"] = {{"approx_cost", r.approx_cost},
                     {"exact_cost", r.exact_cost},
                     {"exact_bound", r.exact_cost},
                     {"exact_gap", r.exact_gap},
                     {"saving", 1 - r.exact_cost / r.approx_cost}};
  j["seconds"] = {{"scene", 0.1},  {"roadmap", 2.0}, {"approx", 0.5},
                  {"exact", 1.25}, {"verify", 0.1},  {"total", r.total}};
  return j;
}

std::string SummaryJson(const FakeRun& r) {
  return JsonText(SummaryDocument(r));
}

// The CSV row of `csv` whose first fields are `prefix` (e.g.
// "sphere,Sphere,3,graph_nodes,").
std::string RowStartingWith(const std::string& csv, const std::string& prefix) {
  std::istringstream lines(csv);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind(prefix, 0) == 0) return line;
  }
  return "";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

// results.csv as rows of column -> value.
std::vector<std::map<std::string, std::string>> ReadCsv(const fs::path& path) {
  std::istringstream lines(ReadAll(path));
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(lines, line)) {
    const std::vector<std::string> fields = SplitCsvLine(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < fields.size(); ++i) {
      row[header[i]] = fields[i];
    }
    rows.push_back(row);
  }
  return rows;
}

size_t CountOccurrences(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos;
       at = text.find(part, at + 1)) {
    ++n;
  }
  return n;
}

// A sweep file over configs/cubes.yaml in `dir`.
std::string WriteSweep(const TempDir& dir, const std::string& parameters,
                       const std::string& name = "sweep.yaml") {
  return dir.Write(name, "config: " + Source("configs/cubes.yaml") +
                             "\nparameters:\n" + parameters +
                             "plan_args: [--no-figures, --quiet]\n");
}

// ------------------------------------------------------------ plan summary

TEST(PlanSummary, ReadsAFolderOrItsSummaryFile) {
  TempDir dir;
  FakeRun r;
  r.t100 = std::nullopt;
  dir.Write("run/summary.json", SummaryJson(r));
  for (const std::string& path :
       {dir.File("run"), dir.File("run/summary.json")}) {
    const PlanSummary s = ReadPlanSummary(path);
    EXPECT_EQ(s.name, "sphere");
    EXPECT_EQ(s.seed, 1);
    EXPECT_EQ(s.structure_nodes, 482);
    EXPECT_EQ(s.graph_edges, 200);
    EXPECT_EQ(s.seconds_to_95, 0.5);
    EXPECT_FALSE(s.seconds_to_100.has_value());
    EXPECT_EQ(s.approx.steps_in_path, 25);
    EXPECT_EQ(s.approx.search_seconds, 0.3);
    EXPECT_EQ(s.exact.status, "optimal");
    EXPECT_EQ(s.exact_cost, 90);
    EXPECT_EQ(s.total_seconds, 3);
    EXPECT_EQ(s.approx.verified, true);
  }
}

TEST(PlanSummary, ErrorsNameThePathAndWhatIsWrong) {
  TempDir dir;
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadPlanSummary(dir.File("nowhere")); }),
                       dir.File("nowhere") + ": no such file or folder"));
  fs::create_directories(dir.path() / "unfinished");
  EXPECT_TRUE(
      Contains(ErrorOf([&] { ReadPlanSummary(dir.File("unfinished")); }),
               "no summary.json in this folder"));
  const std::string other = dir.Write("other.json", "{\"format\": \"x\"}");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadPlanSummary(other); }),
                       other + ": not a plan summary"));
  const std::string array = dir.Write("array.json", "[1]");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadPlanSummary(array); }),
                       array + ": not a plan summary"));
  const std::string broken = dir.Write("broken.json", "{\"format\": ");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadPlanSummary(broken); }),
                       broken + ": line 1, column 12"));
  nlohmann::ordered_json no_nodes = SummaryDocument(FakeRun{});
  no_nodes["roadmap"].erase("graph_nodes");
  const std::string missing = dir.Write("missing.json", JsonText(no_nodes));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadPlanSummary(missing); }),
                       missing + ": roadmap.graph_nodes: missing key"));
  nlohmann::ordered_json v2 = SummaryDocument(FakeRun{});
  v2["version"] = 2;
  const std::string version = dir.Write("v2.json", JsonText(v2));
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadPlanSummary(version); }),
                       "version 2 is not supported"));
}

TEST(PlanSummary, WrongTypesAreErrorsNamingTheKeyPathAndTheTypes) {
  auto error = [](const std::function<void(nlohmann::ordered_json*)>& change) {
    nlohmann::ordered_json doc = SummaryDocument(FakeRun{});
    change(&doc);
    return ErrorOf([&] { ParsePlanSummary(JsonText(doc), "s.json"); });
  };
  EXPECT_EQ(error([](auto* d) { (*d)["roadmap"]["graph_nodes"] = "30"; }),
            "s.json: roadmap.graph_nodes: expected a number, got a string");
  EXPECT_EQ(error([](auto* d) { (*d)["roadmap"]["arcs"] = true; }),
            "s.json: roadmap.arcs: expected a number or null, got a bool");
  EXPECT_EQ(
      error([](auto* d) { (*d)["approx"]["verification"]["verified"] = 1; }),
      "s.json: approx.verification.verified: expected true, false or "
      "null, got a number");
  EXPECT_EQ(
      error([](auto* d) { (*d)["exact"] = nlohmann::ordered_json::array(); }),
      "s.json: exact: expected an object, got an array");
  EXPECT_EQ(error([](auto* d) {
              (*d)["overrides"] = {"planner.k=5", 5};
            }),
            "s.json: overrides: expected an array of strings");
  EXPECT_EQ(error([](auto* d) { (*d)["seed"] = 1.5; }),
            "s.json: seed: expected a non-negative integer");
  EXPECT_EQ(error([](auto* d) { (*d)["format"] = 1; }),
            "s.json: not a plan summary (\"format\" is a number, expected "
            "\"coverwalk-plan-summary\")");
  // A key written twice is a JSON error, placed.
  std::string text = SummaryJson(FakeRun{});
  text.insert(text.find("\"seed\""), "\"seed\": 2,\n  ");
  EXPECT_TRUE(Contains(ErrorOf([&] { ParsePlanSummary(text, "s.json"); }),
                       "s.json: line 7, column 3: key \"seed\" appears twice"))
      << text;
}

TEST(PlanSummary, MedianIsTheMiddleOrTheMeanOfTheTwoMiddles) {
  EXPECT_FALSE(Median({}).has_value());
  EXPECT_EQ(Median({3}), 3);
  EXPECT_EQ(Median({5, 1, 3}), 3);
  EXPECT_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvNumber(0.1), "0.1");
  EXPECT_EQ(CsvNumber(std::nullopt), "");
}

// ------------------------------------------------------------------- table

// Three sphere runs and one cubes run.
std::vector<PlanSummary> TableRuns() {
  std::vector<PlanSummary> runs;
  const int graph_nodes[] = {40, 30, 34};
  const std::optional<double> t100[] = {1.0, std::nullopt, 3.0};
  for (int k = 0; k < 3; ++k) {
    FakeRun r;
    r.seed = k + 1;
    r.graph_nodes = graph_nodes[k];
    r.t100 = t100[k];
    r.approx_cost = 100 + 10 * k;  // 100, 110, 120
    runs.push_back(
        ParsePlanSummary(SummaryJson(r), "sphere" + std::to_string(k)));
  }
  FakeRun c;
  c.name = "cubes";
  c.nodes = 84;
  c.triangles = 144;
  runs.push_back(ParsePlanSummary(SummaryJson(c), "cubes"));
  return runs;
}

TEST(Table, MapsOurStructuresToThePapersColumns) {
  EXPECT_EQ(PaperStructureName("propeller"), "Propeller");
  EXPECT_EQ(PaperStructureName("sphere"), "Sphere");
  EXPECT_EQ(PaperStructureName("tubes"), "Tubes");
  EXPECT_EQ(PaperStructureName("ship_stern"), "Ship");
  EXPECT_FALSE(PaperStructureName("cubes").has_value());
}

TEST(Table, CsvHasMediansOverSeedsAndThePapersNumbers) {
  const std::string csv = FormatPlanTable(TableRuns(), TableFormat::kCsv);
  EXPECT_TRUE(Contains(csv,
                       "structure,paper_structure,runs,figure,unit,ours,"
                       "known,paper,ratio_to_paper\n"));
  EXPECT_EQ(RowStartingWith(csv, "sphere,Sphere,3,graph_nodes,"),
            "sphere,Sphere,3,graph_nodes,count,34,3,785,");
  EXPECT_EQ(RowStartingWith(csv, "sphere,Sphere,3,structure_nodes,"),
            "sphere,Sphere,3,structure_nodes,count,482,3,482,");
  // One run never reached 100%: the median of the two that did. Times and
  // lengths also give ours / paper (2 / 108).
  EXPECT_EQ(RowStartingWith(csv, "sphere,Sphere,3,seconds_to_100,"),
            "sphere,Sphere,3,seconds_to_100,s,2,2,108,0.018518518518518517");
  EXPECT_EQ(RowStartingWith(csv, "sphere,Sphere,3,approx_cost,"),
            "sphere,Sphere,3,approx_cost,m,110,3,1779,0.061832490163012926");
  EXPECT_EQ(RowStartingWith(csv, "sphere,Sphere,3,ip_seconds,"),
            "sphere,Sphere,3,ip_seconds,s,0.3,3,110,0.002727272727272727");
  EXPECT_EQ(RowStartingWith(csv, "sphere,Sphere,3,steps_in_path,"),
            "sphere,Sphere,3,steps_in_path,count,25,3,352,");
  EXPECT_EQ(RowStartingWith(csv, "sphere,Sphere,3,exact_cost,"),
            "sphere,Sphere,3,exact_cost,m,90,3,,");
  // No paper column for cubes; the paper's structures come first.
  EXPECT_EQ(RowStartingWith(csv, "cubes,,1,structure_nodes,"),
            "cubes,,1,structure_nodes,count,84,1,,");
  EXPECT_LT(csv.find("sphere,"), csv.find("cubes,"));
}

TEST(Table, MarkdownPutsThePaperBesideOurs) {
  const std::string md = FormatPlanTable(TableRuns(), TableFormat::kMarkdown);
  EXPECT_TRUE(Contains(md,
                       "| | sphere (ours, 3 runs) | Sphere (paper) | ratio | "
                       "cubes (ours, 1 run) |\n|---|---:|---:|---:|---:|\n"))
      << md;
  EXPECT_TRUE(Contains(md, "| Graph nodes | 34 | 785 | - | 30 |\n")) << md;
  EXPECT_TRUE(
      Contains(md, "| 100% coverage time [s] | 2 (2/3) | 108 | 0.0185 | 1.5 |\n"))
      << md;
  EXPECT_TRUE(Contains(md,
                       "| Length of inspection path, exact [m] | 90.0 | - "
                       "| - | 90.0 |\n"))
      << md;
  EXPECT_TRUE(Contains(md, "| Exact gap | 0.00% | - | - | 0.00% |\n")) << md;
}

TEST(TableCli, ARunNamedTwiceCountsOnceAndStderrSaysWhichWasDropped) {
  TempDir dir;
  FakeRun r;
  dir.Write("a/summary.json", SummaryJson(r));
  const RunResult md =
      Coverwalk("table " + ShellQuote(dir.File("a")) + " " +
                ShellQuote(dir.File("a/summary.json")));
  ASSERT_EQ(md.exit_code, 0) << Describe(md);
  EXPECT_TRUE(Contains(md.out, "(ours, 1 run)")) << md.out;
  EXPECT_TRUE(Contains(md.err, "table: dropped " + dir.File("a/summary.json") +
                                   ": the same run as " + dir.File("a")))
      << Describe(md);
  // Two different runs: nothing dropped, nothing said.
  r.seed = 2;
  dir.Write("b/summary.json", SummaryJson(r));
  const RunResult two = Coverwalk("table " + ShellQuote(dir.File("a")) + " " +
                                  ShellQuote(dir.File("b")));
  ASSERT_EQ(two.exit_code, 0) << Describe(two);
  EXPECT_TRUE(Contains(two.out, "(ours, 2 runs)")) << two.out;
  EXPECT_EQ(two.err, "");
}

TEST(Table, RunsOfOneStructureWithOtherParametersAreOtherGroups) {
  std::vector<PlanSummary> runs;
  auto add = [&](int seed, int graph_nodes,
                 std::vector<std::string> overrides) {
    FakeRun r;
    r.seed = seed;
    r.graph_nodes = graph_nodes;
    r.overrides = std::move(overrides);
    runs.push_back(ParsePlanSummary(SummaryJson(r),
                                    "run" + std::to_string(runs.size())));
  };
  // solver.lp is the same everywhere and seed is the replicate: neither
  // splits a group. planner.k does; a run that does not set it is
  // "(config)".
  add(1, 30, {"planner.k=5", "solver.lp=clp"});
  add(2, 40, {"planner.k=5", "solver.lp=clp", "seed=2"});
  add(1, 50, {"planner.k=10", "solver.lp=clp"});
  add(3, 36, {"planner.k=5", "solver.lp=clp"});
  add(1, 70, {"solver.lp=clp"});
  const std::string csv = FormatPlanTable(runs, TableFormat::kCsv);
  EXPECT_EQ(RowStartingWith(csv, "sphere [planner.k=5],Sphere,3,graph_nodes,"),
            "sphere [planner.k=5],Sphere,3,graph_nodes,count,36,3,785,")
      << csv;
  EXPECT_EQ(RowStartingWith(csv, "sphere [planner.k=10],Sphere,1,graph_nodes,"),
            "sphere [planner.k=10],Sphere,1,graph_nodes,count,50,1,785,")
      << csv;
  EXPECT_EQ(
      RowStartingWith(csv, "sphere [planner.k=(config)],Sphere,1,graph_nodes,"),
      "sphere [planner.k=(config)],Sphere,1,graph_nodes,count,70,1,785,")
      << csv;
  // A name's groups in the order of their first run.
  EXPECT_LT(csv.find("sphere [planner.k=5]"), csv.find("sphere [planner.k=10]"));
  const std::string md = FormatPlanTable(runs, TableFormat::kMarkdown);
  EXPECT_TRUE(Contains(md,
                       "| | sphere [planner.k=5] (ours, 3 runs) | Sphere "
                       "(paper) | ratio | sphere [planner.k=10] (ours, 1 run) "
                       "| Sphere (paper) | ratio |"))
      << md;
  // Runs that differ in their seeds only are one group, named plainly.
  runs.pop_back();
  runs.erase(runs.begin() + 2);
  const std::string one = FormatPlanTable(runs, TableFormat::kCsv);
  EXPECT_EQ(RowStartingWith(one, "sphere,Sphere,3,graph_nodes,"),
            "sphere,Sphere,3,graph_nodes,count,36,3,785,")
      << one;
}

TEST(TableCli, WritesCsvToAFileAndMarkdownToStdout) {
  TempDir dir;
  FakeRun r;
  dir.Write("a/summary.json", SummaryJson(r));
  r.seed = 2;
  r.graph_nodes = 50;
  dir.Write("b/summary.json", SummaryJson(r));
  const RunResult md = Coverwalk("table " + ShellQuote(dir.File("a")) + " " +
                                 ShellQuote(dir.File("b/summary.json")));
  ASSERT_EQ(md.exit_code, 0) << Describe(md);
  EXPECT_TRUE(Contains(md.out, "| Graph nodes | 40 | 785 | - |")) << md.out;
  const RunResult csv =
      Coverwalk("table " + ShellQuote(dir.File("a")) + " " + ShellQuote(dir.File("b")) +
                " --format csv --out " + ShellQuote(dir.File("t.csv")));
  ASSERT_EQ(csv.exit_code, 0) << Describe(csv);
  EXPECT_EQ(csv.out, "");
  EXPECT_EQ(RowStartingWith(ReadAll(dir.File("t.csv")),
                            "sphere,Sphere,2,graph_edges,"),
            "sphere,Sphere,2,graph_edges,count,200,2,6014,");
}

TEST(TableCli, BadPathOrNonSummaryExitsWith2NamingIt) {
  TempDir dir;
  dir.Write("a/summary.json", SummaryJson(FakeRun{}));
  const std::string other = dir.Write("other.json", "{\"x\": 1}");
  for (const std::string& bad : {dir.File("missing"), other}) {
    const RunResult run =
        Coverwalk("table " + ShellQuote(dir.File("a")) + " " + ShellQuote(bad));
    EXPECT_EQ(run.exit_code, 2) << Describe(run);
    EXPECT_TRUE(Contains(run.err, "error: " + bad)) << Describe(run);
    EXPECT_EQ(run.out, "");
  }
  const RunResult format =
      Coverwalk("table " + ShellQuote(dir.File("a")) + " --format html");
  EXPECT_EQ(format.exit_code, 2) << Describe(format);
  EXPECT_TRUE(Contains(format.err, "html")) << Describe(format);
}

// ------------------------------------------------------------------- sweep

TEST(Sweep, CellsAreTheProductWithTheLastKeyFastest) {
  TempDir dir;
  const std::string file =
      WriteSweep(dir, "  seed: [1, 2]\n  planner.k: [5, 10]\n");
  const SweepSpec spec = ReadSweepSpec(file);
  EXPECT_EQ(spec.config_path, Source("configs/cubes.yaml"));
  const std::vector<SweepCell> cells = SweepCells(spec);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(PlanArguments(spec, cells[1], "D"),
            (std::vector<std::string>{"plan", spec.config_path, "--out", "D",
                                      "--seed", "1", "--set", "planner.k=10",
                                      "--no-figures", "--quiet"}));
  // Cells run in parallel get a share of the cores, unless plan_args says.
  EXPECT_EQ(PlanArguments(spec, cells[1], "D", 3).back(), "3");
  SweepSpec with_threads = spec;
  with_threads.plan_args.push_back("--threads=2");
  EXPECT_EQ(PlanArguments(with_threads, cells[1], "D", 3).back(),
            "--threads=2");
  const RunResult run = Coverwalk("sweep " + ShellQuote(file) + " --list");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_EQ(run.out,
            "000 seed=1 planner.k=5\n"
            "001 seed=1 planner.k=10\n"
            "002 seed=2 planner.k=5\n"
            "003 seed=2 planner.k=10\n");
  const RunResult shard =
      Coverwalk("sweep " + ShellQuote(file) + " --list --shard 1/2");
  EXPECT_EQ(shard.out, "001 seed=1 planner.k=10\n003 seed=2 planner.k=10\n");
}

TEST(Sweep, BadSweepFilesAreRejectedNamingTheKey) {
  TempDir dir;
  const std::string config = Source("configs/cubes.yaml");
  auto error = [&](const std::string& text) {
    const std::string file = dir.Write("bad.yaml", text);
    return ErrorOf([&] { ReadSweepSpec(file); });
  };
  EXPECT_TRUE(Contains(error("parameters: {seed: [1]}\n"), "config: missing"));
  EXPECT_TRUE(Contains(error("config: " + config + "\nparams: {}\n"),
                       "params: unknown key"));
  EXPECT_TRUE(Contains(error("config: " + config + "\nparamters: {}\n"),
                       "paramters: unknown key; did you mean 'parameters'? "
                       "(accepted: config, parameters, plan_args)"));
  EXPECT_TRUE(Contains(error("config: " + config + "\nparameters: {k: 3}\n"),
                       "parameters.k: expected a non-empty list"));
  EXPECT_TRUE(
      Contains(error("config: " + config + "\nparameters: {seed: [x]}\n"),
               "parameters.seed: 'x' is not a seed"));
  EXPECT_TRUE(Contains(error("config: " + config + "\nplan_args: [--out=x]\n"),
                       "plan_args: --out is set by the sweep"));
  EXPECT_TRUE(Contains(error("config: nowhere.yaml\n"), "does not exist"));
}

TEST(Sweep, AMeshFileConfigIsCheckedLikeAConfig) {
  TempDir dir;
  const std::string mesh = Source("tests/data/cube.off");
  const SweepSpec good = ReadSweepSpec(dir.Write(
      "good.yaml", "config: " + mesh + "\nparameters:\n  planner.k: [5, 6]\n"));
  EXPECT_NO_THROW(ValidateSweepCells(good, SweepCells(good)));
  const SweepSpec bad = ReadSweepSpec(dir.Write(
      "bad.yaml", "config: " + mesh + "\nparameters:\n  planner.kk: [5]\n"));
  const std::string error =
      ErrorOf([&] { ValidateSweepCells(bad, SweepCells(bad)); });
  EXPECT_TRUE(Contains(error, "planner.kk: unknown key; did you mean 'k'?"))
      << error;
}

TEST(Sweep, UnknownConfigKeyExitsWith2BeforeRunningAnything) {
  TempDir dir;
  const std::string file =
      WriteSweep(dir, "  planner.k: [5, 10]\n  planner.kk: [1]\n");
  const RunResult run =
      Coverwalk("sweep " + ShellQuote(file) + " --out " + ShellQuote(dir.File("out")));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "planner.kk")) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "cell 000")) << Describe(run);
  EXPECT_FALSE(fs::exists(dir.path() / "out")) << "nothing may run";
  // A bad value is found the same way, in the cell that has it.
  const std::string values =
      WriteSweep(dir, "  planner.k: [5, -1]\n", "values.yaml");
  const RunResult bad =
      Coverwalk("sweep " + ShellQuote(values) + " --out " + ShellQuote(dir.File("out")));
  EXPECT_EQ(bad.exit_code, 2) << Describe(bad);
  EXPECT_TRUE(Contains(bad.err, "cell 001 (planner.k=-1)")) << Describe(bad);
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

TEST(Sweep, ListChecksEveryCellAsARunDoesAndExitsWith2OnABadKeyOrValue) {
  TempDir dir;
  const std::string values = WriteSweep(dir, "  planner.k: [5, -1]\n");
  const RunResult bad = Coverwalk("sweep " + ShellQuote(values) + " --list");
  EXPECT_EQ(bad.exit_code, 2) << Describe(bad);
  EXPECT_TRUE(Contains(bad.err, "cell 001 (planner.k=-1)")) << Describe(bad);
  EXPECT_EQ(bad.out, "") << "no cell is listed when one is bad";
  // Every cell, as a run checks them, not only the shard's: cell 001 is in
  // shard 1/2, not 0/2.
  const RunResult shard =
      Coverwalk("sweep " + ShellQuote(values) + " --list --shard 0/2");
  EXPECT_EQ(shard.exit_code, 2) << Describe(shard);
  EXPECT_TRUE(Contains(shard.err, "cell 001 (planner.k=-1)"))
      << Describe(shard);
  const std::string keys = WriteSweep(dir, "  planner.kk: [5]\n", "keys.yaml");
  const RunResult key = Coverwalk("sweep " + ShellQuote(keys) + " --list");
  EXPECT_EQ(key.exit_code, 2) << Describe(key);
  EXPECT_TRUE(Contains(key.err, "cell 000 (planner.kk=5)")) << Describe(key);
  EXPECT_TRUE(Contains(key.err, "planner.kk")) << Describe(key);
  EXPECT_EQ(key.out, "");
}

TEST(Sweep, MergeReportsEveryCellFromItsFiles) {
  TempDir dir;
  const std::string file =
      WriteSweep(dir, "  planner.k: [5, 10]\n  seed: [1, 2, 3]\n");
  const fs::path out = dir.path() / "out";
  // k=5: seeds 1, 2 done, 3 missing; k=10: seed 1 done, 2 failed, 3 done.
  const std::map<std::string, double> costs = {
      {"000", 10}, {"001", 30}, {"003", 40}, {"005", 60}};
  for (const auto& [id, cost] : costs) {
    FakeRun r;
    r.name = "cubes";
    r.approx_cost = cost;
    r.exact_cost = cost - 1;
    r.total = cost / 10;
    dir.Write("out/cells/" + id + "/summary.json", SummaryJson(r));
  }
  dir.Write("out/cells/004/error.txt",
            "exit code 1\nlast lines of log.txt:\nsomething, broke\n");
  const RunResult run = Coverwalk("sweep " + ShellQuote(file) + " --out " +
                                  ShellQuote(out.string()) + " --merge");
  // The reports are written, and the exit code says they are incomplete.
  ASSERT_EQ(run.exit_code, 4) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "6 cells: 4 ok, 1 failed, 1 missing"))
      << Describe(run);
  const auto rows = ReadCsv(out / "results.csv");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].at("id"), "000");
  EXPECT_EQ(rows[0].at("planner.k"), "5");
  EXPECT_EQ(rows[0].at("seed"), "1");
  EXPECT_EQ(rows[0].at("status"), "ok");
  EXPECT_EQ(rows[0].at("approx_cost"), "10");
  EXPECT_EQ(rows[0].at("exact_cost"), "9");
  EXPECT_EQ(rows[0].at("graph_nodes"), "30");
  EXPECT_EQ(rows[0].at("exact_status"), "optimal");
  EXPECT_EQ(rows[2].at("status"), "missing");
  EXPECT_EQ(rows[4].at("status"), "failed");
  EXPECT_EQ(rows[4].at("error"), "exit code 1: something, broke");
  const auto summary = ReadCsv(out / "summary.csv");
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].at("planner.k"), "5");
  EXPECT_EQ(summary[0].count("seed"), 0u);
  EXPECT_EQ(summary[0].at("cells"), "3");
  EXPECT_EQ(summary[0].at("ok"), "2");
  EXPECT_EQ(summary[0].at("approx_cost_median"), "20");
  EXPECT_EQ(summary[1].at("approx_cost_median"), "50");
  EXPECT_EQ(summary[1].at("approx_cost_min"), "40");
  EXPECT_EQ(summary[1].at("approx_cost_max"), "60");
  EXPECT_EQ(summary[1].at("exact_cost_median"), "49");
  EXPECT_EQ(summary[1].at("total_seconds_max"), "6");
  EXPECT_TRUE(
      Contains(ReadAll(out / "summary.md"),
               "| 10 | 3 | 2 | 50.0 [40.0, 60.0] | 49.0 [39.0, 59.0] |"))
      << ReadAll(out / "summary.md");
  EXPECT_TRUE(fs::exists(out / "sweep.json"));
}

TEST(Sweep, AChangedSweepFileIsDetectedNamingTheChange) {
  TempDir dir;
  const std::string out = dir.File("out");
  const std::string file = WriteSweep(dir, "  planner.k: [5, 10]\n");
  // Records the sweep (both cells missing: exit 4).
  ASSERT_EQ(Coverwalk("sweep " + ShellQuote(file) + " --out " +
                      ShellQuote(out) + " --merge")
                .exit_code,
            4);
  WriteSweep(dir, "  planner.k: [5, 10, 20]\n");
  RunResult run =
      Coverwalk("sweep " + ShellQuote(file) + " --out " + ShellQuote(out) + " --merge");
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err,
                       "parameter planner.k had values [5, 10], now "
                       "[5, 10, 20]"))
      << Describe(run);
  WriteSweep(dir, "  planner.k: [5, 10]\n  seed: [1]\n");
  run = Coverwalk("sweep " + ShellQuote(file) + " --out " + ShellQuote(out));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err,
                       "parameters were [planner.k], now [planner.k, "
                       "seed]"))
      << Describe(run);
}

// A stand-in for `coverwalk plan`: writes a summary (graph_nodes = k) unless
// k is 10, where it fails; counts its runs in runs.txt.
std::string WriteFakePlan(const TempDir& dir) {
  const std::string path = dir.Write(
      "fake_plan.sh",
      "#!/bin/sh\n"
      "out=; k=7\n"
      "while [ $# -gt 0 ]; do\n"
      "  case \"$1\" in\n"
      "    --out) out=\"$2\"; shift ;;\n"
      "    --set) case \"$2\" in planner.k=*) k=\"${2#planner.k=}\" ;; esac; "
      "shift ;;\n"
      "  esac\n"
      "  shift\n"
      "done\n"
      "echo run >> \"$out/runs.txt\"\n"
      "echo \"planning k=$k\" >&2\n"
      "if [ \"$k\" = 10 ]; then echo \"error: k=10 is not allowed\" >&2; "
      "exit 2; fi\n"
      "cat > \"$out/summary.json\" <<'EOF'\n" +
          SummaryJson(FakeRun{}) + "EOF\n");
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

TEST(Sweep, AFailedCellIsRecordedDoesNotStopTheOthersAndExitsWith4) {
  TempDir dir;
  const std::string file = WriteSweep(dir, "  planner.k: [5, 10, 20]\n");
  SweepArgs args;
  args.sweep_file = file;
  args.out = dir.File("out");
  args.jobs = 2;
  args.quiet = true;
  args.binary = WriteFakePlan(dir);
  std::ostringstream out;
  std::ostringstream err;
  // 4, "some cells failed", not 1 (an unexpected failure).
  EXPECT_EQ(RunSweep(args, out, err), 4) << out.str() << err.str();
  EXPECT_EQ(kExitSweepIncomplete, 4);
  const fs::path cells = dir.path() / "out" / "cells";
  EXPECT_TRUE(fs::exists(cells / "000" / "summary.json"));
  EXPECT_TRUE(fs::exists(cells / "002" / "summary.json"));
  EXPECT_FALSE(fs::exists(cells / "001" / "summary.json"));
  const std::string error = ReadAll(cells / "001" / "error.txt");
  EXPECT_TRUE(Contains(error, "exit code 2\n")) << error;
  EXPECT_TRUE(Contains(error, "error: k=10 is not allowed")) << error;
  EXPECT_TRUE(Contains(ReadAll(cells / "001" / "log.txt"), "planning k=10"));
  const auto rows = ReadCsv(dir.path() / "out" / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("status"), "ok");
  EXPECT_EQ(rows[1].at("status"), "failed");
  EXPECT_EQ(rows[1].at("error"), "exit code 2: error: k=10 is not allowed");
  EXPECT_EQ(rows[2].at("status"), "ok");
  // A rerun runs the failed cell only.
  EXPECT_EQ(RunSweep(args, out, err), 4);
  EXPECT_EQ(ReadAll(cells / "000" / "runs.txt"), "run\n");
  EXPECT_EQ(ReadAll(cells / "001" / "runs.txt"), "run\nrun\n");
  EXPECT_EQ(CountOccurrences(ReadAll(cells / "001" / "log.txt"),
                             "# coverwalk sweep: attempt"),
            2u);
  EXPECT_EQ(ReadAll(cells / "002" / "runs.txt"), "run\n");
}

// Runs shard `shard` of `file` into `out` with the fake plan; returns the
// exit code.
int RunShard(const std::string& file, const std::string& out,
             const std::string& shard, const std::string& binary) {
  SweepArgs args;
  args.sweep_file = file;
  args.out = out;
  args.shard = shard;
  args.quiet = true;
  args.binary = binary;
  std::ostringstream stdout_text, stderr_text;
  return RunSweep(args, stdout_text, stderr_text);
}

TEST(Sweep, MergeGathersShardFoldersIntoOutAndExitsWith4UntilNoCellIsMissing) {
  TempDir dir;
  // Cells 000 (k=5), 001 (k=10, fails), 002 (k=20), 003 (k=30).
  const std::string file = WriteSweep(dir, "  planner.k: [5, 10, 20, 30]\n");
  const std::string plan = WriteFakePlan(dir);
  const std::string a = dir.File("shard0");
  const std::string b = dir.File("shard1");
  ASSERT_EQ(RunShard(file, a, "0/2", plan), 0);  // 000, 002
  ASSERT_EQ(RunShard(file, b, "1/2", plan), 4);  // 001 failed, 003
  const std::string merged = dir.File("merged");
  const std::string merge = "sweep " + ShellQuote(file) + " --out " +
                            ShellQuote(merged) + " --quiet --merge ";

  // One shard's folder: the other shard's cells are missing, exit 4.
  RunResult run = Coverwalk(merge + ShellQuote(a));
  EXPECT_EQ(run.exit_code, 4) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "4 cells: 2 ok, 0 failed, 2 missing"))
      << Describe(run);

  // Both: every cell is there, the failed one with its error; still 4.
  run = Coverwalk(merge + ShellQuote(a) + " " + ShellQuote(b));
  EXPECT_EQ(run.exit_code, 4) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "4 cells: 3 ok, 1 failed, 0 missing"))
      << Describe(run);
  auto rows = ReadCsv(fs::path(merged) / "results.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].at("status"), "failed");
  EXPECT_EQ(rows[1].at("error"), "exit code 2: error: k=10 is not allowed");
  for (const char* id : {"000", "002", "003"}) {
    EXPECT_TRUE(fs::exists(fs::path(merged) / "cells" / id / "summary.json"))
        << id;
  }

  // The failed cell rerun into its shard's folder; merged again (the folder
  // gathered into may be named among the sources): 0.
  {
    SweepArgs args;
    args.sweep_file = file;
    args.out = b;
    args.shard = "1/2";
    args.quiet = true;
    // Succeeds for every k.
    args.binary = dir.Write("ok_plan.sh",
                            "#!/bin/sh\nwhile [ $# -gt 0 ]; do\n  [ \"$1\" = "
                            "--out ] && out=\"$2\"\n  shift\ndone\ncat > "
                            "\"$out/summary.json\" <<'EOF'\n" +
                                SummaryJson(FakeRun{}) + "EOF\n");
    fs::permissions(args.binary, fs::perms::owner_all);
    std::ostringstream o, e;
    ASSERT_EQ(RunSweep(args, o, e), 0) << o.str() << e.str();
  }
  run = Coverwalk(merge + ShellQuote(merged) + " " + ShellQuote(a) + " " +
                  ShellQuote(b));
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "4 cells: 4 ok, 0 failed, 0 missing"))
      << Describe(run);
  rows = ReadCsv(fs::path(merged) / "results.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].at("status"), "ok");
  // No temporary folders are left behind.
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(fs::path(merged) / "cells")) {
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
    ++entries;
  }
  EXPECT_EQ(entries, 4u);
}

TEST(Sweep, MergeRejectsAFolderThatIsNotAShardOfTheSameSweep) {
  TempDir dir;
  const std::string file = WriteSweep(dir, "  planner.k: [5, 10]\n");
  const std::string other =
      WriteSweep(dir, "  planner.k: [5, 20]\n", "other.yaml");
  const std::string plan = WriteFakePlan(dir);
  ASSERT_EQ(RunShard(other, dir.File("other"), "0/2", plan), 0);
  const std::string merge = "sweep " + ShellQuote(file) + " --out " +
                            ShellQuote(dir.File("merged")) + " --merge ";
  RunResult run = Coverwalk(merge + ShellQuote(dir.File("other")));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err,
                       "parameter planner.k had values [5, 20], now "
                       "[5, 10]"))
      << Describe(run);
  run = Coverwalk(merge + ShellQuote(dir.File("nowhere")));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(
      Contains(run.err, "--merge: " + dir.File("nowhere") + ": no such folder"))
      << Describe(run);
  fs::create_directories(dir.path() / "plain");
  run = Coverwalk(merge + ShellQuote(dir.File("plain")));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "not a sweep folder (no sweep.json"))
      << Describe(run);
}

// ------------------------------------------------ children die with a sweep

// State (field 3 of /proc/<pid>/stat) and start time (field 22, which tells
// a reused pid apart); nullopt when there is no such process.
struct ProcessStat {
  char state = 0;
  unsigned long long start = 0;
};

std::optional<ProcessStat> ReadProcessStat(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  std::getline(in, text);
  const size_t name_end = text.rfind(')');  // the name may hold spaces
  if (name_end == std::string::npos) return std::nullopt;
  std::istringstream fields(text.substr(name_end + 1));
  ProcessStat stat;
  fields >> stat.state;
  std::string skipped;
  for (int field = 4; field < 22; ++field) fields >> skipped;
  fields >> stat.start;
  if (!fields) return std::nullopt;
  return stat;
}

// A process that has ended may stay a zombie until whoever inherited it
// reaps it: that counts as gone.
bool Running(pid_t pid, const ProcessStat& when_started) {
  const std::optional<ProcessStat> now = ReadProcessStat(pid);
  return now && now->start == when_started.start && now->state != 'Z' &&
         now->state != 'X';
}

// Waits up to 20 s for `path` to hold a pid that runs; 0 when none does.
pid_t WaitForPidFile(const fs::path& path) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    std::istringstream text(ReadAll(path));
    pid_t pid = 0;
    if (text >> pid && pid > 0 && ReadProcessStat(pid)) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

// Waits up to 5 s for `pid` to end.
bool EndsWithinSeconds(pid_t pid, const ProcessStat& when_started) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (Running(pid, when_started)) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// RunSweep(args) in a forked copy of this test, in its own process group;
// returns its pid. (The fake plan needs SweepArgs::binary, which the command
// line does not offer.)
pid_t StartSweepProcess(const SweepArgs& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    std::ostringstream out, err;
    int code = 1;
    try {
      code = RunSweep(args, out, err);
    } catch (...) {
    }
    _exit(code);  // no destructors: the TempDir belongs to the test
  }
  setpgid(pid, pid);
  return pid;
}

// A fake plan that writes its pid to <out>/plan.pid and then runs
// `then` (shell text) for much longer than the test waits.
std::string WriteSlowPlan(const TempDir& dir, const std::string& then) {
  const std::string path = dir.Write(
      "slow_plan.sh",
      "#!/bin/sh\n"
      "while [ $# -gt 0 ]; do [ \"$1\" = --out ] && out=\"$2\"; shift; done\n"
      "echo $$ > \"$out/plan.pid.tmp\" && mv \"$out/plan.pid.tmp\" "
      "\"$out/plan.pid\"\n" +
          then + "\n");
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

TEST(SweepProcesses, APlanBinaryThatCannotStartIsAnUnexpectedFailure) {
  TempDir dir;
  SweepArgs args;
  args.sweep_file = WriteSweep(dir, "  planner.k: [5]\n");
  args.out = dir.File("out");
  args.quiet = true;
  args.binary = dir.File("no_such_plan");
  std::ostringstream out, err;
  try {
    RunSweep(args, out, err);
    ADD_FAILURE() << "RunSweep returned";
  } catch (const InputError& e) {
    ADD_FAILURE() << "not bad input: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Contains(e.what(), "cannot start " + args.binary +
                                       ": No such file or directory"))
        << e.what();
  }
}

TEST(SweepProcesses, SigkillOfTheSweepKillsThePlanItIsRunning) {
  TempDir dir;
  SweepArgs args;
  args.sweep_file = WriteSweep(dir, "  planner.k: [5]\n");
  args.out = dir.File("out");
  args.quiet = true;
  args.binary = WriteSlowPlan(dir, "exec sleep 60");
  const pid_t sweep = StartSweepProcess(args);
  const pid_t plan = WaitForPidFile(dir.path() / "out/cells/000/plan.pid");
  const std::optional<ProcessStat> plan_stat = ReadProcessStat(plan);
  kill(sweep, SIGKILL);  // the sweep alone, not its group
  int status = 0;
  waitpid(sweep, &status, 0);
  ASSERT_NE(plan, 0) << "the cell's plan did not start within 20 s";
  ASSERT_TRUE(plan_stat.has_value());
  const bool ended = EndsWithinSeconds(plan, *plan_stat);
  if (!ended) kill(plan, SIGKILL);
  EXPECT_TRUE(ended) << "plan " << plan << " outlived the SIGKILLed sweep";
}

TEST(SweepProcesses, SigtermOfTheSweepReachesEverythingItsCellsStarted) {
  TempDir dir;
  SweepArgs args;
  args.sweep_file = WriteSweep(dir, "  planner.k: [5, 10]\n");
  args.out = dir.File("out");
  args.jobs = 2;
  args.quiet = true;
  // plan starts a child of its own (as plan starts the plot script).
  args.binary = WriteSlowPlan(
      dir,
      "sleep 60 &\n"
      "echo $! > \"$out/child.pid.tmp\" && mv \"$out/child.pid.tmp\" "
      "\"$out/child.pid\"\n"
      "wait");
  const pid_t sweep = StartSweepProcess(args);
  std::vector<pid_t> pids;
  for (const char* id : {"000", "001"}) {
    for (const char* file : {"plan.pid", "child.pid"}) {
      pids.push_back(WaitForPidFile(dir.path() / "out" / "cells" / id / file));
    }
  }
  std::vector<std::optional<ProcessStat>> stats;
  for (const pid_t pid : pids) stats.push_back(ReadProcessStat(pid));
  kill(sweep, SIGTERM);  // the sweep alone, not its group
  int status = 0;
  waitpid(sweep, &status, 0);
  // The cells got the signal (these shell "plans" die of it); the sweep
  // starts no more, writes its reports and says it was interrupted.
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 5)
      << "the sweep should exit 5 (interrupted), status " << status;
  for (size_t i = 0; i < pids.size(); ++i) {
    ASSERT_NE(pids[i], 0) << "process " << i << " did not start within 20 s";
    ASSERT_TRUE(stats[i].has_value());
    const bool ended = EndsWithinSeconds(pids[i], *stats[i]);
    if (!ended) kill(pids[i], SIGKILL);
    EXPECT_TRUE(ended) << (i % 2 == 0 ? "plan " : "plan's child ") << pids[i]
                       << " outlived the sweep";
  }
}

// ----------------------------------------------- sweep with the real `plan`

// Starts `coverwalk <args>` in its own process group; returns its pid.
pid_t StartInOwnGroup(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    std::vector<std::string> text = {COVERWALK_BINARY};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(COVERWALK_BINARY, argv.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also from here, so the group exists before a kill
  return pid;
}

std::vector<std::string> Figures(const fs::path& results) {
  // Everything but the timings.
  std::vector<std::string> rows;
  for (const auto& row : ReadCsv(results)) {
    std::string line;
    for (const char* key : {"id", "seed", "planner.k", "status", "name",
                            "graph_nodes", "graph_edges", "approx_cost",
                            "exact_cost", "exact_gap", "exact_status"}) {
      line += row.at(key) + ",";
    }
    rows.push_back(line);
  }
  return rows;
}

TEST(SweepWithPlan, ResumesAfterSigkillRunningEachCellOnceAndShardsMerge) {
  if (!BinaryHasPlan()) GTEST_SKIP() << "the binary has no plan verb yet";
  TempDir dir;
  const std::string file =
      WriteSweep(dir, "  seed: [1, 2]\n  planner.k: [5, 10]\n");
  const std::string out = dir.File("single");
  const fs::path cells = fs::path(out) / "cells";

  // Kill the sweep's process group once the first cell has finished (its
  // plan child, in a group of its own, dies with it: SweepProcesses).
  const pid_t pid =
      StartInOwnGroup({"sweep", file, "--out", out, "--jobs", "1"});
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::string first_done;
  while (first_done.empty() && std::chrono::steady_clock::now() < deadline) {
    for (const char* id : {"000", "001", "002", "003"}) {
      if (fs::exists(cells / id / "summary.json")) {
        first_done = id;
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(-pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_FALSE(first_done.empty()) << "no cell finished within 60 s";
  EXPECT_FALSE(fs::exists(fs::path(out) / "results.csv"));
  std::vector<std::string> done_before;
  std::map<std::string, fs::file_time_type> written;
  for (const char* id : {"000", "001", "002", "003"}) {
    if (fs::exists(cells / id / "summary.json")) {
      done_before.push_back(id);
      written[id] = fs::last_write_time(cells / id / "summary.json");
    }
  }
  ASSERT_LT(done_before.size(), 4u) << "the kill came too late to test resume";

  const RunResult rerun =
      Coverwalk("sweep " + ShellQuote(file) + " --out " + ShellQuote(out) + " --quiet");
  ASSERT_EQ(rerun.exit_code, 0) << Describe(rerun);
  EXPECT_TRUE(Contains(rerun.out, "4 cells: 4 ok, 0 failed, 0 missing"))
      << Describe(rerun);
  for (const char* id : {"000", "001", "002", "003"}) {
    const std::string log = ReadAll(cells / id / "log.txt");
    const size_t attempts = CountOccurrences(log, "# coverwalk sweep: attempt");
    if (written.count(id) != 0) {
      EXPECT_EQ(attempts, 1u) << "cell " << id << " ran again:\n" << log;
      EXPECT_EQ(fs::last_write_time(cells / id / "summary.json"), written[id]);
    } else {
      EXPECT_GE(attempts, 1u) << id;
      EXPECT_LE(attempts, 2u) << id;  // at most the killed one and the rerun
    }
  }
  // A third run has nothing to do.
  const RunResult again =
      Coverwalk("sweep " + ShellQuote(file) + " --out " + ShellQuote(out) + " --quiet");
  ASSERT_EQ(again.exit_code, 0) << Describe(again);
  EXPECT_EQ(CountOccurrences(ReadAll(cells / first_done / "log.txt"),
                             "# coverwalk sweep: attempt"),
            1u);

  // Two shards into one folder, then --merge: the same figures.
  const std::string sharded = dir.File("sharded");
  for (const char* shard : {"0/2", "1/2"}) {
    const RunResult run =
        Coverwalk("sweep " + ShellQuote(file) + " --out " + ShellQuote(sharded) +
                  " --shard " + shard + " --quiet");
    ASSERT_EQ(run.exit_code, 0) << Describe(run);
    EXPECT_TRUE(Contains(run.out, "--merge")) << Describe(run);
  }
  EXPECT_FALSE(fs::exists(fs::path(sharded) / "results.csv"));
  const RunResult merge = Coverwalk("sweep " + ShellQuote(file) + " --out " +
                                    ShellQuote(sharded) + " --merge");
  ASSERT_EQ(merge.exit_code, 0) << Describe(merge);
  const std::vector<std::string> single =
      Figures(fs::path(out) / "results.csv");
  EXPECT_EQ(single.size(), 4u);
  EXPECT_EQ(Figures(fs::path(sharded) / "results.csv"), single);
  for (const auto& row : ReadCsv(fs::path(out) / "results.csv")) {
    EXPECT_EQ(row.at("name"), "cubes");
    EXPECT_FALSE(row.at("approx_cost").empty());
  }
}

TEST(SweepWithPlan, SigintStopsTheCellsWritesTheReportsAndARerunFinishes) {
  if (!BinaryHasPlan()) GTEST_SKIP() << "the binary has no plan verb yet";
  TempDir dir;
  const std::string file = WriteSweep(dir, "  planner.k: [5, 10, 15]\n");
  const std::string out = dir.File("stopped");
  const fs::path cells = fs::path(out) / "cells";
  const pid_t pid =
      StartInOwnGroup({"sweep", file, "--out", out, "--jobs", "1"});
  // SIGINT to the sweep alone once the first cell's plan is at work (its
  // first line in the cell's log).
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!(fs::exists(cells / "000" / "log.txt") &&
           Contains(ReadAll(cells / "000" / "log.txt"), "plan: cubes")) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 5)
      << "the sweep should exit 5 (interrupted), status " << status;
  // Its reports are written; the cell that was running is "interrupted",
  // the others did not start.
  const auto rows = ReadCsv(fs::path(out) / "results.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("status"), "interrupted");
  EXPECT_TRUE(
      Contains(ReadAll(cells / "000" / "summary.json"), "\"interrupted\""));
  EXPECT_EQ(rows[1].at("status"), "missing");
  EXPECT_EQ(rows[2].at("status"), "missing");
  EXPECT_FALSE(fs::exists(cells / "000" / "error.txt"));
  // The same command again runs what is left, the interrupted cell too.
  const RunResult rerun = Coverwalk("sweep " + ShellQuote(file) + " --out " +
                                    ShellQuote(out) + " --quiet");
  ASSERT_EQ(rerun.exit_code, 0) << Describe(rerun);
  EXPECT_TRUE(Contains(rerun.out, "3 cells: 3 ok, 0 failed, 0 missing"))
      << Describe(rerun);
}

}  // namespace
}  // namespace coverwalk
