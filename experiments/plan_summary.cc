#include "experiments/plan_summary.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/check.h"
#include "core/errors.h"

namespace coverwalk {

JsonValue JsonValue::Bool(bool value) {
  JsonValue v;
  v.type_ = Type::kBool;
  v.bool_ = value;
  return v;
}
JsonValue JsonValue::Number(double value) {
  JsonValue v;
  v.type_ = Type::kNumber;
  v.number_ = value;
  return v;
}
JsonValue JsonValue::String(std::string value) {
  JsonValue v;
  v.type_ = Type::kString;
  v.string_ = std::move(value);
  return v;
}
JsonValue JsonValue::Array(std::vector<JsonValue> elements) {
  JsonValue v;
  v.type_ = Type::kArray;
  v.array_ = std::move(elements);
  return v;
}
JsonValue JsonValue::Object(std::vector<Member> members) {
  JsonValue v;
  v.type_ = Type::kObject;
  v.object_ = std::move(members);
  return v;
}

bool JsonValue::AsBool() const {
  CW_CHECK(type_ == Type::kBool, "JSON value is not a bool");
  return bool_;
}
double JsonValue::AsNumber() const {
  CW_CHECK(type_ == Type::kNumber, "JSON value is not a number");
  return number_;
}
const std::string& JsonValue::AsString() const {
  CW_CHECK(type_ == Type::kString, "JSON value is not a string");
  return string_;
}
const std::vector<JsonValue>& JsonValue::AsArray() const {
  CW_CHECK(type_ == Type::kArray, "JSON value is not an array");
  return array_;
}
const std::vector<JsonValue::Member>& JsonValue::AsObject() const {
  CW_CHECK(type_ == Type::kObject, "JSON value is not an object");
  return object_;
}

const JsonValue* JsonValue::Find(std::string_view key) const {
  if (type_ != Type::kObject) return nullptr;
  for (const Member& m : object_) {
    if (m.first == key) return &m.second;
  }
  return nullptr;
}

const char* JsonTypeName(JsonValue::Type type) {
  switch (type) {
    case JsonValue::Type::kNull:
      return "null";
    case JsonValue::Type::kBool:
      return "a bool";
    case JsonValue::Type::kNumber:
      return "a number";
    case JsonValue::Type::kString:
      return "a string";
    case JsonValue::Type::kArray:
      return "an array";
    case JsonValue::Type::kObject:
      return "an object";
  }
  return "?";
}

namespace {

// Nesting deeper than this is refused rather than risking the stack.
constexpr int kMaxDepth = 256;

class JsonParser {
 public:
  JsonParser(std::string_view text, const std::string& source)
      : text_(text), source_(source) {}

  JsonValue ParseDocument() {
    SkipWhitespace();
    JsonValue value = ParseValue(0);
    SkipWhitespace();
    if (pos_ != text_.size())
      Fail("unexpected " + Found() + " after the value");
    return value;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    size_t line = 1;
    size_t column = 1;
    for (size_t i = 0; i < pos_ && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw InputError(source_ + ": line " + std::to_string(line) + ", column " +
                     std::to_string(column) + ": " + what);
  }

  // The character at pos_, described for a message.
  std::string Found() const {
    if (pos_ >= text_.size()) return "end of file";
    const unsigned char c = static_cast<unsigned char>(text_[pos_]);
    if (c < 0x20 || c >= 0x7f) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "byte 0x%02x", c);
      return buf;
    }
    return std::string("'") + static_cast<char>(c) + "'";
  }

  void SkipWhitespace() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' ||
            text_[pos_] == '\r')) {
      ++pos_;
    }
  }

  bool Consume(char c) {
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }

  void ExpectLiteral(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) {
      Fail("expected a JSON value, found " + Found());
    }
    pos_ += word.size();
  }

  JsonValue ParseValue(int depth) {
    if (depth > kMaxDepth) Fail("nesting deeper than 256 levels");
    if (pos_ >= text_.size()) Fail("expected a JSON value, found end of file");
    const char c = text_[pos_];
    switch (c) {
      case '{':
        return ParseObject(depth);
      case '[':
        return ParseArray(depth);
      case '"':
        return JsonValue::String(ParseString());
      case 't':
        ExpectLiteral("true");
        return JsonValue::Bool(true);
      case 'f':
        ExpectLiteral("false");
        return JsonValue::Bool(false);
      case 'n':
        ExpectLiteral("null");
        return JsonValue();
      default:
        if (c == '-' || (c >= '0' && c <= '9')) return ParseNumber();
        Fail("expected a JSON value, found " + Found());
    }
  }

  JsonValue ParseObject(int depth) {
    ++pos_;  // '{'
    std::vector<JsonValue::Member> members;
    SkipWhitespace();
    if (Consume('}')) return JsonValue::Object(std::move(members));
    while (true) {
      SkipWhitespace();
      if (pos_ >= text_.size() || text_[pos_] != '"') {
        Fail("expected a string key, found " + Found());
      }
      const size_t key_pos = pos_;
      std::string key = ParseString();
      for (const JsonValue::Member& m : members) {
        if (m.first == key) {
          pos_ = key_pos;
          Fail("key \"" + key + "\" appears twice in the object");
        }
      }
      SkipWhitespace();
      if (!Consume(':')) Fail("expected ':' after the key, found " + Found());
      SkipWhitespace();
      JsonValue value = ParseValue(depth + 1);
      members.emplace_back(std::move(key), std::move(value));
      SkipWhitespace();
      if (Consume(',')) continue;
      if (Consume('}')) break;
      Fail("expected ',' or '}' in the object, found " + Found());
    }
    return JsonValue::Object(std::move(members));
  }

  JsonValue ParseArray(int depth) {
    ++pos_;  // '['
    std::vector<JsonValue> elements;
    SkipWhitespace();
    if (Consume(']')) return JsonValue::Array(std::move(elements));
    while (true) {
      SkipWhitespace();
      elements.push_back(ParseValue(depth + 1));
      SkipWhitespace();
      if (Consume(',')) continue;
      if (Consume(']')) break;
      Fail("expected ',' or ']' in the array, found " + Found());
    }
    return JsonValue::Array(std::move(elements));
  }

  unsigned ParseHex4() {
    if (pos_ + 4 > text_.size()) Fail("truncated \\u escape");
    unsigned value = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = text_[pos_];
      unsigned digit = 0;
      if (c >= '0' && c <= '9') {
        digit = static_cast<unsigned>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        digit = static_cast<unsigned>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        digit = static_cast<unsigned>(c - 'A' + 10);
      } else {
        Fail("expected a hex digit in the \\u escape, found " + Found());
      }
      value = value * 16 + digit;
      ++pos_;
    }
    return value;
  }

  static void AppendUtf8(unsigned cp, std::string* out) {
    if (cp < 0x80) {
      out->push_back(static_cast<char>(cp));
    } else if (cp < 0x800) {
      out->push_back(static_cast<char>(0xc0 | (cp >> 6)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3f)));
    } else if (cp < 0x10000) {
      out->push_back(static_cast<char>(0xe0 | (cp >> 12)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3f)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3f)));
    } else {
      out->push_back(static_cast<char>(0xf0 | (cp >> 18)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3f)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3f)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3f)));
    }
  }

  std::string ParseString() {
    ++pos_;  // '"'
    std::string out;
    while (true) {
      if (pos_ >= text_.size()) Fail("unterminated string");
      const char c = text_[pos_];
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (static_cast<unsigned char>(c) < 0x20) {
        Fail("control character " + Found() + " inside a string");
      }
      if (c != '\\') {
        out.push_back(c);
        ++pos_;
        continue;
      }
      ++pos_;
      if (pos_ >= text_.size()) Fail("unterminated string");
      const char e = text_[pos_++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out.push_back(e);
          break;
        case 'b':
          out.push_back('\b');
          break;
        case 'f':
          out.push_back('\f');
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'u': {
          unsigned cp = ParseHex4();
          if (cp >= 0xd800 && cp < 0xdc00) {
            if (text_.substr(pos_, 2) != "\\u") {
              Fail("high surrogate \\u escape without its low half");
            }
            pos_ += 2;
            const unsigned low = ParseHex4();
            if (low < 0xdc00 || low >= 0xe000) {
              Fail("high surrogate \\u escape without its low half");
            }
            cp = 0x10000 + ((cp - 0xd800) << 10) + (low - 0xdc00);
          } else if (cp >= 0xdc00 && cp < 0xe000) {
            Fail("lone low surrogate in a \\u escape");
          }
          AppendUtf8(cp, &out);
          break;
        }
        default:
          --pos_;
          Fail("unknown escape \\" + std::string(1, e) + " in a string");
      }
    }
  }

  JsonValue ParseNumber() {
    const size_t start = pos_;
    auto digits = [&] {
      const size_t from = pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') {
        ++pos_;
      }
      return pos_ > from;
    };
    Consume('-');
    if (Consume('0')) {
      if (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') {
        Fail("a number may not have a leading zero");
      }
    } else if (!digits()) {
      Fail("expected a digit, found " + Found());
    }
    if (Consume('.') && !digits()) {
      Fail("expected a digit after '.', found " + Found());
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (!Consume('+')) Consume('-');
      if (!digits()) Fail("expected a digit in the exponent, found " + Found());
    }
    double value = 0.0;
    const char* first = text_.data() + start;
    const char* last = text_.data() + pos_;
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range) {
      pos_ = start;
      Fail("number out of the range of a double");
    }
    if (ec != std::errc() || ptr != last) {
      pos_ = start;
      Fail("malformed number");
    }
    return JsonValue::Number(value);
  }

  std::string_view text_;
  const std::string& source_;
  size_t pos_ = 0;
};

// Typed access to a parsed summary with messages naming the file and key.
class SummaryReader {
 public:
  SummaryReader(const JsonValue& root, const std::string& source)
      : root_(root), source_(source) {}

  [[noreturn]] void Fail(const std::string& key,
                         const std::string& what) const {
    throw InputError(source_ + ": " + key + ": " + what);
  }

  // The value at dotted `key` ("roadmap.graph_nodes"); nullptr when a part
  // of the path is absent.
  const JsonValue* Lookup(const std::string& key) const {
    const JsonValue* v = &root_;
    size_t begin = 0;
    while (true) {
      const size_t dot = key.find('.', begin);
      const std::string part = key.substr(begin, dot - begin);
      if (!v->is_object()) return nullptr;
      v = v->Find(part);
      if (v == nullptr || dot == std::string::npos) return v;
      begin = dot + 1;
    }
  }

  const JsonValue& Require(const std::string& key) const {
    const JsonValue* v = Lookup(key);
    if (v == nullptr) Fail(key, "missing key (a plan summary has it)");
    return *v;
  }

  double RequiredNumber(const std::string& key) const {
    const JsonValue& v = Require(key);
    if (!v.is_number()) {
      Fail(key,
           std::string("expected a number, got ") + JsonTypeName(v.type()));
    }
    return v.AsNumber();
  }

  std::string RequiredString(const std::string& key) const {
    const JsonValue& v = Require(key);
    if (!v.is_string()) {
      Fail(key,
           std::string("expected a string, got ") + JsonTypeName(v.type()));
    }
    return v.AsString();
  }

  // Absent or null: nullopt.
  std::optional<double> OptionalNumber(const std::string& key) const {
    const JsonValue* v = Lookup(key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    if (!v->is_number()) {
      Fail(key, std::string("expected a number or null, got ") +
                    JsonTypeName(v->type()));
    }
    return v->AsNumber();
  }

  std::string OptionalString(const std::string& key) const {
    const JsonValue* v = Lookup(key);
    if (v == nullptr || v->is_null()) return "";
    if (!v->is_string()) {
      Fail(key, std::string("expected a string or null, got ") +
                    JsonTypeName(v->type()));
    }
    return v->AsString();
  }

  std::optional<bool> OptionalBool(const std::string& key) const {
    const JsonValue* v = Lookup(key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    if (!v->is_bool()) {
      Fail(key, std::string("expected true, false or null, got ") +
                    JsonTypeName(v->type()));
    }
    return v->AsBool();
  }

  PlanModeSummary Mode(const std::string& mode) const {
    PlanModeSummary m;
    const JsonValue* v = Lookup(mode);
    if (v == nullptr || v->is_null()) return m;
    if (!v->is_object()) {
      Fail(mode,
           std::string("expected an object, got ") + JsonTypeName(v->type()));
    }
    m.present = true;
    m.status = OptionalString(mode + ".status");
    m.cost = OptionalNumber(mode + ".cost");
    m.bound = OptionalNumber(mode + ".bound");
    m.gap = OptionalNumber(mode + ".gap");
    m.steps_in_subtours = OptionalNumber(mode + ".steps_in_subtours");
    m.steps_in_path = OptionalNumber(mode + ".steps_in_path");
    m.seconds = OptionalNumber(mode + ".seconds");
    m.search_seconds = OptionalNumber(mode + ".search.seconds");
    m.presolve_seconds = OptionalNumber(mode + ".presolve.seconds");
    m.verified = OptionalBool(mode + ".verification.verified");
    return m;
  }

 private:
  const JsonValue& root_;
  const std::string& source_;
};

}  // namespace

JsonValue ParseJson(std::string_view text, const std::string& source_name) {
  return JsonParser(text, source_name).ParseDocument();
}

JsonValue ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path +
                     ": cannot open the file (it is missing or not "
                     "readable)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(path + ": cannot read the file");
  return ParseJson(text.str(), path);
}

PlanSummary ParsePlanSummary(std::string_view text,
                             const std::string& source_name) {
  const JsonValue root = ParseJson(text, source_name);
  if (!root.is_object()) {
    throw InputError(source_name + ": not a plan summary (the document is " +
                     JsonTypeName(root.type()) +
                     ", expected an object with \"format\": "
                     "\"coverwalk-plan-summary\")");
  }
  const JsonValue* format = root.Find("format");
  if (format == nullptr || !format->is_string() ||
      format->AsString() != "coverwalk-plan-summary") {
    throw InputError(source_name + ": not a plan summary (\"format\" is " +
                     (format == nullptr ? std::string("missing")
                      : format->is_string()
                          ? "\"" + format->AsString() + "\""
                          : std::string(JsonTypeName(format->type()))) +
                     ", expected \"coverwalk-plan-summary\")");
  }
  const SummaryReader r(root, source_name);
  const double version = r.RequiredNumber("version");
  if (version != 1.0) {
    std::ostringstream v;
    v << version;
    throw InputError(source_name + ": plan summary version " + v.str() +
                     " is not supported (this coverwalk reads version 1)");
  }

  PlanSummary s;
  s.path = source_name;
  s.name = r.RequiredString("name");
  s.config = r.OptionalString("config");
  s.status = r.OptionalString("status");
  if (s.status.empty()) s.status = "complete";  // files before the key
  if (s.status != "complete" && s.status != "interrupted") {
    r.Fail("status", "expected \"complete\" or \"interrupted\"");
  }
  if (const std::optional<double> seed = r.OptionalNumber("seed")) {
    if (*seed < 0 || *seed != std::floor(*seed) ||
        *seed > 9.007199254740992e15) {
      r.Fail("seed", "expected a non-negative integer");
    }
    s.seed = static_cast<int64_t>(*seed);
  }
  if (const JsonValue* o = r.Lookup("overrides");
      o != nullptr && !o->is_null()) {
    if (!o->is_array()) r.Fail("overrides", "expected an array of strings");
    for (const JsonValue& e : o->AsArray()) {
      if (!e.is_string()) r.Fail("overrides", "expected an array of strings");
      s.overrides.push_back(e.AsString());
    }
  }
  s.structure_nodes = r.RequiredNumber("structure.nodes");
  s.structure_triangles = r.RequiredNumber("structure.triangles");
  s.roadmap_status = r.OptionalString("roadmap.status");
  s.graph_nodes = r.RequiredNumber("roadmap.graph_nodes");
  s.graph_edges = r.RequiredNumber("roadmap.graph_edges");
  s.arcs = r.OptionalNumber("roadmap.arcs");
  s.seconds_to_95 = r.OptionalNumber("roadmap.seconds_to_95");
  s.seconds_to_100 = r.OptionalNumber("roadmap.seconds_to_100");
  s.coverage = r.OptionalNumber("roadmap.coverage");
  s.roadmap_seconds = r.OptionalNumber("roadmap.seconds");
  s.approx = r.Mode("approx");
  s.exact = r.Mode("exact");
  s.approx_cost = r.OptionalNumber("comparison.approx_cost");
  s.exact_cost = r.OptionalNumber("comparison.exact_cost");
  s.exact_bound = r.OptionalNumber("comparison.exact_bound");
  s.exact_gap = r.OptionalNumber("comparison.exact_gap");
  s.saving = r.OptionalNumber("comparison.saving");
  // The comparison block is the summary's digest; fall back on the modes
  // when a writer left it out.
  if (!s.approx_cost) s.approx_cost = s.approx.cost;
  if (!s.exact_cost) s.exact_cost = s.exact.cost;
  if (!s.exact_gap) s.exact_gap = s.exact.gap;
  s.total_seconds = r.OptionalNumber("seconds.total");
  return s;
}

PlanSummary ReadPlanSummary(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    throw InputError(path +
                     ": no such file or folder (expected a plan "
                     "output folder or its summary.json)");
  }
  std::string file = path;
  if (fs::is_directory(st)) {
    file = (fs::path(path) / "summary.json").string();
    if (!fs::exists(file, ec)) {
      throw InputError(path +
                       ": no summary.json in this folder (it is not a "
                       "plan output folder, or its run did not "
                       "finish)");
    }
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    throw InputError(file + ": cannot open the file (it is not readable)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParsePlanSummary(text.str(), file);
}

std::optional<double> Median(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  if (n % 2 == 1) return values[n / 2];
  return 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string CsvField(std::string_view value) {
  if (value.find_first_of(",\"\r\n") == std::string_view::npos) {
    return std::string(value);
  }
  std::string out = "\"";
  for (char c : value) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string CsvNumber(std::optional<double> value) {
  if (!value || !std::isfinite(*value)) return "";
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, *value);
  CW_CHECK(ec == std::errc(), "to_chars failed");
  return std::string(buf, ptr);
}

}  // namespace coverwalk
