// experiments/json_files.h: the text coverwalk's JSON files have (pretty,
// ordered, integers as integers, non-finite doubles as null) and the strict
// reader (errors naming the source, line and column; repeated keys, numbers
// out of range and deep nesting refused).
#include "experiments/json_files.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace coverwalk {
namespace {

using Json = nlohmann::ordered_json;
using test::Contains;
using test::ErrorOf;
using test::TempDir;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The InputError text of ParseJson(text, "f.json").
std::string ParseError(const std::string& text) {
  return ErrorOf([&] { ParseJson(text, "f.json"); });
}

// ---------------------------------------------------------------- writing

TEST(JsonFiles, TextIsPrettyPrintedInInsertionOrderWithATrailingNewline) {
  Json j;
  j["z"] = 1;
  j["a"] = {1.5, "x"};
  j["m"] = Json::object();
  j["e"] = Json::array();
  EXPECT_EQ(JsonText(j),
            "{\n"
            "  \"z\": 1,\n"
            "  \"a\": [\n"
            "    1.5,\n"
            "    \"x\"\n"
            "  ],\n"
            "  \"m\": {},\n"
            "  \"e\": []\n"
            "}\n");
}

TEST(JsonFiles, NonFiniteDoublesAreWrittenAsNull) {
  const Json j = {std::nan(""), std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
  const std::string text = JsonText(j);
  EXPECT_EQ(text, "[\n  null,\n  null,\n  null\n]\n");
  const Json back = Json::parse(text);
  for (const Json& v : back) EXPECT_TRUE(v.is_null());
}

TEST(JsonFiles, IntegersStayIntegersAndDoublesReadBackExactly) {
  Json j;
  j["int"] = int64_t{42};
  j["int32"] = int32_t{-7};
  j["max"] = std::numeric_limits<int64_t>::max();
  j["integral_double"] = 3.0;
  j["tenth"] = 0.1;
  const std::string text = JsonText(j);
  EXPECT_TRUE(Contains(text, "\"int\": 42,\n")) << text;
  EXPECT_TRUE(Contains(text, "\"max\": 9223372036854775807,\n")) << text;
  EXPECT_TRUE(Contains(text, "\"integral_double\": 3.0,\n")) << text;
  EXPECT_TRUE(Contains(text, "\"tenth\": 0.1\n")) << text;
  const Json back = Json::parse(text);
  EXPECT_TRUE(back["int"].is_number_integer());
  EXPECT_EQ(back["int32"].get<int64_t>(), -7);
  EXPECT_EQ(back["max"].get<int64_t>(), std::numeric_limits<int64_t>::max());
  EXPECT_TRUE(back["integral_double"].is_number_float());

  // Shortest round-trip text: every double reads back as itself.
  const std::vector<double> doubles = {
      0.1 + 0.2,
      1.0 / 3.0,
      -2.5e-300,
      std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::max(),
      166.36740669749469,
      1.7083700464288122e-16,
      -0.0};
  for (const double d : doubles) {
    const Json v = Json::parse(JsonText(Json(d)));
    ASSERT_TRUE(v.is_number_float()) << d;
    EXPECT_EQ(v.get<double>(), d) << JsonText(Json(d));
    EXPECT_EQ(std::signbit(v.get<double>()), std::signbit(d));
  }
}

TEST(JsonFiles, StringsAreEscapedAndBadUtf8BecomesTheReplacementCharacter) {
  const std::string s = "quote \" backslash \\ newline \n tab \t bell \x07 /";
  const std::string text = JsonText(Json(s));
  EXPECT_EQ(text,
            "\"quote \\\" backslash \\\\ newline \\n tab \\t bell \\u0007 "
            "/\"\n");
  EXPECT_EQ(Json::parse(text).get<std::string>(), s);
  // A Latin-1 file name: 0xe9 alone is not UTF-8.
  const std::string latin1 = JsonText(Json("caf\xe9.yaml"));
  EXPECT_EQ(latin1, "\"caf\xef\xbf\xbd.yaml\"\n");
  EXPECT_EQ(Json::parse(latin1).get<std::string>(), "caf\uFFFD.yaml");
  // Valid UTF-8 is written as it is.
  EXPECT_EQ(JsonText(Json("\xc3\xa9")), "\"\xc3\xa9\"\n");
}

TEST(JsonFiles, WriteJsonAtomicallyWritesTheText) {
  TempDir dir;
  const std::string path = dir.File("x.json");
  const Json j = {{"b", 1}, {"a", {true, nullptr}}};
  WriteJsonAtomically(path, j);
  EXPECT_EQ(ReadText(path), JsonText(j));
}

// ---------------------------------------------------------------- reading

TEST(JsonFiles, ReadJsonFileReadsAFileInOrderAndNamesAMissingOne) {
  TempDir dir;
  const std::string path =
      dir.Write("x.json", "{\"b\": 1, \"a\": [true, null]}");
  const Json j = ReadJsonFile(path);
  EXPECT_EQ(j, Json({{"b", 1}, {"a", {true, nullptr}}}));
  EXPECT_EQ(j.begin().key(), "b");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadJsonFile(dir.File("none.json")); }),
                       dir.File("none.json") + ": cannot open the file"));
  const std::string bad = dir.Write("bad.json", "{\n  \"a\": }");
  EXPECT_TRUE(Contains(ErrorOf([&] { ReadJsonFile(bad); }),
                       bad + ": line 2, column 8: "));
}

TEST(JsonFiles, ParsesEveryKindOfValueInOrder) {
  const Json v = ParseJson(
      R"( {"a": [1, -2.5e1, true, false, null], "s": "x\"\u00e9\ud83d\ude00",)"
      R"( "o": {}} )",
      "test");
  ASSERT_TRUE(v.is_object());
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v.begin().key(), "a");
  const Json& a = v["a"];
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(a[0].get<double>(), 1.0);
  EXPECT_EQ(a[1].get<double>(), -25.0);
  EXPECT_TRUE(a[2].get<bool>());
  EXPECT_FALSE(a[3].get<bool>());
  EXPECT_TRUE(a[4].is_null());
  EXPECT_EQ(v["s"].get<std::string>(), "x\"\xc3\xa9\xf0\x9f\x98\x80");
  EXPECT_TRUE(v["o"].is_object());
  EXPECT_EQ(v.find("missing"), v.end());
  EXPECT_STREQ(JsonTypeName(v), "an object");
  EXPECT_STREQ(JsonTypeName(a[0]), "a number");
  EXPECT_STREQ(JsonTypeName(a[1]), "a number");
  EXPECT_STREQ(JsonTypeName(a[2]), "a bool");
  EXPECT_STREQ(JsonTypeName(a[4]), "null");
  EXPECT_STREQ(JsonTypeName(v["s"]), "a string");
  EXPECT_STREQ(JsonTypeName(a), "an array");
}

TEST(JsonFiles, ErrorsNameTheSourceLineAndColumn) {
  EXPECT_TRUE(Contains(ParseError("{\n  \"a\": 1,\n  }"),
                       "f.json: line 3, column 3: syntax error while parsing "
                       "object key - unexpected '}'; expected string literal"))
      << ParseError("{\n  \"a\": 1,\n  }");
  EXPECT_TRUE(Contains(ParseError("[1, 2"),
                       "f.json: line 1, column 6: syntax error while parsing "
                       "array - unexpected end of input; expected ']'"));
  // The place of the second digit of a number with a leading zero.
  EXPECT_TRUE(Contains(ParseError("{\"a\": 01}"),
                       "f.json: line 1, column 8: syntax error while parsing "
                       "object - unexpected number literal"));
  EXPECT_TRUE(Contains(ParseError("[1] x"),
                       "f.json: line 1, column 5: syntax error while parsing "
                       "value - invalid literal"));
  EXPECT_TRUE(Contains(ParseError("[1] x"), "expected end of input"));
  EXPECT_TRUE(Contains(ParseError("\"abc"),
                       "f.json: line 1, column 5: syntax error while parsing "
                       "value - invalid string: missing closing quote"));
  EXPECT_TRUE(Contains(ParseError("nul"), "f.json: line 1, column 4: "));
  EXPECT_TRUE(Contains(ParseError("nul"), "invalid literal"));
  EXPECT_TRUE(Contains(ParseError(""),
                       "f.json: line 1, column 1: syntax error while parsing "
                       "value - unexpected end of input"));
  // The message is nlohmann-json's without its own prefix.
  EXPECT_FALSE(Contains(ParseError("[1, 2"), "json.exception"));
  EXPECT_FALSE(Contains(ParseError("[1, 2"), "parse error at"));
}

TEST(JsonFiles, ReadingIsStrict) {
  EXPECT_TRUE(Contains(ParseError("[1,]"), "line 1, column 4:"));
  EXPECT_TRUE(Contains(ParseError("{\"a\": 1,}"), "line 1, column 9:"));
  EXPECT_TRUE(Contains(ParseError("// a comment\n1"), "line 1, column 1:"));
  EXPECT_TRUE(Contains(ParseError("[NaN]"), "line 1, column 2:"));
  EXPECT_TRUE(Contains(ParseError("['a']"), "line 1, column 2:"));
  EXPECT_TRUE(Contains(ParseError("[\"a\tb\"]"),
                       "line 1, column 4: syntax error while parsing value - "
                       "invalid string: control character U+0009"));
  EXPECT_TRUE(Contains(ParseError("[\"\\x\"]"),
                       "line 1, column 4: syntax error while parsing value - "
                       "invalid string: forbidden character after backslash"));
  // 0xe9 opens a 3-byte sequence: the quote after it is where it breaks.
  EXPECT_TRUE(Contains(ParseError("[\"caf\xe9\"]"),
                       "line 1, column 7: syntax error while parsing value - "
                       "invalid string: ill-formed UTF-8 byte"));
  // A lone low surrogate, found at its last hex digit.
  EXPECT_TRUE(Contains(ParseError("[\"\\udc00\"]"), "line 1, column 8:"));
  EXPECT_TRUE(Contains(ParseError("[\"\\udc00\"]"), "surrogate"));
  EXPECT_TRUE(
      Contains(ParseError("{\"a\": 1}\n{\"b\": 2}"), "line 2, column 1:"));
}

TEST(JsonFiles, RepeatedKeyInAnObjectIsAnErrorNamingTheKeyAndItsPlace) {
  EXPECT_TRUE(Contains(ParseError("{\"a\": 1, \"a\": 2}"),
                       "f.json: line 1, column 10: key \"a\" appears twice "
                       "in the object"));
  EXPECT_TRUE(Contains(ParseError("{\n  \"k\": 1,\n  \"k\": {}\n}"),
                       "f.json: line 3, column 3: key \"k\" appears twice"));
  // Escaped quotes and backslashes inside the key: the place is its opening
  // quote all the same.
  EXPECT_TRUE(Contains(ParseError(R"({"a\"b": 1, "a\"b": 2})"),
                       "line 1, column 13: key \"a\\\"b\" appears twice"));
  EXPECT_TRUE(Contains(ParseError(R"({"a\\": 1, "a\\": 2})"),
                       "line 1, column 12: key \"a\\\\\" appears twice"));
  // Deeper down, after a closed object with the same key.
  EXPECT_TRUE(Contains(
      ParseError(R"({"x": {"k": 1}, "y": [{"k": 1, "j": 2, "k": 3}]})"),
      "line 1, column 40: key \"k\" appears twice"));
  // The same key in different objects is fine.
  const Json ok =
      ParseJson(R"({"k": {"k": 1}, "l": [{"k": 2}, {"k": 3}]})", "f.json");
  EXPECT_EQ(ok["l"][1]["k"], 3);
}

TEST(JsonFiles, NumberBeyondTheRangeOfADoubleIsAnErrorAtTheNumber) {
  EXPECT_TRUE(Contains(ParseError("[1, -1e400]"),
                       "f.json: line 1, column 5: number overflow parsing "
                       "'-1e400' (beyond the range of a double)"))
      << ParseError("[1, -1e400]");
  EXPECT_TRUE(Contains(ParseError("{\n \"a\": 2e999}"),
                       "f.json: line 2, column 7: number overflow"))
      << ParseError("{\n \"a\": 2e999}");
  EXPECT_TRUE(Contains(ParseError("1e400"), "f.json: line 1, column 1: "));
  // Large integers become doubles; tiny ones round to zero, as in any
  // reader.
  EXPECT_EQ(ParseJson("1e-400", "f").get<double>(), 0.0);
  EXPECT_TRUE(ParseJson("123456789012345678901234567890", "f").is_number());
}

TEST(JsonFiles, NestingDeeperThan256LevelsIsRefused) {
  const std::string ok = std::string(256, '[') + std::string(256, ']');
  EXPECT_TRUE(ParseJson(ok, "f").is_array());
  const std::string deep = std::string(257, '[') + std::string(257, ']');
  EXPECT_TRUE(Contains(ParseError(deep),
                       "f.json: line 1, column 257: nesting deeper than 256 "
                       "levels"));
  EXPECT_TRUE(Contains(ParseError(std::string(100000, '[')), "nesting deeper"));
}

}  // namespace
}  // namespace coverwalk
