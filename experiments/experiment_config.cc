#include "experiments/experiment_config.h"

#include <array>
#include <filesystem>
#include <set>
#include <utility>

#include "core/errors.h"
#include "core/inspection_problem.h"
#include "experiments/config_reader.h"

namespace coverwalk {
namespace {

Vec3 ToVec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

std::string FormatPoint(const Vec3& p) {
  return "(" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ", " +
         FormatNumber(p.z()) + ")";
}

// Degrees to radians, exact at +-90 (so that +-90 deg gives exactly the
// CspaceBox default +-pi/2).
double PitchFromDeg(double deg) { return deg / 90.0 * (kPi / 2.0); }

// Options::IsValid turned into an InputError naming the file and section.
template <typename Options>
void Validate(const Options& options, const ConfigMap& section) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw section.Error(error.empty() ? std::string("invalid values") : error);
  }
}

// {min: [x, y, z], max: [x, y, z]} with min <= max on every axis.
Aabb ReadMinMax(ConfigMap& map) {
  const Vec3 lo = ToVec3(map.Require("min").AsDoubleArray<3>());
  const Vec3 hi = ToVec3(map.Require("max").AsDoubleArray<3>());
  if ((lo.array() > hi.array()).any()) {
    throw map.Error("min " + FormatPoint(lo) + " exceeds max " +
                    FormatPoint(hi) + " on an axis (accepted: min <= max)");
  }
  return Aabb(lo, hi);
}

Aabb ReadBox(ConfigMap& parent, std::string_view key) {
  ConfigMap map = parent.Require(key).AsMap();
  const Aabb box = ReadMinMax(map);
  map.Finish();
  return box;
}

void ReadSonar(ConfigMap& root, SonarOptions* sonar) {
  std::optional<ConfigMap> map = root.FindMap("sonar");
  if (!map) return;
  map->Read("field_of_view_deg", &sonar->field_of_view_deg,
            Range::Open(0, 180));
  map->Read("min_range", &sonar->min_range, Range::AtLeast(0));
  map->Read("max_range", &sonar->max_range, Range::Above(0));
  map->Read("beam_thickness", &sonar->beam_thickness, Range::AtLeast(0));
  map->Read("thickness_samples", &sonar->thickness_samples, Range::AtLeast(1));
  map->Read("limit_incidence", &sonar->limit_incidence);
  map->Read("max_incidence_deg", &sonar->max_incidence_deg,
            Range::OpenClosed(0, 90));
  map->Finish();
  Validate(*sonar, *map);
}

void ReadViewSearch(ConfigMap& planner, ViewSearchOptions* view) {
  std::optional<ConfigMap> map = planner.FindMap("view_search");
  if (!map) return;
  map->Read("preferred_range", &view->preferred_range, Range::AtLeast(0));
  map->Read("view_from_front", &view->view_from_front);
  map->Read("max_front_angle_deg", &view->max_front_angle_deg,
            Range::OpenClosed(0, 90));
  map->Read("front_weight", &view->front_weight, Range::AtLeast(0));
  map->Read("max_iterations", &view->max_iterations, Range::AtLeast(1));
  map->Finish();
  Validate(*view, *map);
}

void ReadPlanner(ConfigMap& root, RoadmapOptions* planner) {
  std::optional<ConfigMap> map = root.FindMap("planner");
  if (!map) return;
  map->Read("k", &planner->k, Range::AtLeast(1));
  map->Read("missing_view_fraction", &planner->missing_view_fraction,
            Range::Closed(0, 1));
  map->Read("pitch_weight", &planner->pitch_weight, Range::AtLeast(0));
  int samples = 0;
  if (map->Read("max_samples", &samples, Range::AtLeast(0))) {
    planner->max_samples = samples;
  }
  if (map->Read("stall_samples", &samples, Range::AtLeast(1))) {
    planner->stall_samples = samples;
  }
  map->Read("require_new_coverage", &planner->require_new_coverage);
  map->Read("connector_distance", &planner->connector_distance,
            Range::AtLeast(0));
  map->Read("view_tries", &planner->view_tries, Range::AtLeast(0));
  map->Read("view_edge_length", &planner->view_edge_length, Range::Above(0));
  map->Read("time_limit", &planner->time_limit, Range::Above(0));
  map->Read("max_batch", &planner->max_batch, Range::AtLeast(1));
  double deg = 0.0;
  if (map->Read("vertical_yaw_deg", &deg, Range::Closed(-180, 180))) {
    planner->vertical_yaw = DegToRad(deg);
  }
  ReadViewSearch(*map, &planner->view_search);
  map->Finish();
  Validate(*planner, *map);
}

void ReadSolver(ConfigMap& root, PostmanSolverOptions* solver) {
  std::optional<ConfigMap> map = root.FindMap("solver");
  if (!map) return;
  map->ReadEnum("lp",
                {{"clp", LpBackendKind::kClp}, {"ipopt", LpBackendKind::kIpopt}},
                &solver->lp);
  map->Read("time_limit", &solver->search.time_limit_seconds, Range::Above(0));
  map->Read("relative_gap", &solver->search.relative_gap,
            Range::ClosedOpen(0, 1));
  int nodes = 0;
  if (map->Read("node_limit", &nodes, Range::AtLeast(1))) {
    solver->search.node_limit = nodes;
  }
  map->Read("presolve_rows", &solver->presolve_rows);
  map->Read("use_approximate_incumbent", &solver->use_approximate_incumbent);
  map->Read("max_cut_rounds_root", &solver->search.max_cut_rounds_root,
            Range::AtLeast(0));
  map->Read("max_cut_rounds_node", &solver->search.max_cut_rounds_node,
            Range::AtLeast(0));
  map->Read("strong_branching_candidates",
            &solver->search.strong_branching_candidates, Range::AtLeast(0));
  map->Read("restricted_search_runs", &solver->restricted_search.max_runs,
            Range::AtLeast(0));
  map->Read("usage_cuts", &solver->connectivity.usage_cuts);
  map->Read("group_cutset_cuts", &solver->connectivity.group_cutset_cuts);
  map->Read("parity_cuts", &solver->parity_cuts);
  map->Read("cgl_cuts", &solver->cgl_cuts);
  map->Read("ip1_stage_fraction", &solver->ip1_stage_fraction,
            Range::Above(0));
  bool log = solver->search.verbosity > 0;
  if (map->Read("log", &log)) solver->search.verbosity = log ? 1 : 0;
  map->Finish();
  Validate(*solver, *map);
}

void ReadVehicle(ConfigMap& root, VehicleOptions* vehicle) {
  std::optional<ConfigMap> map = root.FindMap("vehicle");
  if (!map) return;
  map->Read("radius", &vehicle->radius, Range::Above(0));
  map->Finish();
  Validate(*vehicle, *map);
}

std::optional<CspaceBox> ReadCspace(ConfigMap& root) {
  std::optional<ConfigMap> map = root.FindMap("cspace");
  if (!map) return std::nullopt;
  CspaceBox cspace;
  cspace.box = ReadMinMax(*map);
  double deg = 0.0;
  if (map->Read("min_pitch_deg", &deg, Range::Closed(-90, 90))) {
    cspace.min_pitch = PitchFromDeg(deg);
  }
  if (map->Read("max_pitch_deg", &deg, Range::Closed(-90, 90))) {
    cspace.max_pitch = PitchFromDeg(deg);
  }
  map->Finish();
  if (cspace.min_pitch > cspace.max_pitch) {
    throw map->Error(
        "min_pitch_deg exceeds max_pitch_deg (accepted: "
        "min_pitch_deg <= max_pitch_deg)");
  }
  Validate(cspace, *map);
  return cspace;
}

std::optional<Configuration> ReadStart(ConfigMap& root,
                                       const std::optional<CspaceBox>& cspace) {
  std::optional<ConfigMap> map = root.FindMap("start");
  if (!map) return std::nullopt;
  Configuration start;
  start.position = ToVec3(map->Require("position").AsDoubleArray<3>());
  start.pitch = DefaultStartPitch(cspace ? *cspace : CspaceBox());
  double deg = 0.0;
  if (map->Read("pitch_deg", &deg, Range::Closed(-90, 90))) {
    start.pitch = PitchFromDeg(deg);
  }
  map->Finish();
  if (cspace && !cspace->Contains(start)) {
    throw map->Error(
        "the start configuration (position " + FormatPoint(start.position) +
        ", pitch " + FormatNumber(RadToDeg(start.pitch)) +
        " deg) lies outside the cspace box (min " +
        FormatPoint(cspace->box.min) + ", max " + FormatPoint(cspace->box.max) +
        ", pitch " + FormatNumber(RadToDeg(cspace->min_pitch)) + " to " +
        FormatNumber(RadToDeg(cspace->max_pitch)) + " deg)");
  }
  return start;
}

void ReadSphere(ConfigMap& map, UvSphereOptions* sphere) {
  map.Read("radius", &sphere->radius, Range::Above(0));
  map.Read("segments", &sphere->segments, Range::AtLeast(3));
  map.Read("rings", &sphere->rings, Range::AtLeast(1));
  std::array<double, 3> center{};
  if (map.Read("center", &center)) sphere->center = ToVec3(center);
}

void ReadCubes(ConfigMap& map, RandomCubesOptions* cubes,
               std::optional<uint64_t>* seed) {
  map.Read("count", &cubes->count, Range::AtLeast(1));
  map.Read("edge", &cubes->edge, Range::Above(0));
  if (map.Has("region")) cubes->region = ReadBox(map, "region");
  map.Read("min_gap", &cubes->min_gap, Range::AtLeast(0));
  uint64_t value = 0;
  if (map.Read("seed", &value)) *seed = value;
  map.Read("max_tries", &cubes->max_tries, Range::AtLeast(1));
}

void ReadTubes(ConfigMap& map, InterwovenTubesOptions* tubes) {
  map.Read("tubes", &tubes->tubes, Range::AtLeast(2));
  map.Read("size", &tubes->size, Range::Above(0));
  map.Read("tube_radius", &tubes->tube_radius, Range::Above(0));
  map.Read("around", &tubes->around, Range::AtLeast(3));
  map.Read("along", &tubes->along, Range::AtLeast(8));
  map.Read("waves", &tubes->waves, Range::AtLeast(1));
}

// The keys of mesh parts only.
void ReadMeshOnlyKeys(ConfigMap& map, PartConfig* part) {
  if (map.Has("crop")) part->load.crop_box = ReadBox(map, "crop");
  map.Read("submeshes", &part->load.submeshes);
  map.Read("weld_tolerance", &part->load.cleaning.weld_tolerance,
           Range::AtLeast(0));
  map.Read("min_triangle_area", &part->load.cleaning.min_triangle_area,
           Range::AtLeast(0));
  map.Read("cancel_opposite_pairs", &part->load.cleaning.cancel_opposite_pairs);
}

// `names` collects the explicit part names read so far (they must be
// unique).
PartConfig ReadPart(const ConfigValue& entry,
                    const std::filesystem::path& base_dir,
                    std::set<std::string>* names) {
  ConfigMap map = entry.AsMap();
  PartConfig part;
  part.key_path = entry.key_path();

  const bool has_mesh = map.Has("mesh");
  const bool has_procedural = map.Has("procedural");
  map.Read("name", &part.name);
  if (map.Has("name")) {
    if (part.name.empty()) {
      throw map.KeyError("name", "expected a non-empty name");
    }
    if (!names->insert(part.name).second) {
      throw map.KeyError("name", "duplicate part name '" + part.name +
                                     "' (part names must be unique)");
    }
  }
  map.ReadEnum(
      "role",
      {{"inspect", PartRole::kInspect}, {"obstacle", PartRole::kObstacle}},
      &part.role);
  map.Read("scale", &part.load.scale, Range::Above(0));
  std::array<double, 3> a{};
  if (map.Read("translate", &a)) part.translate = ToVec3(a);
  if (map.Read("rotate_deg", &a)) part.rotate_deg = ToVec3(a);
  part.load.transform = PartTransform(part.translate, part.rotate_deg);

  if (has_mesh && has_procedural) {
    throw map.Error(
        "give exactly one of 'mesh' (a file) or 'procedural' (sphere, cubes, "
        "tubes), not both");
  }
  if (!has_mesh && !has_procedural) {
    // Accept every key of every kind, so that a misspelt 'mesh' is reported
    // as an unknown key with its did-you-mean, and a part that only forgot
    // 'procedural: sphere' gets the message below.
    PartConfig scratch;
    ReadMeshOnlyKeys(map, &scratch);
    ReadSphere(map, &scratch.sphere);
    ReadCubes(map, &scratch.cubes, &scratch.cubes_seed);
    ReadTubes(map, &scratch.tubes);
    map.Finish();
    throw map.Error(
        "missing 'mesh' (a file) or 'procedural' (sphere, cubes, tubes): "
        "exactly one is needed");
  }

  if (has_mesh) {
    part.mesh = map.Require("mesh").AsString();
    if (part.mesh.empty()) {
      throw map.KeyError("mesh", "expected a file path, got ''");
    }
    std::filesystem::path resolved(part.mesh);
    if (resolved.is_relative()) resolved = base_dir / resolved;
    part.mesh_path =
        std::filesystem::absolute(resolved).lexically_normal().string();
    ReadMeshOnlyKeys(map, &part);
    map.Finish();
    Validate(part.load, map);
    return part;
  }

  const ProceduralKind kind =
      map.Require("procedural")
          .AsEnum<ProceduralKind>({{"sphere", ProceduralKind::kSphere},
                                   {"cubes", ProceduralKind::kCubes},
                                   {"tubes", ProceduralKind::kTubes}});
  part.procedural = kind;
  switch (kind) {
    case ProceduralKind::kSphere:
      ReadSphere(map, &part.sphere);
      break;
    case ProceduralKind::kCubes:
      ReadCubes(map, &part.cubes, &part.cubes_seed);
      break;
    case ProceduralKind::kTubes:
      ReadTubes(map, &part.tubes);
      break;
  }
  map.Finish();
  Validate(part.load, map);
  switch (kind) {
    case ProceduralKind::kSphere:
      Validate(part.sphere, map);
      break;
    case ProceduralKind::kCubes:
      Validate(part.cubes, map);
      break;
    case ProceduralKind::kTubes:
      Validate(part.tubes, map);
      break;
  }
  return part;
}

std::string DefaultPartName(const PartConfig& part) {
  if (part.procedural) return ProceduralKindName(*part.procedural);
  const std::string stem = std::filesystem::path(part.mesh).stem().string();
  return stem.empty() ? std::string("part") : stem;
}

void ReadStructure(ConfigMap& root, const std::filesystem::path& base_dir,
                   ExperimentConfig* config) {
  ConfigMap map = root.Require("structure").AsMap();
  map.Read("spacing", &config->structure.spacing, Range::AtLeast(0));
  const ConfigValue parts_value = map.Require("parts");
  const std::vector<ConfigValue> entries = parts_value.AsList();
  if (entries.empty()) {
    throw parts_value.Error("expected at least one part");
  }
  map.Finish();
  Validate(config->structure, map);

  std::set<std::string> explicit_names;
  for (const ConfigValue& entry : entries) {
    config->parts.push_back(ReadPart(entry, base_dir, &explicit_names));
  }

  // Default names (file stem or kind), made unique against every explicit
  // name and each other with _2, _3, ...
  std::set<std::string> used;
  for (const PartConfig& part : config->parts) {
    if (!part.name.empty()) used.insert(part.name);
  }
  for (PartConfig& part : config->parts) {
    if (!part.name.empty()) continue;
    const std::string base = DefaultPartName(part);
    std::string name = base;
    for (int k = 2; used.count(name) > 0; ++k) {
      name = base + "_" + std::to_string(k);
    }
    part.name = name;
    used.insert(name);
  }

  bool any_inspected = false;
  for (const PartConfig& part : config->parts) {
    any_inspected = any_inspected || part.role == PartRole::kInspect;
  }
  if (!any_inspected) {
    throw parts_value.Error(
        "no part has role inspect (at least one part must be inspected)");
  }
}

}  // namespace

const char* ProceduralKindName(ProceduralKind kind) {
  switch (kind) {
    case ProceduralKind::kSphere:
      return "sphere";
    case ProceduralKind::kCubes:
      return "cubes";
    case ProceduralKind::kTubes:
      return "tubes";
  }
  return "unknown";
}

RandomCubesOptions CubesOptionsFor(const ExperimentConfig& config,
                                   const PartConfig& part) {
  RandomCubesOptions cubes = part.cubes;
  cubes.seed = part.cubes_seed.value_or(config.seed);
  return cubes;
}

Eigen::Isometry3d PartTransform(const Vec3& translate, const Vec3& rotate_deg) {
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(DegToRad(rotate_deg.z()), Vec3::UnitZ()) *
       Eigen::AngleAxisd(DegToRad(rotate_deg.y()), Vec3::UnitY()) *
       Eigen::AngleAxisd(DegToRad(rotate_deg.x()), Vec3::UnitX()))
          .toRotationMatrix();
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = rotation;
  transform.translation() = translate;
  return transform;
}

ExperimentConfig LoadExperimentConfig(
    const std::string& path, const std::vector<std::string>& overrides) {
  ConfigDocument document = ConfigDocument::LoadFile(path);
  document.ApplyOverrides(overrides);

  ExperimentConfig config;
  config.source_path = path;
  const std::filesystem::path base_dir =
      std::filesystem::path(path).parent_path();

  ConfigMap root = document.Root();
  // Unknown sections first: a misspelt section name is the likelier mistake.
  for (std::string_view section :
       {"seed", "structure", "vehicle", "sonar", "cspace", "start", "planner",
        "solver"}) {
    root.Has(section);
  }
  root.Finish();

  root.Read("seed", &config.seed);
  ReadStructure(root, base_dir, &config);
  ReadVehicle(root, &config.vehicle);
  ReadSonar(root, &config.sonar);
  ReadPlanner(root, &config.planner);
  config.planner.seed = config.seed;
  ReadSolver(root, &config.solver);
  config.cspace = ReadCspace(root);
  config.start = ReadStart(root, config.cspace);
  return config;
}

PostmanSolverOptions SolverOptionsFromOverrides(
    const std::vector<std::string>& overrides) {
  ConfigDocument document = ConfigDocument::Parse("{}", "--set");
  document.ApplyOverrides(overrides);
  ConfigMap root = document.Root();
  root.Has("solver");
  root.Finish();  // only solver.* keys
  PostmanSolverOptions solver;
  ReadSolver(root, &solver);
  return solver;
}

ExperimentConfig MeshFileExperimentConfig(const std::string& mesh_path) {
  ExperimentConfig config;
  PartConfig part;
  part.mesh = mesh_path;
  part.mesh_path = mesh_path;
  part.name = DefaultPartName(part);
  config.parts.push_back(std::move(part));
  return config;
}

}  // namespace coverwalk
