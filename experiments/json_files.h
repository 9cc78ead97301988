// The JSON files coverwalk writes (plan's and solve's summary.json, a
// sweep's sweep.json) and reads back (table, sweep, a plan folder's earlier
// run), through nlohmann-json's ordered_json: objects keep insertion order,
// so a file's keys come in the order the writer put them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace coverwalk {

// The text of `value`: pretty-printed with a 2-space indent, keys in
// insertion order, and a trailing newline. Integers are printed as integers;
// doubles as the shortest text that parses back to the same double, with a
// ".0" when integral (so a reader can tell 3.0 from 3); non-finite doubles as
// null (JSON has no infinity or NaN: readers see "unknown", never a made-up
// number). Bytes of a string that are not valid UTF-8 are written as U+FFFD
// (a file name in another encoding must not keep a finished run from writing
// its summary).
std::string JsonText(const nlohmann::ordered_json& value);

// WriteFileAtomically(path, JsonText(value)) (result_files.h).
void WriteJsonAtomically(const std::string& path,
                         const nlohmann::ordered_json& value);

// Parses one JSON document strictly: RFC 8259 (no comments, no trailing
// commas, nothing but whitespace after the value, strings in UTF-8, numbers
// within a double's range), objects in the text's key order, nesting at most
// 256 deep. A key that appears twice in one object is an error too (JSON
// leaves its meaning open; nlohmann-json alone would keep the last one). Any
// of these is an InputError "<source_name>: line L, column C: <what is
// wrong>", L and C counted from 1, C in bytes.
nlohmann::ordered_json ParseJson(std::string_view text,
                                 const std::string& source_name);

// ParseJson of a file's contents; InputError "<path>: cannot open ..." when
// it cannot be read.
nlohmann::ordered_json ReadJsonFile(const std::string& path);

// "null", "a bool", "a number", "a string", "an array" or "an object", for
// messages.
const char* JsonTypeName(const nlohmann::ordered_json& value);

}  // namespace coverwalk
