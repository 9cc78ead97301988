// `coverwalk mesh-info <config.yaml | mesh file> [--spacing S] [--quiet]`:
// loads the structure of a config (or one mesh file as a single inspected
// part with every default) and reports, per part, the file, the role, raw and
// cleaned vertex and triangle counts, what cleaning and cropping removed, the
// edge topology (boundary, non-manifold, closed or open, parts) and the
// bounding box; then the scene totals: triangles (inspected / obstacle) and
// the structure nodes at the spacing. Warnings (open or non-manifold meshes)
// go to stderr.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "experiments/command.h"
#include "experiments/experiment_config.h"
#include "experiments/scene_builder.h"

namespace CLI {
class App;
}  // namespace CLI

namespace coverwalk {

struct MeshInfoArgs {
  std::string input;              // a config (.yaml, .yml) or a mesh file
  std::optional<double> spacing;  // m, replaces structure.spacing (>= 0)
  bool quiet = false;             // print only the scene totals
};

void RegisterMeshInfoCommand(CLI::App& app, CommandAction* action);

// The verb itself: the report goes to `out` once everything is loaded (so a
// failure prints nothing there), warnings to `err`. Throws InputError for
// bad input. Returns the exit code.
int RunMeshInfo(const MeshInfoArgs& args, std::ostream& out, std::ostream& err);

// The report printed by mesh-info.
std::string FormatMeshInfo(const ExperimentConfig& config,
                           const BuiltScene& built, bool quiet);

}  // namespace coverwalk
