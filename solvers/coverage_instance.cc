#include "solvers/coverage_instance.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/errors.h"

namespace coverwalk {
namespace {

constexpr std::string_view kMagic = "coverwalk-instance";
constexpr int64_t kVersion = 1;
constexpr int64_t kMaxCount = std::numeric_limits<int32_t>::max();
constexpr int64_t kMaxNodesWithoutCoords = int64_t{1} << 20;

// Reads non-blank lines with comments removed, split into tokens, and
// remembers the 1-based number of the line they came from.
class LineReader {
public:
  LineReader(std::istream &in, const std::string &source)
      : in_(in), source_(source) {}

  // The next line with at least one token, or false at end of input.
  bool Next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_number_;
      tokens_.clear();
      const std::size_t hash = line.find('#');
      if (hash != std::string::npos)
        line.resize(hash);
      std::size_t pos = 0;
      constexpr std::string_view kSpace = " \t\r\f\v";
      while (true) {
        pos = line.find_first_not_of(kSpace, pos);
        if (pos == std::string::npos)
          break;
        std::size_t end = line.find_first_of(kSpace, pos);
        if (end == std::string::npos)
          end = line.size();
        tokens_.push_back(line.substr(pos, end - pos));
        pos = end;
      }
      if (!tokens_.empty())
        return true;
    }
    if (in_.bad()) {
      throw InputError(source_ + ": read error after line " +
                       std::to_string(line_number_));
    }
    tokens_.clear();
    at_end_ = true;
    return false;
  }

  const std::vector<std::string> &tokens() const { return tokens_; }

  // Throws InputError "<source>, line <L>: <message>"; at end of input L is
  // the last line of the file.
  [[noreturn]] void Fail(const std::string &message) const {
    std::string where = source_ + ", line " + std::to_string(line_number_);
    if (at_end_)
      where += " (end of file)";
    throw InputError(where + ": " + message);
  }
  [[noreturn]] void FailAt(int64_t line, const std::string &message) const {
    throw InputError(source_ + ", line " + std::to_string(line) + ": " +
                     message);
  }
  int64_t line_number() const { return line_number_; }

  // Token `i` as a decimal integer in [lo, hi]; `what` names it.
  int64_t Integer(std::size_t i, const char *what, int64_t lo,
                  int64_t hi) const {
    const std::string &token = tokens_[i];
    int64_t value = 0;
    const char *first = token.data();
    const char *last = first + token.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range && ptr == last) {
      Fail(std::string(what) + " '" + token + "' is out of range [" +
           std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    if (ec != std::errc() || ptr != last) {
      Fail(std::string("expected an integer ") + what + ", found '" + token +
           "'");
    }
    if (value < lo || value > hi) {
      Fail(std::string(what) + " " + token + " out of range [" +
           std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return value;
  }

  // Token `i` as an index in [0, size); `what` names it.
  int32_t Index(std::size_t i, const char *what, int64_t size) const {
    const std::string &token = tokens_[i];
    int64_t value = 0;
    const char *first = token.data();
    const char *last = first + token.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ptr != last ||
        (ec != std::errc() && ec != std::errc::result_out_of_range)) {
      Fail(std::string("expected an integer ") + what + ", found '" + token +
           "'");
    }
    if (ec == std::errc::result_out_of_range || value < 0 || value >= size) {
      Fail(std::string(what) + " " + token + " out of range [0, " +
           std::to_string(size) + ")");
    }
    return static_cast<int32_t>(value);
  }

  // Token `i` as a finite decimal number; `what` names it.
  double Finite(std::size_t i, const char *what) const {
    const std::string &token = tokens_[i];
    double value = 0.0;
    const char *first = token.data();
    const char *last = first + token.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range && ptr == last) {
      Fail(std::string(what) + " '" + token +
           "' is outside the range of a double (magnitude above 1.8e308 or "
           "non-zero below 4.9e-324)");
    }
    if (ec != std::errc() || ptr != last) {
      Fail(std::string("expected a number for ") + what + ", found '" + token +
           "'");
    }
    if (!std::isfinite(value)) {
      Fail(std::string(what) + " '" + token + "' is not finite");
    }
    return value;
  }

private:
  std::istream &in_;
  const std::string &source_;
  std::vector<std::string> tokens_;
  int64_t line_number_ = 0;
  bool at_end_ = false;
};

std::string Quoted(const std::vector<std::string> &tokens) {
  std::string text;
  for (const std::string &token : tokens) {
    if (!text.empty())
      text += ' ';
    text += token;
  }
  constexpr std::size_t kMaxShown = 80;
  if (text.size() > kMaxShown)
    text = text.substr(0, kMaxShown) + "...";
  return "'" + text + "'";
}

// Appends `value` with 17 significant digits (%.17g, independent of the
// locale): enough to read every double back bit-exact.
void AppendDouble(double value, std::string *out) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value,
                                       std::chars_format::general, 17);
  // 64 bytes hold any double at 17 digits; ec cannot be set.
  out->append(buffer, ec == std::errc() ? ptr : buffer);
}

// The shortest text that reads back to `value`, for messages.
std::string Shortest(double value) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, ec == std::errc() ? ptr : buffer);
}

void AppendInt(int64_t value, std::string *out) {
  char buffer[24];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out->append(buffer, ec == std::errc() ? ptr : buffer);
}

} // namespace

CoverageGraph ParseCoverageInstance(std::istream &in,
                                    const std::string &source_name) {
  LineReader reader(in, source_name);

  // Magic and version.
  if (!reader.Next()) {
    reader.Fail("empty input, expected 'coverwalk-instance 1'");
  }
  {
    const auto &t = reader.tokens();
    if (t[0] != kMagic) {
      reader.Fail("expected 'coverwalk-instance 1' (not a coverwalk instance)"
                  ", found " +
                  Quoted(t));
    }
    if (t.size() != 2) {
      reader.Fail("expected 'coverwalk-instance 1', found " + Quoted(t));
    }
    if (t[1] != std::to_string(kVersion)) {
      reader.Fail("unsupported version '" + t[1] +
                  "', expected 'coverwalk-instance 1'");
    }
  }

  // Header: nodes, depot, targets in any order, then arcs.
  std::optional<int64_t> num_nodes;
  std::optional<int64_t> num_targets;
  std::optional<int64_t> depot; // range-checked once N is known
  int64_t depot_line = 0;
  int64_t nodes_line = 0;
  int64_t targets_line = 0;
  int64_t num_arcs = 0;
  while (true) {
    if (!reader.Next()) {
      reader.Fail("missing header key 'arcs <M>'");
    }
    const auto &t = reader.tokens();
    const std::string &key = t[0];
    const bool known =
        key == "nodes" || key == "depot" || key == "targets" || key == "arcs";
    if (!known) {
      reader.Fail("expected a header key (nodes, depot, targets or arcs), "
                  "found '" +
                  key + "'");
    }
    if (t.size() != 2) {
      reader.Fail("expected '" + key + " <value>', found " + Quoted(t));
    }
    if (key == "nodes") {
      if (num_nodes)
        reader.Fail("duplicated header key 'nodes'");
      num_nodes = reader.Integer(1, "node count", 0, kMaxCount);
      nodes_line = reader.line_number();
      if (*num_nodes == 0) {
        reader.Fail("nodes 0: an instance needs at least one node (the "
                    "depot), expected nodes in [1, " +
                    std::to_string(kMaxCount) + "]");
      }
    } else if (key == "targets") {
      if (num_targets)
        reader.Fail("duplicated header key 'targets'");
      num_targets = reader.Integer(1, "target count", 0, kMaxCount);
      targets_line = reader.line_number();
    } else if (key == "depot") {
      if (depot)
        reader.Fail("duplicated header key 'depot'");
      // Any integer here; the range needs N, which may come later.
      depot = reader.Integer(1, "depot", std::numeric_limits<int64_t>::min(),
                             std::numeric_limits<int64_t>::max());
      depot_line = reader.line_number();
    } else { // arcs
      if (!num_nodes)
        reader.Fail("missing header key 'nodes' before 'arcs'");
      if (!depot) {
        reader.Fail("missing header key 'depot' before 'arcs'");
      }
      if (!num_targets) {
        reader.Fail("missing header key 'targets' before 'arcs'");
      }
      num_arcs = reader.Integer(1, "arc count", 0, kMaxCount);
      break;
    }
  }
  if (*depot < 0 || *depot >= *num_nodes) {
    reader.FailAt(depot_line, "depot " + std::to_string(*depot) +
                                  " out of range [0, " +
                                  std::to_string(*num_nodes) + ")");
  }

  // The declared counts, before anything is allocated for them (arc and
  // observation lines are read one by one, but the nodes' array and the
  // solvers' per-target arrays come from the header alone).
  CheckCoverageGraphMemory(source_name, static_cast<double>(*num_nodes),
                           static_cast<double>(num_arcs),
                           static_cast<double>(*num_targets), 0.0);
  CoverageGraph graph;
  graph.num_targets = static_cast<int32_t>(*num_targets);
  graph.depot = static_cast<int32_t>(*depot);
  graph.arcs.clear();
  graph.observation_offsets.assign(1, 0);
  graph.observation_ids.clear();
  // Declared counts come from the file: reserve only a bounded amount.
  constexpr int64_t kMaxReserve = 1 << 20;
  graph.arcs.reserve(static_cast<std::size_t>(std::min(num_arcs, kMaxReserve)));
  graph.observation_offsets.reserve(
      static_cast<std::size_t>(std::min(num_arcs, kMaxReserve) + 1));

  // Arcs.
  std::vector<int32_t> ids;
  double total_cost = 0.0;  // of the arcs so far, each <= kMaxArcCost
  for (int64_t a = 0; a < num_arcs; ++a) {
    const auto expected_arcs = [&] {
      return "expected " + std::to_string(num_arcs) + " arc lines, found " +
             std::to_string(a);
    };
    if (!reader.Next())
      reader.Fail(expected_arcs());
    const auto &t = reader.tokens();
    if (t[0] == "coords")
      reader.Fail(expected_arcs() + " before 'coords'");
    if (t.size() < 4) {
      reader.Fail("arc line has " + std::to_string(t.size()) +
                  " tokens, expected '<tail> <head> <cost> <n> <target "
                  "ids...>'");
    }
    GraphArc arc;
    arc.tail = reader.Index(0, "tail", *num_nodes);
    arc.head = reader.Index(1, "head", *num_nodes);
    arc.cost = reader.Finite(2, "cost");
    if (arc.cost < 0.0) {
      reader.Fail("cost " + t[2] +
                  ": negative costs are not allowed, expected a cost in [0, " +
                  Shortest(kMaxArcCost) + "]");
    }
    if (arc.cost > kMaxArcCost) {
      reader.Fail("cost " + t[2] + " is above the maximum arc cost " +
                  Shortest(kMaxArcCost) + ", expected a cost in [0, " +
                  Shortest(kMaxArcCost) + "]");
    }
    total_cost += arc.cost;
    if (total_cost > kMaxTotalArcCost) {
      reader.Fail("cost " + t[2] + " brings the sum of the arc costs to " +
                  Shortest(total_cost) + ", above the maximum " +
                  Shortest(kMaxTotalArcCost) +
                  ", expected all arc costs to sum to at most " +
                  Shortest(kMaxTotalArcCost));
    }
    arc.yaw = 0.0;
    const int64_t n = reader.Integer(3, "target id count n", 0, kMaxCount);
    if (static_cast<int64_t>(t.size()) - 4 != n) {
      reader.Fail("arc line declares n = " + std::to_string(n) +
                  " target ids but has " + std::to_string(t.size() - 4) +
                  ", expected exactly 4 + n tokens");
    }
    ids.clear();
    for (std::size_t i = 4; i < t.size(); ++i) {
      ids.push_back(reader.Index(i, "target", *num_targets));
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    graph.arcs.push_back(arc);
    graph.observation_ids.insert(graph.observation_ids.end(), ids.begin(),
                                 ids.end());
    graph.observation_offsets.push_back(
        static_cast<int64_t>(graph.observation_ids.size()));
  }

  // Nothing but the target ids backs the target count (kMaxUnlistedTargets
  // in core/coverage_graph.h says why it is bounded).
  const int64_t listed = static_cast<int64_t>(graph.observation_ids.size());
  if (*num_targets > std::max(listed, kMaxUnlistedTargets)) {
    reader.FailAt(targets_line,
                  "targets " + std::to_string(*num_targets) +
                      ": an instance declares at most max(L, " +
                      std::to_string(kMaxUnlistedTargets) + ") = " +
                      std::to_string(std::max(listed, kMaxUnlistedTargets)) +
                      " targets for the L = " + std::to_string(listed) +
                      " target ids its arcs list (more could only be "
                      "targets that no arc observes)");
  }

  // Optional coords, then end of input.
  bool has_coords = false;
  if (reader.Next()) {
    const auto &t = reader.tokens();
    if (t[0] != "coords") {
      reader.Fail("trailing data " + Quoted(t) + " after " +
                  std::to_string(num_arcs) +
                  " arc lines, expected 'coords' or end of file");
    }
    if (t.size() != 1) {
      reader.Fail("expected 'coords' alone on its line, found " + Quoted(t));
    }
    has_coords = true;
    graph.nodes.reserve(
        static_cast<std::size_t>(std::min(*num_nodes, kMaxReserve)));
    for (int64_t i = 0; i < *num_nodes; ++i) {
      if (!reader.Next()) {
        reader.Fail("coords section ends after " + std::to_string(i) +
                    " of the expected " + std::to_string(*num_nodes) +
                    " lines (one 'x y z' per node)");
      }
      const auto &c = reader.tokens();
      if (c.size() != 3) {
        reader.Fail("coords line for node " + std::to_string(i) + " has " +
                    std::to_string(c.size()) + " tokens, expected 'x y z'");
      }
      Configuration q;
      q.position = Vec3(reader.Finite(0, "x"), reader.Finite(1, "y"),
                        reader.Finite(2, "z"));
      graph.nodes.push_back(q);
    }
    if (reader.Next()) {
      reader.Fail("trailing data " + Quoted(reader.tokens()) + " after " +
                  std::to_string(*num_nodes) +
                  " coords lines, expected end of file (coords section has "
                  "more lines than nodes?)");
    }
  } else {
    // Without coords nothing in the file backs the node count: bound it
    // before allocating (see kMaxNodesWithoutCoords in the header).
    const int64_t limit = std::max(2 * num_arcs + 1, kMaxNodesWithoutCoords);
    if (*num_nodes > limit) {
      reader.FailAt(
          nodes_line,
          "nodes " + std::to_string(*num_nodes) +
              ": without a coords section an instance declares at most "
              "max(2M + 1, " +
              std::to_string(kMaxNodesWithoutCoords) +
              ") = " + std::to_string(limit) +
              " nodes for its M = " + std::to_string(num_arcs) +
              " arcs (more could only be isolated nodes); give a coords "
              "section (one 'x y z' line per node) for more");
    }
    graph.nodes.resize(static_cast<std::size_t>(*num_nodes));
  }
  graph.SetMetadata("coords", has_coords ? "given" : "absent");
  graph.Validate(source_name);
  return graph;
}

CoverageGraph ReadCoverageInstance(const std::string &path) {
  std::ifstream in(path);
  if (!in) {
    throw InputError("cannot open coverage instance '" + path +
                     "': " + std::strerror(errno));
  }
  return ParseCoverageInstance(in, path);
}

void WriteCoverageInstance(const CoverageGraph &graph, std::ostream &out) {
  graph.Validate("cannot write coverage instance");
  std::string text;
  text += kMagic;
  text += ' ';
  AppendInt(kVersion, &text);
  text += "\nnodes ";
  AppendInt(graph.num_nodes(), &text);
  text += "\ndepot ";
  AppendInt(graph.depot, &text);
  text += "\ntargets ";
  AppendInt(graph.num_targets, &text);
  text += "\narcs ";
  AppendInt(graph.num_arcs(), &text);
  text += '\n';
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const GraphArc &arc = graph.arcs[static_cast<std::size_t>(a)];
    const auto observed = graph.Observations(a);
    AppendInt(arc.tail, &text);
    text += ' ';
    AppendInt(arc.head, &text);
    text += ' ';
    AppendDouble(arc.cost, &text);
    text += ' ';
    AppendInt(static_cast<int64_t>(observed.size()), &text);
    for (const int32_t id : observed) {
      text += ' ';
      AppendInt(id, &text);
    }
    text += '\n';
    if (text.size() >= (1u << 16)) {
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      text.clear();
    }
  }
  // A graph read without coords has placeholder positions: writing them
  // would turn them into real coordinates on the next read.
  const std::string *coords = graph.FindMetadata("coords");
  const bool positions_known = coords == nullptr || *coords != "absent";
  if (positions_known) text += "coords\n";
  for (const Configuration &q : graph.nodes) {
    if (!positions_known) break;
    for (int k = 0; k < 3; ++k) {
      AppendDouble(q.position[k], &text);
      text += k < 2 ? ' ' : '\n';
    }
    if (text.size() >= (1u << 16)) {
      out.write(text.data(), static_cast<std::streamsize>(text.size()));
      text.clear();
    }
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.flush();
  if (!out)
    throw InputError("cannot write coverage instance: write failed");
}

void WriteCoverageInstance(const CoverageGraph &graph,
                           const std::string &path) {
  namespace fs = std::filesystem;
  const std::string context = "cannot write coverage instance '" + path + "'";
  graph.Validate(context);
  const std::string tmp_path =
      path + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
  try {
    std::ofstream out(tmp_path, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw InputError(context + ": cannot create temporary file '" + tmp_path +
                       "': " + std::strerror(errno));
    }
    try {
      WriteCoverageInstance(graph, out);
    } catch (const InputError &e) {
      throw InputError(context + " (temporary file '" + tmp_path +
                       "'): " + e.what());
    }
    out.close();
    if (!out) {
      throw InputError(context + ": closing temporary file '" + tmp_path +
                       "' failed: " + std::strerror(errno));
    }
    std::error_code ec;
    fs::rename(tmp_path, path, ec);
    if (ec) {
      throw InputError(context + ": cannot rename '" + tmp_path +
                       "' to it: " + ec.message());
    }
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp_path, ignored);
    throw;
  }
}

} // namespace coverwalk
