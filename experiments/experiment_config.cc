#include "experiments/experiment_config.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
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
  map->Read("strong_branching_iteration_limit",
            &solver->search.strong_branching_iteration_limit,
            Range::AtLeast(0));
  map->Read("restricted_search_runs", &solver->restricted_search.max_runs,
            Range::AtLeast(0));
  map->Read("restricted_search_time_fraction",
            &solver->restricted_search.max_time_fraction,
            Range::OpenClosed(0, 1));
  map->Read("usage_cuts", &solver->connectivity.usage_cuts);
  map->Read("group_cutset_cuts", &solver->connectivity.group_cutset_cuts);
  map->Read("row_flow_cuts", &solver->connectivity.row_flow_cuts);
  map->Read("back_cuts", &solver->connectivity.back_cuts);
  map->Read("parity_cuts", &solver->parity_cuts);
  map->Read("cgl_cuts", &solver->cgl_cuts);
  map->Read("ip1_cuts", &solver->ip1_cuts);
  map->Read("ip1_stage_fraction", &solver->ip1_stage_fraction,
            Range::Above(0));
  int stage_nodes = 0;
  if (map->Read("ip1_stage_node_limit", &stage_nodes, Range::AtLeast(1))) {
    solver->ip1_stage_node_limit = stage_nodes;
  }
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
  map.Read("exclude_buried", &config->buried.exclude);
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

namespace {

// The config in `document`; relative mesh paths resolve against `base_dir`.
ExperimentConfig ReadExperimentConfig(const ConfigDocument& document,
                                      const std::filesystem::path& base_dir) {
  ExperimentConfig config;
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

}  // namespace

ExperimentConfig LoadExperimentConfig(
    const std::string& path, const std::vector<std::string>& overrides) {
  ConfigDocument document = ConfigDocument::LoadFile(path);
  document.ApplyOverrides(overrides);
  ExperimentConfig config =
      ReadExperimentConfig(document, std::filesystem::path(path).parent_path());
  config.source_path = path;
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

bool IsConfigPath(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) {
    ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  }
  return ext == ".yaml" || ext == ".yml";
}

ExperimentConfig LoadExperimentInput(
    const std::string& path, const std::vector<std::string>& overrides) {
  if (IsConfigPath(path)) return LoadExperimentConfig(path, overrides);
  YAML::Emitter yaml;
  yaml << YAML::BeginMap << YAML::Key << "structure" << YAML::Value
       << YAML::BeginMap << YAML::Key << "parts" << YAML::Value
       << YAML::BeginSeq << YAML::BeginMap << YAML::Key << "mesh" << YAML::Value
       << YAML::DoubleQuoted << path << YAML::EndMap << YAML::EndSeq
       << YAML::EndMap << YAML::EndMap;
  ConfigDocument document = ConfigDocument::Parse(yaml.c_str(), path);
  document.ApplyOverrides(overrides);
  ExperimentConfig config =
      ReadExperimentConfig(document, std::filesystem::path());
  for (PartConfig& part : config.parts) part.key_path.clear();
  return config;
}

// ---------------------------------------------------------------------------
// Writing a config.

namespace {

// A YAML double-quoted scalar (JSON-style escapes, which YAML accepts).
std::string YamlQuote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      static const char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Bool(bool b) { return b ? "true" : "false"; }

std::string List(const Vec3& v) {
  std::string out = "[";  // appended, not "[" + ...: GCC 12's -Wrestrict
  out += FormatNumber(v.x());
  out += ", ";
  out += FormatNumber(v.y());
  out += ", ";
  out += FormatNumber(v.z());
  return out + "]";
}

std::string MinMax(const Aabb& box) {
  return "{min: " + List(box.min) + ", max: " + List(box.max) + "}";
}

// The degrees that `to_rad` turns into exactly `rad`: among the doubles
// within 64 ulps of the plain conversion, the one with the shortest text
// (a value read from "37.5" comes back as "37.5"), nearest first on ties.
template <typename ToRad>
std::string ExactDegrees(double rad, ToRad to_rad) {
  const double guess = RadToDeg(rad);
  std::string best = FormatNumber(guess);
  bool found = to_rad(guess) == rad;
  double down = guess;
  double up = guess;
  for (int i = 0; i < 64; ++i) {
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    for (const double d : {down, up}) {
      if (to_rad(d) != rad) continue;
      std::string text = FormatNumber(d);
      if (!found || text.size() < best.size()) best = std::move(text);
      found = true;
    }
  }
  return best;
}

// "key: value" lines at an indent.
class YamlLines {
 public:
  explicit YamlLines(std::string* out) : out_(out) {}
  void Line(int indent, const std::string& text) {
    *out_ += std::string(static_cast<size_t>(indent), ' ') + text + "\n";
  }
  void Key(int indent, const std::string& key, const std::string& value) {
    Line(indent, key + ": " + value);
  }

 private:
  std::string* out_;
};

void WritePart(const PartConfig& part, YamlLines* y) {
  y->Line(4, "- name: " + YamlQuote(part.name));
  const int i = 6;
  y->Key(i, "role", PartRoleName(part.role));
  if (part.procedural) {
    y->Key(i, "procedural", ProceduralKindName(*part.procedural));
    switch (*part.procedural) {
      case ProceduralKind::kSphere:
        y->Key(i, "radius", FormatNumber(part.sphere.radius));
        y->Key(i, "segments", std::to_string(part.sphere.segments));
        y->Key(i, "rings", std::to_string(part.sphere.rings));
        y->Key(i, "center", List(part.sphere.center));
        break;
      case ProceduralKind::kCubes:
        y->Key(i, "count", std::to_string(part.cubes.count));
        y->Key(i, "edge", FormatNumber(part.cubes.edge));
        y->Key(i, "region", MinMax(part.cubes.region));
        y->Key(i, "min_gap", FormatNumber(part.cubes.min_gap));
        if (part.cubes_seed) {  // else the run's seed places them
          y->Key(i, "seed", std::to_string(*part.cubes_seed));
        }
        y->Key(i, "max_tries", std::to_string(part.cubes.max_tries));
        break;
      case ProceduralKind::kTubes:
        y->Key(i, "tubes", std::to_string(part.tubes.tubes));
        y->Key(i, "size", FormatNumber(part.tubes.size));
        y->Key(i, "tube_radius", FormatNumber(part.tubes.tube_radius));
        y->Key(i, "around", std::to_string(part.tubes.around));
        y->Key(i, "along", std::to_string(part.tubes.along));
        y->Key(i, "waves", std::to_string(part.tubes.waves));
        break;
    }
  } else {
    y->Key(i, "mesh", YamlQuote(part.mesh_path));
  }
  y->Key(i, "scale", FormatNumber(part.load.scale));
  y->Key(i, "translate", List(part.translate));
  y->Key(i, "rotate_deg", List(part.rotate_deg));
  if (part.procedural) return;
  if (part.load.crop_box) y->Key(i, "crop", MinMax(*part.load.crop_box));
  if (!part.load.submeshes.empty()) {
    std::string names;
    for (const std::string& name : part.load.submeshes) {
      names += (names.empty() ? "" : ", ") + YamlQuote(name);
    }
    y->Key(i, "submeshes", "[" + names + "]");
  }
  const MeshCleaningOptions& c = part.load.cleaning;
  y->Key(i, "weld_tolerance", FormatNumber(c.weld_tolerance));
  y->Key(i, "min_triangle_area", FormatNumber(c.min_triangle_area));
  y->Key(i, "cancel_opposite_pairs", Bool(c.cancel_opposite_pairs));
}

}  // namespace

std::string ExperimentConfigYaml(const ExperimentConfig& config,
                                 const std::string& comment) {
  std::string out;
  YamlLines y(&out);
  if (!comment.empty()) {
    size_t begin = 0;
    while (begin <= comment.size()) {
      size_t end = comment.find('\n', begin);
      if (end == std::string::npos) end = comment.size();
      const std::string line = comment.substr(begin, end - begin);
      y.Line(0, line.empty() ? "#" : "# " + line);
      begin = end + 1;
    }
  }
  y.Key(0, "seed", std::to_string(config.seed));

  y.Line(0, "structure:");
  y.Key(2, "spacing", FormatNumber(config.structure.spacing));
  y.Key(2, "exclude_buried", Bool(config.buried.exclude));
  y.Line(2, "parts:");
  for (const PartConfig& part : config.parts) WritePart(part, &y);

  y.Line(0, "vehicle:");
  y.Key(2, "radius", FormatNumber(config.vehicle.radius));

  const SonarOptions& sonar = config.sonar;
  y.Line(0, "sonar:");
  y.Key(2, "field_of_view_deg", FormatNumber(sonar.field_of_view_deg));
  y.Key(2, "min_range", FormatNumber(sonar.min_range));
  y.Key(2, "max_range", FormatNumber(sonar.max_range));
  y.Key(2, "beam_thickness", FormatNumber(sonar.beam_thickness));
  y.Key(2, "thickness_samples", std::to_string(sonar.thickness_samples));
  y.Key(2, "limit_incidence", Bool(sonar.limit_incidence));
  y.Key(2, "max_incidence_deg", FormatNumber(sonar.max_incidence_deg));

  if (config.cspace) {
    const CspaceBox& c = *config.cspace;
    y.Line(0, "cspace:");
    y.Key(2, "min", List(c.box.min));
    y.Key(2, "max", List(c.box.max));
    y.Key(2, "min_pitch_deg", ExactDegrees(c.min_pitch, PitchFromDeg));
    y.Key(2, "max_pitch_deg", ExactDegrees(c.max_pitch, PitchFromDeg));
  }
  if (config.start) {
    y.Line(0, "start:");
    y.Key(2, "position", List(config.start->position));
    y.Key(2, "pitch_deg", ExactDegrees(config.start->pitch, PitchFromDeg));
  }

  const RoadmapOptions& p = config.planner;
  y.Line(0, "planner:");
  y.Key(2, "k", std::to_string(p.k));
  y.Key(2, "missing_view_fraction", FormatNumber(p.missing_view_fraction));
  y.Key(2, "pitch_weight", FormatNumber(p.pitch_weight));
  y.Key(2, "max_samples", std::to_string(p.max_samples));
  y.Key(2, "stall_samples", std::to_string(p.stall_samples));
  y.Key(2, "require_new_coverage", Bool(p.require_new_coverage));
  y.Key(2, "connector_distance", FormatNumber(p.connector_distance));
  y.Key(2, "view_tries", std::to_string(p.view_tries));
  y.Key(2, "view_edge_length", FormatNumber(p.view_edge_length));
  y.Key(2, "time_limit", FormatNumber(p.time_limit));
  y.Key(2, "max_batch", std::to_string(p.max_batch));
  y.Key(2, "vertical_yaw_deg",
        ExactDegrees(p.vertical_yaw, [](double d) { return DegToRad(d); }));
  const ViewSearchOptions& v = p.view_search;
  y.Line(2, "view_search:");
  y.Key(4, "preferred_range", FormatNumber(v.preferred_range));
  y.Key(4, "view_from_front", Bool(v.view_from_front));
  y.Key(4, "max_front_angle_deg", FormatNumber(v.max_front_angle_deg));
  y.Key(4, "front_weight", FormatNumber(v.front_weight));
  y.Key(4, "max_iterations", std::to_string(v.max_iterations));

  const PostmanSolverOptions& s = config.solver;
  y.Line(0, "solver:");
  y.Key(2, "lp", LpBackendKindName(s.lp));
  y.Key(2, "time_limit", FormatNumber(s.search.time_limit_seconds));
  y.Key(2, "relative_gap", FormatNumber(s.search.relative_gap));
  if (s.search.node_limit != BranchAndCutOptions().node_limit) {
    y.Key(2, "node_limit", std::to_string(s.search.node_limit));
  }
  y.Key(2, "presolve_rows", Bool(s.presolve_rows));
  y.Key(2, "use_approximate_incumbent", Bool(s.use_approximate_incumbent));
  y.Key(2, "max_cut_rounds_root", std::to_string(s.search.max_cut_rounds_root));
  y.Key(2, "max_cut_rounds_node", std::to_string(s.search.max_cut_rounds_node));
  y.Key(2, "strong_branching_candidates",
        std::to_string(s.search.strong_branching_candidates));
  y.Key(2, "strong_branching_iteration_limit",
        std::to_string(s.search.strong_branching_iteration_limit));
  y.Key(2, "restricted_search_runs",
        std::to_string(s.restricted_search.max_runs));
  y.Key(2, "restricted_search_time_fraction",
        FormatNumber(s.restricted_search.max_time_fraction));
  y.Key(2, "usage_cuts", Bool(s.connectivity.usage_cuts));
  y.Key(2, "group_cutset_cuts", Bool(s.connectivity.group_cutset_cuts));
  y.Key(2, "row_flow_cuts", Bool(s.connectivity.row_flow_cuts));
  y.Key(2, "back_cuts", Bool(s.connectivity.back_cuts));
  y.Key(2, "parity_cuts", Bool(s.parity_cuts));
  y.Key(2, "cgl_cuts", Bool(s.cgl_cuts));
  y.Key(2, "ip1_cuts", Bool(s.ip1_cuts));
  y.Key(2, "ip1_stage_fraction", FormatNumber(s.ip1_stage_fraction));
  y.Key(2, "ip1_stage_node_limit", std::to_string(s.ip1_stage_node_limit));
  y.Key(2, "log", Bool(s.search.verbosity > 0));
  return out;
}

}  // namespace coverwalk
