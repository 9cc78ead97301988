#include "experiments/config_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <system_error>

#include "core/check.h"

namespace coverwalk {
namespace {

char Lower(char c) {
  return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
}

std::string ToLower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = Lower(c);
  return out;
}

std::string Join(const std::vector<std::string>& items, std::string_view sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += sep;
    out += items[i];
  }
  return out;
}

std::string Quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string_view Trim(std::string_view s) {
  const auto is_space = [](char c) {
    return std::isspace(static_cast<unsigned char>(c)) != 0;
  };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::optional<double> ParseDouble(std::string_view s) {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return std::nullopt;
  }
  if (s.empty()) return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || end != s.data() + s.size() ||
      !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// Integer text: digits with an optional sign. nullopt when it is not one;
// *overflow is set when it is one but does not fit.
template <typename Int>
std::optional<Int> ParseInteger(std::string_view s, bool* overflow) {
  *overflow = false;
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return std::nullopt;
  }
  if (s.empty()) return std::nullopt;
  Int value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (end != s.data() + s.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    *overflow = true;
    return std::nullopt;
  }
  if (ec != std::errc()) return std::nullopt;
  return value;
}

// True when `child` is `ancestor` or lies below it in the key-path sense.
bool IsSameOrBelow(std::string_view child, std::string_view ancestor) {
  if (child.size() < ancestor.size()) return false;
  if (child.substr(0, ancestor.size()) != ancestor) return false;
  if (child.size() == ancestor.size()) return true;
  const char next = child[ancestor.size()];
  return next == '.' || next == '[';
}

std::string FormatError(const internal::ConfigSource& source,
                        std::string_view key_path, std::string_view message) {
  std::string out = source.origin + ": ";
  out += key_path.empty() ? std::string("(top level)") : std::string(key_path);
  out += ": ";
  out += message;
  if (!key_path.empty()) {
    std::vector<std::string> related;
    for (const auto& [path, text] : source.overrides) {
      if (IsSameOrBelow(path, key_path) || IsSameOrBelow(key_path, path)) {
        related.push_back(Quoted(text));
      }
    }
    if (!related.empty()) {
      out += " [from override " + Join(related, ", ") + "]";
    }
  }
  return out;
}

std::string ChildKeyPath(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return std::string(parent) + "." + std::string(key);
}

// One step of an override's key path: a mapping key or a list index.
struct PathStep {
  std::string key;  // empty for an index step
  size_t index = 0;
  bool is_index() const { return key.empty(); }
};

bool IsKeyChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' ||
         c == '-';
}

// Parses "a.b[1].c" into steps; nullopt on bad syntax.
std::optional<std::vector<PathStep>> ParseKeyPath(std::string_view path) {
  std::vector<PathStep> steps;
  size_t i = 0;
  while (true) {
    const size_t start = i;
    while (i < path.size() && IsKeyChar(path[i])) ++i;
    if (i == start) return std::nullopt;
    steps.push_back({std::string(path.substr(start, i - start)), 0});
    while (i < path.size() && path[i] == '[') {
      const size_t digits = ++i;
      while (i < path.size() &&
             std::isdigit(static_cast<unsigned char>(path[i])) != 0) {
        ++i;
      }
      if (i == digits || i >= path.size() || path[i] != ']')
        return std::nullopt;
      size_t index = 0;
      const auto [end, ec] =
          std::from_chars(path.data() + digits, path.data() + i, index);
      if (ec != std::errc() || end != path.data() + i) return std::nullopt;
      steps.push_back({std::string(), index});
      ++i;  // ']'
    }
    if (i == path.size()) break;
    if (path[i] != '.') return std::nullopt;
    ++i;
  }
  return steps;
}

std::string StepsToPath(const std::vector<PathStep>& steps, size_t count) {
  std::string out;
  for (size_t i = 0; i < count; ++i) {
    if (steps[i].is_index()) {
      out += "[" + std::to_string(steps[i].index) + "]";
    } else {
      if (!out.empty()) out += ".";
      out += steps[i].key;
    }
  }
  return out;
}

std::string NodeKind(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "an empty value";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "the value " + Quoted(node.Scalar());
}

}  // namespace

// ---------------------------------------------------------------------------
// Names.

int EditDistance(std::string_view a_in, std::string_view b_in) {
  const std::string a = ToLower(a_in);
  const std::string b = ToLower(b_in);
  const size_t n = a.size();
  const size_t m = b.size();
  // d[i][j]: distance between the first i characters of a and j of b.
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] =
          std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

std::optional<std::string> ClosestMatch(
    std::string_view word, const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  int best_distance = std::numeric_limits<int>::max();
  const std::string lower_word = ToLower(word);
  for (const std::string& candidate : candidates) {
    const int distance = EditDistance(word, candidate);
    const size_t longer = std::max(word.size(), candidate.size());
    const size_t shorter = std::min(word.size(), candidate.size());
    const int threshold = std::max(2, static_cast<int>(longer / 3));
    const std::string lower_candidate = ToLower(candidate);
    const bool prefix =
        shorter >= 3 && (lower_candidate.starts_with(lower_word) ||
                         lower_word.starts_with(lower_candidate));
    const bool plausible = prefix || (distance <= threshold &&
                                      distance < static_cast<int>(longer));
    if (plausible && distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

std::string DidYouMean(std::string_view word,
                       const std::vector<std::string>& candidates) {
  const std::optional<std::string> guess = ClosestMatch(word, candidates);
  return guess ? "; did you mean " + Quoted(*guess) + "?" : std::string();
}

// ---------------------------------------------------------------------------
// Range.

bool Range::Contains(double x) const {
  if (lo && (lo_inclusive ? x < *lo : x <= *lo)) return false;
  if (hi && (hi_inclusive ? x > *hi : x >= *hi)) return false;
  return true;
}

std::string Range::Describe(std::string_view name) const {
  const std::string n(name);
  if (lo && hi) {
    return FormatNumber(*lo) + (lo_inclusive ? " <= " : " < ") + n +
           (hi_inclusive ? " <= " : " < ") + FormatNumber(*hi);
  }
  if (lo) return n + (lo_inclusive ? " >= " : " > ") + FormatNumber(*lo);
  if (hi) return n + (hi_inclusive ? " <= " : " < ") + FormatNumber(*hi);
  return "any number";
}

std::string FormatNumber(double value) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  CW_CHECK(ec == std::errc(), "to_chars of a double");
  return std::string(buffer, end);
}

// ---------------------------------------------------------------------------
// ConfigValue.

ConfigValue::ConfigValue(YAML::Node node, std::string key_path,
                         std::shared_ptr<const internal::ConfigSource> source)
    : node_(std::move(node)),
      key_path_(std::move(key_path)),
      source_(std::move(source)) {}

std::string ConfigValue::name() const {
  const size_t dot = key_path_.rfind('.');
  return dot == std::string::npos ? key_path_ : key_path_.substr(dot + 1);
}

InputError ConfigValue::Error(std::string_view message) const {
  return InputError(FormatError(*source_, key_path_, message));
}

std::string ConfigValue::Got() const {
  if (!node_.IsDefined() || node_.IsNull()) return "got nothing";
  if (node_.IsSequence()) return "got a list";
  if (node_.IsMap()) return "got a mapping";
  return "got " + Quoted(node_.Scalar());
}

double ConfigValue::AsDouble(const Range& range) const {
  std::optional<double> value;
  if (node_.IsScalar()) value = ParseDouble(node_.Scalar());
  if (!value) throw Error("expected a number, " + Got());
  if (!range.Contains(*value)) {
    throw Error(node_.Scalar() +
                " is out of range (accepted: " + range.Describe(name()) + ")");
  }
  return *value;
}

int ConfigValue::AsInt(const Range& range) const {
  bool overflow = false;
  std::optional<int> value;
  if (node_.IsScalar()) value = ParseInteger<int>(node_.Scalar(), &overflow);
  if (overflow) {
    throw Error(node_.Scalar() + " is too large for an integer");
  }
  if (!value) throw Error("expected an integer, " + Got());
  if (!range.Contains(*value)) {
    throw Error(node_.Scalar() +
                " is out of range (accepted: " + range.Describe(name()) + ")");
  }
  return *value;
}

uint64_t ConfigValue::AsUint64() const {
  bool overflow = false;
  std::optional<uint64_t> value;
  if (node_.IsScalar()) {
    value = ParseInteger<uint64_t>(node_.Scalar(), &overflow);
  }
  if (overflow) {
    throw Error(node_.Scalar() + " is too large (accepted: 0 to " +
                std::to_string(std::numeric_limits<uint64_t>::max()) + ")");
  }
  if (!value) throw Error("expected a non-negative integer, " + Got());
  return *value;
}

bool ConfigValue::AsBool() const {
  if (node_.IsScalar()) {
    const std::string s = ToLower(node_.Scalar());
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  throw Error("expected true or false, " + Got());
}

std::string ConfigValue::AsString() const {
  if (!node_.IsScalar()) throw Error("expected a string, " + Got());
  return node_.Scalar();
}

size_t ConfigValue::AsChoice(const std::vector<std::string>& names) const {
  if (!node_.IsScalar()) {
    throw Error("expected one of " + Join(names, ", ") + ", " + Got());
  }
  const std::string& text = node_.Scalar();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == text) return i;
  }
  const std::string message = "unknown value " + Quoted(text) +
                              DidYouMean(text, names) +
                              " (accepted: " + Join(names, ", ") + ")";
  throw Error(message);
}

std::vector<double> ConfigValue::AsDoubleList(size_t size,
                                              const Range& range) const {
  const std::string what = size == 0 ? std::string("a list of numbers")
                                     : "a list of " + std::to_string(size) +
                                           (size == 1 ? " number" : " numbers");
  if (!node_.IsSequence()) throw Error("expected " + what + ", " + Got());
  if (size != 0 && node_.size() != size) {
    throw Error("expected " + what + ", got a list of " +
                std::to_string(node_.size()));
  }
  std::vector<double> out;
  out.reserve(node_.size());
  for (const ConfigValue& element : AsList()) {
    out.push_back(element.AsDouble(range));
  }
  return out;
}

std::vector<std::string> ConfigValue::AsStringList() const {
  if (!node_.IsSequence()) throw Error("expected a list of names, " + Got());
  std::vector<std::string> out;
  out.reserve(node_.size());
  for (const ConfigValue& element : AsList()) out.push_back(element.AsString());
  return out;
}

std::vector<ConfigValue> ConfigValue::AsList() const {
  if (!node_.IsSequence()) throw Error("expected a list, " + Got());
  std::vector<ConfigValue> out;
  out.reserve(node_.size());
  for (size_t i = 0; i < node_.size(); ++i) {
    out.emplace_back(node_[i], key_path_ + "[" + std::to_string(i) + "]",
                     source_);
  }
  return out;
}

ConfigMap ConfigValue::AsMap() const {
  if (!node_.IsMap() && !node_.IsNull()) {
    throw Error("expected a mapping (key: value entries), " + Got());
  }
  return ConfigMap(node_, key_path_, source_);
}

// ---------------------------------------------------------------------------
// ConfigMap.

ConfigMap::ConfigMap(YAML::Node node, std::string key_path,
                     std::shared_ptr<const internal::ConfigSource> source)
    : node_(std::move(node)),
      key_path_(std::move(key_path)),
      source_(std::move(source)) {
  CW_CHECK(!node_.IsDefined() || node_.IsMap() || node_.IsNull(),
           "ConfigMap over a node that is not a mapping");
}

ConfigMap::ConfigMap(ConfigMap&& other) noexcept
    : node_(std::move(other.node_)),
      key_path_(std::move(other.key_path_)),
      source_(std::move(other.source_)),
      accepted_(std::move(other.accepted_)),
      finished_(other.finished_) {
  other.finished_ = true;
}

ConfigMap& ConfigMap::operator=(ConfigMap&& other) noexcept {
  if (this != &other) {
    // yaml-cpp's Node::operator= writes through to the referenced node;
    // reset() rebinds the handle instead.
    node_.reset(other.node_);
    key_path_ = std::move(other.key_path_);
    source_ = std::move(other.source_);
    accepted_ = std::move(other.accepted_);
    finished_ = other.finished_;
    other.finished_ = true;
  }
  return *this;
}

ConfigMap::~ConfigMap() {
  // A section read without Finish() would accept misspelt keys silently.
  CW_DCHECK(finished_ || std::uncaught_exceptions() > 0);
}

std::string ConfigMap::ChildPath(std::string_view key) const {
  return ChildKeyPath(key_path_, key);
}

InputError ConfigMap::Error(std::string_view message) const {
  return InputError(FormatError(*source_, key_path_, message));
}

InputError ConfigMap::KeyError(std::string_view key,
                               std::string_view message) const {
  return InputError(FormatError(*source_, ChildPath(key), message));
}

void ConfigMap::Accept(std::string_view key) {
  if (std::find(accepted_.begin(), accepted_.end(), key) == accepted_.end()) {
    accepted_.emplace_back(key);
  }
}

bool ConfigMap::Has(std::string_view key) { return Find(key).has_value(); }

std::optional<ConfigValue> ConfigMap::Find(std::string_view key) {
  Accept(key);
  if (!node_.IsMap()) return std::nullopt;
  // The const operator[] looks up without inserting.
  const YAML::Node& map = node_;
  YAML::Node child = map[std::string(key)];
  if (!child.IsDefined()) return std::nullopt;
  return ConfigValue(child, ChildPath(key), source_);
}

ConfigValue ConfigMap::Require(std::string_view key) {
  std::optional<ConfigValue> found = Find(key);
  if (found) return *found;
  std::vector<std::string> unclaimed;
  for (const std::string& present : PresentKeys()) {
    if (std::find(accepted_.begin(), accepted_.end(), present) ==
        accepted_.end()) {
      unclaimed.push_back(present);
    }
  }
  std::string message = "missing required key";
  if (std::optional<std::string> guess = ClosestMatch(key, unclaimed)) {
    message += " (found " + Quoted(*guess) + ": a misspelling?)";
  }
  throw KeyError(key, message);
}

std::optional<ConfigMap> ConfigMap::FindMap(std::string_view key) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return std::nullopt;
  return found->AsMap();
}

bool ConfigMap::Read(std::string_view key, double* value, const Range& range) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return false;
  *value = found->AsDouble(range);
  return true;
}

bool ConfigMap::Read(std::string_view key, int* value, const Range& range) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return false;
  *value = found->AsInt(range);
  return true;
}

bool ConfigMap::Read(std::string_view key, uint64_t* value) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return false;
  *value = found->AsUint64();
  return true;
}

bool ConfigMap::Read(std::string_view key, bool* value) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return false;
  *value = found->AsBool();
  return true;
}

bool ConfigMap::Read(std::string_view key, std::string* value) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return false;
  *value = found->AsString();
  return true;
}

bool ConfigMap::Read(std::string_view key, std::vector<std::string>* value) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return false;
  *value = found->AsStringList();
  return true;
}

std::vector<std::string> ConfigMap::PresentKeys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& entry : node_) {
    if (entry.first.IsScalar()) keys.push_back(entry.first.Scalar());
  }
  return keys;
}

void ConfigMap::Finish() {
  finished_ = true;
  if (!node_.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    if (!entry.first.IsScalar()) {
      throw Error("keys must be names, got " + NodeKind(entry.first) +
                  " as a key");
    }
    const std::string& key = entry.first.Scalar();
    if (!seen.insert(key).second) {
      throw KeyError(key, "duplicate key (each key may appear once)");
    }
    if (std::find(accepted_.begin(), accepted_.end(), key) != accepted_.end()) {
      continue;
    }
    std::string message = "unknown key" + DidYouMean(key, accepted_);
    if (accepted_.empty()) {
      message += " (no keys are accepted here)";
    } else {
      message += " (accepted: " + Join(accepted_, ", ") + ")";
    }
    throw KeyError(key, message);
  }
}

// ---------------------------------------------------------------------------
// ConfigDocument.

ConfigDocument::ConfigDocument(YAML::Node root, std::string origin)
    : root_(std::move(root)),
      source_(std::make_shared<internal::ConfigSource>()) {
  source_->origin = std::move(origin);
}

ConfigDocument ConfigDocument::LoadFile(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw InputError(path + ": cannot read the config file: no such file");
  }
  if (std::filesystem::is_directory(status)) {
    throw InputError(path + ": cannot read the config file: it is a folder");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in || in.bad()) {
    throw InputError(path + ": cannot read the config file");
  }
  return Parse(text.str(), path);
}

ConfigDocument ConfigDocument::Parse(const std::string& text,
                                     const std::string& origin) {
  try {
    return ConfigDocument(YAML::Load(text), origin);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) +
                     ": invalid YAML: " + e.msg);
  }
}

ConfigMap ConfigDocument::Root() const {
  if (root_.IsDefined() && !root_.IsMap() && !root_.IsNull()) {
    throw InputError(FormatError(*source_, "",
                                 "expected a mapping of sections (key: value "
                                 "entries), got " +
                                     NodeKind(root_)));
  }
  return ConfigMap(root_, "", source_);
}

void ConfigDocument::ApplyOverrides(
    const std::vector<std::string>& assignments) {
  for (const std::string& assignment : assignments) ApplyOverride(assignment);
}

void ConfigDocument::ApplyOverride(const std::string& assignment) {
  const auto fail = [&](std::string_view path, std::string_view message) {
    return InputError(source_->origin + ": " + std::string(path) +
                      ": bad override " + Quoted(assignment) + ": " +
                      std::string(message));
  };
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos) {
    throw fail(Trim(assignment), "expected key.path=value");
  }
  const std::string_view path_text =
      Trim(std::string_view(assignment).substr(0, equals));
  const std::string_view value_text =
      Trim(std::string_view(assignment).substr(equals + 1));
  const std::optional<std::vector<PathStep>> steps = ParseKeyPath(path_text);
  if (!steps) {
    throw fail(path_text,
               "the key path must be names joined by '.', each optionally "
               "followed by [index], e.g. structure.parts[0].scale");
  }
  if (value_text.empty()) throw fail(path_text, "no value after '='");
  YAML::Node value;
  try {
    value = YAML::Load(std::string(value_text));
  } catch (const YAML::Exception& e) {
    throw fail(path_text, "cannot parse the value as YAML: " + e.msg);
  }

  if (root_.IsDefined() && !root_.IsMap() && !root_.IsNull()) {
    throw InputError(
        FormatError(*source_, "",
                    "expected a mapping of sections, got " + NodeKind(root_)));
  }
  if (!root_.IsDefined() || root_.IsNull()) {
    root_.reset(YAML::Node(YAML::NodeType::Map));
  }

  // Walk down with fresh handles (never assign to a handle: yaml-cpp would
  // overwrite the node it refers to).
  YAML::Node node = root_;
  for (size_t i = 0; i < steps->size(); ++i) {
    const PathStep& step = (*steps)[i];
    const bool last = i + 1 == steps->size();
    const std::string here = StepsToPath(*steps, i);
    YAML::Node child;
    if (step.is_index()) {
      if (!node.IsSequence()) {
        throw fail(here, "cannot index " + NodeKind(node) + " with [" +
                             std::to_string(step.index) + "]");
      }
      if (step.index >= node.size()) {
        throw fail(here, "index " + std::to_string(step.index) +
                             " is out of range (the list has " +
                             std::to_string(node.size()) + " items)");
      }
      if (last) {
        node[step.index] = value;
        break;
      }
      child.reset(node[step.index]);
    } else {
      if (!node.IsMap() && !node.IsNull()) {
        throw fail(here.empty() ? std::string("(top level)") : here,
                   "cannot set key " + Quoted(step.key) + " in " +
                       NodeKind(node) + ", which is not a mapping");
      }
      if (last) {
        node[step.key] = value;
        break;
      }
      child.reset(node[step.key]);
      if (!child.IsDefined() && !(*steps)[i + 1].is_index()) {
        // A missing section: create it as an empty mapping.
        node[step.key] = YAML::Node(YAML::NodeType::Map);
        child.reset(node[step.key]);
      } else if (!child.IsDefined()) {
        throw fail(StepsToPath(*steps, i + 1), "there is no list to index");
      }
    }
    node.reset(child);
  }
  source_->overrides.emplace_back(StepsToPath(*steps, steps->size()),
                                  assignment);
}

}  // namespace coverwalk
