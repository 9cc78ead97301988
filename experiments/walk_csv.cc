#include "experiments/walk_csv.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <istream>
#include <limits>
#include <sstream>
#include <string_view>

#include "core/errors.h"

namespace coverwalk {
namespace {

constexpr std::string_view kWalkCsvHeader =
    "step,arc,x,y,z,yaw_deg,pitch_deg,length_m";
constexpr size_t kWalkCsvFields = 8;
constexpr const char* kFieldNames[kWalkCsvFields] = {
    "step", "arc", "x", "y", "z", "yaw_deg", "pitch_deg", "length_m"};

std::vector<std::string_view> SplitCommas(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t begin = 0;
  while (true) {
    const size_t comma = line.find(',', begin);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(begin));
      return fields;
    }
    fields.push_back(line.substr(begin, comma - begin));
    begin = comma + 1;
  }
}

// A plain decimal integer (optional '-', digits, nothing else).
bool ParseInteger(std::string_view text, int64_t* value) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

// A finite decimal number.
bool ParseFinite(std::string_view text, double* value) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

}  // namespace

std::vector<WalkWaypoint> WalkWaypoints(const CoverageGraph& graph,
                                        const Walk& walk) {
  std::vector<WalkWaypoint> rows;
  rows.reserve(walk.arcs.size() + 1);
  auto row = [&](int64_t step, int32_t arc, int32_t node, double yaw,
                 double length) {
    WalkWaypoint w;
    w.step = step;
    w.arc = arc;
    w.pose = graph.nodes[static_cast<size_t>(node)];
    w.yaw = yaw;
    w.length = length;
    rows.push_back(w);
  };
  const double first_yaw =
      walk.arcs.empty() ? 0.0
                        : graph.arcs[static_cast<size_t>(walk.arcs[0])].yaw;
  row(0, -1, graph.depot, first_yaw, 0.0);
  double length = 0.0;
  for (size_t k = 0; k < walk.arcs.size(); ++k) {
    const GraphArc& arc = graph.arcs[static_cast<size_t>(walk.arcs[k])];
    length += arc.cost;
    row(static_cast<int64_t>(k + 1), walk.arcs[k], arc.head, arc.yaw, length);
  }
  return rows;
}

std::string WalkCsv(const CoverageGraph& graph, const Walk& walk) {
  std::ostringstream out;
  out.precision(12);
  out << kWalkCsvHeader << "\n";
  for (const WalkWaypoint& w : WalkWaypoints(graph, walk)) {
    const Vec3& p = w.pose.position;
    out << w.step << "," << w.arc << "," << p.x() << "," << p.y() << ","
        << p.z() << "," << w.yaw * 180.0 / kPi << ","
        << w.pose.pitch * 180.0 / kPi << "," << w.length << "\n";
  }
  return out.str();
}

Walk WalkOfWaypoints(const std::vector<WalkWaypoint>& rows) {
  Walk walk;
  for (size_t k = 1; k < rows.size(); ++k) walk.arcs.push_back(rows[k].arc);
  walk.cost = rows.empty() ? 0.0 : rows.back().length;
  return walk;
}

std::vector<WalkWaypoint> ParseWalkCsv(std::istream& in,
                                       const std::string& source_name) {
  auto error = [&](int64_t line, const std::string& what) {
    return InputError(source_name + ", line " + std::to_string(line) + ": " +
                      what);
  };
  std::vector<WalkWaypoint> rows;
  bool have_header = false;
  int64_t line_number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (!have_header) {
      if (line != kWalkCsvHeader) {
        throw error(line_number, "found '" + line + "', expected the header '" +
                                     std::string(kWalkCsvHeader) + "'");
      }
      have_header = true;
      continue;
    }
    const std::vector<std::string_view> fields = SplitCommas(line);
    if (fields.size() != kWalkCsvFields) {
      throw error(line_number, std::to_string(fields.size()) +
                                   " fields, expected " +
                                   std::to_string(kWalkCsvFields) + " (" +
                                   std::string(kWalkCsvHeader) + ")");
    }
    int64_t step = 0;
    int64_t arc = 0;
    if (!ParseInteger(fields[0], &step) || step < 0) {
      throw error(line_number, "step '" + std::string(fields[0]) +
                                   "' is not an integer >= 0");
    }
    if (!ParseInteger(fields[1], &arc) ||
        arc > std::numeric_limits<int32_t>::max() ||
        arc < std::numeric_limits<int32_t>::min()) {
      throw error(line_number, "arc '" + std::string(fields[1]) +
                                   "' is not a 32-bit integer");
    }
    double numbers[kWalkCsvFields] = {};
    for (size_t f = 2; f < kWalkCsvFields; ++f) {
      if (!ParseFinite(fields[f], &numbers[f])) {
        throw error(line_number, std::string(kFieldNames[f]) + " '" +
                                     std::string(fields[f]) +
                                     "' is not a finite number");
      }
    }
    if (rows.empty()) {
      if (arc != -1) {
        throw error(line_number, "the first row (the depot) has arc " +
                                     std::to_string(arc) + ", expected -1");
      }
    } else if (arc < 0) {
      throw error(line_number, "arc " + std::to_string(arc) +
                                   " is negative (only the first row, the "
                                   "depot, has arc -1)");
    }
    WalkWaypoint w;
    w.step = step;
    w.arc = static_cast<int32_t>(arc);
    w.pose.position = Vec3(numbers[2], numbers[3], numbers[4]);
    w.yaw = numbers[5] * kPi / 180.0;
    w.pose.pitch = numbers[6] * kPi / 180.0;
    w.length = numbers[7];
    rows.push_back(w);
  }
  if (in.bad()) throw error(line_number, "read error");
  if (!have_header) {
    throw error(line_number + 1, "the file is empty, expected the header '" +
                                     std::string(kWalkCsvHeader) + "'");
  }
  if (rows.empty()) {
    throw error(line_number + 1,
                "no rows after the header, expected at least the depot row "
                "(arc -1)");
  }
  return rows;
}

std::vector<WalkWaypoint> ReadWalkCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw InputError(path +
                     ": cannot open the walk file (it is missing or not "
                     "readable)");
  }
  return ParseWalkCsv(file, path);
}

}  // namespace coverwalk
