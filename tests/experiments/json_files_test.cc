// experiments/json_files.h: the text coverwalk's JSON files have (pretty,
// ordered, integers as integers, non-finite doubles as null).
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
using test::TempDir;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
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

}  // namespace
}  // namespace coverwalk
