// Writing result files: atomically (temp file + rename, so an interrupted
// run never leaves a half-written file that looks whole) and a small JSON
// writer for summaries.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace coverwalk {

// Writes `content` to `path + ".tmp.<pid>"` and renames it over `path`.
// Throws InputError naming the file when it cannot be written (the
// temporary file is removed).
void WriteFileAtomically(const std::string& path, std::string_view content);

// Creates `dir` (and its parents) if missing; InputError naming it when it
// cannot be created or is not a directory.
void EnsureDirectory(const std::string& dir);

// Builds one JSON value in text form. Keys keep insertion order; doubles are
// printed with 17 significant digits (round-trip exact); non-finite doubles
// become null (JSON has no infinity), so readers see "unknown", never a
// made-up number.
class JsonWriter {
 public:
  JsonWriter& BeginObject();  // at top level, as a value, or after Key()
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(std::string_view key);
  JsonWriter& String(std::string_view value);
  JsonWriter& Number(double value);
  JsonWriter& Integer(int64_t value);
  JsonWriter& Bool(bool value);
  JsonWriter& Null();
  // Shorthands for Key(k).<Value>(v).
  JsonWriter& Field(std::string_view key, std::string_view value);
  JsonWriter& Field(std::string_view key, const char* value);
  JsonWriter& Field(std::string_view key, double value);
  JsonWriter& Field(std::string_view key, int64_t value);
  JsonWriter& Field(std::string_view key, int32_t value);
  JsonWriter& Field(std::string_view key, bool value);
  // The text; the writer must be back at top level (CW_CHECK).
  std::string Finish() const;

 private:
  void BeforeValue();
  std::string out_;
  // One entry per open container: true once it has an element.
  std::vector<bool> has_element_;
  bool after_key_ = false;
};

// `value` as a JSON string literal (quotes and escapes included).
std::string JsonQuote(std::string_view value);

}  // namespace coverwalk
