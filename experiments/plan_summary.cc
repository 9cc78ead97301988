#include "experiments/plan_summary.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/check.h"
#include "core/errors.h"
#include "experiments/json_files.h"

namespace coverwalk {

namespace {

using Json = nlohmann::ordered_json;

// Typed access to a parsed summary with messages naming the file and key.
class SummaryReader {
 public:
  SummaryReader(const Json& root, const std::string& source)
      : root_(root), source_(source) {}

  [[noreturn]] void Fail(const std::string& key,
                         const std::string& what) const {
    throw InputError(source_ + ": " + key + ": " + what);
  }

  // The value at dotted `key` ("roadmap.graph_nodes"); nullptr when a part
  // of the path is absent.
  const Json* Lookup(const std::string& key) const {
    const Json* v = &root_;
    size_t begin = 0;
    while (true) {
      const size_t dot = key.find('.', begin);
      const std::string part = key.substr(begin, dot - begin);
      if (!v->is_object()) return nullptr;
      const auto it = v->find(part);
      v = it == v->end() ? nullptr : &*it;
      if (v == nullptr || dot == std::string::npos) return v;
      begin = dot + 1;
    }
  }

  const Json& Require(const std::string& key) const {
    const Json* v = Lookup(key);
    if (v == nullptr) Fail(key, "missing key (a plan summary has it)");
    return *v;
  }

  double RequiredNumber(const std::string& key) const {
    const Json& v = Require(key);
    if (!v.is_number()) {
      Fail(key, std::string("expected a number, got ") + JsonTypeName(v));
    }
    return v.get<double>();
  }

  std::string RequiredString(const std::string& key) const {
    const Json& v = Require(key);
    if (!v.is_string()) {
      Fail(key, std::string("expected a string, got ") + JsonTypeName(v));
    }
    return v.get<std::string>();
  }

  // Absent or null: nullopt.
  std::optional<double> OptionalNumber(const std::string& key) const {
    const Json* v = Lookup(key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    if (!v->is_number()) {
      Fail(key,
           std::string("expected a number or null, got ") + JsonTypeName(*v));
    }
    return v->get<double>();
  }

  std::string OptionalString(const std::string& key) const {
    const Json* v = Lookup(key);
    if (v == nullptr || v->is_null()) return "";
    if (!v->is_string()) {
      Fail(key,
           std::string("expected a string or null, got ") + JsonTypeName(*v));
    }
    return v->get<std::string>();
  }

  std::optional<bool> OptionalBool(const std::string& key) const {
    const Json* v = Lookup(key);
    if (v == nullptr || v->is_null()) return std::nullopt;
    if (!v->is_boolean()) {
      Fail(key, std::string("expected true, false or null, got ") +
                    JsonTypeName(*v));
    }
    return v->get<bool>();
  }

  PlanModeSummary Mode(const std::string& mode) const {
    PlanModeSummary m;
    const Json* v = Lookup(mode);
    if (v == nullptr || v->is_null()) return m;
    if (!v->is_object()) {
      Fail(mode, std::string("expected an object, got ") + JsonTypeName(*v));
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
  const Json& root_;
  const std::string& source_;
};

}  // namespace

PlanSummary ParsePlanSummary(std::string_view text,
                             const std::string& source_name) {
  const Json root = ParseJson(text, source_name);
  if (!root.is_object()) {
    throw InputError(source_name + ": not a plan summary (the document is " +
                     JsonTypeName(root) +
                     ", expected an object with \"format\": "
                     "\"coverwalk-plan-summary\")");
  }
  const SummaryReader r(root, source_name);
  const Json* format = r.Lookup("format");
  if (format == nullptr || !format->is_string() ||
      format->get<std::string>() != "coverwalk-plan-summary") {
    throw InputError(source_name + ": not a plan summary (\"format\" is " +
                     (format == nullptr ? std::string("missing")
                      : format->is_string()
                          ? "\"" + format->get<std::string>() + "\""
                          : std::string(JsonTypeName(*format))) +
                     ", expected \"coverwalk-plan-summary\")");
  }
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
  if (const Json* o = r.Lookup("overrides"); o != nullptr && !o->is_null()) {
    if (!o->is_array()) r.Fail("overrides", "expected an array of strings");
    for (const Json& e : *o) {
      if (!e.is_string()) r.Fail("overrides", "expected an array of strings");
      s.overrides.push_back(e.get<std::string>());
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
