// Reading the JSON files coverwalk writes (summary.json, sweep.json) in
// tests, by dotted key path, through nlohmann-json.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace coverwalk::test {

// `text` parsed, keys in the file's order; a test failure and null when it
// is not JSON.
inline nlohmann::ordered_json ParseJsonOrFail(const std::string& text) {
  nlohmann::ordered_json doc =
      nlohmann::ordered_json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) {
    ADD_FAILURE() << "not JSON:\n" << text;
    return nullptr;
  }
  return doc;
}

// The value at the dotted key path `path` of `doc`
// ("exact.verification.verified"); nullptr when a part is missing.
inline const nlohmann::ordered_json* JsonAt(const nlohmann::ordered_json& doc,
                                            const std::string& path) {
  const nlohmann::ordered_json* v = &doc;
  size_t begin = 0;
  while (true) {
    const size_t dot = path.find('.', begin);
    const auto it = v->find(path.substr(begin, dot - begin));
    if (it == v->end()) return nullptr;
    v = &*it;
    if (dot == std::string::npos) return v;
    begin = dot + 1;
  }
}
// Not on a temporary: the pointer would outlive it.
const nlohmann::ordered_json* JsonAt(nlohmann::ordered_json&& doc,
                                     const std::string& path) = delete;

// The top-level keys of `doc`, in order.
inline std::vector<std::string> JsonKeys(const nlohmann::ordered_json& doc) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : doc.items()) keys.push_back(key);
  return keys;
}

}  // namespace coverwalk::test
