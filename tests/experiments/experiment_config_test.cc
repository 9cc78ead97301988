#include "experiments/experiment_config.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/inspection_problem.h"
#include "experiments/config_reader.h"
#include "experiments/scene_builder.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

using coverwalk::test::Contains;
using coverwalk::test::ErrorOf;
using coverwalk::test::StartsWith;
using coverwalk::test::TempDir;

namespace fs = std::filesystem;

const char kMinimal[] =
    "structure:\n"
    "  parts:\n"
    "    - procedural: sphere\n";

// Loads kMinimal with `extra` appended.
ExperimentConfig LoadWith(const TempDir& dir, const std::string& extra,
                          const std::vector<std::string>& overrides = {}) {
  return LoadExperimentConfig(
      dir.Write("config.yaml", std::string(kMinimal) + extra), overrides);
}

// The error of loading `yaml`, with the config path replaced by "CONFIG".
std::string LoadError(const std::string& yaml,
                      const std::vector<std::string>& overrides = {}) {
  TempDir dir;
  const std::string path = dir.Write("config.yaml", yaml);
  std::string message = ErrorOf([&] { LoadExperimentConfig(path, overrides); });
  if (StartsWith(message, path))
    message = "CONFIG" + message.substr(path.size());
  return message;
}

TEST(ExperimentConfig, KeysNotGivenKeepTheCoreStructDefaults) {
  TempDir dir;
  const ExperimentConfig config = LoadWith(dir, "");
  const SonarOptions sonar;
  EXPECT_EQ(config.sonar.field_of_view_deg, sonar.field_of_view_deg);
  EXPECT_EQ(config.sonar.min_range, sonar.min_range);
  EXPECT_EQ(config.sonar.max_range, sonar.max_range);
  EXPECT_EQ(config.sonar.beam_thickness, sonar.beam_thickness);
  EXPECT_EQ(config.sonar.thickness_samples, sonar.thickness_samples);
  EXPECT_EQ(config.sonar.limit_incidence, sonar.limit_incidence);
  EXPECT_EQ(config.sonar.max_incidence_deg, sonar.max_incidence_deg);
  EXPECT_EQ(config.vehicle.radius, VehicleOptions().radius);
  EXPECT_EQ(config.structure.spacing, StructureOptions().spacing);
  EXPECT_EQ(config.seed, ExperimentConfig().seed);
  EXPECT_FALSE(config.cspace.has_value());
  EXPECT_FALSE(config.start.has_value());

  ASSERT_EQ(config.parts.size(), 1u);
  const PartConfig& part = config.parts[0];
  const UvSphereOptions sphere;
  EXPECT_EQ(part.name, "sphere");
  EXPECT_EQ(part.role, PartRole::kInspect);
  EXPECT_EQ(part.procedural, ProceduralKind::kSphere);
  EXPECT_EQ(part.sphere.radius, sphere.radius);
  EXPECT_EQ(part.sphere.segments, sphere.segments);
  EXPECT_EQ(part.sphere.rings, sphere.rings);
  EXPECT_EQ(part.sphere.center, sphere.center);
  const MeshLoadOptions load;
  EXPECT_EQ(part.load.scale, load.scale);
  EXPECT_TRUE(part.load.transform.isApprox(load.transform));
  EXPECT_FALSE(part.load.crop_box.has_value());
  EXPECT_TRUE(part.load.submeshes.empty());
  EXPECT_EQ(part.load.cleaning.weld_tolerance, load.cleaning.weld_tolerance);
  EXPECT_EQ(part.key_path, "structure.parts[0]");
}

TEST(ExperimentConfig, ProceduralDefaultsAreTheCoreStructDefaults) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(dir.Write(
      "config.yaml",
      "structure:\n  parts:\n    - procedural: cubes\n    - procedural: "
      "tubes\n"));
  const RandomCubesOptions cubes;
  const PartConfig& c = config.parts[0];
  EXPECT_EQ(c.cubes.count, cubes.count);
  EXPECT_EQ(c.cubes.edge, cubes.edge);
  EXPECT_EQ(c.cubes.region.min, cubes.region.min);
  EXPECT_EQ(c.cubes.region.max, cubes.region.max);
  EXPECT_EQ(c.cubes.min_gap, cubes.min_gap);
  // No seed of its own: the run's.
  EXPECT_FALSE(c.cubes_seed.has_value());
  EXPECT_EQ(CubesOptionsFor(config, c).seed, config.seed);
  EXPECT_EQ(c.cubes.max_tries, cubes.max_tries);
  const InterwovenTubesOptions tubes;
  const PartConfig& t = config.parts[1];
  EXPECT_EQ(t.tubes.tubes, tubes.tubes);
  EXPECT_EQ(t.tubes.size, tubes.size);
  EXPECT_EQ(t.tubes.tube_radius, tubes.tube_radius);
  EXPECT_EQ(t.tubes.around, tubes.around);
  EXPECT_EQ(t.tubes.along, tubes.along);
  EXPECT_EQ(t.tubes.waves, tubes.waves);
  EXPECT_EQ(t.tubes.scale, tubes.scale);
}

TEST(ExperimentConfig, ReadsEverySection) {
  TempDir dir;
  const std::string path =
      dir.Write("configs/full.yaml",
                "seed: 42\n"
                "structure:\n"
                "  spacing: 0.25\n"
                "  parts:\n"
                "    - name: hull\n"
                "      role: obstacle\n"
                "      mesh: ../meshes/hull.stl\n"
                "      scale: 0.001\n"
                "      translate: [1, 2, 3]\n"
                "      rotate_deg: [0, 0, 90]\n"
                "      crop: {min: [-1, -2, -3], max: [1, 2, 3]}\n"
                "      submeshes: [blade, hub]\n"
                "      weld_tolerance: 0.001\n"
                "    - procedural: sphere\n"
                "      radius: 2\n"
                "      segments: 8\n"
                "      rings: 4\n"
                "      center: [0, 0, 1]\n"
                "    - procedural: cubes\n"
                "      count: 3\n"
                "      edge: 2\n"
                "      region: {min: [-10, -10, -10], max: [10, 10, 10]}\n"
                "      min_gap: 0.5\n"
                "      seed: 7\n"
                "      max_tries: 50\n"
                "    - procedural: tubes\n"
                "      tubes: 3\n"
                "      size: 20\n"
                "      tube_radius: 1\n"
                "      around: 6\n"
                "      along: 16\n"
                "      waves: 3\n"
                "      scale: 2\n"
                "vehicle: {radius: 1.5}\n"
                "sonar:\n"
                "  field_of_view_deg: 40\n"
                "  min_range: 0.5\n"
                "  max_range: 12\n"
                "  beam_thickness: 0.1\n"
                "  thickness_samples: 4\n"
                "  limit_incidence: true\n"
                "  max_incidence_deg: 60\n"
                "cspace:\n"
                "  min: [-20, -20, -10]\n"
                "  max: [20, 20, 10]\n"
                "  min_pitch_deg: -45\n"
                "  max_pitch_deg: 90\n"
                "start: {position: [0, -15, 0], pitch_deg: 30}\n");
  const ExperimentConfig config = LoadExperimentConfig(path);
  EXPECT_EQ(config.source_path, path);
  EXPECT_EQ(config.seed, 42u);
  EXPECT_EQ(config.structure.spacing, 0.25);
  ASSERT_EQ(config.parts.size(), 4u);

  const PartConfig& hull = config.parts[0];
  EXPECT_EQ(hull.name, "hull");
  EXPECT_EQ(hull.role, PartRole::kObstacle);
  EXPECT_FALSE(hull.is_procedural());
  EXPECT_EQ(hull.mesh, "../meshes/hull.stl");
  EXPECT_EQ(hull.mesh_path, (dir.path() / "meshes" / "hull.stl").string());
  EXPECT_EQ(hull.load.scale, 0.001);
  EXPECT_EQ(hull.translate, Vec3(1, 2, 3));
  EXPECT_EQ(hull.rotate_deg, Vec3(0, 0, 90));
  ASSERT_TRUE(hull.load.crop_box.has_value());
  EXPECT_EQ(hull.load.crop_box->min, Vec3(-1, -2, -3));
  EXPECT_EQ(hull.load.crop_box->max, Vec3(1, 2, 3));
  EXPECT_EQ(hull.load.submeshes, (std::vector<std::string>{"blade", "hub"}));
  EXPECT_EQ(hull.load.cleaning.weld_tolerance, 0.001);
  // Yaw 90 deg maps x to y, then the translation.
  EXPECT_TRUE((hull.load.transform * Vec3(1, 0, 0)).isApprox(Vec3(1, 3, 3)));

  const PartConfig& sphere = config.parts[1];
  EXPECT_EQ(sphere.name, "sphere");
  EXPECT_EQ(sphere.role, PartRole::kInspect);
  EXPECT_EQ(sphere.sphere.radius, 2.0);
  EXPECT_EQ(sphere.sphere.segments, 8);
  EXPECT_EQ(sphere.sphere.rings, 4);
  EXPECT_EQ(sphere.sphere.center, Vec3(0, 0, 1));

  const PartConfig& cubes = config.parts[2];
  EXPECT_EQ(cubes.cubes.count, 3);
  EXPECT_EQ(cubes.cubes.edge, 2.0);
  EXPECT_EQ(cubes.cubes.region.min, Vec3(-10, -10, -10));
  EXPECT_EQ(cubes.cubes.min_gap, 0.5);
  EXPECT_EQ(cubes.cubes_seed, std::optional<uint64_t>(7));
  EXPECT_EQ(CubesOptionsFor(config, cubes).seed, 7u);
  EXPECT_EQ(cubes.cubes.max_tries, 50);

  const PartConfig& tubes = config.parts[3];
  EXPECT_EQ(tubes.tubes.tubes, 3);
  EXPECT_EQ(tubes.tubes.size, 20.0);
  EXPECT_EQ(tubes.tubes.tube_radius, 1.0);
  EXPECT_EQ(tubes.tubes.around, 6);
  EXPECT_EQ(tubes.tubes.along, 16);
  EXPECT_EQ(tubes.tubes.waves, 3);
  EXPECT_EQ(tubes.load.scale, 2.0);  // the part scale (see the schema)

  EXPECT_EQ(config.vehicle.radius, 1.5);
  EXPECT_EQ(config.sonar.field_of_view_deg, 40.0);
  EXPECT_EQ(config.sonar.min_range, 0.5);
  EXPECT_EQ(config.sonar.max_range, 12.0);
  EXPECT_EQ(config.sonar.beam_thickness, 0.1);
  EXPECT_EQ(config.sonar.thickness_samples, 4);
  EXPECT_TRUE(config.sonar.limit_incidence);
  EXPECT_EQ(config.sonar.max_incidence_deg, 60.0);

  ASSERT_TRUE(config.cspace.has_value());
  EXPECT_EQ(config.cspace->box.min, Vec3(-20, -20, -10));
  EXPECT_EQ(config.cspace->box.max, Vec3(20, 20, 10));
  EXPECT_DOUBLE_EQ(config.cspace->min_pitch, -kPi / 4);
  EXPECT_EQ(config.cspace->max_pitch, kPi / 2);  // exact at 90 deg
  ASSERT_TRUE(config.start.has_value());
  EXPECT_EQ(config.start->position, Vec3(0, -15, 0));
  EXPECT_DOUBLE_EQ(config.start->pitch, kPi / 6);
}

TEST(ExperimentConfig, RotationIsRzRyRxOfRollPitchYaw) {
  const Eigen::Isometry3d t = PartTransform(Vec3::Zero(), Vec3(90, 0, 90));
  // Rx(90) maps y to z; Rz(90) leaves z alone: y -> z.
  EXPECT_TRUE((t * Vec3(0, 1, 0)).isApprox(Vec3(0, 0, 1)));
  // Rx(90) leaves x; Rz(90) maps x to y.
  EXPECT_TRUE((t * Vec3(1, 0, 0)).isApprox(Vec3(0, 1, 0)));
  const Eigen::Isometry3d p = PartTransform(Vec3(0, 0, 5), Vec3(0, 90, 0));
  // Ry(90) maps x to -z, then the translation.
  EXPECT_TRUE((p * Vec3(1, 0, 0)).isApprox(Vec3(0, 0, 4)));
}

TEST(ExperimentConfig, MisspeltKeyGivesDidYouMean) {
  EXPECT_EQ(LoadError(std::string(kMinimal) + "sonar: {max_rnge: 12}\n"),
            "CONFIG: sonar.max_rnge: unknown key; did you mean 'max_range'? "
            "(accepted: field_of_view_deg, min_range, max_range, "
            "beam_thickness, thickness_samples, limit_incidence, "
            "max_incidence_deg)");
  EXPECT_TRUE(StartsWith(
      LoadError("structure:\n  spacng: 1\n  parts:\n    - procedural: "
                "sphere\n"),
      "CONFIG: structure.spacng: unknown key; did you mean 'spacing'?"));
  EXPECT_TRUE(StartsWith(
      LoadError("structure:\n  parts:\n    - procedural: sphere\n"
                "      radious: 3\n"),
      "CONFIG: structure.parts[0].radious: unknown key; did you mean "
      "'radius'?"));
}

TEST(ExperimentConfig, WrongTypeNamesTheKeyAndTheBadValue) {
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - procedural: sphere\n"
                      "      radius: abc\n"),
            "CONFIG: structure.parts[0].radius: expected a number, got 'abc'");
  EXPECT_EQ(LoadError(std::string(kMinimal) + "seed: -1\n"),
            "CONFIG: seed: expected a non-negative integer, got '-1'");
  EXPECT_EQ(LoadError(std::string(kMinimal) + "start: {position: [1, 2]}\n"),
            "CONFIG: start.position: expected a list of 3 numbers, got a "
            "list of 2");
}

TEST(ExperimentConfig, OutOfRangeValueNamesTheAcceptedRange) {
  EXPECT_EQ(
      LoadError(std::string(kMinimal) + "sonar: {field_of_view_deg: 200}\n"),
      "CONFIG: sonar.field_of_view_deg: 200 is out of range (accepted: "
      "0 < field_of_view_deg < 180)");
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - procedural: sphere\n"
                      "      segments: 2\n"),
            "CONFIG: structure.parts[0].segments: 2 is out of range "
            "(accepted: segments >= 3)");
  EXPECT_EQ(LoadError(std::string(kMinimal) + "vehicle: {radius: 0}\n"),
            "CONFIG: vehicle.radius: 0 is out of range (accepted: radius > 0)");
}

TEST(ExperimentConfig, UnknownSectionIsAnError) {
  EXPECT_EQ(LoadError(std::string(kMinimal) + "plotting: {k: 10}\n"),
            "CONFIG: plotting: unknown key (accepted: seed, structure, "
            "vehicle, sonar, cspace, start, planner, solver)");
  EXPECT_TRUE(StartsWith(LoadError(std::string(kMinimal) + "sonr: {}\n"),
                         "CONFIG: sonr: unknown key; did you mean 'sonar'?"));
}

TEST(ExperimentConfig, MissingStructureIsAnError) {
  EXPECT_EQ(LoadError("sonar: {max_range: 5}\n"),
            "CONFIG: structure: missing required key");
  EXPECT_EQ(LoadError("structure: {spacing: 1}\n"),
            "CONFIG: structure.parts: missing required key");
  EXPECT_EQ(LoadError("structure: {parts: []}\n"),
            "CONFIG: structure.parts: expected at least one part");
}

TEST(ExperimentConfig, BothMeshAndProceduralIsAnError) {
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - procedural: sphere\n"
                      "      mesh: x.stl\n"),
            "CONFIG: structure.parts[0]: give exactly one of 'mesh' (a file) "
            "or 'procedural' (sphere, cubes, tubes), not both");
}

TEST(ExperimentConfig, NeitherMeshNorProceduralIsAnError) {
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - name: hull\n"),
            "CONFIG: structure.parts[0]: missing 'mesh' (a file) or "
            "'procedural' (sphere, cubes, tubes): exactly one is needed");
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - radius: 3\n"),
            "CONFIG: structure.parts[0]: missing 'mesh' (a file) or "
            "'procedural' (sphere, cubes, tubes): exactly one is needed");
  // A misspelt 'mesh' is reported as such.
  EXPECT_TRUE(StartsWith(
      LoadError("structure:\n  parts:\n    - mesh_file: hull.stl\n"),
      "CONFIG: structure.parts[0].mesh_file: unknown key; did you mean "
      "'mesh'?"));
}

TEST(ExperimentConfig, UnknownProceduralKindSuggestsOne) {
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - procedural: spheer\n"),
            "CONFIG: structure.parts[0].procedural: unknown value 'spheer'; "
            "did you mean 'sphere'? (accepted: sphere, cubes, tubes)");
}

TEST(ExperimentConfig, KeysOfOtherKindsAreUnknown) {
  // A sphere has no count, and crop is for mesh parts only.
  EXPECT_TRUE(
      StartsWith(LoadError("structure:\n  parts:\n    - procedural: sphere\n"
                           "      count: 3\n"),
                 "CONFIG: structure.parts[0].count: unknown key"));
  EXPECT_TRUE(
      StartsWith(LoadError("structure:\n  parts:\n    - procedural: sphere\n"
                           "      crop: {min: [0, 0, 0], max: [1, 1, 1]}\n"),
                 "CONFIG: structure.parts[0].crop: unknown key"));
}

TEST(ExperimentConfig, OptionsIsValidFailureNamesTheFileAndSection) {
  const std::string message = LoadError(
      std::string(kMinimal) + "sonar: {min_range: 5, max_range: 3}\n");
  EXPECT_TRUE(StartsWith(message, "CONFIG: sonar: ")) << message;
}

TEST(ExperimentConfig, CropAndBoxesNeedMinBelowMax) {
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - mesh: x.stl\n"
                      "      crop: {min: [0, 0, 0], max: [1, -1, 1]}\n"),
            "CONFIG: structure.parts[0].crop: min (0, 0, 0) exceeds max (1, "
            "-1, 1) on an axis (accepted: min <= max)");
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - mesh: x.stl\n"
                      "      crop: {min: [0, 0, 0]}\n"),
            "CONFIG: structure.parts[0].crop.max: missing required key");
}

TEST(ExperimentConfig, CubesWithoutASeedArePlacedByTheRunsSeed) {
  TempDir dir;
  const std::string path = dir.Write(
      "cubes.yaml",
      "seed: 5\nstructure:\n  parts:\n    - procedural: cubes\n"
      "    - procedural: cubes\n      seed: 7\n"
      "      region: {min: [20, 20, 20], max: [30, 30, 30]}\n");
  ExperimentConfig config = LoadExperimentConfig(path);
  EXPECT_EQ(CubesOptionsFor(config, config.parts[0]).seed, 5u);
  EXPECT_EQ(CubesOptionsFor(config, config.parts[1]).seed, 7u);
  // --seed replaces config.seed: the first part follows, the second keeps
  // its own.
  config.seed = 9;
  EXPECT_EQ(CubesOptionsFor(config, config.parts[0]).seed, 9u);
  EXPECT_EQ(CubesOptionsFor(config, config.parts[1]).seed, 7u);
  // The scene is built with those seeds.
  const BuiltScene built = BuildScene(config);
  RandomCubesOptions first = config.parts[0].cubes;
  first.seed = 9;
  const TriangleMesh expected = MakeRandomCubes(first);
  ASSERT_GE(built.scene->mesh().num_vertices(), expected.num_vertices());
  EXPECT_EQ(built.parts[0].mesh.vertices, expected.vertices);
}

TEST(ExperimentConfig, StartWithoutPitchLooksStraightDownAsTheAutomaticStart) {
  TempDir dir;
  const ExperimentConfig config =
      LoadWith(dir, "start: {position: [0, 0, 8]}\n");
  ASSERT_TRUE(config.start.has_value());
  EXPECT_DOUBLE_EQ(config.start->pitch, -kPi / 2);
  EXPECT_DOUBLE_EQ(config.start->pitch, DefaultStartPitch(CspaceBox()));
  // Clamped to the box's pitch range, as the automatic start is.
  const ExperimentConfig clamped = LoadWith(
      dir,
      "cspace: {min: [-20, -20, -20], max: [20, 20, 20], min_pitch_deg: -30}\n"
      "start: {position: [0, 0, 8]}\n");
  ASSERT_TRUE(clamped.start.has_value());
  EXPECT_DOUBLE_EQ(clamped.start->pitch, -kPi / 6);
  // A pitch given is kept.
  const ExperimentConfig given =
      LoadWith(dir, "start: {position: [0, 0, 8], pitch_deg: 0}\n");
  EXPECT_DOUBLE_EQ(given.start->pitch, 0.0);
}

TEST(ExperimentConfig, StartOutsideTheCspaceBoxIsAnError) {
  const std::string message =
      LoadError(std::string(kMinimal) +
                "cspace: {min: [-10, -10, -10], max: [10, 10, 10]}\n"
                "start: {position: [0, 0, 20]}\n");
  EXPECT_TRUE(StartsWith(message, "CONFIG: start: the start configuration"))
      << message;
  EXPECT_TRUE(Contains(message, "outside the cspace box")) << message;
}

TEST(ExperimentConfig, NoInspectedPartIsAnError) {
  EXPECT_EQ(LoadError("structure:\n  parts:\n    - procedural: sphere\n"
                      "      role: obstacle\n"),
            "CONFIG: structure.parts: no part has role inspect (at least one "
            "part must be inspected)");
}

TEST(ExperimentConfig, MeshPathsResolveAgainstTheConfigFolder) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(
      dir.Write("a/b/config.yaml",
                "structure:\n  parts:\n    - mesh: ../m/hull.STL\n"
                "    - mesh: /abs/prop.obj\n    - mesh: same.ply\n"));
  EXPECT_EQ(config.parts[0].mesh_path,
            (dir.path() / "a" / "m" / "hull.STL").string());
  EXPECT_EQ(config.parts[1].mesh_path, "/abs/prop.obj");
  EXPECT_EQ(config.parts[2].mesh_path,
            (dir.path() / "a" / "b" / "same.ply").string());
  EXPECT_EQ(config.parts[0].name, "hull");
  EXPECT_EQ(config.parts[1].name, "prop");
  EXPECT_EQ(config.parts[2].name, "same");
}

TEST(ExperimentConfig, DefaultNamesAreMadeUniqueAndExplicitOnesMustBe) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(
      dir.Write("config.yaml",
                "structure:\n  parts:\n    - procedural: sphere\n"
                "    - procedural: sphere\n    - {procedural: sphere, name: "
                "sphere_2}\n"));
  EXPECT_EQ(config.parts[0].name, "sphere");
  EXPECT_EQ(config.parts[1].name, "sphere_3");
  EXPECT_EQ(config.parts[2].name, "sphere_2");
  EXPECT_EQ(LoadError("structure:\n  parts:\n"
                      "    - {procedural: sphere, name: a}\n"
                      "    - {procedural: sphere, name: a}\n"),
            "CONFIG: structure.parts[1].name: duplicate part name 'a' (part "
            "names must be unique)");
}

TEST(ExperimentConfig, OverridesApplyBeforeValidation) {
  TempDir dir;
  const ExperimentConfig config =
      LoadWith(dir, "sonar: {max_range: 12}\n",
               {"sonar.max_range=20", "structure.parts[0].radius=3",
                "vehicle.radius=0.5", "cspace.min=[-9, -9, -9]",
                "cspace.max=[9, 9, 9]"});
  EXPECT_EQ(config.sonar.max_range, 20.0);
  EXPECT_EQ(config.parts[0].sphere.radius, 3.0);
  EXPECT_EQ(config.vehicle.radius, 0.5);
  ASSERT_TRUE(config.cspace.has_value());
  EXPECT_EQ(config.cspace->box.max, Vec3(9, 9, 9));
}

TEST(ExperimentConfig, OverridesAreValidatedLikeTheFile) {
  EXPECT_EQ(LoadError(kMinimal, {"sonar.max_range=abc"}),
            "CONFIG: sonar.max_range: expected a number, got 'abc' [from "
            "override 'sonar.max_range=abc']");
  EXPECT_TRUE(StartsWith(LoadError(kMinimal, {"sonar.max_rnge=3"}),
                         "CONFIG: sonar.max_rnge: unknown key; did you mean "
                         "'max_range'?"));
  EXPECT_TRUE(StartsWith(
      LoadError(kMinimal, {"planner.max_sample=10"}),
      "CONFIG: planner.max_sample: unknown key; did you mean 'max_samples'?"));
  EXPECT_EQ(LoadError(kMinimal, {"planner.k=0"}),
            "CONFIG: planner.k: 0 is out of range (accepted: k >= 1) "
            "[from override 'planner.k=0']");
  EXPECT_EQ(LoadError(kMinimal, {"structure.parts[2].radius=1"}),
            "CONFIG: structure.parts: bad override "
            "'structure.parts[2].radius=1': index 2 is out of range (the "
            "list has 1 items)");
}

TEST(ExperimentConfig, MissingConfigFileIsAnInputError) {
  EXPECT_EQ(ErrorOf([] { LoadExperimentConfig("/nonexistent/c.yaml"); }),
            "/nonexistent/c.yaml: cannot read the config file: no such file");
}

TEST(ExperimentConfig, RepositoryConfigsLoad) {
  for (const char* name : {"sphere", "cubes", "tubes", "stern_section"}) {
    SCOPED_TRACE(name);
    const ExperimentConfig config = LoadExperimentConfig(
        std::string(COVERWALK_SOURCE_DIR) + "/configs/" + name + ".yaml");
    EXPECT_FALSE(config.parts.empty());
  }
}

TEST(LoadExperimentInput, MeshFileIsOneInspectedPartWithDefaults) {
  const ExperimentConfig config = LoadExperimentInput("meshes/hull.stl");
  ASSERT_EQ(config.parts.size(), 1u);
  EXPECT_EQ(config.parts[0].name, "hull");
  EXPECT_EQ(config.parts[0].role, PartRole::kInspect);
  EXPECT_EQ(config.parts[0].mesh, "meshes/hull.stl");
  EXPECT_EQ(config.parts[0].mesh_path,
            fs::absolute("meshes/hull.stl").lexically_normal().string());
  EXPECT_TRUE(config.parts[0].key_path.empty());
  EXPECT_TRUE(config.source_path.empty());
  EXPECT_EQ(config.structure.spacing, StructureOptions().spacing);
  EXPECT_EQ(config.planner.k, RoadmapOptions().k);
}

TEST(LoadExperimentInput, MeshFileTakesOverridesThroughTheConfigReader) {
  const ExperimentConfig config = LoadExperimentInput(
      "hull.obj", {"structure.spacing=1.5", "planner.k=7", "seed=4",
                   "structure.parts[0].scale=0.001"});
  EXPECT_EQ(config.structure.spacing, 1.5);
  EXPECT_EQ(config.planner.k, 7);
  EXPECT_EQ(config.seed, 4u);
  EXPECT_EQ(config.planner.seed, 4u);
  EXPECT_EQ(config.parts.at(0).load.scale, 0.001);
  EXPECT_EQ(ErrorOf([] { LoadExperimentInput("hull.obj", {"planner.kk=5"}); }),
            "hull.obj: planner.kk: unknown key; did you mean 'k'? (accepted: "
            "k, missing_view_fraction, pitch_weight, max_samples, "
            "stall_samples, require_new_coverage, connector_distance, "
            "view_tries, view_edge_length, time_limit, max_batch, "
            "vertical_yaw_deg, view_search) [from override 'planner.kk=5']");
  // A mesh path that YAML would read as something else is still a path.
  const ExperimentConfig odd = LoadExperimentInput("a: \"b\" #c.stl");
  EXPECT_EQ(odd.parts.at(0).mesh, "a: \"b\" #c.stl");
}

TEST(LoadExperimentInput, YamlFileIsReadAsAConfig) {
  TempDir dir;
  const std::string path =
      dir.Write("c.YML", std::string(kMinimal) + "planner: {k: 3}\n");
  const ExperimentConfig config = LoadExperimentInput(path, {"seed=9"});
  EXPECT_EQ(config.source_path, path);
  EXPECT_EQ(config.planner.k, 3);
  EXPECT_EQ(config.seed, 9u);
  EXPECT_TRUE(IsConfigPath("x.yaml"));
  EXPECT_TRUE(IsConfigPath("x.Yml"));
  EXPECT_FALSE(IsConfigPath("x.stl"));
  EXPECT_FALSE(IsConfigPath("yaml"));
}

// Every field the config schema carries, compared exactly (bit for bit for
// doubles): what "loading config.yaml gives the same ExperimentConfig" means.
// Not compared: source_path, each part's `mesh` as written and key_path.
void ExpectSameConfig(const ExperimentConfig& a, const ExperimentConfig& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.structure.spacing, b.structure.spacing);
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (size_t i = 0; i < a.parts.size(); ++i) {
    SCOPED_TRACE("part " + std::to_string(i));
    const PartConfig& p = a.parts[i];
    const PartConfig& q = b.parts[i];
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.role, q.role);
    EXPECT_EQ(p.mesh_path, q.mesh_path);
    EXPECT_EQ(p.procedural, q.procedural);
    EXPECT_EQ(p.sphere.radius, q.sphere.radius);
    EXPECT_EQ(p.sphere.segments, q.sphere.segments);
    EXPECT_EQ(p.sphere.rings, q.sphere.rings);
    EXPECT_EQ(p.sphere.center, q.sphere.center);
    EXPECT_EQ(p.cubes.count, q.cubes.count);
    EXPECT_EQ(p.cubes.edge, q.cubes.edge);
    EXPECT_EQ(p.cubes.region.min, q.cubes.region.min);
    EXPECT_EQ(p.cubes.region.max, q.cubes.region.max);
    EXPECT_EQ(p.cubes.min_gap, q.cubes.min_gap);
    EXPECT_EQ(p.cubes.seed, q.cubes.seed);
    EXPECT_EQ(p.cubes_seed, q.cubes_seed);
    EXPECT_EQ(p.cubes.max_tries, q.cubes.max_tries);
    EXPECT_EQ(p.tubes.tubes, q.tubes.tubes);
    EXPECT_EQ(p.tubes.size, q.tubes.size);
    EXPECT_EQ(p.tubes.tube_radius, q.tubes.tube_radius);
    EXPECT_EQ(p.tubes.around, q.tubes.around);
    EXPECT_EQ(p.tubes.along, q.tubes.along);
    EXPECT_EQ(p.tubes.waves, q.tubes.waves);
    EXPECT_EQ(p.tubes.scale, q.tubes.scale);
    EXPECT_EQ(p.load.scale, q.load.scale);
    EXPECT_EQ(p.load.transform.matrix(), q.load.transform.matrix());
    EXPECT_EQ(p.translate, q.translate);
    EXPECT_EQ(p.rotate_deg, q.rotate_deg);
    ASSERT_EQ(p.load.crop_box.has_value(), q.load.crop_box.has_value());
    if (p.load.crop_box) {
      EXPECT_EQ(p.load.crop_box->min, q.load.crop_box->min);
      EXPECT_EQ(p.load.crop_box->max, q.load.crop_box->max);
    }
    EXPECT_EQ(p.load.submeshes, q.load.submeshes);
    EXPECT_EQ(p.load.cleaning.weld_tolerance, q.load.cleaning.weld_tolerance);
    EXPECT_EQ(p.load.cleaning.min_triangle_area,
              q.load.cleaning.min_triangle_area);
    EXPECT_EQ(p.load.cleaning.cancel_opposite_pairs,
              q.load.cleaning.cancel_opposite_pairs);
  }
  EXPECT_EQ(a.vehicle.radius, b.vehicle.radius);
  EXPECT_EQ(a.sonar.field_of_view_deg, b.sonar.field_of_view_deg);
  EXPECT_EQ(a.sonar.min_range, b.sonar.min_range);
  EXPECT_EQ(a.sonar.max_range, b.sonar.max_range);
  EXPECT_EQ(a.sonar.beam_thickness, b.sonar.beam_thickness);
  EXPECT_EQ(a.sonar.thickness_samples, b.sonar.thickness_samples);
  EXPECT_EQ(a.sonar.limit_incidence, b.sonar.limit_incidence);
  EXPECT_EQ(a.sonar.max_incidence_deg, b.sonar.max_incidence_deg);
  ASSERT_EQ(a.cspace.has_value(), b.cspace.has_value());
  if (a.cspace) {
    EXPECT_EQ(a.cspace->box.min, b.cspace->box.min);
    EXPECT_EQ(a.cspace->box.max, b.cspace->box.max);
    EXPECT_EQ(a.cspace->min_pitch, b.cspace->min_pitch);
    EXPECT_EQ(a.cspace->max_pitch, b.cspace->max_pitch);
  }
  ASSERT_EQ(a.start.has_value(), b.start.has_value());
  if (a.start) {
    EXPECT_EQ(a.start->position, b.start->position);
    EXPECT_EQ(a.start->pitch, b.start->pitch);
  }
  const RoadmapOptions& p = a.planner;
  const RoadmapOptions& q = b.planner;
  EXPECT_EQ(p.k, q.k);
  EXPECT_EQ(p.missing_view_fraction, q.missing_view_fraction);
  EXPECT_EQ(p.pitch_weight, q.pitch_weight);
  EXPECT_EQ(p.seed, q.seed);
  EXPECT_EQ(p.max_samples, q.max_samples);
  EXPECT_EQ(p.require_new_coverage, q.require_new_coverage);
  EXPECT_EQ(p.connector_distance, q.connector_distance);
  EXPECT_EQ(p.stall_samples, q.stall_samples);
  EXPECT_EQ(p.view_tries, q.view_tries);
  EXPECT_EQ(p.view_edge_length, q.view_edge_length);
  EXPECT_EQ(p.time_limit, q.time_limit);
  EXPECT_EQ(p.max_batch, q.max_batch);
  EXPECT_EQ(p.vertical_yaw, q.vertical_yaw);
  EXPECT_EQ(p.view_search.preferred_range, q.view_search.preferred_range);
  EXPECT_EQ(p.view_search.view_from_front, q.view_search.view_from_front);
  EXPECT_EQ(p.view_search.max_front_angle_deg,
            q.view_search.max_front_angle_deg);
  EXPECT_EQ(p.view_search.front_weight, q.view_search.front_weight);
  EXPECT_EQ(p.view_search.max_iterations, q.view_search.max_iterations);
  const PostmanSolverOptions& s = a.solver;
  const PostmanSolverOptions& t = b.solver;
  EXPECT_EQ(s.lp, t.lp);
  EXPECT_EQ(s.search.time_limit_seconds, t.search.time_limit_seconds);
  EXPECT_EQ(s.search.relative_gap, t.search.relative_gap);
  EXPECT_EQ(s.search.node_limit, t.search.node_limit);
  EXPECT_EQ(s.presolve_rows, t.presolve_rows);
  EXPECT_EQ(s.use_approximate_incumbent, t.use_approximate_incumbent);
  EXPECT_EQ(s.search.max_cut_rounds_root, t.search.max_cut_rounds_root);
  EXPECT_EQ(s.search.max_cut_rounds_node, t.search.max_cut_rounds_node);
  EXPECT_EQ(s.search.strong_branching_candidates,
            t.search.strong_branching_candidates);
  EXPECT_EQ(s.restricted_search.max_runs, t.restricted_search.max_runs);
  EXPECT_EQ(s.restricted_search.max_time_fraction,
            t.restricted_search.max_time_fraction);
  EXPECT_EQ(s.connectivity.usage_cuts, t.connectivity.usage_cuts);
  EXPECT_EQ(s.connectivity.group_cutset_cuts, t.connectivity.group_cutset_cuts);
  EXPECT_EQ(s.parity_cuts, t.parity_cuts);
  EXPECT_EQ(s.cgl_cuts, t.cgl_cuts);
  EXPECT_EQ(s.ip1_cuts, t.ip1_cuts);
  EXPECT_EQ(s.ip1_stage_node_limit, t.ip1_stage_node_limit);
  EXPECT_EQ(s.ip1_stage_fraction, t.ip1_stage_fraction);
  EXPECT_EQ(s.search.verbosity, t.search.verbosity);
}

// `config` written by ExperimentConfigYaml into another folder and loaded
// back: the same config, and the same text when written again.
void ExpectRoundTrip(const ExperimentConfig& config) {
  TempDir dir;
  const std::string text = ExperimentConfigYaml(config, "a comment\n\nline 3");
  EXPECT_TRUE(StartsWith(text, "# a comment\n#\n# line 3\nseed: ")) << text;
  const std::string path = dir.Write("plan/out/config.yaml", text);
  const ExperimentConfig loaded = LoadExperimentConfig(path);
  ExpectSameConfig(config, loaded);
  EXPECT_EQ(ExperimentConfigYaml(loaded, "a comment\n\nline 3"), text);
}

TEST(ExperimentConfigYaml, EveryRepositoryConfigRoundTrips) {
  for (const char* name :
       {"sphere", "cubes", "tubes", "propeller", "ship_stern", "stern_section",
        "dtc_stern", "ship_aurora"}) {
    SCOPED_TRACE(name);
    ExpectRoundTrip(LoadExperimentConfig(std::string(COVERWALK_SOURCE_DIR) +
                                         "/configs/" + name + ".yaml"));
  }
}

TEST(ExperimentConfigYaml, EveryKeyAwayFromItsDefaultRoundTrips) {
  TempDir dir;
  const std::string path = dir.Write(
      "configs/all.yaml",
      "seed: 77\n"
      "structure:\n"
      "  spacing: 0.37\n"
      "  parts:\n"
      "    - {name: ball, procedural: sphere, radius: 2.5, segments: 7,\n"
      "       rings: 5, center: [1, 2, 3], role: obstacle, scale: 1.5,\n"
      "       translate: [0.1, 0.2, 0.3], rotate_deg: [10, 20, 33.3]}\n"
      "    - {procedural: cubes, count: 3, edge: 0.7,\n"
      "       region: {min: [-4, -4, -3], max: [4, 4, 3]}, min_gap: 0.5,\n"
      "       seed: 9, max_tries: 500}\n"
      "    - {procedural: tubes, tubes: 3, size: 8, tube_radius: 0.4,\n"
      "       around: 5, along: 24, waves: 3, scale: 0.5}\n"
      "    - {mesh: ../meshes/hull.stl, scale: 0.001,\n"
      "       crop: {min: [-1, -2, -3], max: [1, 2, 3]},\n"
      "       submeshes: [keel, \"rudder \\\"2\\\"\"], weld_tolerance: 1e-5,\n"
      "       min_triangle_area: 1e-9, cancel_opposite_pairs: true}\n"
      "vehicle: {radius: 0.8}\n"
      "sonar: {field_of_view_deg: 24.5, min_range: 0.5, max_range: 12,\n"
      "        beam_thickness: 0.1, thickness_samples: 3,\n"
      "        limit_incidence: true, max_incidence_deg: 70.1}\n"
      "cspace: {min: [-30, -30, -20], max: [30, 30, 10],\n"
      "         min_pitch_deg: -89.9, max_pitch_deg: 37.3}\n"
      "start: {position: [0.1, 0.2, 9.3], pitch_deg: -12.34}\n"
      "planner:\n"
      "  k: 7\n"
      "  missing_view_fraction: 0.11\n"
      "  pitch_weight: 2.5\n"
      "  max_samples: 1234\n"
      "  stall_samples: 77\n"
      "  require_new_coverage: false\n"
      "  connector_distance: 4.5\n"
      "  view_tries: 9\n"
      "  view_edge_length: 0.9\n"
      "  time_limit: 12.5\n"
      "  max_batch: 5\n"
      "  vertical_yaw_deg: -123.4\n"
      "  view_search: {preferred_range: 3.3, view_from_front: false,\n"
      "                max_front_angle_deg: 61, front_weight: 0.25,\n"
      "                max_iterations: 12}\n"
      "solver:\n"
      "  lp: ipopt\n"
      "  time_limit: 7.5\n"
      "  relative_gap: 0.003\n"
      "  node_limit: 99\n"
      "  presolve_rows: false\n"
      "  use_approximate_incumbent: false\n"
      "  max_cut_rounds_root: 17\n"
      "  max_cut_rounds_node: 3\n"
      "  strong_branching_candidates: 2\n"
      "  restricted_search_runs: 4\n"
      "  restricted_search_time_fraction: 0.3\n"
      "  usage_cuts: false\n"
      "  group_cutset_cuts: true\n"
      "  parity_cuts: false\n"
      "  cgl_cuts: false\n"
      "  ip1_cuts: true\n"
      "  ip1_stage_fraction: 0.35\n"
      "  ip1_stage_node_limit: 77\n"
      "  log: true\n");
  const ExperimentConfig config = LoadExperimentConfig(path);
  // Every value differs from the default, so a key the writer left out
  // would come back as the default and fail the comparison.
  ASSERT_EQ(config.parts.size(), 4u);
  EXPECT_EQ(config.parts[1].cubes_seed, 9u);
  EXPECT_NE(config.planner.vertical_yaw, 0.0);
  EXPECT_TRUE(config.parts[3].load.crop_box.has_value());
  ExpectRoundTrip(config);
  // The mesh was written relative to configs/; the copy elsewhere still
  // finds the same file.
  EXPECT_EQ(config.parts[3].mesh_path,
            (dir.path() / "meshes" / "hull.stl").string());
}

TEST(ExperimentConfigYaml, AnglesComeBackBitForBit) {
  // Degrees that do not survive rad -> deg -> rad by plain arithmetic.
  for (const double deg : {-89.9, 0.1, 37.3, 45.0, 89.99999, -90.0, 90.0}) {
    SCOPED_TRACE(deg);
    TempDir dir;
    const std::string value = FormatNumber(deg);
    const ExperimentConfig config =
        LoadWith(dir, "start: {position: [0, 0, 0], pitch_deg: " + value +
                          "}\nplanner: {vertical_yaw_deg: " + value + "}\n");
    ExpectRoundTrip(config);
    // ... and as written, not as 37.299999999999997.
    const std::string text = ExperimentConfigYaml(config);
    EXPECT_TRUE(Contains(text, "  pitch_deg: " + value + "\n")) << text;
    EXPECT_TRUE(Contains(text, "  vertical_yaw_deg: " + value + "\n")) << text;
  }
}

TEST(ExperimentConfigYaml, CubesWithoutASeedStayPlacedByTheRunsSeed) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(dir.Write(
      "c.yaml", "seed: 5\nstructure: {parts: [{procedural: cubes}]}\n"));
  ASSERT_FALSE(config.parts.at(0).cubes_seed.has_value());
  ExpectRoundTrip(config);
  const std::string text = ExperimentConfigYaml(config);
  EXPECT_TRUE(Contains(text, "seed: 5\n")) << text;
  EXPECT_FALSE(Contains(text, "      seed:")) << text;
}

TEST(ExperimentConfigYaml, BareMeshWithOverridesRoundTrips) {
  const ExperimentConfig config = LoadExperimentInput(
      "meshes/hull.stl", {"structure.spacing=0.25", "sonar.max_range=8"});
  ExpectRoundTrip(config);
}

// BuildScene needs the core library.

TEST(BuildScene, MissingMeshFileNamesTheConfigKeyAndResolvedPath) {
  TempDir dir;
  const std::string path = dir.Write(
      "configs/c.yaml", "structure:\n  parts:\n    - mesh: ../no/such.stl\n");
  const ExperimentConfig config = LoadExperimentConfig(path);
  const std::string message = ErrorOf([&] { BuildScene(config); });
  EXPECT_TRUE(StartsWith(message, path + ": structure.parts[0].mesh: "))
      << message;
  EXPECT_TRUE(Contains(message, (dir.path() / "no" / "such.stl").string()))
      << message;
}

TEST(BuildScene, PaperSphereAtSpacingZeroHas482NodesOn960Triangles) {
  ExperimentConfig config = LoadExperimentConfig(
      std::string(COVERWALK_SOURCE_DIR) + "/configs/sphere.yaml",
      {"structure.spacing=0"});
  const BuiltScene built = BuildScene(config);
  ASSERT_EQ(built.parts.size(), 1u);
  EXPECT_EQ(built.scene->mesh().num_triangles(), 960);
  EXPECT_EQ(built.structure.size(), 482);
  EXPECT_TRUE(built.parts[0].topology.closed());
  EXPECT_TRUE(built.parts[0].warnings.empty());
}

TEST(BuildScene, ObstaclePartsCarryNoNodes) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(dir.Write(
      "c.yaml",
      "structure:\n  spacing: 0\n  parts:\n"
      "    - procedural: sphere\n"
      "    - {procedural: sphere, role: obstacle, translate: [20, 0, 0]}\n"));
  const BuiltScene built = BuildScene(config);
  EXPECT_EQ(built.scene->mesh().num_triangles(), 2 * 960);
  EXPECT_EQ(built.structure.size(), 482);
  // The obstacle sphere was moved by its transform.
  EXPECT_NEAR(built.parts[1].topology.bounds.Center().x(), 20.0, 1e-9);
}


TEST(ExperimentConfig, SolverSectionMapsOntoPostmanSolverOptions) {
  TempDir dir;
  const ExperimentConfig defaults = LoadWith(dir, "");
  EXPECT_EQ(defaults.solver.lp, LpBackendKind::kClp);
  const ExperimentConfig config = LoadWith(
      dir,
      "solver:\n  lp: ipopt\n  time_limit: 12.5\n  relative_gap: 0.01\n"
      "  node_limit: 40\n  presolve_rows: false\n  usage_cuts: false\n"
      "  strong_branching_candidates: 0\n  restricted_search_runs: 0\n"
      "  log: true\n");
  EXPECT_EQ(config.solver.lp, LpBackendKind::kIpopt);
  EXPECT_EQ(config.solver.search.time_limit_seconds, 12.5);
  EXPECT_EQ(config.solver.search.relative_gap, 0.01);
  EXPECT_EQ(config.solver.search.node_limit, 40);
  EXPECT_FALSE(config.solver.presolve_rows);
  EXPECT_FALSE(config.solver.connectivity.usage_cuts);
  EXPECT_EQ(config.solver.search.strong_branching_candidates, 0);
  EXPECT_EQ(config.solver.restricted_search.max_runs, 0);
  EXPECT_EQ(config.solver.search.verbosity, 1);
  // --set reaches the section like any other.
  const ExperimentConfig overridden = LoadWith(dir, "", {"solver.lp=ipopt"});
  EXPECT_EQ(overridden.solver.lp, LpBackendKind::kIpopt);
}

TEST(ExperimentConfig, BadSolverValuesNameTheKeyAndTheAcceptedValues) {
  EXPECT_TRUE(Contains(LoadError(std::string(kMinimal) + "solver: {lp: cplex}\n"),
                       "solver.lp"));
  EXPECT_TRUE(Contains(LoadError(std::string(kMinimal) + "solver: {lp: cplex}\n"),
                       "clp"));
  EXPECT_EQ(LoadError(std::string(kMinimal) + "solver: {relative_gap: 1}\n"),
            "CONFIG: solver.relative_gap: 1 is out of range (accepted: "
            "0 <= relative_gap < 1)");
  EXPECT_TRUE(StartsWith(
      LoadError(std::string(kMinimal) + "solver: {usage_cuts: false, "
                                        "group_cutset_cuts: false}\n"),
      "CONFIG: solver:"));
  EXPECT_TRUE(StartsWith(LoadError(std::string(kMinimal) + "solver: {lpp: clp}\n"),
                         "CONFIG: solver.lpp: unknown key; did you mean 'lp'?"));
}

}  // namespace
}  // namespace coverwalk
