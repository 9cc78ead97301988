// `coverwalk view DIR [--out FILE] [--max-triangles N] [--max-nodes N]
//  [--max-roadmap-edges N]`: writes the interactive 3D viewer of a result
// folder (experiments/viewer_page.h), one HTML file that opens from disk in
// any current browser with no network:
//   - a plan folder (summary.json of `plan`): DIR/viewer.html (or FILE),
//     drawn from the folder's files alone: mesh.obj, structure_nodes.csv,
//     graph.cwg, walk_arcs.csv, summary.json and config.yaml (for the sonar
//     fan), so a folder copied to another machine works;
//   - a sweep folder (sweep.json of `sweep`): each finished cell's
//     cells/<id>/viewer.html, then DIR/index.html (or FILE) linking every
//     cell's viewer with its parameters, status, costs and figures.
// `plan` writes viewer.html itself unless --no-figures (PlanViewer).
// Exit codes: 0, or 2 for bad input (not a result folder, a missing or
// malformed file, three.js missing: the message names it).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>

#include "experiments/command.h"
#include "experiments/viewer_page.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

inline constexpr const char* kViewerFile = "viewer.html";
inline constexpr const char* kSweepIndexFile = "index.html";

struct ViewArgs {
  std::string dir;
  std::string out;  // default DIR/viewer.html (plan) or DIR/index.html
  ViewerOptions options;
};

void RegisterViewCommand(CLI::App& app, CommandAction* action);
int RunView(const ViewArgs& args, std::ostream& out);

// The viewer's input from a plan folder; `summary` is the summary file to
// read (DIR/summary.json, or plan's draft while it runs). InputError naming
// the file that is missing or malformed.
ViewerInput ReadPlanViewerInput(const std::string& dir,
                                const std::string& summary);

}  // namespace coverwalk
