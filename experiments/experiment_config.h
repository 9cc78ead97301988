// One experiment, as a YAML file: the structure to inspect, the vehicle, the
// sonar, and optionally the C-space box and the start configuration.
//
// The YAML maps onto the options structs of core/, whose in-class defaults
// are the defaults: a key not given keeps the struct's default. Every key is
// checked (type, range, spelling) by experiments/config_reader.h, then every
// options struct's IsValid. Unknown keys and unknown sections are errors.
//
// Schema (units: metres and degrees; angles in the file are degrees, the
// structs hold radians where their comments say so):
//
//   seed: 1                      # planner seed (non-negative integer)
//   structure:                   # required
//     spacing: 0.5               # m, max node step; 0 = the mesh vertices
//     exclude_buried: true       # nodes inside another closed part's solid
//                                # (overlapping parts, core/buried_nodes.h)
//                                # are not targets; false = every node is
//                                # one, as before
//     parts:                     # required, one or more
//       - name: hull             # optional; default: the file stem or the
//                                # procedural kind, made unique (sphere_2)
//         role: inspect          # inspect | obstacle (default inspect)
//         mesh: ../meshes/x.stl  # relative to the config's folder, or
//                                # absolute
//         scale: 0.001           # file units -> metres (> 0, default 1)
//         translate: [0, 0, 0]   # m
//         rotate_deg: [0, 0, 0]  # roll, pitch, yaw about x, y, z:
//                                # R = Rz(yaw) Ry(pitch) Rx(roll)
//         crop: {min: [x, y, z], max: [x, y, z]}  # m, after scale+transform
//         submeshes: [name, ...] # keep only these sub-meshes (default all)
//         weld_tolerance: 0.0    # m, 0 welds exactly equal vertices only
//         min_triangle_area: 0.0 # m^2, triangles at most this are dropped
//         cancel_opposite_pairs: false  # drop both triangles of a pair on
//                                # the same vertices with opposite windings
//       - procedural: sphere     # sphere | cubes | tubes, instead of mesh:
//         radius: 5              # sphere: m
//         segments: 24           # sphere: >= 3
//         rings: 20              # sphere: >= 1 (24 * 20 + 2 poles = 482)
//         center: [0, 0, 0]      # sphere: m
//         count: 6               # cubes: >= 1
//         edge: 1                # cubes: m
//         region: {min: [-5, -5, -5], max: [5, 5, 5]}  # cubes: m, centres
//         min_gap: 1             # cubes: m between cube surfaces
//         seed: 1                # cubes: placement seed; default: the
//                                # run's seed (top-level seed, --seed), so
//                                # a seed sweep draws new cubes; give it
//                                # to keep one placement for every run
//         max_tries: 10000       # cubes: draws before giving up
//         tubes: 4               # tubes: >= 2
//         size: 10               # tubes: m, extent of the weave
//         tube_radius: 0.5       # tubes: m
//         around: 8              # tubes: >= 3
//         along: 40              # tubes: >= 8 and >= 4 waves
//         waves: 2               # tubes: over-under waves per loop, >= 1
//         # name, role, scale, translate and rotate_deg apply to procedural
//         # parts too (for tubes, `scale` is the part scale, which is the same
//         # as InterwovenTubesOptions::scale: every coordinate is multiplied);
//         # crop, submeshes and the cleaning keys are for mesh parts only.
//         # Exactly one of mesh / procedural per part; at least one part
//         # must have role inspect.
//   vehicle:
//     radius: 1.0                # m, bounding sphere of the hull + margin
//   sonar:
//     field_of_view_deg: 30      # full fan angle, 0 < x < 180
//     min_range: 1               # m
//     max_range: 10              # m, > min_range
//     beam_thickness: 0          # m, 0 = a plane
//     thickness_samples: 8       # poses tested per slab interval
//     limit_incidence: false
//     max_incidence_deg: 75      # from the node's normal, 0 < x <= 90
//   cspace:                      # optional; when absent the planner uses
//                                # the scene's box grown by max_range
//     min: [x, y, z]             # m, required in the section
//     max: [x, y, z]             # m, required in the section
//     min_pitch_deg: -90         # -90 <= x <= 90
//     max_pitch_deg: 90
//   start:                       # optional start configuration q0
//                                # (section absent: found automatically, see
//                                # InspectionProblem::DefaultStart)
//     position: [x, y, z]        # m, required in the section; inside cspace
//     pitch_deg: -90             # sonar pitch, -90 <= x <= 90; default
//                                # straight down (-90) as the automatic
//                                # start, clamped to cspace's pitch range
//                                # (DefaultStartPitch)
//   planner:                     # the roadmap (core/roadmap_builder.h)
//     k: 10                      # nearest neighbours per sample
//     missing_view_fraction: 0.05  # eps: below it, ADD_MISSING_VIEW
//     pitch_weight: 1.0          # m per rad in the C-space metric
//     max_samples: 200000        # ADD_TO_GRAPH draws in all
//     stall_samples: 5000        # draws without new coverage before views
//     require_new_coverage: true # keep only samples that see something new
//     connector_distance: 0      # m, ... or are this far from the graph
//                                # (0 = the sonar's max range)
//     view_tries: 100            # view-search starts per missing node
//     view_edge_length: 1.0      # m, the edge planted across the fan
//     time_limit: 600            # s, the whole build
//     max_batch: 64              # samples evaluated in parallel at most
//     vertical_yaw_deg: 0        # yaw of sampled vertical arcs
//     view_search:               # core/view_search.h
//       preferred_range: 0       # m, 0 = middle of the sonar's range
//       view_from_front: true
//       max_front_angle_deg: 80
//       front_weight: 1.0
//       max_iterations: 50
//
//   solver:                      # the postman solvers
//   (solvers/postman_solver.h)
//     lp: clp                    # LP backend: clp | ipopt
//     time_limit: 60             # s, each mode's wall time (exact mode
//                                #   includes its IP (1) stage)
//     relative_gap: 1e-6         # stop at this gap, 0 <= x < 1
//     node_limit: ...            # branch-and-bound nodes (default: none)
//     presolve_rows: true        # merge identical, drop dominated rows
//     use_approximate_incumbent: true  # exact mode starts from approx
//     max_cut_rounds_root: 100
//     max_cut_rounds_node: 10
//     strong_branching_candidates: 8   # 0 = pseudocosts only
//     restricted_search_runs: 30       # RINS-like runs of the exact mode
//     restricted_search_time_fraction: 1  # their total share of time_limit
//     usage_cuts: true           # x(delta+(S)) >= y_a
//     group_cutset_cuts: true    # x(delta+(S)) + x(R outside S) >= 1
//     row_flow_cuts: false       # group-cutset sets by one max-flow per row
//     back_cuts: true            # each set's far side too (Koch-Martin)
//     parity_cuts: true          # odd-cut inequalities (parity_separator.h)
//     cgl_cuts: true             # Cgl Gomory/MIR/zero-half/... at the root
//     ip1_cuts: false            # the two above in IP (1) too
//     ip1_stage_fraction: 0.1    # --mode exact: share of time_limit for
//                                #   its IP (1) stage, in (0, 1]
//     ip1_stage_node_limit: 100  # ... and its nodes, >= 1
//     log: false                 # branch-and-cut progress lines on stderr
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/buried_nodes.h"
#include "core/geometry.h"
#include "core/mesh_loader.h"
#include "core/procedural_structures.h"
#include "core/roadmap_builder.h"
#include "core/scene.h"
#include "core/sonar_model.h"
#include "core/structure.h"
#include "core/vehicle_model.h"
#include "solvers/postman_solver.h"

namespace coverwalk {

enum class ProceduralKind { kSphere, kCubes, kTubes };
const char* ProceduralKindName(ProceduralKind kind);  // "sphere", ...

// One entry of structure.parts.
struct PartConfig {
  std::string name;
  PartRole role = PartRole::kInspect;
  // Key path of the entry for messages, e.g. "structure.parts[0]"; empty for
  // a part made in code (e.g. from a bare mesh file on the command line).
  std::string key_path;

  // A mesh part: `mesh` as written, `mesh_path` resolved against the config
  // file's folder (absolute, normalised). Both empty for a procedural part.
  std::string mesh;
  std::string mesh_path;

  // A procedural part: the kind and its options (only the kind's struct is
  // used).
  std::optional<ProceduralKind> procedural;
  UvSphereOptions sphere;
  RandomCubesOptions cubes;  // its `seed` is not used: see cubes_seed
  InterwovenTubesOptions tubes;
  // cubes: the part's own placement seed; absent: the run's seed
  // (CubesOptionsFor).
  std::optional<uint64_t> cubes_seed;

  // scale, transform (from translate and rotate_deg), crop, sub-meshes and
  // cleaning. Procedural parts use scale and transform only.
  MeshLoadOptions load;
  Vec3 translate = Vec3::Zero();   // m, as given
  Vec3 rotate_deg = Vec3::Zero();  // roll, pitch, yaw [deg], as given

  bool is_procedural() const { return procedural.has_value(); }
};

struct ExperimentConfig {
  // The config file as given (messages name it); empty when made in code.
  std::string source_path;
  uint64_t seed = 1;
  StructureOptions structure;
  // Buried structure nodes (core/buried_nodes.h): structure.exclude_buried.
  BuriedNodeOptions buried;
  std::vector<PartConfig> parts;
  VehicleOptions vehicle;
  SonarOptions sonar;
  std::optional<CspaceBox> cspace;
  std::optional<Configuration> start;
  // The roadmap builder (section planner:); its seed is the top-level seed.
  RoadmapOptions planner;
  // The postman solvers (section solver:).
  PostmanSolverOptions solver;
};

// Reads, overrides ("key.path=value", applied to the YAML tree before any
// check) and validates an experiment config. Throws InputError whose message
// starts with `path` and the key path.
ExperimentConfig LoadExperimentConfig(
    const std::string& path, const std::vector<std::string>& overrides = {});

// The solver section alone, for commands without a config (`solve --set
// solver.parity_cuts=false`): the defaults with `overrides` applied; a key
// outside solver: is an error naming it. Same checks as a config file.
PostmanSolverOptions SolverOptionsFromOverrides(
    const std::vector<std::string>& overrides);

// True for a path ending in .yaml or .yml (any case).
bool IsConfigPath(const std::string& path);

// What every verb taking "<config.yaml | mesh file>" loads (plan,
// build-graph, verify, mesh-info, sweep's config): a config (IsConfigPath)
// as LoadExperimentConfig reads it, or any other file as a mesh, read as the
// config
//   structure: {parts: [{mesh: <path>}]}
// (one inspected part named after the file stem, every default) by the same
// reader, so that `overrides` go through the same checks (messages start
// with the mesh path). The mesh path resolves against the working folder;
// the file itself is read later, by BuildScene. For a mesh, source_path and
// the part's key_path are empty: the config is made in code, and BuildScene's
// messages name the mesh file alone.
ExperimentConfig LoadExperimentInput(
    const std::string& path, const std::vector<std::string>& overrides = {});

// `config` as a YAML config that LoadExperimentConfig reads back to the same
// ExperimentConfig (`plan` writes it as DIR/config.yaml): every key of the
// schema above with its value, defaults included; cspace, start and a cubes
// part's seed only when set (an unset cubes seed stays the run's seed); part
// names as resolved; mesh paths absolute (mesh_path); numbers in
// their shortest exact form; angles in degrees chosen so that they convert
// back to the same radians bit for bit. Not carried, so different after the
// round trip: source_path, each part's `mesh` as written (it becomes the
// absolute mesh_path) and key_path; fields outside the schema keep their
// defaults (planner threads, progress, ...: settings of the run, not of the
// experiment). `comment` (may be empty) comes first, each line as "# line".
std::string ExperimentConfigYaml(const ExperimentConfig& config,
                                 const std::string& comment = "");

// The options a cubes part is built with: `part.cubes` with the part's own
// seed (cubes_seed) or, when it gives none, the run's (config.seed, which
// --seed replaces).
RandomCubesOptions CubesOptionsFor(const ExperimentConfig& config,
                                   const PartConfig& part);

// Rz(yaw) * Ry(pitch) * Rx(roll) from degrees, then the translation:
// p -> translate + R p.
Eigen::Isometry3d PartTransform(const Vec3& translate, const Vec3& rotate_deg);

}  // namespace coverwalk
