// From an experiment config to the scene and the structure: loads every part
// (mesh files through core/mesh_loader.h, procedural parts through
// core/procedural_structures.h), merges them into a Scene and places the
// structure nodes on the inspected triangles.
#pragma once

#include <memory>
#include <vector>

#include "core/inspection_problem.h"
#include "core/mesh_loader.h"
#include "core/scene.h"
#include "core/structure.h"
#include "experiments/experiment_config.h"

namespace coverwalk {

struct BuiltScene {
  // One report per config part, in config order. For a procedural part,
  // `path` is empty, `cleaning` is CleanMesh's report on the generated mesh
  // (after scale and transform) and `warnings` holds "open mesh: ..." when
  // it is not closed. `mesh` is the part as it went into the scene.
  std::vector<LoadedMesh> parts;
  // Heap-held so that its address (which the sonar model and the planners
  // keep references to) survives moves of BuiltScene.
  std::unique_ptr<Scene> scene;
  // BuildStructure over scene->mesh() with scene->inspect_mask() and
  // config.structure.
  Structure structure;
};

// Throws InputError for a missing or unreadable mesh file (naming the config
// file, the key path, e.g. structure.parts[0].mesh, and the resolved path),
// for a procedural part that cannot be built, and for a scene without an
// inspected triangle.
BuiltScene BuildScene(const ExperimentConfig& config);

// The inspection problem of a config, the same for every verb (build-graph,
// plan, verify): `built`'s scene and structure (moved from) with the
// config's sonar, vehicle and C-space box. Heap-held: InspectionProblem is
// immovable. Throws InputError as InspectionProblem does.
std::unique_ptr<InspectionProblem> MakeInspectionProblem(
    const ExperimentConfig& config, BuiltScene&& built);

// The config's start configuration, or the problem's DefaultStart() when the
// config gives none.
Configuration StartConfiguration(const ExperimentConfig& config,
                                 const InspectionProblem& problem);

}  // namespace coverwalk
