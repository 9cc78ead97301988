// `coverwalk sweep <sweep.yaml> --out DIR [--jobs N] [--list] [--shard i/N]
//  [--merge [SHARD_DIR ...]] [--quiet]`: a parameter sweep of `coverwalk
// plan`, resumable and shardable over machines.
//
// The sweep file (YAML; unknown top-level keys are errors):
//
//   config: sphere.yaml        # experiment config, relative to this file
//   parameters:                # key path -> the values it takes
//     planner.k: [5, 10, 20]   # any config key path (as for --set)
//     solver.lp: [clp, ipopt]
//     seed: [1, 2, 3]          # `seed` goes to plan's --seed
//   plan_args: [--no-figures]  # optional, appended to every plan command
//                              # (not --out, --set or --seed: the sweep
//                              # sets those)
//
// Cells are the Cartesian product of the parameters, keys in file order with
// the last key varying fastest; cell i has the id i zero-padded to at least
// 3 digits and the folder DIR/cells/<id>/, and runs, as a child process of
// this same binary (/proc/self/exe),
//   coverwalk plan <config> --out DIR/cells/<id> --set k=v ... [--seed s]
//                  <plan_args>
// with its stdout and stderr appended to DIR/cells/<id>/log.txt (each
// attempt starts with a line "# coverwalk sweep: attempt ..."). The children
// die with the sweep: each runs in a process group of its own with a
// parent-death signal (SIGKILL, Linux), so a sweep killed by any signal,
// SIGKILL included, leaves no plan running; SIGINT, SIGTERM and SIGHUP sent
// to the sweep are forwarded to the running cells' groups (plan and what it
// started, e.g. the plot script) before the sweep dies of them.
//
// Before anything runs, every cell's overrides are checked by loading the
// config with them (LoadExperimentInput): an unknown key or a bad value is
// exit 2 naming the cell and the key, and nothing runs.
//
// State lives in files only, so a sweep can be killed and rerun at any time:
// a cell is done iff DIR/cells/<id>/summary.json exists (plan writes it
// last). A rerun runs the cells that are not done (missing or failed). A
// failed cell (non-zero exit, or no summary.json) gets DIR/cells/<id>/
// error.txt (the exit status and the last lines of its log) and the others
// go on. DIR/sweep.json records the sweep (file, config, plan_args,
// parameters, cells); a rerun, shard or merge whose sweep file describes a
// different sweep is exit 2 naming the change.
//
// After running (not for a shard: shards would race on the reports) and with
// --merge (which runs nothing), the reports are written from the cells'
// files in DIR. `--merge SHARD_DIR ...` first copies into DIR/cells/ each
// cell that is not done in DIR from the first SHARD_DIR where it is done
// (else, when DIR has no error.txt for it, from the first where it failed),
// for shards run into separate folders; each SHARD_DIR must hold a
// sweep.json of the same sweep (exit 2 otherwise). A merge exits 4 while
// cells are missing or failed, 0 when every cell is ok.
//
// The reports:
//   DIR/results.csv  one row per cell:
//     id,<parameters...>,status,error,name,graph_nodes,graph_edges,
//     seconds_to_95,seconds_to_100,approx_cost,exact_cost,exact_gap,
//     exact_status,total_seconds
//     (status ok | failed | missing)
//   DIR/summary.csv, DIR/summary.md  one row per combination of the
//     parameters other than seed: cells, ok, and median, min, max over the
//     ok cells (the seeds) of approx_cost, exact_cost, total_seconds.
// Every file is written atomically.
//
// --shard i/N (0-based: 0 <= i < N) selects the cells with index % N == i,
// so that N machines (a Slurm job array, GNU parallel; see
// experiments/slurm/sweep_array.sbatch) can share one DIR, or run into N
// folders; `--merge` afterwards writes the reports. --list checks
// every cell's overrides as a run does (exit 2 naming the cell and the key),
// then prints the (selected) cells, "<id> <key=value> ...", and exits.
//
// Exit codes (command.h): 0 when every selected cell is done (--list: 0;
// --merge: every cell of the sweep), 4 (kExitSweepIncomplete) when some cell
// failed or, at --merge, is missing (see results.csv / error.txt), 2 for bad
// input, 1 for an unexpected failure (e.g. the plan binary cannot be
// started).
#pragma once

#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "experiments/command.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

struct SweepParameter {
  std::string key;                  // config key path, or "seed"
  std::vector<std::string> values;  // YAML text, as given to --set
};

struct SweepSpec {
  std::string path;         // the sweep file, as given
  std::string config;       // as written in the sweep file
  std::string config_path;  // resolved against the sweep file's folder
  std::vector<SweepParameter> parameters;
  std::vector<std::string> plan_args;
};

struct SweepCell {
  size_t index = 0;
  std::string id;  // zero-padded index
  // (key, value) per parameter, in the sweep file's key order.
  std::vector<std::pair<std::string, std::string>> assignment;
};

// Reads and checks a sweep file (structure only: the config keys are
// checked by ValidateSweepCells). InputError naming the file and the key.
SweepSpec ReadSweepSpec(const std::string& path);

// The Cartesian product, last key fastest. One cell (no overrides) when
// there are no parameters.
std::vector<SweepCell> SweepCells(const SweepSpec& spec);

// Loads the config with each cell's overrides; the first InputError is
// rethrown naming the sweep file and the cell.
void ValidateSweepCells(const SweepSpec& spec,
                        const std::vector<SweepCell>& cells);

// The arguments after the binary for one cell's plan run. `threads` > 0
// appends `--threads N` unless plan_args already set it (sweep --jobs J
// gives each cell max(1, cores / J) threads so that cells in parallel do
// not oversubscribe the machine; the results do not depend on it).
std::vector<std::string> PlanArguments(const SweepSpec& spec,
                                       const SweepCell& cell,
                                       const std::string& cell_dir,
                                       int threads = 0);

struct SweepArgs {
  std::string sweep_file;
  std::string out;
  int jobs = 1;        // cells run at once
  std::string shard;   // "i/N", empty: all cells
  bool list = false;   // print the cells and exit
  bool merge = false;  // write the reports from the cells' files, run nothing
  // With merge: shard folders (each the --out of `--shard i/N`) whose cells
  // are copied into `out` first (see --merge DIR... above).
  std::vector<std::string> merge_from;
  bool quiet = false;  // no progress lines on stderr
  // The binary to run `plan` with; empty: /proc/self/exe.
  std::string binary;
};

void RegisterSweepCommand(CLI::App& app, CommandAction* action);

int RunSweep(const SweepArgs& args, std::ostream& out, std::ostream& err);

}  // namespace coverwalk
