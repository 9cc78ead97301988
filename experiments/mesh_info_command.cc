#include "experiments/mesh_info_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "core/errors.h"

namespace coverwalk {
namespace {

// Six significant digits: enough for metres, free of float noise.
std::string Num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

std::string Point(const Vec3& p) {
  return "(" + Num(p.x()) + ", " + Num(p.y()) + ", " + Num(p.z()) + ")";
}

std::string Plural(int64_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    out += items[i];
  }
  return out;
}

std::string DescribeProcedural(const ExperimentConfig& config,
                               const PartConfig& part) {
  switch (*part.procedural) {
    case ProceduralKind::kSphere:
      return "procedural sphere (radius " + Num(part.sphere.radius) + " m, " +
             std::to_string(part.sphere.segments) + " segments, " +
             std::to_string(part.sphere.rings) + " rings)";
    case ProceduralKind::kCubes:
      return "procedural cubes (" + std::to_string(part.cubes.count) +
             " of edge " + Num(part.cubes.edge) + " m, seed " +
             std::to_string(CubesOptionsFor(config, part).seed) +
             (part.cubes_seed ? "" : ", the run's") + ")";
    case ProceduralKind::kTubes:
      return "procedural tubes (" + std::to_string(part.tubes.tubes) +
             " tubes, size " + Num(part.tubes.size) + " m, tube radius " +
             Num(part.tubes.tube_radius) + " m)";
  }
  return "procedural";
}

// One "  label:  value" line, labels aligned.
void Line(std::ostream& out, const std::string& label,
          const std::string& value) {
  std::string padded = label + ":";
  padded.resize(std::max<size_t>(padded.size() + 1, 18), ' ');
  out << "  " << padded << value << "\n";
}

void FormatPart(std::ostream& out, size_t index,
                const ExperimentConfig& config, const PartConfig& part,
                const LoadedMesh& loaded) {
  const MeshCleaningReport& c = loaded.cleaning;
  const MeshTopologyReport& t = loaded.topology;
  out << "part " << index << ": " << part.name << "\n";
  if (part.is_procedural()) {
    Line(out, "source", DescribeProcedural(config, part));
  } else {
    Line(out, "file", part.mesh_path);
    if (loaded.submesh_names.size() > 1) {
      Line(out, "submeshes", Join(loaded.submesh_names));
    }
  }
  Line(out, "role", PartRoleName(part.role));
  Line(out, "vertices",
       std::to_string(c.input_vertices) + " raw -> " +
           std::to_string(c.output_vertices) + " cleaned");
  Line(out, "triangles",
       std::to_string(c.input_triangles) + " raw -> " +
           std::to_string(c.output_triangles) + " cleaned");
  Line(out, "cleaning",
       "welded " + std::to_string(c.welded_vertices) + " vertices, dropped " +
           std::to_string(c.degenerate_triangles) + " degenerate + " +
           std::to_string(c.duplicate_triangles) + " duplicate + " +
           std::to_string(c.cancelled_triangles) +
           " cancelled opposite-pair triangles, " +
           std::to_string(c.unused_vertices) + " unused vertices");
  Line(out, "cropped", Plural(loaded.cropped_triangles, "triangle"));
  Line(out, "edges",
       std::to_string(t.edges) + " (boundary " +
           std::to_string(t.boundary_edges) + ", non-manifold " +
           std::to_string(t.non_manifold_edges) + ")");
  Line(out, "surface",
       std::string(t.closed() ? "closed" : "open") + ", " +
           Plural(t.parts, "part"));
  const Vec3 size = t.bounds.Size();
  Line(out, "size",
       Num(size.x()) + " x " + Num(size.y()) + " x " + Num(size.z()) + " m");
  if (!t.bounds.IsEmpty()) {
    Line(out, "bounds",
         "min " + Point(t.bounds.min) + ", max " + Point(t.bounds.max) + " m");
  }
}

}  // namespace

std::string FormatMeshInfo(const ExperimentConfig& config,
                           const BuiltScene& built, bool quiet) {
  std::ostringstream out;
  const Scene& scene = *built.scene;
  if (!quiet) {
    for (size_t i = 0; i < config.parts.size(); ++i) {
      FormatPart(out, i, config, config.parts[i], built.parts[i]);
      out << "\n";
    }
  }
  int64_t inspected_parts = 0;
  for (const PartConfig& part : config.parts) {
    inspected_parts += part.role == PartRole::kInspect ? 1 : 0;
  }
  const int64_t inspected = scene.num_inspected_triangles();
  const int64_t total = scene.mesh().num_triangles();
  const Aabb bounds = scene.Bounds();
  const Vec3 size = bounds.Size();

  out << "scene\n";
  Line(out, "parts",
       std::to_string(config.parts.size()) + " (inspected " +
           std::to_string(inspected_parts) + ", obstacle " +
           std::to_string(static_cast<int64_t>(config.parts.size()) -
                          inspected_parts) +
           ")");
  Line(out, "triangles",
       std::to_string(total) + " (inspected " + std::to_string(inspected) +
           ", obstacle " + std::to_string(total - inspected) + ")");
  Line(out, "size",
       Num(size.x()) + " x " + Num(size.y()) + " x " + Num(size.z()) + " m");
  Line(out, "structure nodes",
       std::to_string(built.structure.size()) +
           (config.structure.spacing == 0.0
                ? std::string(" (spacing 0: the mesh vertices)")
                : " (spacing " + Num(config.structure.spacing) + " m)"));
  return out.str();
}

int RunMeshInfo(const MeshInfoArgs& args, std::ostream& out,
                std::ostream& err) {
  ExperimentConfig config = LoadExperimentInput(args.input);
  if (args.spacing) {
    const double spacing = *args.spacing;
    if (!std::isfinite(spacing) || spacing < 0.0) {
      throw InputError("--spacing: " + Num(spacing) +
                       " is out of range (accepted: spacing >= 0)");
    }
    config.structure.spacing = spacing;
    std::string error;
    if (!config.structure.IsValid(&error)) {
      throw InputError("--spacing: " + error);
    }
  }
  const BuiltScene built = BuildScene(config);
  for (size_t i = 0; i < built.parts.size(); ++i) {
    for (const std::string& warning : built.parts[i].warnings) {
      err << "warning: part '" << config.parts[i].name << "': " << warning
          << "\n";
    }
  }
  out << FormatMeshInfo(config, built, args.quiet);
  out.flush();
  return kExitOk;
}

void RegisterMeshInfoCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<MeshInfoArgs>();
  auto spacing = std::make_shared<double>(0.0);
  CLI::App* sub = app.add_subcommand(
      "mesh-info",
      "Load the structure of a config (or one mesh file) and report each "
      "part's counts, cleaning, topology and bounds, and the scene's "
      "triangles and structure nodes");
  sub->add_option("input", args->input,
                  "Experiment config (.yaml, .yml) or mesh file (STL, OBJ, "
                  "PLY, OFF, DAE, ...), loaded as one inspected part")
      ->required();
  CLI::Option* spacing_option = sub->add_option(
      "--spacing", *spacing,
      "Structure node spacing [m], replacing structure.spacing; 0 = the mesh "
      "vertices");
  sub->add_flag("-q,--quiet", args->quiet,
                "Print only the scene totals (warnings still go to stderr)");
  sub->callback([args, spacing, spacing_option, action] {
    if (spacing_option->count() > 0) args->spacing = *spacing;
    *action = [args] { return RunMeshInfo(*args, std::cout, std::cerr); };
  });
}

}  // namespace coverwalk
