#include "experiments/scene_builder.h"

#include <filesystem>
#include <string>
#include <system_error>
#include <utility>

#include "core/errors.h"
#include "core/mesh_cleaning.h"
#include "core/mesh_topology.h"
#include "core/procedural_structures.h"

namespace coverwalk {
namespace {

// "config.yaml: structure.parts[0].mesh: " (or "" for a config made in code,
// whose errors then name only the mesh file).
std::string Where(const ExperimentConfig& config, const PartConfig& part,
                  const std::string& key) {
  if (config.source_path.empty() || part.key_path.empty()) return "";
  return config.source_path + ": " + part.key_path + key + ": ";
}

LoadedMesh LoadMeshPart(const ExperimentConfig& config,
                        const PartConfig& part) {
  const std::string where = Where(config, part, ".mesh");
  std::error_code ec;
  if (!std::filesystem::exists(part.mesh_path, ec)) {
    std::string message =
        where + "mesh file '" + part.mesh_path + "' does not exist";
    if (part.mesh != part.mesh_path) {
      message += " (written '" + part.mesh +
                 "', relative to the config file's folder)";
    }
    throw InputError(message);
  }
  try {
    return LoadMesh(part.mesh_path, part.load);
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
}

LoadedMesh BuildProceduralPart(const ExperimentConfig& config,
                               const PartConfig& part) {
  TriangleMesh mesh;
  try {
    switch (*part.procedural) {
      case ProceduralKind::kSphere:
        mesh = MakeUvSphere(part.sphere);
        break;
      case ProceduralKind::kCubes:
        mesh = MakeRandomCubes(CubesOptionsFor(config, part));
        break;
      case ProceduralKind::kTubes:
        mesh = MakeInterwovenTubes(part.tubes);
        break;
    }
  } catch (const InputError& e) {
    throw InputError(Where(config, part, "") + e.what());
  }
  mesh.Transform(part.load.transform, part.load.scale);

  LoadedMesh loaded;
  loaded.mesh = CleanMesh(mesh, part.load.cleaning, &loaded.cleaning);
  loaded.topology = ComputeTopology(loaded.mesh);
  loaded.welded_topology = loaded.topology;
  loaded.warnings = TopologyWarnings(loaded.topology);
  return loaded;
}

}  // namespace

BuiltScene BuildScene(const ExperimentConfig& config) {
  BuiltScene built;
  std::vector<ScenePart> scene_parts;
  for (const PartConfig& part : config.parts) {
    LoadedMesh loaded = part.is_procedural() ? BuildProceduralPart(config, part)
                                             : LoadMeshPart(config, part);
    ScenePart scene_part;
    scene_part.name = part.name;
    scene_part.role = part.role;
    scene_part.mesh = loaded.mesh;
    scene_parts.push_back(std::move(scene_part));
    built.parts.push_back(std::move(loaded));
  }
  try {
    built.scene = std::make_unique<Scene>(std::move(scene_parts));
  } catch (const InputError& e) {
    if (config.source_path.empty()) throw;
    throw InputError(config.source_path + ": structure.parts: " + e.what());
  }
  built.structure = BuildStructure(
      built.scene->mesh(), built.scene->inspect_mask(), config.structure);
  return built;
}

std::unique_ptr<InspectionProblem> MakeInspectionProblem(
    const ExperimentConfig& config, BuiltScene&& built) {
  return std::make_unique<InspectionProblem>(
      std::move(built.scene), std::move(built.structure), config.sonar,
      config.vehicle, config.cspace);
}

Configuration StartConfiguration(const ExperimentConfig& config,
                                 const InspectionProblem& problem) {
  return config.start ? *config.start : problem.DefaultStart();
}

}  // namespace coverwalk
