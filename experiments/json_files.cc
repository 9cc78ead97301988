#include "experiments/json_files.h"

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <set>
#include <vector>

#include "core/errors.h"
#include "experiments/result_files.h"

namespace coverwalk {
namespace {

using Json = nlohmann::ordered_json;

// Nesting deeper than this is refused (a summary is 5 levels deep).
constexpr int kMaxDepth = 256;

// A char iterator over the text that records how far the parser has read,
// so that errors nlohmann-json does not place (a repeated key, a number out
// of range) can be placed. The parser reads one byte at a time through it.
class TrackedIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  TrackedIterator(const char* at, const char** read_to)
      : at_(at), read_to_(read_to) {}
  reference operator*() const { return *at_; }
  TrackedIterator& operator++() {
    ++at_;
    *read_to_ = at_;
    return *this;
  }
  TrackedIterator operator++(int) {
    TrackedIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const TrackedIterator& other) const {
    return at_ == other.at_;
  }

 private:
  const char* at_;
  const char** read_to_;
};

// "line L, column C" of byte `offset` (the end of the text when past it).
std::string Place(std::string_view text, size_t offset) {
  offset = std::min(offset, text.size());
  size_t line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return "line " + std::to_string(line) + ", column " +
         std::to_string(offset - line_start + 1);
}

[[noreturn]] void Fail(std::string_view text, const std::string& source,
                       size_t offset, const std::string& what) {
  throw InputError(source + ": " + Place(text, offset) + ": " + what);
}

// nlohmann-json's message without its "[json.exception.parse_error.101]
// parse error at line L, column C: " prefix (the place is computed here).
std::string Detail(const std::string& what) {
  const size_t column = what.find(", column ");
  if (column != std::string::npos) {
    const size_t colon = what.find(": ", column);
    if (colon != std::string::npos) return what.substr(colon + 2);
  }
  const size_t bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

// The opening quote of the string token that ends just before `end` (the
// byte after its closing quote): the first quote before the closing one that
// is not escaped, i.e. not preceded by an odd run of backslashes.
size_t StringTokenStart(std::string_view text, size_t end) {
  if (end < 2) return 0;
  for (size_t q = end - 1; q-- > 0;) {
    if (text[q] != '"') continue;
    size_t backslashes = 0;
    while (backslashes < q && text[q - 1 - backslashes] == '\\') ++backslashes;
    if (backslashes % 2 == 0) return q;
  }
  return 0;
}

// The first byte of the number token the parser has just read, `read_to`
// bytes in: it has read the number and the byte after it (unless the text
// ended), and a number ends with a digit.
size_t NumberTokenStart(std::string_view text, size_t read_to) {
  size_t end = std::min(read_to, text.size());
  if (end > 0 && (text[end - 1] < '0' || text[end - 1] > '9')) --end;
  size_t start = end;
  while (start > 0 &&
         std::string_view("0123456789+-.eE").find(text[start - 1]) !=
             std::string_view::npos) {
    --start;
  }
  return start;
}

}  // namespace

std::string JsonText(const Json& value) {
  return value.dump(2, ' ', /*ensure_ascii=*/false,
                    Json::error_handler_t::replace) +
         "\n";
}

void WriteJsonAtomically(const std::string& path, const Json& value) {
  WriteFileAtomically(path, JsonText(value));
}

Json ParseJson(std::string_view text, const std::string& source_name) {
  const char* read_to = text.data();
  auto offset = [&] { return static_cast<size_t>(read_to - text.data()); };
  // The keys seen so far in each open object, innermost last.
  std::vector<std::set<std::string>> keys;
  const Json::parser_callback_t check = [&](int depth,
                                            Json::parse_event_t event,
                                            Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        if (depth >= kMaxDepth) {
          Fail(text, source_name, offset() - 1,
               "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
        }
        if (event == Json::parse_event_t::object_start) keys.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        keys.pop_back();
        break;
      case Json::parse_event_t::key: {
        const std::string& key = parsed.get_ref<const std::string&>();
        if (!keys.back().insert(key).second) {
          Fail(text, source_name, StringTokenStart(text, offset()),
               "key " + Json(key).dump() + " appears twice in the object");
        }
        break;
      }
      case Json::parse_event_t::array_end:
      case Json::parse_event_t::value:
        break;
    }
    return true;
  };
  const TrackedIterator first(text.data(), &read_to);
  const TrackedIterator last(text.data() + text.size(), &read_to);
  try {
    return Json::parse(first, last, check, /*allow_exceptions=*/true,
                       /*ignore_comments=*/false);
  } catch (const Json::parse_error& e) {
    // e.byte counts the bytes read, the one the parser stopped at included
    // (the end of the text counts as one).
    Fail(text, source_name, e.byte == 0 ? 0 : e.byte - 1, Detail(e.what()));
  } catch (const Json::out_of_range& e) {
    // A number beyond a double's range (1e400): its token was just read.
    Fail(text, source_name, NumberTokenStart(text, offset()),
         Detail(e.what()) + " (beyond the range of a double)");
  } catch (const Json::exception& e) {
    Fail(text, source_name, offset(), Detail(e.what()));
  }
}

Json ReadJsonFile(const std::string& path) {
  return ParseJson(ReadFileToString(path), path);
}

const char* JsonTypeName(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return "a bool";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "a number";
    case Json::value_t::string:
      return "a string";
    case Json::value_t::array:
      return "an array";
    case Json::value_t::object:
      return "an object";
    case Json::value_t::binary:
      return "binary data";
    case Json::value_t::discarded:
      return "a discarded value";
  }
  return "?";
}

}  // namespace coverwalk
