// A strict, reusable reader for YAML configs (yaml-cpp underneath).
//
// It walks a YAML mapping by key path ("sonar.max_range",
// "structure.parts[1].scale"), reads typed values, checks ranges and tracks
// which keys the reading code asked for, so that a key nobody asked for is an
// error rather than a silently ignored typo. Every failure is an InputError
// whose text starts with the origin (the config file) and the key path:
//
//   configs/sphere.yaml: sonar.max_rnge: unknown key; did you mean
//       'max_range'? (accepted: field_of_view_deg, min_range, max_range, ...)
//   configs/sphere.yaml: sonar.max_range: expected a number, got 'abc'
//   configs/sphere.yaml: sonar.max_range: -3 is out of range (accepted:
//       max_range > 0)
//   configs/sphere.yaml: structure.parts: missing required key
//
// Overrides ("key.path=value", for `--set` on the command line) are applied
// to the YAML tree before anything is read, so they go through exactly the
// same checks; a message about an overridden key (or a section holding one)
// ends with "[from override 'key.path=value']".
//
// Typical use, one function per section:
//
//   ConfigDocument doc = ConfigDocument::LoadFile(path);
//   doc.ApplyOverrides(overrides);
//   ConfigMap root = doc.Root();
//   if (std::optional<ConfigMap> sonar = root.FindMap("sonar")) {
//     sonar->Read("max_range", &options.max_range, Range::Above(0));
//     sonar->Finish();                     // unknown keys -> InputError
//   }
//   root.Finish();
//
// A key that is absent leaves the destination untouched, so the in-class
// defaults of the options structs stay the defaults.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/errors.h"

namespace coverwalk {

// Optimal-string-alignment distance (Levenshtein plus adjacent
// transpositions), case-insensitive: the cost of turning `a` into `b`.
int EditDistance(std::string_view a, std::string_view b);

// The candidate closest to `word` by EditDistance, when it is close enough
// to be a plausible misspelling: distance <= max(2, longer length / 3) and
// shorter than the longer of the two (so "kk" suggests "k", "x" does not),
// or one is a prefix of the other (at least 3 characters). Ties go to the
// earlier candidate.
std::optional<std::string> ClosestMatch(
    std::string_view word, const std::vector<std::string>& candidates);

// "; did you mean 'x'?" with x = ClosestMatch(word, candidates), or "" when
// nothing is close: the one wording of every unknown-name message (config
// keys and values, sweep file keys, command names), e.g.
//   "unknown key" + DidYouMean(key, accepted) + " (accepted: ...)".
std::string DidYouMean(std::string_view word,
                       const std::vector<std::string>& candidates);

// The accepted interval of a number; each bound inclusive or exclusive.
struct Range {
  std::optional<double> lo;
  std::optional<double> hi;
  bool lo_inclusive = true;
  bool hi_inclusive = true;

  static Range Any() { return {}; }
  static Range AtLeast(double lo) { return {lo, std::nullopt, true, true}; }
  static Range Above(double lo) { return {lo, std::nullopt, false, true}; }
  static Range AtMost(double hi) { return {std::nullopt, hi, true, true}; }
  static Range Closed(double lo, double hi) { return {lo, hi, true, true}; }
  static Range Open(double lo, double hi) { return {lo, hi, false, false}; }
  // lo < x <= hi.
  static Range OpenClosed(double lo, double hi) {
    return {lo, hi, false, true};
  }
  // lo <= x < hi.
  static Range ClosedOpen(double lo, double hi) {
    return {lo, hi, true, false};
  }

  bool Contains(double x) const;
  // The range as an inequality on `name`, e.g. "0 < max_incidence_deg <= 90".
  std::string Describe(std::string_view name) const;
};

// Shortest decimal text that reads back as `value` ("0.001", "1e+20", "5").
std::string FormatNumber(double value);

namespace internal {
// What every value of one document shares: where it came from.
struct ConfigSource {
  std::string origin;  // the file path as given, or a label
  // Canonical key path of each override -> the override as written.
  std::vector<std::pair<std::string, std::string>> overrides;
};
}  // namespace internal

class ConfigMap;

// One YAML node and its key path. Conversions throw InputError naming the
// origin, the key path and the offending text.
class ConfigValue {
 public:
  ConfigValue(YAML::Node node, std::string key_path,
              std::shared_ptr<const internal::ConfigSource> source);

  const std::string& key_path() const { return key_path_; }
  // The last key or index of the path ("max_range", "parts[1]").
  std::string name() const;
  const YAML::Node& node() const { return node_; }

  bool IsNull() const { return node_.IsNull(); }
  bool IsScalar() const { return node_.IsScalar(); }
  bool IsList() const { return node_.IsSequence(); }
  bool IsMap() const { return node_.IsMap(); }

  // A finite number (integer or decimal, optional exponent) in `range`.
  double AsDouble(const Range& range = Range::Any()) const;
  // An integer that fits an int, in `range`. "1.5" and "1e3" are rejected.
  int AsInt(const Range& range = Range::Any()) const;
  // A non-negative integer (seeds).
  uint64_t AsUint64() const;
  // true/false (also yes/no, on/off), any case.
  bool AsBool() const;
  // Any scalar, as written. Null and lists/mappings are rejected.
  std::string AsString() const;
  // One of `names` (exact); otherwise "unknown value 'x'; did you mean ...
  // (accepted: ...)". Returns the index into `names`.
  size_t AsChoice(const std::vector<std::string>& names) const;
  template <typename Enum>
  Enum AsEnum(
      std::initializer_list<std::pair<std::string_view, Enum>> choices) const;
  // A list of numbers, each in `range`; `size` = 0 accepts any length.
  std::vector<double> AsDoubleList(size_t size = 0,
                                   const Range& range = Range::Any()) const;
  // Exactly N numbers, e.g. a point [x, y, z].
  template <size_t N>
  std::array<double, N> AsDoubleArray(const Range& range = Range::Any()) const;
  std::vector<std::string> AsStringList() const;
  // The elements of a list, with key paths "key[i]".
  std::vector<ConfigValue> AsList() const;
  // A mapping; null (a key with nothing after the colon) is an empty one.
  ConfigMap AsMap() const;

  // "origin: key.path: message [from override ...]", to throw.
  InputError Error(std::string_view message) const;

 private:
  // "got 'abc'", "got nothing", "got a list", "got a mapping".
  std::string Got() const;

  YAML::Node node_;
  std::string key_path_;
  std::shared_ptr<const internal::ConfigSource> source_;
};

// A YAML mapping that records which keys were asked for. Every Find / Require
// / Has / Read registers its key as accepted (present or not); Finish() then
// rejects any key present in the document that was never asked for, with a
// did-you-mean from the accepted keys, and rejects duplicate keys.
// Finish() must be called once the section is read (a debug check enforces
// it); before, a key that nobody reads is silently ignored.
class ConfigMap {
 public:
  ConfigMap(YAML::Node node, std::string key_path,
            std::shared_ptr<const internal::ConfigSource> source);
  ConfigMap(ConfigMap&& other) noexcept;
  ConfigMap& operator=(ConfigMap&& other) noexcept;
  ConfigMap(const ConfigMap&) = delete;
  ConfigMap& operator=(const ConfigMap&) = delete;
  ~ConfigMap();

  const std::string& key_path() const { return key_path_; }

  // True when `key` is present (null counts as present).
  bool Has(std::string_view key);
  std::optional<ConfigValue> Find(std::string_view key);
  // Throws "origin: path.key: missing required key" when absent (and names a
  // present, not yet accepted key that looks like a misspelling of it).
  ConfigValue Require(std::string_view key);
  std::optional<ConfigMap> FindMap(std::string_view key);

  // Optional typed reads: when `key` is present, convert (throwing on a bad
  // value) into *value and return true; otherwise leave *value alone.
  bool Read(std::string_view key, double* value,
            const Range& range = Range::Any());
  bool Read(std::string_view key, int* value,
            const Range& range = Range::Any());
  bool Read(std::string_view key, uint64_t* value);
  bool Read(std::string_view key, bool* value);
  bool Read(std::string_view key, std::string* value);
  bool Read(std::string_view key, std::vector<std::string>* value);
  template <size_t N>
  bool Read(std::string_view key, std::array<double, N>* value,
            const Range& range = Range::Any());
  template <typename Enum>
  bool ReadEnum(
      std::string_view key,
      std::initializer_list<std::pair<std::string_view, Enum>> choices,
      Enum* value);

  // Throws for the first key present but never asked for, or a duplicate.
  void Finish();

  // Accepted keys in the order they were first asked for.
  const std::vector<std::string>& accepted_keys() const { return accepted_; }
  // Keys present in the document, in document order.
  std::vector<std::string> PresentKeys() const;

  // "origin: key.path: message" for the mapping itself.
  InputError Error(std::string_view message) const;
  // The same for one of its keys (present or not).
  InputError KeyError(std::string_view key, std::string_view message) const;
  std::string ChildPath(std::string_view key) const;

 private:
  void Accept(std::string_view key);

  YAML::Node node_;
  std::string key_path_;
  std::shared_ptr<const internal::ConfigSource> source_;
  std::vector<std::string> accepted_;
  bool finished_ = false;
};

// A parsed YAML document and its origin. The root must be a mapping (an empty
// document is an empty mapping).
class ConfigDocument {
 public:
  // Throws InputError "path: cannot read ..." or "path:line:column: invalid
  // YAML: ...".
  static ConfigDocument LoadFile(const std::string& path);
  // `origin` labels messages (e.g. a file name or "<test>").
  static ConfigDocument Parse(const std::string& text,
                              const std::string& origin);

  // Applies "key.path=value": the value is parsed as YAML (so "12", "true",
  // "[1, 2, 3]" and "{min: [0,0,0], max: [1,1,1]}" all work) and replaces or
  // creates the node at the key path; missing mappings along the path are
  // created, list indices must exist. Key paths: names of letters, digits,
  // '_' and '-', joined by '.', each optionally followed by [index].
  void ApplyOverride(const std::string& assignment);
  void ApplyOverrides(const std::vector<std::string>& assignments);

  const std::string& origin() const { return source_->origin; }
  // A fresh view of the root mapping (its own accepted-key record).
  ConfigMap Root() const;
  const YAML::Node& root_node() const { return root_; }

 private:
  ConfigDocument(YAML::Node root, std::string origin);

  YAML::Node root_;
  std::shared_ptr<internal::ConfigSource> source_;
};

// ---------------------------------------------------------------------------
// Templates.

template <typename Enum>
Enum ConfigValue::AsEnum(
    std::initializer_list<std::pair<std::string_view, Enum>> choices) const {
  std::vector<std::string> names;
  names.reserve(choices.size());
  for (const auto& choice : choices) names.emplace_back(choice.first);
  return (choices.begin() + AsChoice(names))->second;
}

template <size_t N>
std::array<double, N> ConfigValue::AsDoubleArray(const Range& range) const {
  const std::vector<double> values = AsDoubleList(N, range);
  std::array<double, N> out;
  for (size_t i = 0; i < N; ++i) out[i] = values[i];
  return out;
}

template <size_t N>
bool ConfigMap::Read(std::string_view key, std::array<double, N>* value,
                     const Range& range) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return false;
  *value = found->AsDoubleArray<N>(range);
  return true;
}

template <typename Enum>
bool ConfigMap::ReadEnum(
    std::string_view key,
    std::initializer_list<std::pair<std::string_view, Enum>> choices,
    Enum* value) {
  std::optional<ConfigValue> found = Find(key);
  if (!found) return false;
  *value = found->AsEnum(choices);
  return true;
}

}  // namespace coverwalk
