// LoadMesh on the fixtures in tests/data, on files written here, and on the
// four public meshes in shared/meshes (facts from shared/meshes/SOURCES.md).
#include "core/mesh_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/errors.h"
#include "tests/mesh_bytes.h"
#include "tests/test_support.h"

namespace coverwalk {
namespace {

namespace fs = std::filesystem;
using test::BinaryStl;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string DataPath(const std::string& name) {
  return std::string(COVERWALK_TEST_DATA_DIR) + "/" + name;
}

std::string SharedMesh(const std::string& name) {
  return std::string(COVERWALK_SHARED_DIR) + "/meshes/" + name;
}

// The cube of tests/data/cube_*.{stl,obj,ply,off,dae}: [0, 1]^3, CCW out.
TriangleMesh UnitCube() {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0),
                   Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 1, 1), Vec3(0, 1, 1)};
  mesh.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                    {0, 1, 5}, {0, 5, 4}, {3, 7, 6}, {3, 6, 2},
                    {0, 4, 7}, {0, 7, 3}, {1, 2, 6}, {1, 6, 5}};
  return mesh;
}

// Divergence theorem: positive for a closed mesh wound CCW = outward.
double SignedVolume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
    volume += mesh.Corner(t, 0).dot(mesh.Corner(t, 1).cross(mesh.Corner(t, 2)));
  }
  return volume / 6.0;
}

void ExpectBox(const Aabb& box, const Vec3& min, const Vec3& max,
               double tolerance) {
  EXPECT_NEAR((box.min - min).cwiseAbs().maxCoeff(), 0.0, tolerance)
      << "min " << box.min.transpose() << " expected " << min.transpose();
  EXPECT_NEAR((box.max - max).cwiseAbs().maxCoeff(), 0.0, tolerance)
      << "max " << box.max.transpose() << " expected " << max.transpose();
}

// Runs `load`, expects an InputError whose text holds every fragment.
void ExpectInputError(const std::function<void()>& load,
                      const std::vector<std::string>& fragments) {
  try {
    load();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(what.find(fragment), std::string::npos)
          << "'" << fragment << "' not in: " << what;
    }
  }
}

void ExpectLoadFails(const std::string& path,
                     const std::vector<std::string>& fragments,
                     const MeshLoadOptions& options = MeshLoadOptions()) {
  std::vector<std::string> all = fragments;
  all.push_back("'" + path + "'");
  ExpectInputError([&] { LoadMesh(path, options); }, all);
}

// ------------------------------------------------------------- fixtures

TEST(MeshLoader, StlAsciiAndBinaryGiveSameCleanedMesh) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const TriangleMesh cube = UnitCube();
  const std::string binary =
      dir.Write("cube_binary.stl", BinaryStl(cube, cube.num_triangles()));
  const LoadedMesh from_ascii =
      LoadMesh(DataPath("cube_ascii.stl"), MeshLoadOptions());
  const LoadedMesh from_binary = LoadMesh(binary, MeshLoadOptions());
  EXPECT_EQ(from_ascii.mesh.vertices, from_binary.mesh.vertices);
  EXPECT_EQ(from_ascii.mesh.triangles, from_binary.mesh.triangles);
  EXPECT_EQ(from_binary.cleaning.input_vertices, 36);
  EXPECT_EQ(from_binary.cleaning.welded_vertices, 28);
  EXPECT_EQ(from_binary.mesh.num_vertices(), 8);
  EXPECT_EQ(from_binary.mesh.num_triangles(), 12);
  EXPECT_TRUE(from_binary.topology.closed());
  // Facet for facet, the corners are the cube's, in the file's order.
  ASSERT_EQ(from_ascii.mesh.num_triangles(), cube.num_triangles());
  for (int32_t t = 0; t < cube.num_triangles(); ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      EXPECT_EQ(from_ascii.mesh.Corner(t, corner), cube.Corner(t, corner));
    }
  }
  EXPECT_EQ(from_ascii.submesh_names, std::vector<std::string>{"cube"});
  EXPECT_EQ(from_binary.submesh_names, std::vector<std::string>{""});
}

TEST(MeshLoader, EveryFormatGivesTheClosedOutwardUnitCube) {
  struct Case {
    std::string file;
    std::vector<std::string> submeshes;
  };
  const std::vector<Case> cases = {{"cube_ascii.stl", {}},
                                   {"cube.ply", {}},
                                   {"cube.off", {}},
                                   {"cube_and_plate.obj", {"cube"}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    MeshLoadOptions options;
    options.submeshes = c.submeshes;
    const LoadedMesh loaded = LoadMesh(DataPath(c.file), options);
    EXPECT_EQ(loaded.path, DataPath(c.file));
    EXPECT_EQ(loaded.mesh.num_vertices(), 8);
    EXPECT_EQ(loaded.mesh.num_triangles(), 12);
    EXPECT_EQ(loaded.topology.edges, 18);
    EXPECT_EQ(loaded.topology.manifold_edges, 18);
    EXPECT_EQ(loaded.topology.parts, 1);
    EXPECT_TRUE(loaded.topology.closed());
    EXPECT_TRUE(loaded.warnings.empty());
    EXPECT_EQ(loaded.cropped_triangles, 0);
    ExpectBox(loaded.topology.bounds, Vec3(0, 0, 0), Vec3(1, 1, 1), 0.0);
    EXPECT_NEAR(SignedVolume(loaded.mesh), 1.0, 1e-12);
  }
}

TEST(MeshLoader, ColladaNodeTransformIsAppliedAndTheFilesAxesAreKept) {
  // cube.dae: Z_UP, its node translates the cube 10 m along x. assimp
  // would turn a Z_UP file to Y up; the loader keeps the file's axes.
  const LoadedMesh loaded = LoadMesh(DataPath("cube.dae"), MeshLoadOptions());
  EXPECT_EQ(loaded.submesh_names, std::vector<std::string>{"cube"});
  EXPECT_EQ(loaded.mesh.num_vertices(), 8);
  EXPECT_EQ(loaded.mesh.num_triangles(), 12);
  EXPECT_TRUE(loaded.topology.closed());
  ExpectBox(loaded.topology.bounds, Vec3(10, 0, 0), Vec3(11, 1, 1), 0.0);
  EXPECT_NEAR(SignedVolume(loaded.mesh), 1.0, 1e-12);
}

TEST(MeshLoader, ObjQuadsAreTriangulatedAndEachObjectIsANamedSubMesh) {
  const LoadedMesh loaded =
      LoadMesh(DataPath("cube_and_plate.obj"), MeshLoadOptions());
  EXPECT_EQ(loaded.submesh_names, (std::vector<std::string>{"cube", "plate"}));
  EXPECT_EQ(loaded.mesh.num_triangles(), 14);  // 6 + 1 quads
  EXPECT_EQ(loaded.mesh.num_vertices(), 12);
  EXPECT_EQ(loaded.topology.parts, 2);
  EXPECT_EQ(loaded.topology.boundary_edges, 4);
  EXPECT_FALSE(loaded.topology.closed());
  EXPECT_EQ(loaded.warnings,
            std::vector<std::string>{"open mesh: 4 boundary edges"});
  ExpectBox(loaded.topology.bounds, Vec3(0, 0, 0), Vec3(1, 1, 3), 0.0);
}

TEST(MeshLoader, SelectingASubMeshByNameKeepsOnlyThatSubMesh) {
  MeshLoadOptions options;
  options.submeshes = {"plate"};
  const LoadedMesh loaded = LoadMesh(DataPath("cube_and_plate.obj"), options);
  EXPECT_EQ(loaded.submesh_names, (std::vector<std::string>{"cube", "plate"}));
  EXPECT_EQ(loaded.mesh.num_triangles(), 2);
  EXPECT_EQ(loaded.mesh.num_vertices(), 4);
  EXPECT_EQ(loaded.topology.boundary_edges, 4);
  ExpectBox(loaded.topology.bounds, Vec3(0, 0, 3), Vec3(1, 1, 3), 0.0);
  EXPECT_EQ(loaded.warnings,
            std::vector<std::string>{"open mesh: 4 boundary edges"});
}

TEST(MeshLoader, UnknownSubMeshNameIsAnErrorListingTheNamesPresent) {
  MeshLoadOptions options;
  options.submeshes = {"cube", "hull"};
  ExpectLoadFails(DataPath("cube_and_plate.obj"), {"'hull'", "'cube', 'plate'"},
                  options);
}

TEST(MeshLoader, UnnamedSubMeshesAreListedAsUnnamedInTheError) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const std::string path =
      dir.Write("unnamed.stl", BinaryStl(UnitCube(), 12));  // binary: no name
  MeshLoadOptions options;
  options.submeshes = {"hull"};
  ExpectLoadFails(path, {"'hull'", "sub-meshes are: '' (unnamed)"}, options);
}

TEST(MeshLoader, DirtyStlReportsItsDegenerateAndDuplicateTriangles) {
  // dirty_cube_ascii.stl: the cube's 12 facets plus a reversed copy of
  // facet {4, 5, 6} and a facet with a repeated corner {1, 2, 2}.
  const LoadedMesh loaded =
      LoadMesh(DataPath("dirty_cube_ascii.stl"), MeshLoadOptions());
  EXPECT_EQ(loaded.cleaning.input_triangles, 14);
  EXPECT_EQ(loaded.cleaning.input_vertices, 42);
  EXPECT_EQ(loaded.cleaning.welded_vertices, 34);
  EXPECT_EQ(loaded.cleaning.degenerate_triangles, 1);
  EXPECT_EQ(loaded.cleaning.duplicate_triangles, 1);
  EXPECT_EQ(loaded.cleaning.unused_vertices, 0);
  EXPECT_EQ(loaded.cleaning.output_triangles, 12);
  EXPECT_EQ(loaded.cleaning.output_vertices, 8);
  // As read, the copy makes its three edges non-manifold; the repeated-index
  // facet adds no edge.
  EXPECT_EQ(loaded.welded_topology.edges, 18);
  EXPECT_EQ(loaded.welded_topology.non_manifold_edges, 3);
  EXPECT_FALSE(loaded.welded_topology.closed());
  EXPECT_TRUE(loaded.topology.closed());
  EXPECT_TRUE(loaded.warnings.empty());
  EXPECT_NEAR(SignedVolume(loaded.mesh), 1.0, 1e-12);
}

TEST(MeshLoader, ScaleConvertsFileUnitsToMetres) {
  MeshLoadOptions options;
  options.scale = 2.5;
  const LoadedMesh loaded = LoadMesh(DataPath("cube_ascii.stl"), options);
  ExpectBox(loaded.topology.bounds, Vec3(0, 0, 0), Vec3(2.5, 2.5, 2.5), 1e-12);
  EXPECT_NEAR(SignedVolume(loaded.mesh), 15.625, 1e-9);
}

TEST(MeshLoader, TransformMovesTheBoundsAfterScaling) {
  MeshLoadOptions options;
  options.scale = 2.0;
  options.transform.rotate(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()));
  options.transform.pretranslate(Vec3(5, 0, -1));
  const LoadedMesh loaded = LoadMesh(DataPath("cube_ascii.stl"), options);
  // (x, y, z) -> (5 - 2y, 2x, 2z - 1).
  ExpectBox(loaded.topology.bounds, Vec3(3, 0, -1), Vec3(5, 2, 1), 1e-12);
  EXPECT_NEAR(SignedVolume(loaded.mesh), 8.0, 1e-9);  // winding kept
  EXPECT_TRUE(loaded.topology.closed());
}

TEST(MeshLoader, CropKeepsOnlyTrianglesWithAllThreeVerticesInsideInMetres) {
  MeshLoadOptions options;
  options.scale = 10.0;
  // In metres, after scaling: only the bottom face (z = 0) lies in z <= 5.
  options.crop_box = Aabb(Vec3(-kInf, -kInf, -kInf), Vec3(kInf, kInf, 5.0));
  const LoadedMesh loaded = LoadMesh(DataPath("cube_ascii.stl"), options);
  EXPECT_EQ(loaded.cropped_triangles, 10);
  EXPECT_EQ(loaded.mesh.num_triangles(), 2);
  EXPECT_EQ(loaded.mesh.num_vertices(), 4);
  EXPECT_EQ(loaded.cleaning.input_triangles, 2);
  EXPECT_EQ(loaded.topology.boundary_edges, 4);
  ExpectBox(loaded.topology.bounds, Vec3(0, 0, 0), Vec3(10, 10, 0), 1e-12);
  EXPECT_EQ(loaded.warnings,
            std::vector<std::string>{"open mesh: 4 boundary edges"});

  // The box is closed: a face on it is inside.
  options.crop_box = Aabb(Vec3(0, 0, 0), Vec3(10, 10, 10));
  EXPECT_EQ(LoadMesh(DataPath("cube_ascii.stl"), options).cropped_triangles, 0);
}

TEST(MeshLoader, CropThatKeepsNoTriangleIsAnError) {
  MeshLoadOptions options;
  options.crop_box = Aabb(Vec3(5, 5, 5), Vec3(6, 6, 6));
  ExpectLoadFails(DataPath("cube_ascii.stl"), {"crop box", "none of its 12"},
                  options);
}

TEST(LoadedMesh, ReportNamesTheFileTheCountsAndTheWarnings) {
  MeshLoadOptions options;
  options.submeshes = {"plate"};
  const LoadedMesh loaded = LoadMesh(DataPath("cube_and_plate.obj"), options);
  const std::string report = loaded.Report();
  EXPECT_NE(report.find(DataPath("cube_and_plate.obj")), std::string::npos);
  EXPECT_NE(report.find("'cube', 'plate'"), std::string::npos);
  EXPECT_NE(report.find(loaded.cleaning.OneLine()), std::string::npos);
  EXPECT_NE(report.find(loaded.topology.OneLine()), std::string::npos);
  EXPECT_NE(report.find("warning: open mesh: 4 boundary edges"),
            std::string::npos);
}

// --------------------------------------------------------------- errors

TEST(MeshLoader, MissingFileThrowsInputErrorNamingThePath) {
  ExpectLoadFails(DataPath("no_such_mesh.stl"), {"does not exist"});
}

TEST(MeshLoader, EmptyFileThrowsInputErrorNamingThePath) {
  ExpectLoadFails(DataPath("empty.stl"), {"is empty"});
}

TEST(MeshLoader, GarbageFileThrowsInputErrorNamingThePath) {
  ExpectLoadFails(DataPath("garbage.stl"), {"cannot be read as a mesh"});
}

TEST(MeshLoader, DirectoryThrowsInputErrorNamingThePath) {
  ExpectLoadFails(COVERWALK_TEST_DATA_DIR, {"is a directory"});
}

TEST(MeshLoader, UnreadableFileThrowsInputErrorNamingThePath) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const std::string path = dir.Write("locked.stl", BinaryStl(UnitCube(), 12));
  fs::permissions(path, fs::perms::none);
  if (std::FILE* file = std::fopen(path.c_str(), "rb")) {
    std::fclose(file);
    GTEST_SKIP() << "this user can read a file with no permissions (root)";
  }
  ExpectLoadFails(path, {"cannot be opened for reading"});
}

TEST(MeshLoader, TruncatedBinaryStlThrowsInputError) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  TriangleMesh one = UnitCube();
  one.triangles.resize(1);
  const std::string path = dir.Write("truncated.stl", BinaryStl(one, 100));
  ExpectLoadFails(path, {"cannot be read as a mesh"});
}

TEST(MeshLoader, CorruptFilesOfEveryFormatThrowInputErrorNotACrash) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  std::string nan_facet = BinaryStl(UnitCube(), 12);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&nan_facet[84 + 12], &nan, sizeof(float));  // first corner x
  const std::vector<std::pair<std::string, std::string>> files = {
      {"index_out_of_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n"},
      {"only_lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"},
      {"not_obj.obj", "hello\nthis is not an obj file\n"},
      {"truncated.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0\n"},
      {"truncated.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n"},
      {"truncated.dae",
       "<?xml version=\"1.0\"?>\n<COLLADA version=\"1.4.1\"><asset><unit "},
      {"truncated_ascii.stl",
       "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"},
      {"no_facets.stl", "solid empty\nendsolid empty\n"},
      {"nan.stl", nan_facet},
      {"unknown.xyz", std::string(512, '\x07')},
  };
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    ExpectLoadFails(dir.Write(name, bytes), {});
  }
}

// Files that assimp 5.2.5 crashed on, hung on or exhausted memory with; the
// fuzz harnesses found them (inputs in tests/data/regressions/mesh_*_fuzzer/,
// replayed by the FuzzReplay tests). LoadMesh refuses them first.

TEST(MeshLoader, PlyHeaderWithoutEndHeaderIsAnInputErrorNotACrashOrAHang) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const std::string path = dir.Write(
      "misspelt.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_h%ader\n0 0 0\n1 0 0\n"
      "0 1 0\n3 0 1 2\n");
  ExpectLoadFails(path, {"corrupt PLY file", "no end_header line"});
}

TEST(MeshLoader, PlyElementCountBeyondTheFileIsAnInputError) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const std::string path = dir.Write(
      "huge_count.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n"
      "0123456789ab");
  ExpectLoadFails(path, {"element 'vertex' declares 4000000000 instances",
                         "only 12 bytes follow the header"});
}

TEST(MeshLoader,
     PlyHeaderDeclaringAnElementTwiceIsAnInputErrorNamingBothLines) {
  // assimp aborted on this (ai_assert in its triangulation).
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const std::string path = dir.Write(
      "twice.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ExpectLoadFails(path,
                  {"corrupt PLY file",
                   "its header has element 'vertex' twice (lines 3 and 7)"});
}

TEST(MeshLoader, PlyHeaderWithASecondFormatLineIsAnInputError) {
  // A second header inside the first one: assimp segfaulted in ~Importer.
  // CR LF lines count as one line each.
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const std::string path = dir.Write(
      "format_twice.ply",
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\n"
      "property float y\r\nproperty float typly\r\nformat ascii 1.0\r\n"
      "property float z\r\nend_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n");
  ExpectLoadFails(path,
                  {"corrupt PLY file",
                   "its header has a 'format' line twice (lines 2 and 7)"});
}

TEST(MeshLoader, PlyFaceWithoutCornersIsAnInputErrorNotAnAbort) {
  // assimp flagged the mesh as polygons and its triangulation aborted on an
  // ai_assert.
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const std::string path =
      dir.Write("no_corners.ply",
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                "property float y\nproperty float z\nelement face 2\n"
                "property list uchar int vertex_indices\nend_header\n"
                "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n");
  ExpectLoadFails(path, {"corrupt: face 1 of 2 in sub-mesh 0 has no corners"});
}

TEST(MeshLoader, PlyWithCrLfLinesOrASpaceBeforeEndHeaderStillLoads) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  const std::string path = dir.Write(
      "crlf.ply",
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\n  end_header\r\n"
      "0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n");
  EXPECT_EQ(LoadMesh(path, MeshLoadOptions()).mesh.num_triangles(), 1);
}

TEST(MeshLoader, OffCountsBeyondItsLinesAreAnInputErrorNotAHugeAllocation) {
  coverwalk::test::TempDir dir("coverwalk_mesh_loader");
  // 2^32 - 1 faces after 3 vertices: assimp allocated and initialised them
  // all before reading a line.
  ExpectLoadFails(
      dir.Write("faces.off", "OFF\n3 4294967295 0\n0 0 0\n1 0 0\n0 1 0\n"),
      {"corrupt OFF file", "declares 3 vertices and 4294967295 faces",
       "only 3 lines follow"});
  ExpectLoadFails(
      dir.Write("vertices.off", "# comment\nCOFF 77777777777779 1 0\n0 0 0\n"),
      {"declares 77777777777779 vertices and 1 faces", "only 1 line follows"});
  // Flag letters without "OFF" ('C' colours, the first '4' homogeneous
  // coordinates): assimp reads the rest of the token as the vertex count (a
  // 5.7 GB allocation), and so does the check.
  ExpectLoadFails(dir.Write("flags.off", "C4444444444 1 0\n0 0 0\n"),
                  {"declares 444444444 vertices and 1 faces"});
  // Counts exactly matching the lines (comments, blank lines and a face
  // count on the keyword's line are fine).
  EXPECT_EQ(LoadMesh(dir.Write("exact.off",
                               "OFF 3 1 0\n\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                     MeshLoadOptions())
                .mesh.num_triangles(),
            1);
}

// --------------------------------------------------------------- options

TEST(MeshLoadOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(MeshLoadOptions().IsValid(&error)) << error;
  MeshLoadOptions options;
  options.crop_box = Aabb(Vec3(-kInf, -kInf, 0), Vec3(kInf, kInf, 0));
  EXPECT_TRUE(options.IsValid(&error)) << error;  // flat, unbounded: fine
}

TEST(MeshLoadOptions, RejectsBadValuesNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto expect_invalid = [](const MeshLoadOptions& options,
                                 const std::string& field) {
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << field;
    EXPECT_NE(error.find(field), std::string::npos) << error;
  };
  for (double scale : {0.0, -0.001, nan, kInf}) {
    MeshLoadOptions options;
    options.scale = scale;
    expect_invalid(options, "scale");
  }
  {
    MeshLoadOptions options;
    options.transform.linear() *= 2.0;  // not rigid
    expect_invalid(options, "transform");
    options.transform = Eigen::Isometry3d::Identity();
    options.transform.linear()(2, 2) = -1.0;  // a mirror
    expect_invalid(options, "transform");
    options.transform = Eigen::Isometry3d::Identity();
    options.transform.translation().x() = nan;
    expect_invalid(options, "transform");
  }
  {
    MeshLoadOptions options;
    options.crop_box = Aabb();
    expect_invalid(options, "crop_box");
    options.crop_box = Aabb(Vec3(0, 0, 1), Vec3(1, 1, 0));
    expect_invalid(options, "crop_box");
    options.crop_box = Aabb(Vec3(0, nan, 0), Vec3(1, 1, 1));
    expect_invalid(options, "crop_box");
  }
  {
    MeshLoadOptions options;
    options.cleaning.weld_tolerance = -1.0;
    expect_invalid(options, "cleaning: weld_tolerance");
  }
}

TEST(MeshLoader, InvalidOptionsThrowInputErrorWithTheIsValidMessage) {
  MeshLoadOptions options;
  options.scale = -1.0;
  std::string error;
  ASSERT_FALSE(options.IsValid(&error));
  ExpectLoadFails(DataPath("cube_ascii.stl"), {error}, options);
  // Options are checked before the file: a missing file with bad options
  // reports the options.
  ExpectLoadFails(DataPath("no_such_mesh.stl"), {error}, options);
}

// ------------------------------------------------- the shared meshes
//
// SOURCES.md counts V as distinct positions and states edge facts of the
// mesh as read. Our "as read" topology (welded_topology) reproduces them:
// a triangle with a repeated index adds no edges. Where our cleaned counts
// differ from SOURCES.md's words, the test says why.

TEST(SharedMeshes,
     PropellerAsReadMatchesSourcesAndKeepingOneOfEachPairOpensIt) {
  const LoadedMesh loaded = LoadMesh(
      SharedMesh("propeller_4blade_shaft_bladex.stl"), MeshLoadOptions());
  // As read: 6899 facets, 3446 distinct corners, 10292 of 10312 edges
  // shared by two, 20 non-manifold, none open, one part (SOURCES.md).
  EXPECT_EQ(loaded.cleaning.input_triangles, 6899);
  EXPECT_EQ(loaded.cleaning.input_vertices, 3 * 6899);
  EXPECT_EQ(loaded.cleaning.input_vertices - loaded.cleaning.welded_vertices,
            3446);
  EXPECT_EQ(loaded.welded_topology.edges, 10312);
  EXPECT_EQ(loaded.welded_topology.manifold_edges, 10292);
  EXPECT_EQ(loaded.welded_topology.non_manifold_edges, 20);
  EXPECT_EQ(loaded.welded_topology.boundary_edges, 0);
  EXPECT_EQ(loaded.welded_topology.parts, 1);
  // 11 facets have a repeated corner, 20 are copies. All 20 copies are
  // *reversed* copies (zero-thickness flaps at the blade roots, 5 per
  // blade): keeping the first of each pair, as the default does, leaves 25
  // boundary and 5 non-manifold edges. SOURCES.md's "almost closed" holds
  // only when both triangles of each pair go (next test).
  EXPECT_EQ(loaded.cleaning.degenerate_triangles, 11);
  EXPECT_EQ(loaded.cleaning.duplicate_triangles, 20);
  EXPECT_EQ(loaded.cleaning.unused_vertices, 0);
  EXPECT_EQ(loaded.mesh.num_triangles(), 6868);
  EXPECT_EQ(loaded.mesh.num_vertices(), 3446);
  EXPECT_EQ(loaded.topology.edges, 10312);
  EXPECT_EQ(loaded.topology.boundary_edges, 25);
  EXPECT_EQ(loaded.topology.non_manifold_edges, 5);
  EXPECT_EQ(loaded.topology.parts, 1);
  EXPECT_FALSE(loaded.topology.closed());
  EXPECT_EQ(loaded.warnings,
            (std::vector<std::string>{
                "open mesh: 25 boundary edges",
                "non-manifold mesh: 5 edges shared by 3 or more triangles"}));
  // 1484 x 244.5 x 245.4 mm; the shaft runs out to x = -1350 (-1349.9989).
  ExpectBox(loaded.topology.bounds, Vec3(-1349.999, -124.966, -124.664),
            Vec3(133.69, 119.548, 120.699), 1e-3);
}

TEST(SharedMeshes, PropellerIsClosedWhenOppositePairsCancel) {
  MeshLoadOptions options;
  options.cleaning.cancel_opposite_pairs = true;
  const LoadedMesh loaded =
      LoadMesh(SharedMesh("propeller_4blade_shaft_bladex.stl"), options);
  EXPECT_EQ(loaded.cleaning.degenerate_triangles, 11);
  EXPECT_EQ(loaded.cleaning.duplicate_triangles, 0);
  EXPECT_EQ(loaded.cleaning.cancelled_triangles, 40);
  // The 20 flap tips are used by no other triangle.
  EXPECT_EQ(loaded.cleaning.unused_vertices, 20);
  EXPECT_EQ(loaded.mesh.num_triangles(), 6848);
  EXPECT_EQ(loaded.mesh.num_vertices(), 3426);
  EXPECT_EQ(loaded.topology.edges, 10272);
  EXPECT_EQ(loaded.topology.manifold_edges, 10272);
  EXPECT_EQ(loaded.topology.parts, 1);
  EXPECT_TRUE(loaded.topology.closed());
  EXPECT_TRUE(loaded.warnings.empty());
  // Euler characteristic 2: a closed genus-0 surface.
  EXPECT_EQ(loaded.mesh.num_vertices() - loaded.topology.edges +
                loaded.mesh.num_triangles(),
            2);
}

TEST(SharedMeshes, PropellerCroppedAtMinus100MmKeepsThePropellerAlone) {
  MeshLoadOptions options;
  options.cleaning.cancel_opposite_pairs = true;
  options.crop_box = Aabb(Vec3(-100, -kInf, -kInf), Vec3(kInf, kInf, kInf));
  const LoadedMesh loaded =
      LoadMesh(SharedMesh("propeller_4blade_shaft_bladex.stl"), options);
  // Gone: the shaft's 344 facets with a corner at x < -100 mm. Left: the hub
  // (x = -70 .. 60), the four blades and a shaft stub, open at its cut.
  EXPECT_EQ(loaded.cropped_triangles, 344);
  EXPECT_EQ(loaded.mesh.num_triangles(), 6504);
  EXPECT_EQ(loaded.mesh.num_vertices(), 3264);
  EXPECT_EQ(loaded.topology.parts, 1);
  EXPECT_EQ(loaded.topology.boundary_edges, 22);  // the cut ring
  EXPECT_EQ(loaded.topology.non_manifold_edges, 0);
  ExpectBox(loaded.topology.bounds, Vec3(-98.6543, -124.966, -124.664),
            Vec3(133.69, 119.548, 120.699), 1e-3);
  // The blades' diameter, D = 250 mm, is what is left across y and z.
  EXPECT_NEAR(loaded.topology.bounds.Size().y(), 244.514, 1e-3);
  EXPECT_NEAR(loaded.topology.bounds.Size().z(), 245.364, 1e-3);
}

TEST(SharedMeshes, PropellerScaledBy0001IsInMetres) {
  MeshLoadOptions options;
  options.scale = 0.001;
  const LoadedMesh loaded =
      LoadMesh(SharedMesh("propeller_4blade_shaft_bladex.stl"), options);
  ExpectBox(loaded.topology.bounds, Vec3(-1.349999, -0.124966, -0.124664),
            Vec3(0.13369, 0.119548, 0.120699), 1e-6);
  EXPECT_EQ(loaded.welded_topology.non_manifold_edges, 20);
  // The default min_triangle_area (0) drops only zero-area triangles, so
  // the 8 thin slivers (under 1e-12 m^2 in metres) that fill cracks stay:
  // the same 11 degenerate triangles and the same open edges as at scale 1.
  EXPECT_EQ(loaded.cleaning.degenerate_triangles, 11);
  EXPECT_EQ(loaded.cleaning.duplicate_triangles, 20);
  EXPECT_EQ(loaded.mesh.num_triangles(), 6868);
  EXPECT_EQ(loaded.topology.boundary_edges, 25);

  // A size threshold in m^2 applies after scaling: at 1e-12 m^2 those 8
  // slivers go too, and the cracks they filled open.
  options.cleaning.min_triangle_area = 1e-12;
  const LoadedMesh strict =
      LoadMesh(SharedMesh("propeller_4blade_shaft_bladex.stl"), options);
  EXPECT_EQ(strict.cleaning.degenerate_triangles, 19);
  EXPECT_EQ(strict.mesh.num_triangles(), 6860);
  EXPECT_EQ(strict.topology.boundary_edges, 49);
}

TEST(SharedMeshes, SternSectionIsClosedWith2939VerticesAnd5882Triangles) {
  const LoadedMesh loaded = LoadMesh(
      SharedMesh("stern_section_twin_nozzle_vesseljs.stl"), MeshLoadOptions());
  EXPECT_EQ(loaded.cleaning.input_triangles, 5882);
  EXPECT_EQ(loaded.cleaning.welded_vertices, 3 * 5882 - 2939);
  EXPECT_EQ(loaded.cleaning.degenerate_triangles, 0);
  EXPECT_EQ(loaded.cleaning.duplicate_triangles, 0);
  EXPECT_EQ(loaded.cleaning.unused_vertices, 0);
  EXPECT_EQ(loaded.mesh.num_vertices(), 2939);
  EXPECT_EQ(loaded.mesh.num_triangles(), 5882);
  EXPECT_EQ(loaded.topology.edges, 8823);
  EXPECT_EQ(loaded.topology.manifold_edges, 8823);
  EXPECT_EQ(loaded.topology.parts, 1);
  EXPECT_TRUE(loaded.topology.closed());
  EXPECT_TRUE(loaded.warnings.empty());
  // 40.0 x 40.01 x 30.0 (SOURCES.md); it sits at x = -167 .. -127, the aft
  // end of the vessel it was cut from.
  ExpectBox(loaded.topology.bounds, Vec3(-167, -20.0063, 0.000834),
            Vec3(-127, 20.0063, 30.0028), 1e-3);
}

TEST(SharedMeshes, DtcSternSectionIsOpenAtTheCutWith149BoundaryEdges) {
  const LoadedMesh loaded =
      LoadMesh(SharedMesh("dtc_hull_stern_section.stl"), MeshLoadOptions());
  EXPECT_EQ(loaded.cleaning.input_triangles, 43337);
  EXPECT_EQ(loaded.cleaning.degenerate_triangles, 0);
  EXPECT_EQ(loaded.cleaning.duplicate_triangles, 0);
  EXPECT_EQ(loaded.mesh.num_vertices(), 21744);
  EXPECT_EQ(loaded.mesh.num_triangles(), 43337);
  EXPECT_EQ(loaded.topology.edges, 65080);
  EXPECT_EQ(loaded.topology.boundary_edges, 149);
  EXPECT_EQ(loaded.topology.manifold_edges, 64931);
  EXPECT_EQ(loaded.topology.non_manifold_edges, 0);
  EXPECT_EQ(loaded.topology.parts, 1);
  EXPECT_FALSE(loaded.topology.closed());
  EXPECT_EQ(loaded.warnings,
            std::vector<std::string>{"open mesh: 149 boundary edges"});
  // 1.113 x 0.8585 x 0.5723 m; keel at z = 0, cut at x <= 1.0.
  ExpectBox(loaded.topology.bounds, Vec3(-0.113504, -0.429241, 0.0),
            Vec3(0.999941, 0.429241, 0.572322), 1e-5);
}

TEST(SharedMeshes,
     AuroraShipAsReadHas82Parts712BoundaryAnd179NonManifoldEdges) {
  const LoadedMesh loaded =
      LoadMesh(SharedMesh("ship_aurora_37m_uuvsim.stl"), MeshLoadOptions());
  // As read (SOURCES.md): 22744 facets, 11323 distinct corners, 82 parts,
  // 712 boundary and 179 non-manifold edges.
  EXPECT_EQ(loaded.cleaning.input_triangles, 22744);
  EXPECT_EQ(loaded.cleaning.input_vertices - loaded.cleaning.welded_vertices,
            11323);
  EXPECT_EQ(loaded.welded_topology.parts, 82);
  EXPECT_EQ(loaded.welded_topology.boundary_edges, 712);
  EXPECT_EQ(loaded.welded_topology.non_manifold_edges, 179);
  EXPECT_EQ(loaded.welded_topology.edges, 33596);
  // SOURCES.md: 492 degenerate and 126 duplicate. We drop 494 as degenerate:
  // the 492 with a repeated corner and 2 exactly collinear ones (area 0).
  // Degenerates go first, so copies of a degenerate triangle are not counted
  // again as duplicates: 96 of SOURCES.md's 126 copies are copies of
  // degenerate triangles, and 30 copies of real ones are left.
  EXPECT_EQ(loaded.cleaning.degenerate_triangles, 494);
  EXPECT_EQ(loaded.cleaning.duplicate_triangles, 30);
  EXPECT_EQ(loaded.cleaning.unused_vertices, 0);
  EXPECT_EQ(loaded.mesh.num_triangles(), 22220);
  EXPECT_EQ(loaded.mesh.num_vertices(), 11323);
  // Dropping the two collinear slivers opens the cracks they filled.
  EXPECT_EQ(loaded.topology.edges, 33594);
  EXPECT_EQ(loaded.topology.boundary_edges, 714);
  EXPECT_EQ(loaded.topology.manifold_edges, 32739);
  EXPECT_EQ(loaded.topology.non_manifold_edges, 141);
  EXPECT_EQ(loaded.topology.parts, 82);
  EXPECT_FALSE(loaded.topology.closed());
  EXPECT_EQ(loaded.warnings.size(), 2u);
  // 12.23 x 37.0 x 19.69 m, long axis y, keel at z = -2.29.
  ExpectBox(loaded.topology.bounds, Vec3(-7.43355, -18.5, -2.29079),
            Vec3(4.80101, 18.5, 17.4021), 1e-4);
  // Of the 494 degenerate triangles, 492 have a repeated corner (SOURCES.md's
  // count) and 2 are exactly collinear with zero area.
}

}  // namespace
}  // namespace coverwalk
