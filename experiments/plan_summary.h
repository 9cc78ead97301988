// Reading what `coverwalk plan` writes: the typed view of DIR/summary.json
// that `table` and `sweep` consume (the JSON itself is read by ParseJson,
// json_files.h).
//
// The summary's layout is the plan output contract ("format":
// "coverwalk-plan-summary", "version": 1; see plan_command.h). summary.json
// is written last, so a folder holding one is a finished run.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coverwalk {

// One solve mode of a plan run ("approx" or "exact" in summary.json).
// Nullable figures are nullopt when the summary has null.
struct PlanModeSummary {
  bool present = false;         // false: the mode was not run (key absent)
  std::string status;           // PostmanStatusName: optimal, feasible, ...
  std::optional<double> cost;   // m (walk length)
  std::optional<double> bound;  // m, proven lower bound
  std::optional<double> gap;    // relative, (cost - bound)/cost
  std::optional<double> steps_in_subtours;  // arcs
  std::optional<double> steps_in_path;      // arcs
  std::optional<double> seconds;            // s, the whole mode
  std::optional<double> search_seconds;     // s, its branch-and-cut
  std::optional<double> presolve_seconds;   // s
  std::optional<bool> verified;             // the walk re-simulated fine
};

// The figures of one plan run's summary.json that the reports use.
struct PlanSummary {
  std::string path;  // the summary.json that was read
  std::string name;  // config stem: "sphere", "ship_stern", ...
  std::string config;
  // "complete", or "interrupted" (a stop request ended the run early; a
  // resumed sweep runs such a cell again). Files without it: "complete".
  std::string status = "complete";
  std::optional<int64_t> seed;
  std::vector<std::string> overrides;  // "key=value"

  double structure_nodes = 0.0;
  double structure_triangles = 0.0;

  std::string roadmap_status;
  double graph_nodes = 0.0;
  double graph_edges = 0.0;
  std::optional<double> arcs;
  std::optional<double> seconds_to_95;   // s; nullopt: never reached
  std::optional<double> seconds_to_100;  // s; nullopt: never reached
  std::optional<double> coverage;        // fraction 0..1
  std::optional<double> roadmap_seconds;

  PlanModeSummary approx;
  PlanModeSummary exact;

  // "comparison"
  std::optional<double> approx_cost;  // m
  std::optional<double> exact_cost;   // m
  std::optional<double> exact_bound;  // m
  std::optional<double> exact_gap;    // relative
  std::optional<double> saving;       // 1 - exact/approx

  // "seconds"
  std::optional<double> total_seconds;
};

// Reads `path`: a plan output folder (its summary.json is read) or a
// summary.json file. InputError naming the path when it is missing, when a
// folder has no summary.json (the run did not finish), when the JSON is
// malformed, when it is not a plan summary ("format" is not
// "coverwalk-plan-summary" or "version" is not 1), or when a key the
// reports need is missing or has the wrong type (the message names the key
// path, e.g. "roadmap.graph_nodes").
PlanSummary ReadPlanSummary(const std::string& path);

// The same from text already read; `source_name` is used in messages.
PlanSummary ParsePlanSummary(std::string_view text,
                             const std::string& source_name);

// Helpers shared by the reports built from summaries (table, sweep).

// The median of `values` (the mean of the two middle ones for an even
// count); nullopt for none.
std::optional<double> Median(std::vector<double> values);

// `value` as one CSV field (RFC 4180): quoted, with inner quotes doubled,
// when it holds a comma, a quote or a line break; as is otherwise.
std::string CsvField(std::string_view value);

// `value` for a CSV cell: shortest round-trip text ("12", "0.1"); empty for
// nullopt.
std::string CsvNumber(std::optional<double> value);

}  // namespace coverwalk
