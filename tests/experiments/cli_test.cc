// End-to-end tests of the `coverwalk` executable: run it, capture stdout and
// stderr through temp files, check exit codes and printed counts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/experiments/cli_support.h"
#include "tests/test_support.h"

namespace {

using coverwalk::test::Coverwalk;
using coverwalk::test::Describe;
using coverwalk::test::ReadAll;
using coverwalk::test::RunResult;
using coverwalk::test::ShellQuote;
using coverwalk::test::SourcePath;

using coverwalk::test::Contains;
using coverwalk::test::TempDir;

namespace fs = std::filesystem;

// The integer after "<label>:" on the first line that holds it.
std::optional<long> Count(const std::string& text, const std::string& label) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t at = line.find(label + ":");
    if (at == std::string::npos) continue;
    std::istringstream rest(line.substr(at + label.size() + 1));
    long value = 0;
    if (rest >> value) return value;
  }
  return std::nullopt;
}

// The rest of the first line holding "<label>:", without leading spaces.
std::string Value(const std::string& text, const std::string& label) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t at = line.find(label + ":");
    if (at == std::string::npos) continue;
    const std::string rest = line.substr(at + label.size() + 1);
    const size_t first = rest.find_first_not_of(' ');
    return first == std::string::npos ? "" : rest.substr(first);
  }
  return "";
}

// An ASCII STL tetrahedron: 4 triangles, closed, corners repeated per
// triangle as STL does.
const char kTetrahedron[] =
    "solid tet\n"
    "facet normal 0 0 -1\n outer loop\n"
    "  vertex 0 0 0\n  vertex 0 1 0\n  vertex 1 0 0\n"
    " endloop\nendfacet\n"
    "facet normal 0 -1 0\n outer loop\n"
    "  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 0 1\n"
    " endloop\nendfacet\n"
    "facet normal -1 0 0\n outer loop\n"
    "  vertex 0 0 0\n  vertex 0 0 1\n  vertex 0 1 0\n"
    " endloop\nendfacet\n"
    "facet normal 1 1 1\n outer loop\n"
    "  vertex 1 0 0\n  vertex 0 1 0\n  vertex 0 0 1\n"
    " endloop\nendfacet\n"
    "endsolid tet\n";

TEST(CoverwalkCli, HelpListsTheMeshInfoVerb) {
  const RunResult run = Coverwalk("--help");
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "mesh-info")) << Describe(run);
}

TEST(CoverwalkCli, VersionPrintsTheProjectVersion) {
  const RunResult run = Coverwalk("--version");
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "coverwalk ")) << Describe(run);
}

TEST(CoverwalkCli, MeshInfoHelpDescribesItsOptions) {
  const RunResult run = Coverwalk("mesh-info --help");
  EXPECT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "--spacing")) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "--quiet")) << Describe(run);
}

TEST(CoverwalkCli, UsageErrorsExitWith2) {
  for (const char* args :
       {"", "no-such-verb", "mesh-info", "mesh-info x.yaml --no-such-option",
        "mesh-info x.yaml --spacing abc"}) {
    SCOPED_TRACE(args);
    const RunResult run = Coverwalk(args);
    EXPECT_EQ(run.exit_code, 2) << Describe(run);
    EXPECT_TRUE(run.err.starts_with("error: ")) << Describe(run);
    EXPECT_TRUE(run.out.empty()) << Describe(run);
  }
}

TEST(CoverwalkCli, UnknownOrMissingCommandIsNamedAndTheVerbsListed) {
  const RunResult bogus = Coverwalk("bogus");
  EXPECT_EQ(bogus.exit_code, 2) << Describe(bogus);
  EXPECT_TRUE(
      bogus.err.starts_with("error: unknown command 'bogus' (commands: "
                            "mesh-info, build-graph, solve, verify, "))
      << Describe(bogus);
  for (const char* verb : {"plan", "sweep", "table", "plot", "help"}) {
    EXPECT_TRUE(Contains(bogus.err, verb)) << verb << "\n" << Describe(bogus);
  }
  const RunResult typo = Coverwalk("verfy x.yaml");
  EXPECT_EQ(typo.exit_code, 2) << Describe(typo);
  EXPECT_TRUE(typo.err.starts_with(
      "error: unknown command 'verfy'; did you mean 'verify'? (commands: "))
      << Describe(typo);
  const RunResult none = Coverwalk("");
  EXPECT_EQ(none.exit_code, 2) << Describe(none);
  EXPECT_TRUE(
      none.err.starts_with("error: a command is required (commands: "
                           "mesh-info, "))
      << Describe(none);
  EXPECT_FALSE(Contains(bogus.err + typo.err + none.err, "subcommand"));
}

TEST(CoverwalkCli, HelpWordPrintsTheHelpOfTheProgramOrOfAVerb) {
  const RunResult help = Coverwalk("help");
  EXPECT_EQ(help.exit_code, 0) << Describe(help);
  EXPECT_EQ(help.out, Coverwalk("--help").out);
  EXPECT_TRUE(Contains(help.out, "mesh-info")) << Describe(help);
  const RunResult plan = Coverwalk("help plan");
  EXPECT_EQ(plan.exit_code, 0) << Describe(plan);
  EXPECT_EQ(plan.out, Coverwalk("plan --help").out);
  EXPECT_TRUE(Contains(plan.out, "--mode")) << Describe(plan);
  const RunResult unknown = Coverwalk("help bogus");
  EXPECT_EQ(unknown.exit_code, 2) << Describe(unknown);
  EXPECT_TRUE(unknown.err.starts_with("error: unknown command 'bogus'"))
      << Describe(unknown);
}

// tests/data/cube_ascii.stl as a binary STL: an 80-byte header (not
// starting with "solid"), the triangle count, then per triangle the normal
// and three corners as little-endian floats and a 2-byte attribute.
std::string BinaryStlCube() {
  std::istringstream ascii(ReadAll(std::string(COVERWALK_SOURCE_DIR) +
                                   "/tests/data/cube_ascii.stl"));
  std::vector<float> corners;
  std::string word;
  while (ascii >> word) {
    if (word != "vertex") continue;
    for (int i = 0; i < 3; ++i) {
      float v = 0;
      ascii >> v;
      corners.push_back(v);
    }
  }
  std::string out(80, ' ');
  out.replace(0, 11, "binary cube");
  const uint32_t triangles = static_cast<uint32_t>(corners.size() / 9);
  out.append(reinterpret_cast<const char*>(&triangles), 4);
  for (uint32_t t = 0; t < triangles; ++t) {
    const float normal[3] = {0, 0, 0};
    out.append(reinterpret_cast<const char*>(normal), 12);
    out.append(reinterpret_cast<const char*>(&corners[9 * t]), 36);
    out.append(2, '\0');
  }
  return out;
}

TEST(CoverwalkCli, BuildGraphSolveAndVerifyTakeBareMeshFiles) {
  TempDir dir;
  const std::string binary = dir.Write("cube_binary.stl", BinaryStlCube());
  for (const std::string& mesh :
       {std::string(COVERWALK_SOURCE_DIR) + "/tests/data/cube.off", binary}) {
    SCOPED_TRACE(mesh);
    const std::string graph = dir.File(fs::path(mesh).stem().string() + ".cwg");
    const std::string out = dir.File(fs::path(mesh).stem().string());
    const std::string set = " --set structure.spacing=0.4";  // default 0.5
    const RunResult build =
        Coverwalk("build-graph " + ShellQuote(mesh) + " --out " +
                  ShellQuote(graph) + " --quiet" + set);
    ASSERT_EQ(build.exit_code, 0) << Describe(build);
    EXPECT_TRUE(Contains(build.out, "roadmap (complete)")) << Describe(build);
    const RunResult solve =
        Coverwalk("solve " + ShellQuote(graph) + " --out " + ShellQuote(out) +
                  " --mode exact --quiet");
    ASSERT_EQ(solve.exit_code, 0) << Describe(solve);
    const RunResult verify = Coverwalk(
        "verify " + ShellQuote(mesh) + " --graph " + ShellQuote(graph) +
        " --walk " + ShellQuote(out + "/walk_exact.csv") + " --quiet" + set);
    EXPECT_EQ(verify.exit_code, 0) << Describe(verify);
    EXPECT_TRUE(verify.out.starts_with("verify: verified,"))
        << Describe(verify);
    // Without the override the structure differs: the graph is not its.
    const RunResult other = Coverwalk(
        "verify " + ShellQuote(mesh) + " --graph " + ShellQuote(graph) +
        " --walk " + ShellQuote(out + "/walk_exact.csv") + " --quiet");
    EXPECT_EQ(other.exit_code, 2) << Describe(other);
    EXPECT_TRUE(Contains(other.err, "num_targets")) << Describe(other);
  }
  const RunResult info = Coverwalk("mesh-info " + ShellQuote(binary));
  EXPECT_EQ(info.exit_code, 0) << Describe(info);
  EXPECT_TRUE(Contains(info.out, "part 0: cube_binary\n")) << Describe(info);
}

TEST(CoverwalkCli, MeshInfoOnThePaperSphereCounts482NodesAnd960Triangles) {
  const RunResult run = Coverwalk(
      "mesh-info " + SourcePath("configs/sphere.yaml") + " --spacing 0");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_EQ(Count(run.out, "structure nodes"), 482) << Describe(run);
  EXPECT_EQ(Count(run.out, "triangles"), 960) << Describe(run);  // the part
  const size_t scene_at = run.out.find("\nscene\n");
  ASSERT_NE(scene_at, std::string::npos) << Describe(run);
  const std::string scene = run.out.substr(scene_at);
  EXPECT_EQ(Value(scene, "triangles"), "960 (inspected 960, obstacle 0)")
      << Describe(run);
  EXPECT_EQ(Value(run.out, "surface"), "closed, 1 part") << Describe(run);
  EXPECT_TRUE(run.err.empty()) << Describe(run);
}

TEST(CoverwalkCli, QuietPrintsOnlyTheSceneTotals) {
  const RunResult run =
      Coverwalk("mesh-info " + SourcePath("configs/sphere.yaml") +
                " --spacing 0 --quiet");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_EQ(Count(run.out, "structure nodes"), 482) << Describe(run);
  EXPECT_FALSE(Contains(run.out, "part 0")) << Describe(run);
}

TEST(CoverwalkCli, SpacingOptionReplacesTheConfigSpacing) {
  const RunResult dense =
      Coverwalk("mesh-info " + SourcePath("configs/sphere.yaml") +
                " --spacing 0.5 --quiet");
  ASSERT_EQ(dense.exit_code, 0) << Describe(dense);
  const std::optional<long> nodes = Count(dense.out, "structure nodes");
  ASSERT_TRUE(nodes.has_value()) << Describe(dense);
  EXPECT_GT(*nodes, 482) << Describe(dense);

  const RunResult negative = Coverwalk(
      "mesh-info " + SourcePath("configs/sphere.yaml") + " --spacing=-1");
  EXPECT_EQ(negative.exit_code, 2) << Describe(negative);
  EXPECT_TRUE(negative.err.starts_with("error: ")) << Describe(negative);
  EXPECT_TRUE(negative.out.empty()) << Describe(negative);
}

TEST(CoverwalkCli, MeshInfoOnAMeshFileLoadsItAsOneInspectedPart) {
  TempDir dir;
  const std::string stl = dir.Write("tet.stl", kTetrahedron);
  const RunResult run =
      Coverwalk("mesh-info " + ShellQuote(stl) + " --spacing 0");
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "part 0: tet\n")) << Describe(run);
  EXPECT_EQ(Value(run.out, "role"), "inspect") << Describe(run);
  EXPECT_TRUE(Value(run.out, "vertices").ends_with("-> 4 cleaned"))
      << Describe(run);
  EXPECT_TRUE(Value(run.out, "triangles").ends_with("-> 4 cleaned"))
      << Describe(run);
  EXPECT_EQ(Count(run.out, "structure nodes"), 4) << Describe(run);
  EXPECT_EQ(Value(run.out, "surface"), "closed, 1 part") << Describe(run);
}

TEST(CoverwalkCli, OpenMeshWarnsOnStderr) {
  TempDir dir;
  // One triangle: three boundary edges.
  const std::string stl = dir.Write(
      "tri.stl",
      "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n"
      "  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\nendsolid t\n");
  const RunResult run = Coverwalk("mesh-info " + ShellQuote(stl));
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "warning: part 'tri'")) << Describe(run);
  EXPECT_EQ(Value(run.out, "surface"), "open, 1 part") << Describe(run);
}

TEST(CoverwalkCli, MissingMeshFileExitsWith2AndNamesThePath) {
  TempDir dir;
  const std::string config =
      dir.Write("configs/c.yaml",
                "structure:\n  parts:\n    - mesh: ../meshes/missing.stl\n");
  const RunResult run = Coverwalk("mesh-info " + ShellQuote(config));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(
      run.err.starts_with("error: " + config + ": structure.parts[0].mesh: "))
      << Describe(run);
  EXPECT_TRUE(
      Contains(run.err, (dir.path() / "meshes" / "missing.stl").string()))
      << Describe(run);
  EXPECT_FALSE(Contains(run.out, "structure nodes")) << Describe(run);
  EXPECT_TRUE(run.out.empty()) << Describe(run);
}

TEST(CoverwalkCli, MissingBareMeshFileExitsWith2) {
  const RunResult run = Coverwalk("mesh-info /nonexistent/hull.stl");
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(run.err.starts_with("error: ")) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "/nonexistent/hull.stl")) << Describe(run);
  EXPECT_TRUE(run.out.empty()) << Describe(run);
}

TEST(CoverwalkCli, ConfigErrorsExitWith2WithTheMessage) {
  TempDir dir;
  const std::string config = dir.Write(
      "c.yaml",
      "structure:\n  parts:\n    - procedural: sphere\nsonar: {max_rnge: 3}\n");
  const RunResult run = Coverwalk("mesh-info " + ShellQuote(config));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(run.err.starts_with("error: " + config +
                                  ": sonar.max_rnge: unknown key; did you "
                                  "mean 'max_range'?"))
      << Describe(run);
  EXPECT_TRUE(run.out.empty()) << Describe(run);
}

TEST(CoverwalkCli, MeshInfoOnTheBundledConfigs) {
  for (const char* name : {"cubes", "tubes", "stern_section"}) {
    SCOPED_TRACE(name);
    const RunResult run = Coverwalk(
        "mesh-info " + SourcePath(std::string("configs/") + name + ".yaml") +
        " --quiet");
    ASSERT_EQ(run.exit_code, 0) << Describe(run);
    const std::optional<long> nodes = Count(run.out, "structure nodes");
    ASSERT_TRUE(nodes.has_value()) << Describe(run);
    EXPECT_GT(*nodes, 0) << Describe(run);
  }
}

// configs/propeller.yaml's comment: cancelling the opposite pairs leaves
// the file's mesh closed and manifold, and the crop then opens it at the
// shaft cut only, so the warning every run prints is the 22-edge ring of
// the cut (tests/core/mesh_loader_test.cc checks the uncropped mesh).
TEST(CoverwalkCli, PropellerConfigIsOpenOnlyAtItsShaftCut) {
  const RunResult run = Coverwalk("mesh-info " +
                                  SourcePath("configs/propeller.yaml"));
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_EQ(Value(run.out, "edges"), "9767 (boundary 22, non-manifold 0)")
      << run.out;
  EXPECT_EQ(Count(run.out, "cropped"), 344) << run.out;
  EXPECT_EQ(run.err, "warning: part 'propeller': open mesh: 22 boundary edges\n")
      << run.err;
}

}  // namespace
