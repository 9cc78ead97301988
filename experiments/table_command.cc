#include "experiments/table_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <filesystem>
#include <map>
#include <set>
#include <memory>
#include <sstream>

#include "core/errors.h"
#include "experiments/result_files.h"

namespace coverwalk {
namespace {

enum class Unit { kCount, kSeconds, kMetres, kFraction };

const char* UnitName(Unit unit) {
  switch (unit) {
    case Unit::kCount:
      return "count";
    case Unit::kSeconds:
      return "s";
    case Unit::kMetres:
      return "m";
    case Unit::kFraction:
      return "fraction";
  }
  return "";
}

// The paper's rows, in its order (DESIGN.md, "Reference structures (Table I
// of the paper)"). Index = Figure::paper_row.
constexpr int kPaperRows = 11;
struct PaperColumn {
  const char* our_name;
  const char* paper_name;
  std::array<double, kPaperRows> values;
};
// Rows: structure nodes, structure triangles, graph nodes, graph edges,
// 95% time, 100% time, IP time, Alg. 5 time, steps in subtours, steps in
// path, path length [m].
const std::array<PaperColumn, 4> kPaperTable = {{
    {"propeller",
     "Propeller",
     {1922, 712, 194, 806, 32, 62, 2, 3, 74, 84, 351}},
    {"sphere",
     "Sphere",
     {482, 960, 785, 6014, 70, 108, 110, 71, 295, 352, 1779}},
    {"tubes",
     "Tubes",
     {1280, 2562, 585, 2786, 56, 142, 97, 24, 256, 305, 1331}},
    {"ship_stern",
     "Ship",
     {3771, 2460, 958, 4078, 187, 2792, 50, 61, 269, 330, 1005}},
}};

const PaperColumn* FindPaperColumn(const std::string& name) {
  for (const PaperColumn& c : kPaperTable) {
    if (name == c.our_name) return &c;
  }
  return nullptr;
}

struct Figure {
  const char* label;  // Markdown row label
  const char* key;    // CSV `figure`
  Unit unit;
  int paper_row;  // index into PaperColumn::values, -1: not in the paper
  std::function<std::optional<double>(const PlanSummary&)> value;
};

std::optional<double> Alg5Seconds(const PlanSummary& s) {
  const PlanModeSummary& a = s.approx;
  if (!a.seconds || !a.search_seconds) return std::nullopt;
  return std::max(
      0.0, *a.seconds - *a.search_seconds - a.presolve_seconds.value_or(0.0));
}

const std::vector<Figure>& Figures() {
  using S = PlanSummary;
  static const std::vector<Figure> figures = {
      {"Structure nodes", "structure_nodes", Unit::kCount, 0,
       [](const S& s) { return std::optional<double>(s.structure_nodes); }},
      {"Structure triangles", "structure_triangles", Unit::kCount, 1,
       [](const S& s) { return std::optional<double>(s.structure_triangles); }},
      {"Graph nodes", "graph_nodes", Unit::kCount, 2,
       [](const S& s) { return std::optional<double>(s.graph_nodes); }},
      {"Graph edges", "graph_edges", Unit::kCount, 3,
       [](const S& s) { return std::optional<double>(s.graph_edges); }},
      {"95% coverage time [s]", "seconds_to_95", Unit::kSeconds, 4,
       [](const S& s) { return s.seconds_to_95; }},
      {"100% coverage time [s]", "seconds_to_100", Unit::kSeconds, 5,
       [](const S& s) { return s.seconds_to_100; }},
      {"IP solution time [s]", "ip_seconds", Unit::kSeconds, 6,
       [](const S& s) { return s.approx.search_seconds; }},
      {"Alg. 5 solution time [s]", "alg5_seconds", Unit::kSeconds, 7,
       Alg5Seconds},
      {"Steps in subtours only (approx)", "steps_in_subtours", Unit::kCount, 8,
       [](const S& s) { return s.approx.steps_in_subtours; }},
      {"Steps in inspection path (approx)", "steps_in_path", Unit::kCount, 9,
       [](const S& s) { return s.approx.steps_in_path; }},
      {"Length of inspection path, approx [m]", "approx_cost", Unit::kMetres,
       10, [](const S& s) { return s.approx_cost; }},
      {"Length of inspection path, exact [m]", "exact_cost", Unit::kMetres, -1,
       [](const S& s) { return s.exact_cost; }},
      {"Exact gap", "exact_gap", Unit::kFraction, -1,
       [](const S& s) { return s.exact_gap; }},
      {"Saving exact vs approx", "saving", Unit::kFraction, -1,
       [](const S& s) { return s.saving; }},
      {"Steps in inspection path (exact)", "exact_steps_in_path", Unit::kCount,
       -1, [](const S& s) { return s.exact.steps_in_path; }},
      {"Exact solution time [s]", "exact_seconds", Unit::kSeconds, -1,
       [](const S& s) { return s.exact.seconds; }},
      {"Total time [s]", "total_seconds", Unit::kSeconds, -1,
       [](const S& s) { return s.total_seconds; }},
  };
  return figures;
}

std::string Printf(const char* format, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

// A figure for the Markdown table.
std::string FormatValue(double value, Unit unit) {
  switch (unit) {
    case Unit::kCount:
      return value == std::floor(value) ? Printf("%.0f", value)
                                        : Printf("%.1f", value);
    case Unit::kSeconds:
      return std::fabs(value) >= 100 ? Printf("%.0f", value)
                                     : Printf("%.3g", value);
    case Unit::kMetres:
      return Printf("%.1f", value);
    case Unit::kFraction:
      return Printf("%.2f%%", 100.0 * value);
  }
  return "";
}

struct Group {
  std::string name;   // the structure (the summaries' "name")
  std::string label;  // name, plus the parameters that set it apart
  const PaperColumn* paper = nullptr;
  std::vector<const PlanSummary*> runs;
};

// A run's --set overrides as key -> value (the last one of a key wins, as
// in plan), the seed left out: seeds are the runs a median is taken over.
std::map<std::string, std::string> Parameters(const PlanSummary& s) {
  std::map<std::string, std::string> parameters;
  for (const std::string& o : s.overrides) {
    const size_t eq = o.find('=');
    const std::string key = o.substr(0, eq);
    if (key == "seed") continue;
    parameters[key] = eq == std::string::npos ? "" : o.substr(eq + 1);
  }
  return parameters;
}

// Groups: one per structure name and values of the parameters that differ
// between that name's runs (a key some runs do not set counts as
// "(config)" for those), labelled "name [k=v, ...]" when there are such
// parameters. The paper's structures first in its order, then the others
// by name; a name's groups in the order of their first run.
std::vector<Group> GroupRuns(const std::vector<PlanSummary>& runs) {
  std::vector<std::string> names;  // in order of first appearance
  std::map<std::string, std::vector<const PlanSummary*>> by_name;
  for (const PlanSummary& s : runs) {
    if (by_name.count(s.name) == 0) names.push_back(s.name);
    by_name[s.name].push_back(&s);
  }
  std::vector<std::string> ordered;
  for (const PaperColumn& c : kPaperTable) {
    if (by_name.count(c.our_name) > 0) ordered.push_back(c.our_name);
  }
  std::vector<std::string> others;
  for (const std::string& n : names) {
    if (FindPaperColumn(n) == nullptr) others.push_back(n);
  }
  std::sort(others.begin(), others.end());
  ordered.insert(ordered.end(), others.begin(), others.end());

  std::vector<Group> groups;
  for (const std::string& name : ordered) {
    const std::vector<const PlanSummary*>& named = by_name[name];
    std::vector<std::map<std::string, std::string>> parameters;
    std::set<std::string> keys;
    for (const PlanSummary* s : named) {
      parameters.push_back(Parameters(*s));
      for (const auto& [key, value] : parameters.back()) keys.insert(key);
    }
    auto value_of = [](const std::map<std::string, std::string>& p,
                       const std::string& key) {
      const auto it = p.find(key);
      return it == p.end() ? std::string("(config)") : it->second;
    };
    std::vector<std::string> differing;
    for (const std::string& key : keys) {
      for (const auto& p : parameters) {
        if (value_of(p, key) != value_of(parameters.front(), key)) {
          differing.push_back(key);
          break;
        }
      }
    }
    std::vector<std::string> labels;  // index = group within the name
    const size_t first_group = groups.size();
    for (size_t i = 0; i < named.size(); ++i) {
      std::string label = name;
      if (!differing.empty()) {
        label += " [";
        for (size_t k = 0; k < differing.size(); ++k) {
          label += (k > 0 ? ", " : "") + differing[k] + "=" +
                   value_of(parameters[i], differing[k]);
        }
        label += "]";
      }
      const auto it = std::find(labels.begin(), labels.end(), label);
      if (it == labels.end()) {
        labels.push_back(label);
        Group g;
        g.name = name;
        g.label = label;
        g.paper = FindPaperColumn(name);
        groups.push_back(std::move(g));
        groups.back().runs.push_back(named[i]);
      } else {
        groups[first_group + static_cast<size_t>(it - labels.begin())]
            .runs.push_back(named[i]);
      }
    }
  }
  return groups;
}

struct Cell {
  std::optional<double> median;
  size_t known = 0;
  size_t runs = 0;
};

Cell Summarise(const Group& g, const Figure& f) {
  std::vector<double> values;
  for (const PlanSummary* s : g.runs) {
    const std::optional<double> v = f.value(*s);
    if (v && std::isfinite(*v)) values.push_back(*v);
  }
  Cell c;
  c.known = values.size();
  c.runs = g.runs.size();
  c.median = Median(std::move(values));
  return c;
}

// ours / paper for times and path lengths (the rows where a ratio says
// something across machines and structures); none for counts.
std::optional<double> RatioToPaper(const Group& g, const Figure& f,
                                   const Cell& c) {
  if (g.paper == nullptr || f.paper_row < 0 || !c.median) return std::nullopt;
  if (f.unit != Unit::kSeconds && f.unit != Unit::kMetres) return std::nullopt;
  const double paper = g.paper->values[static_cast<size_t>(f.paper_row)];
  if (!(paper > 0.0)) return std::nullopt;
  return *c.median / paper;
}

std::string Markdown(const std::vector<Group>& groups) {
  std::ostringstream out;
  out << "Table I (Englot & Hover 2010): ours, the median over each "
         "structure's runs, beside the paper's\n\n";
  out << "| |";
  for (const Group& g : groups) {
    out << " " << g.label << " (ours, " << g.runs.size()
        << (g.runs.size() == 1 ? " run" : " runs") << ") |";
    if (g.paper != nullptr) {
      out << " " << g.paper->paper_name << " (paper) | ratio |";
    }
  }
  out << "\n|---|";
  for (const Group& g : groups)
    out << (g.paper != nullptr ? "---:|---:|---:|" : "---:|");
  out << "\n";
  for (const Figure& f : Figures()) {
    out << "| " << f.label << " |";
    for (const Group& g : groups) {
      const Cell c = Summarise(g, f);
      out << " ";
      if (c.median) {
        out << FormatValue(*c.median, f.unit);
        if (c.known < c.runs) out << " (" << c.known << "/" << c.runs << ")";
      } else {
        out << "-";
      }
      out << " |";
      if (g.paper != nullptr) {
        out << " "
            << (f.paper_row >= 0
                    // The paper prints whole numbers throughout.
                    ? Printf("%.0f",
                             g.paper->values[static_cast<size_t>(f.paper_row)])
                    : std::string("-"))
            << " |";
        const std::optional<double> ratio = RatioToPaper(g, f, c);
        out << " " << (ratio ? Printf("%.3g", *ratio) : std::string("-"))
            << " |";
      }
    }
    out << "\n";
  }
  return out.str();
}

std::string Csv(const std::vector<Group>& groups) {
  std::ostringstream out;
  out << "structure,paper_structure,runs,figure,unit,ours,known,paper,"
         "ratio_to_paper\n";
  for (const Group& g : groups) {
    for (const Figure& f : Figures()) {
      const Cell c = Summarise(g, f);
      std::optional<double> paper;
      if (g.paper != nullptr && f.paper_row >= 0) {
        paper = g.paper->values[static_cast<size_t>(f.paper_row)];
      }
      out << CsvField(g.label) << ","
          << (g.paper != nullptr ? g.paper->paper_name : "") << ","
          << g.runs.size() << "," << f.key << "," << UnitName(f.unit) << ","
          << CsvNumber(c.median) << "," << c.known << "," << CsvNumber(paper)
          << "," << CsvNumber(RatioToPaper(g, f, c)) << "\n";
    }
  }
  return out.str();
}

}  // namespace

std::optional<std::string> PaperStructureName(const std::string& name) {
  const PaperColumn* c = FindPaperColumn(name);
  if (c == nullptr) return std::nullopt;
  return std::string(c->paper_name);
}

std::string FormatPlanTable(const std::vector<PlanSummary>& runs,
                            TableFormat format) {
  const std::vector<Group> groups = GroupRuns(runs);
  return format == TableFormat::kCsv ? Csv(groups) : Markdown(groups);
}

int RunTable(const TableArgs& args, std::ostream& out, std::ostream& err) {
  TableFormat format = TableFormat::kMarkdown;
  if (args.format == "csv") {
    format = TableFormat::kCsv;
  } else if (args.format != "markdown" && args.format != "md") {
    throw InputError("--format: '" + args.format +
                     "' is not a table format (accepted: markdown, csv)");
  }
  if (args.runs.empty()) {
    throw InputError(
        "no runs given (pass plan output folders or their "
        "summary.json files)");
  }
  std::vector<PlanSummary> runs;
  runs.reserve(args.runs.size());
  // A run named twice (as its folder and its summary.json, or by a glob
  // that overlaps) counts once, and stderr says which was dropped.
  std::map<std::string, std::string> seen;  // summary file -> as given
  for (const std::string& path : args.runs) {
    std::error_code ec;
    std::filesystem::path file(path);
    if (std::filesystem::is_directory(file, ec)) file /= "summary.json";
    const std::filesystem::path canonical =
        std::filesystem::weakly_canonical(file, ec);
    if (!ec) {
      const auto [it, inserted] = seen.emplace(canonical.string(), path);
      if (!inserted) {
        err << "table: dropped " << path << ": the same run as " << it->second
            << " (" << canonical.string() << "), given twice\n";
        continue;
      }
    }
    runs.push_back(ReadPlanSummary(path));
  }
  const std::string text = FormatPlanTable(runs, format);
  if (args.out.empty()) {
    out << text;
  } else {
    WriteFileAtomically(args.out, text);
  }
  return kExitOk;
}

void RegisterTableCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<TableArgs>();
  CLI::App* sub = app.add_subcommand(
      "table",
      "Table I of the paper for a set of plan runs: per structure, medians "
      "over the runs beside the paper's numbers");
  sub->add_option("runs", args->runs,
                  "Plan output folders (or their summary.json files)")
      ->required();
  sub->add_option("--format", args->format, "markdown (default) or csv");
  sub->add_option("-o,--out", args->out,
                  "Write the table to this file (atomically) instead of "
                  "stdout");
  sub->callback([args, action] {
    *action = [args] { return RunTable(*args, std::cout, std::cerr); };
  });
}

}  // namespace coverwalk
