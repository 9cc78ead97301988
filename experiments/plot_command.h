// `coverwalk plot DIR [--out FIGDIR]`: re-draws the figures of a result
// folder (`plan`'s output or a sweep folder with results.csv) from its CSV,
// JSON and OBJ files only, by running experiments/scripts/plot_results.py
// (or its installed copy, see FindPlotScript) (matplotlib, Agg backend) with
// a Python 3 that has matplotlib. The figures
// go to FIGDIR (default DIR/figures); the script's docstring lists them and
// the files each one needs. A figure whose files are missing is skipped with
// a note on stderr.
//
// Exit codes (command.h): the script's own, 0 figures drawn, 2 bad input
// (DIR missing, no recognisable file, a malformed file); 1 when Python 3,
// matplotlib or the script cannot be found (an environment problem, message
// on stderr naming the package to install) or the script fails otherwise.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "experiments/command.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

struct PlotArgs {
  std::string dir;  // result folder to read
  std::string out;  // figure folder; empty = <dir>/figures
  // The summary to read instead of <dir>/summary.json (plan: its draft,
  // summary.json being written after the figures); empty = the default.
  std::string summary;
  // The script's stdout goes to stderr (plan: its stdout is the summary).
  bool script_stdout_to_stderr = false;
};

void RegisterPlotCommand(CLI::App& app, CommandAction* action);

// Checks that `args.dir` is a folder (InputError otherwise), then runs the
// plot script and returns its exit code (kExitFailure, with a message on
// `err`, when the script or a Python with matplotlib is missing). The
// script's stdout and stderr are the caller's. Reused by `plan` to draw its
// figures.
int RunPlot(const PlotArgs& args, std::ostream& err);

// The figures plot_results.py draws from a plan folder (not a sweep
// folder), relative to it: figures/structure.png, figures/roadmap.png,
// figures/walk.png, figures/coverage.png.
const std::vector<std::string>& PlanFigureFiles();

// The path of plot_results.py: $COVERWALK_PLOT_SCRIPT when set, else the
// installed copy next to the running binary (<prefix>/share/coverwalk/ for
// <prefix>/bin/coverwalk, after `cmake --install`) when it exists, else
// <source dir>/experiments/scripts/plot_results.py with the source dir the
// build was configured from (COVERWALK_SOURCE_DIR). The last is not checked
// for existence.
std::string FindPlotScript();

// A Python 3 interpreter that can import matplotlib: $COVERWALK_PYTHON when
// set (and only it), else the first of `python3` on PATH and
// /usr/bin/python3 that can (a python3 on PATH from pyenv or a virtualenv
// does not see Debian's python3-matplotlib, /usr/bin/python3 does). Returns
// "" and sets *error to a message naming the package to install when there
// is none.
std::string FindPlotPython(std::string* error);

}  // namespace coverwalk
