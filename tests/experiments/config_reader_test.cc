#include "experiments/config_reader.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace coverwalk {
namespace {

using coverwalk::test::Contains;
using coverwalk::test::ErrorOf;

ConfigDocument Doc(const std::string& yaml) {
  return ConfigDocument::Parse(yaml, "configs/sphere.yaml");
}

// Reads a small sonar section the way the experiment config does.
struct Sonar {
  double min_range = 1.0;
  double max_range = 10.0;
  int samples = 8;
  bool limit = false;
};

Sonar ReadSonar(const ConfigDocument& doc) {
  Sonar sonar;
  ConfigMap root = doc.Root();
  if (std::optional<ConfigMap> map = root.FindMap("sonar")) {
    map->Read("min_range", &sonar.min_range, Range::AtLeast(0));
    map->Read("max_range", &sonar.max_range, Range::Above(0));
    map->Read("thickness_samples", &sonar.samples, Range::AtLeast(1));
    map->Read("limit_incidence", &sonar.limit);
    map->Finish();
  }
  root.Finish();
  return sonar;
}

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(EditDistance("max_range", "max_range"), 0);
  EXPECT_EQ(EditDistance("max_rnge", "max_range"), 1);    // deletion
  EXPECT_EQ(EditDistance("max_raange", "max_range"), 1);  // insertion
  EXPECT_EQ(EditDistance("max_rangi", "max_range"), 1);   // substitution
  EXPECT_EQ(EditDistance("max_rnage", "max_range"), 1);   // transposition
  EXPECT_EQ(EditDistance("MAX_RANGE", "max_range"), 0);   // case-insensitive
  EXPECT_EQ(EditDistance("", "abc"), 3);
}

TEST(ClosestMatch, SuggestsPlausibleMisspellingsOnly) {
  const std::vector<std::string> keys = {"min_range", "max_range",
                                         "field_of_view_deg", "rotate_deg"};
  EXPECT_EQ(ClosestMatch("max_rnge", keys), "max_range");
  EXPECT_EQ(ClosestMatch("rotate", keys), "rotate_deg");  // a prefix
  EXPECT_EQ(ClosestMatch("planner", keys), std::nullopt);
  EXPECT_EQ(ClosestMatch("x", keys), std::nullopt);
  // One-letter keys: a doubled letter is a misspelling, another letter not.
  const std::vector<std::string> planner = {"k", "missing_view_fraction"};
  EXPECT_EQ(ClosestMatch("kk", planner), "k");
  EXPECT_EQ(ClosestMatch("x", planner), std::nullopt);
  EXPECT_EQ(ClosestMatch("ab", planner), std::nullopt);
}

TEST(DidYouMean, IsTheSuggestionClauseOrNothing) {
  const std::vector<std::string> keys = {"config", "parameters", "plan_args"};
  EXPECT_EQ(DidYouMean("paramters", keys), "; did you mean 'parameters'?");
  EXPECT_EQ(DidYouMean("zzz", keys), "");
}

TEST(Range, DescribesItselfAsAnInequality) {
  EXPECT_EQ(Range::Above(0).Describe("max_range"), "max_range > 0");
  EXPECT_EQ(Range::AtLeast(1).Describe("n"), "n >= 1");
  EXPECT_EQ(Range::Open(0, 180).Describe("fov"), "0 < fov < 180");
  EXPECT_EQ(Range::OpenClosed(0, 90).Describe("a"), "0 < a <= 90");
  EXPECT_TRUE(Range::OpenClosed(0, 90).Contains(90));
  EXPECT_FALSE(Range::OpenClosed(0, 90).Contains(0));
  EXPECT_TRUE(Range::Any().Contains(-1e300));
}

TEST(ConfigReader, AbsentKeysKeepTheDefaults) {
  const Sonar sonar = ReadSonar(Doc("sonar: {max_range: 12}\n"));
  EXPECT_EQ(sonar.min_range, 1.0);
  EXPECT_EQ(sonar.max_range, 12.0);
  EXPECT_EQ(sonar.samples, 8);
  EXPECT_FALSE(sonar.limit);
}

TEST(ConfigReader, EmptyDocumentAndEmptySectionAreEmptyMappings) {
  EXPECT_EQ(ReadSonar(Doc("")).max_range, 10.0);
  EXPECT_EQ(ReadSonar(Doc("sonar:\n")).max_range, 10.0);
}

TEST(ConfigReader, MisspeltKeyGivesDidYouMeanAndTheAcceptedKeys) {
  const std::string message =
      ErrorOf([] { ReadSonar(Doc("sonar:\n  max_rnge: 12\n")); });
  EXPECT_EQ(message,
            "configs/sphere.yaml: sonar.max_rnge: unknown key; did you mean "
            "'max_range'? (accepted: min_range, max_range, thickness_samples, "
            "limit_incidence)");
}

TEST(ConfigReader, UnknownSectionListsTheAcceptedSections) {
  const std::string message =
      ErrorOf([] { ReadSonar(Doc("planner: {k: 10}\n")); });
  EXPECT_EQ(message,
            "configs/sphere.yaml: planner: unknown key (accepted: sonar)");
}

TEST(ConfigReader, WrongTypeNamesTheKeyAndTheBadValue) {
  EXPECT_EQ(ErrorOf([] { ReadSonar(Doc("sonar: {max_range: abc}\n")); }),
            "configs/sphere.yaml: sonar.max_range: expected a number, got "
            "'abc'");
  EXPECT_EQ(ErrorOf([] { ReadSonar(Doc("sonar: {max_range: [1, 2]}\n")); }),
            "configs/sphere.yaml: sonar.max_range: expected a number, got a "
            "list");
  EXPECT_EQ(ErrorOf([] { ReadSonar(Doc("sonar: {max_range:}\n")); }),
            "configs/sphere.yaml: sonar.max_range: expected a number, got "
            "nothing");
  EXPECT_EQ(
      ErrorOf([] { ReadSonar(Doc("sonar: {thickness_samples: 2.5}\n")); }),
      "configs/sphere.yaml: sonar.thickness_samples: expected an integer, got "
      "'2.5'");
  EXPECT_EQ(
      ErrorOf([] { ReadSonar(Doc("sonar: {limit_incidence: maybe}\n")); }),
      "configs/sphere.yaml: sonar.limit_incidence: expected true or false, "
      "got 'maybe'");
  EXPECT_EQ(ErrorOf([] { ReadSonar(Doc("sonar: 5\n")); }),
            "configs/sphere.yaml: sonar: expected a mapping (key: value "
            "entries), got '5'");
}

TEST(ConfigReader, NonFiniteNumbersAreRejected) {
  EXPECT_TRUE(
      Contains(ErrorOf([] { ReadSonar(Doc("sonar: {max_range: .inf}\n")); }),
               "expected a number, got '.inf'"));
  EXPECT_TRUE(
      Contains(ErrorOf([] { ReadSonar(Doc("sonar: {max_range: nan}\n")); }),
               "expected a number"));
}

TEST(ConfigReader, OutOfRangeValueNamesTheAcceptedRange) {
  EXPECT_EQ(ErrorOf([] { ReadSonar(Doc("sonar: {max_range: -3}\n")); }),
            "configs/sphere.yaml: sonar.max_range: -3 is out of range "
            "(accepted: max_range > 0)");
  EXPECT_EQ(ErrorOf([] { ReadSonar(Doc("sonar: {thickness_samples: 0}\n")); }),
            "configs/sphere.yaml: sonar.thickness_samples: 0 is out of range "
            "(accepted: thickness_samples >= 1)");
}

TEST(ConfigReader, DuplicateKeyIsAnError) {
  EXPECT_EQ(ErrorOf([] {
              ReadSonar(Doc("sonar:\n  max_range: 1\n  max_range: 2\n"));
            }),
            "configs/sphere.yaml: sonar.max_range: duplicate key (each key "
            "may appear once)");
}

TEST(ConfigReader, MissingRequiredKeyNamesItsPath) {
  ConfigDocument doc = Doc("structure: {spacing: 0.5}\n");
  const std::string message = ErrorOf([&] {
    ConfigMap root = doc.Root();
    ConfigMap structure = root.Require("structure").AsMap();
    structure.Require("parts");
  });
  EXPECT_EQ(message,
            "configs/sphere.yaml: structure.parts: missing required key");
}

TEST(ConfigReader, MissingRequiredKeyPointsAtALikelyMisspelling) {
  ConfigDocument doc = Doc("structure: {prts: []}\n");
  const std::string message = ErrorOf([&] {
    ConfigMap root = doc.Root();
    ConfigMap structure = root.Require("structure").AsMap();
    structure.Require("parts");
  });
  EXPECT_EQ(message,
            "configs/sphere.yaml: structure.parts: missing required key "
            "(found 'prts': a misspelling?)");
}

TEST(ConfigReader, ReadsEveryTypedValue) {
  ConfigDocument doc =
      Doc("d: -2.5e1\n"
          "i: +7\n"
          "u: 18446744073709551615\n"
          "b: yes\n"
          "s: hull\n"
          "e: obstacle\n"
          "a: [1, 2.5, -3]\n"
          "l: [prop, rudder]\n");
  enum class Role { kInspect, kObstacle };
  double d = 0;
  int i = 0;
  uint64_t u = 0;
  bool b = false;
  std::string s;
  Role e = Role::kInspect;
  std::array<double, 3> a{};
  std::vector<std::string> l;
  ConfigMap root = doc.Root();
  EXPECT_TRUE(root.Read("d", &d));
  EXPECT_TRUE(root.Read("i", &i));
  EXPECT_TRUE(root.Read("u", &u));
  EXPECT_TRUE(root.Read("b", &b));
  EXPECT_TRUE(root.Read("s", &s));
  EXPECT_TRUE(root.ReadEnum(
      "e", {{"inspect", Role::kInspect}, {"obstacle", Role::kObstacle}}, &e));
  EXPECT_TRUE(root.Read("a", &a));
  EXPECT_TRUE(root.Read("l", &l));
  EXPECT_FALSE(root.Read("absent", &d));
  root.Finish();
  EXPECT_EQ(d, -25.0);
  EXPECT_EQ(i, 7);
  EXPECT_EQ(u, UINT64_MAX);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, "hull");
  EXPECT_EQ(e, Role::kObstacle);
  EXPECT_EQ(a, (std::array<double, 3>{1, 2.5, -3}));
  EXPECT_EQ(l, (std::vector<std::string>{"prop", "rudder"}));
  EXPECT_EQ(root.accepted_keys(),
            (std::vector<std::string>{"d", "i", "u", "b", "s", "e", "a", "l",
                                      "absent"}));
}

TEST(ConfigReader, UnknownEnumValueSuggestsTheClosestName) {
  ConfigDocument doc = Doc("role: inspekt\n");
  enum class Role { kInspect, kObstacle };
  EXPECT_EQ(ErrorOf([&] {
              ConfigMap root = doc.Root();
              Role role = Role::kInspect;
              root.ReadEnum(
                  "role",
                  {{"inspect", Role::kInspect}, {"obstacle", Role::kObstacle}},
                  &role);
            }),
            "configs/sphere.yaml: role: unknown value 'inspekt'; did you mean "
            "'inspect'? (accepted: inspect, obstacle)");
}

TEST(ConfigReader, FixedSizeArraysCheckLengthAndElements) {
  const auto read = [](const std::string& yaml) {
    ConfigDocument doc = Doc(yaml);
    ConfigMap root = doc.Root();
    std::array<double, 3> p{};
    root.Read("translate", &p, Range::AtLeast(0));
    root.Finish();
  };
  EXPECT_EQ(ErrorOf([&] { read("translate: [1, 2]\n"); }),
            "configs/sphere.yaml: translate: expected a list of 3 numbers, "
            "got a list of 2");
  EXPECT_EQ(ErrorOf([&] { read("translate: 5\n"); }),
            "configs/sphere.yaml: translate: expected a list of 3 numbers, "
            "got '5'");
  EXPECT_EQ(ErrorOf([&] { read("translate: [1, x, 3]\n"); }),
            "configs/sphere.yaml: translate[1]: expected a number, got 'x'");
  EXPECT_EQ(ErrorOf([&] { read("translate: [1, 2, -3]\n"); }),
            "configs/sphere.yaml: translate[2]: -3 is out of range (accepted: "
            "translate[2] >= 0)");
}

TEST(ConfigReader, ListElementsCarryIndexedKeyPaths) {
  ConfigDocument doc =
      Doc("structure:\n  parts:\n    - {scale: 1}\n    - {scale: zero}\n");
  const std::string message = ErrorOf([&] {
    ConfigMap root = doc.Root();
    ConfigMap structure = root.Require("structure").AsMap();
    for (const ConfigValue& part : structure.Require("parts").AsList()) {
      ConfigMap map = part.AsMap();
      double scale = 1.0;
      map.Read("scale", &scale, Range::Above(0));
      map.Finish();
    }
  });
  EXPECT_EQ(message,
            "configs/sphere.yaml: structure.parts[1].scale: expected a "
            "number, got 'zero'");
}

TEST(ConfigReader, InvalidYamlNamesTheFileAndLine) {
  const std::string message = ErrorOf(
      [] { ConfigDocument::Parse("sonar:\n  a: [1, 2\n", "bad.yaml"); });
  EXPECT_TRUE(message.starts_with("bad.yaml:")) << message;
  EXPECT_TRUE(Contains(message, "invalid YAML")) << message;
}

TEST(ConfigReader, RootThatIsNotAMappingIsAnError) {
  EXPECT_EQ(ErrorOf([] { Doc("- a\n- b\n").Root(); }),
            "configs/sphere.yaml: (top level): expected a mapping of "
            "sections (key: value entries), got a list");
}

TEST(ConfigReader, MissingFileIsAnInputErrorNamingIt) {
  EXPECT_EQ(ErrorOf([] { ConfigDocument::LoadFile("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: cannot read the config file: no such file");
}

TEST(ConfigReader, LoadsAFile) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("coverwalk_config_reader_test_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(path);
    out << "sonar: {max_range: 7}\n";
  }
  const ConfigDocument doc = ConfigDocument::LoadFile(path.string());
  EXPECT_EQ(doc.origin(), path.string());
  EXPECT_EQ(ReadSonar(doc).max_range, 7.0);
  std::filesystem::remove(path);
}

TEST(ConfigOverride, ReplacesAValue) {
  ConfigDocument doc = Doc("sonar: {max_range: 12}\n");
  doc.ApplyOverride("sonar.max_range=15");
  EXPECT_EQ(ReadSonar(doc).max_range, 15.0);
}

TEST(ConfigOverride, CreatesMissingSectionsAndKeys) {
  ConfigDocument doc = Doc("");
  doc.ApplyOverrides({"sonar.max_range=20", "sonar.limit_incidence=true"});
  const Sonar sonar = ReadSonar(doc);
  EXPECT_EQ(sonar.max_range, 20.0);
  EXPECT_TRUE(sonar.limit);
}

TEST(ConfigOverride, LaterOverridesWin) {
  ConfigDocument doc = Doc("sonar: {max_range: 12}\n");
  doc.ApplyOverrides({"sonar.max_range=15", " sonar.max_range = 16 "});
  EXPECT_EQ(ReadSonar(doc).max_range, 16.0);
}

TEST(ConfigOverride, ReachesIntoListsAndTakesYamlValues) {
  ConfigDocument doc =
      Doc("parts:\n  - {scale: 1, translate: [0, 0, 0]}\n  - {scale: 2}\n");
  doc.ApplyOverrides({"parts[1].scale=0.001", "parts[0].translate=[1, 2, 3]"});
  ConfigMap root = doc.Root();
  std::vector<ConfigValue> parts = root.Require("parts").AsList();
  root.Finish();
  ConfigMap first = parts[0].AsMap();
  ConfigMap second = parts[1].AsMap();
  double scale = 0;
  std::array<double, 3> translate{};
  first.Read("scale", &scale);
  first.Read("translate", &translate);
  EXPECT_EQ(translate, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(scale, 1.0);
  second.Read("scale", &scale);
  EXPECT_EQ(scale, 0.001);
  first.Finish();
  second.Finish();
}

TEST(ConfigOverride, ValuesAreValidatedAndTheMessageNamesTheOverride) {
  ConfigDocument doc = Doc("sonar: {max_range: 12}\n");
  doc.ApplyOverride("sonar.max_range=abc");
  EXPECT_EQ(ErrorOf([&] { ReadSonar(doc); }),
            "configs/sphere.yaml: sonar.max_range: expected a number, got "
            "'abc' [from override 'sonar.max_range=abc']");
}

TEST(ConfigOverride, MisspeltKeyIsAnUnknownKey) {
  ConfigDocument doc = Doc("sonar: {max_range: 12}\n");
  doc.ApplyOverride("sonar.max_rnge=3");
  EXPECT_EQ(ErrorOf([&] { ReadSonar(doc); }),
            "configs/sphere.yaml: sonar.max_rnge: unknown key; did you mean "
            "'max_range'? (accepted: min_range, max_range, thickness_samples, "
            "limit_incidence) [from override 'sonar.max_rnge=3']");
}

TEST(ConfigOverride, BadAssignmentsAreInputErrors) {
  ConfigDocument doc = Doc("parts: [{scale: 1}]\nsonar: {max_range: 1}\n");
  EXPECT_EQ(ErrorOf([&] { doc.ApplyOverride("sonar.max_range"); }),
            "configs/sphere.yaml: sonar.max_range: bad override "
            "'sonar.max_range': expected key.path=value");
  EXPECT_EQ(ErrorOf([&] { doc.ApplyOverride("sonar.max_range="); }),
            "configs/sphere.yaml: sonar.max_range: bad override "
            "'sonar.max_range=': no value after '='");
  EXPECT_TRUE(Contains(ErrorOf([&] { doc.ApplyOverride("sonar..x=1"); }),
                       "the key path must be names joined by '.'"));
  EXPECT_EQ(ErrorOf([&] { doc.ApplyOverride("parts[3].scale=2"); }),
            "configs/sphere.yaml: parts: bad override 'parts[3].scale=2': "
            "index 3 is out of range (the list has 1 items)");
  EXPECT_EQ(ErrorOf([&] { doc.ApplyOverride("sonar.max_range.x=2"); }),
            "configs/sphere.yaml: sonar.max_range: bad override "
            "'sonar.max_range.x=2': cannot set key 'x' in the value '1', "
            "which is not a mapping");
  EXPECT_EQ(ErrorOf([&] { doc.ApplyOverride("sonar[0]=2"); }),
            "configs/sphere.yaml: sonar: bad override 'sonar[0]=2': cannot "
            "index a mapping with [0]");
  EXPECT_TRUE(Contains(ErrorOf([&] { doc.ApplyOverride("sonar.a=[1, 2"); }),
                       "cannot parse the value as YAML"));
}

#ifndef NDEBUG
TEST(ConfigMapDeathTest, ASectionReadWithoutFinishAbortsInDebugBuilds) {
  EXPECT_DEATH(
      {
        ConfigDocument doc = Doc("sonar: {max_rnge: 1}\n");
        ConfigMap root = doc.Root();
        root.Has("sonar");
      },
      "check failed");
}
#endif

}  // namespace
}  // namespace coverwalk
