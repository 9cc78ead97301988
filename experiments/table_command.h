// `coverwalk table <run dirs | summary.json files...> [--format markdown|csv]
//  [--out FILE]`: Table I of Englot & Hover (IROS 2010) for a set of plan
// runs, ours beside the paper's.
//
// Runs are grouped by their summary's "name" (the config stem) and the
// values of the parameters (the summary's "overrides", --set key=value,
// seed aside) that differ between the runs of that name: runs of one
// structure with planner.k=5 and planner.k=10 are two groups, labelled
// "sphere [planner.k=5]" and "sphere [planner.k=10]" (a key some runs do
// not set is "(config)" for them); a structure whose runs differ in their
// seeds only is one group labelled with its name. Each figure is the median
// over the group's runs (seeds).
// A figure that some runs lack (null: e.g. 100% coverage never reached, or
// a mode with no walk) is the median of the runs that have it, marked
// "(k/n)" in Markdown and counted in the CSV's `known` column; when no run
// has it, it is "-" (Markdown) or empty (CSV).
//
// Our names map to the paper's columns: propeller -> Propeller,
// sphere -> Sphere, tubes -> Tubes, ship_stern -> Ship; any other name has
// no paper column. The paper's numbers are those of ../shared/DESIGN.md
// ("Reference structures (Table I of the paper)").
//
// How our figures map onto the paper's rows: "IP solution time" is the
// approximate mode's branch-and-cut of IP (1) (approx.search.seconds);
// "Alg. 5 solution time" is the rest of the approximate mode (its seconds
// minus presolve and IP (1): joining the subtours and improving the walk);
// the steps and the path length are the approximate mode's (the paper's
// method). The exact mode's cost, gap and time have no paper row.
//
// Markdown: one table, rows = figures, columns = per group "ours" and
// (when the paper has the structure) "paper" and "ratio". CSV (tidy, one
// row per group and figure; `structure` is the group's label):
//   structure,paper_structure,runs,figure,unit,ours,known,paper,
//   ratio_to_paper
// Structures in the paper's order first, then the others by name; a
// structure's groups in the order of their first run.
//
// A run given twice (its folder and its summary.json, or overlapping
// globs) counts once; stderr says which path was dropped ("table: dropped
// <path>: the same run as <path> ...").
//
// Exit codes: 0, or 2 naming the path that is missing or not a plan summary.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "experiments/command.h"
#include "experiments/plan_summary.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

enum class TableFormat { kMarkdown, kCsv };

struct TableArgs {
  std::vector<std::string> runs;  // plan output folders or summary.json
  std::string format = "markdown";
  std::string out;  // empty: stdout; else written atomically
};

void RegisterTableCommand(CLI::App& app, CommandAction* action);

// The table goes to `out` (or --out), notes on dropped runs to `err`.
int RunTable(const TableArgs& args, std::ostream& out, std::ostream& err);

// The table text for `runs` (at least one).
std::string FormatPlanTable(const std::vector<PlanSummary>& runs,
                            TableFormat format);

// The paper's column for one of our structure names ("Propeller" for
// "propeller"); nullopt when the paper has none.
std::optional<std::string> PaperStructureName(const std::string& name);

}  // namespace coverwalk
