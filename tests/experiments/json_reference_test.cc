// The JSON files coverwalk writes against the ones its hand-written writer
// wrote before the move to nlohmann-json (tests/data/json_reference/; its
// README.md gives the commands): the same commands, run from the same
// folders, must give documents with the same key paths in the same order,
// the same types and the same values. The text itself differs (it is
// pretty-printed now), so the documents are compared once parsed.
//
// Left out of the value comparison, and why (their keys, positions and
// types are compared all the same):
//   - every value under a key whose name contains "seconds" (in plan's
//     summary: roadmap.seconds_to_95, seconds_to_100 and seconds, each
//     mode's seconds, time_split, presolve.seconds and search.*seconds, the
//     separators' and Cgl's seconds, and the whole "seconds" object; in
//     solve's the same per mode): times measured by a clock, different on
//     every run. The one exception is solve's options.time_limit_seconds,
//     the --time-limit given, which is compared;
//   - sweep.json's "sweep_file": the absolute path of the sweep file, which
//     depends on where the source tree is checked out.
// Nothing else is: the relative paths the files record ("config", "input",
// "config_path") are the same because the commands run from the same
// folders; the runs use --threads 1 (the results do not depend on it, and
// the files record no thread count); the files hold no timestamps and no
// host names.
//
// Numbers are typed by the writer's C++ type: int32/int64 are JSON
// integers, doubles are JSON doubles. The hand-written writer printed a
// double with %.17g, so an integral one ("cost": 4) reads back as an
// integer from the reference; nlohmann-json writes it as 4.0. Hence the
// list of the key paths whose values are doubles (kDoublePaths, with every
// path through a "seconds" key): there the new file must hold a double (or
// null where the reference has null), and everywhere else both files must
// hold integers; a reference number with a fraction or an exponent outside
// the list means the list is wrong, which fails too.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/experiments/cli_support.h"
#include "tests/test_support.h"

namespace {

using coverwalk::test::CoverwalkIn;
using coverwalk::test::Describe;
using coverwalk::test::ReadAll;
using coverwalk::test::RunResult;
using coverwalk::test::ShellQuote;
using coverwalk::test::TempDir;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

// Key paths (array indices written "[]", "*" for any one key) whose values
// the writers write as doubles, besides every path through a key that
// contains "seconds".
const char* const kDoublePaths[] = {
    // plan
    "roadmap.memory_bytes",  // CoverageGraph::MemoryBytes() is a double
    "roadmap.coverage",
    "roadmap.coverage_exposed",
    "roadmap.unobservable[].position[]",
    "comparison.*",
    // each mode (plan and solve)
    "*.cost",
    "*.bound",
    "*.gap",
    "*.ip1_objective",
    "*.subtour_cost",
    "*.connecting_cost",
    "*.search.objective",
    "*.search.bound",
    "*.search.root_lp_bound",
    "*.search.root_bound",
    // solve
    "options.relative_gap",
};

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  std::istringstream in(path);
  std::string part;
  while (std::getline(in, part, '.')) parts.push_back(part);
  return parts;
}

// `path` with its array indices as "[]": "a.b[3][0]" -> "a.b[][]".
std::string Pattern(const std::string& path) {
  std::string out;
  bool in_index = false;
  for (const char c : path) {
    if (in_index && c != ']') continue;
    in_index = c == '[';
    out += c;
  }
  return out;
}

bool IsTime(const std::string& path) {
  return Pattern(path).find("seconds") != std::string::npos;
}

bool IsDouble(const std::string& path) {
  if (IsTime(path)) return true;
  const std::vector<std::string> parts = Split(Pattern(path));
  for (const char* pattern : kDoublePaths) {
    const std::vector<std::string> want = Split(pattern);
    if (want.size() != parts.size()) continue;
    bool match = true;
    for (size_t i = 0; i < want.size() && match; ++i) {
      match = want[i] == "*" || want[i] == parts[i];
    }
    if (match) return true;
  }
  return false;
}

// Values that are not compared (see the top of the file).
bool ValueLeftOut(const std::string& path) {
  return (IsTime(path) && path != "options.time_limit_seconds") ||
         path == "sweep_file";
}

const char* Kind(const Json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "bool";
  if (v.is_number()) return "number";
  if (v.is_string()) return "string";
  if (v.is_array()) return "array";
  return "object";
}

// Adds a failure for every difference between `want` (the reference) and
// `got` below `path`; `compared` counts the values compared.
void Compare(const Json& want, const Json& got, const std::string& path,
             int* compared) {
  const std::string where = path.empty() ? "(the document)" : path;
  if (std::string(Kind(want)) != Kind(got)) {
    ADD_FAILURE() << where << ": " << Kind(want) << " in the reference, "
                  << Kind(got) << " now: " << got.dump();
    return;
  }
  if (want.is_object()) {
    std::vector<std::string> want_keys, got_keys;
    for (const auto& [key, value] : want.items()) want_keys.push_back(key);
    for (const auto& [key, value] : got.items()) got_keys.push_back(key);
    EXPECT_EQ(got_keys, want_keys) << where << ": keys or their order differ";
    for (const auto& [key, value] : want.items()) {
      const auto it = got.find(key);
      if (it == got.end()) continue;  // reported above
      Compare(value, *it, path.empty() ? key : path + "." + key, compared);
    }
    return;
  }
  if (want.is_array()) {
    if (want.size() != got.size()) {
      ADD_FAILURE() << where << ": " << want.size()
                    << " elements in the reference, " << got.size() << " now";
      return;
    }
    for (size_t i = 0; i < want.size(); ++i) {
      Compare(want[i], got[i], path + "[" + std::to_string(i) + "]", compared);
    }
    return;
  }
  if (want.is_number()) {
    if (IsDouble(path)) {
      EXPECT_TRUE(got.is_number_float())
          << where << ": a double in the writer, now written " << got.dump();
    } else {
      EXPECT_TRUE(want.is_number_integer())
          << where << ": the reference has " << want.dump()
          << ", not an integer: add the path to kDoublePaths if the writer "
             "writes a double there";
      EXPECT_TRUE(got.is_number_integer())
          << where << ": an integer in the reference, now " << got.dump();
    }
  }
  if (ValueLeftOut(path)) return;
  ++*compared;
  if (want.is_number()) {
    // Exactly: both writers print text that parses back to the double.
    EXPECT_EQ(got.get<double>(), want.get<double>())
        << where << ": reference " << want.dump() << ", now " << got.dump();
  } else {
    EXPECT_EQ(got, want) << where;
  }
}

std::string Reference(const std::string& name) {
  return std::string(COVERWALK_TEST_DATA_DIR) + "/json_reference/" + name;
}

// Compares the file `written` with the reference `name`; also that the
// file is the pretty-printed text of its document (dump(2) and a newline,
// experiments/json_files.h JsonText).
void ExpectSameDocument(const std::string& name, const fs::path& written) {
  const Json want = Json::parse(ReadAll(Reference(name)));
  const std::string text = ReadAll(written);
  ASSERT_FALSE(text.empty()) << written << " is missing or empty";
  const Json got = Json::parse(text);
  int compared = 0;
  Compare(want, got, "", &compared);
  EXPECT_GT(compared, 10) << "too few values compared to mean anything";
  EXPECT_EQ(text, got.dump(2) + "\n") << written;
}

TEST(JsonReference, PlanSummaryHasTheKeysOrderTypesAndValuesOfTheOldWriter) {
  TempDir tmp;
  const fs::path out = tmp.path() / "plan";
  const RunResult run = CoverwalkIn(
      COVERWALK_SOURCE_DIR,
      "plan configs/cubes.yaml --out " + ShellQuote(out.string()) +
          " --seed 1 --threads 1 --set sonar.max_range=1.5 --no-figures "
          "--quiet");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  ExpectSameDocument("plan_summary.json", out / "summary.json");
}

TEST(JsonReference, SolveSummaryHasTheKeysOrderTypesAndValuesOfTheOldWriter) {
  TempDir tmp;
  const fs::path out = tmp.path() / "solve";
  const RunResult run =
      CoverwalkIn(Reference(""), "solve decoy_instance.txt --out " +
                                     ShellQuote(out.string()) +
                                     " --mode both --threads 1 --quiet");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  ExpectSameDocument("solve_summary.json", out / "summary.json");
}

TEST(JsonReference, SweepRecordHasTheKeysOrderTypesAndValuesOfTheOldWriter) {
  TempDir tmp;
  const fs::path out = tmp.path() / "sweep";
  const RunResult run =
      CoverwalkIn(COVERWALK_SOURCE_DIR,
                  "sweep tests/data/json_reference/tiny_sweep.yaml --out " +
                      ShellQuote(out.string()) + " --merge");
  ASSERT_EQ(run.exit_code, 4) << Describe(run);  // the cells are missing
  ExpectSameDocument("sweep.json", out / "sweep.json");
}

// The comparison itself: a changed value, a reordered key and an integer
// written as a double are each found.
TEST(JsonReference, ComparisonFindsAChangedValueAnOrderAndAType) {
  const Json want = Json::parse(R"({"a": 1, "b": {"cost": 4, "c": "x"}})");
  int compared = 0;
  Compare(want, Json::parse(R"({"a": 1, "b": {"cost": 4.0, "c": "x"}})"), "",
          &compared);
  EXPECT_EQ(compared, 3);
  for (const char* changed : {R"({"a": 2, "b": {"cost": 4.0, "c": "x"}})",
                              R"({"b": {"cost": 4.0, "c": "x"}, "a": 1})",
                              R"({"a": 1.0, "b": {"cost": 4.0, "c": "x"}})",
                              R"({"a": 1, "b": {"cost": 4, "c": "x"}})",
                              R"({"a": 1, "b": {"cost": 4.0, "c": "y"}})"}) {
    ::testing::TestPartResultArray failures;
    {
      ::testing::ScopedFakeTestPartResultReporter reporter(
          ::testing::ScopedFakeTestPartResultReporter::
              INTERCEPT_ONLY_CURRENT_THREAD,
          &failures);
      Compare(want, Json::parse(changed), "", &compared);
    }
    EXPECT_GT(failures.size(), 0) << changed;
  }
}

}  // namespace
