// End-to-end tests of `coverwalk plot`: fixture folders written by hand in
// the plan contract's formats, the binary run on them, the PNGs checked for
// a valid signature and header. Skipped (with the binary's own message) when
// python3 or matplotlib is missing; CI installs python3-matplotlib.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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

// The binary says so (exit 1) when it finds no Python with matplotlib.
#define SKIP_WITHOUT_MATPLOTLIB(run)                                     \
  if ((run).exit_code == 1 && Contains((run).err, "is not installed")) { \
    GTEST_SKIP() << (run).err;                                           \
  }

uint32_t BigEndian32(const std::string& bytes, size_t at) {
  return (uint32_t{static_cast<unsigned char>(bytes[at])} << 24) |
         (uint32_t{static_cast<unsigned char>(bytes[at + 1])} << 16) |
         (uint32_t{static_cast<unsigned char>(bytes[at + 2])} << 8) |
         uint32_t{static_cast<unsigned char>(bytes[at + 3])};
}

// Empty when `path` is a PNG: the 8-byte signature, then an IHDR chunk (length
// 13) with non-zero width and height; else what is wrong.
std::string PngProblem(const fs::path& path) {
  if (!fs::is_regular_file(path)) return path.string() + ": missing";
  const std::string bytes = ReadAll(path);
  if (bytes.size() < 33) return path.string() + ": too short for a PNG";
  const std::string signature("\x89PNG\r\n\x1a\n", 8);
  if (bytes.compare(0, 8, signature) != 0) {
    return path.string() + ": no PNG signature";
  }
  if (BigEndian32(bytes, 8) != 13 || bytes.compare(12, 4, "IHDR") != 0) {
    return path.string() + ": first chunk is not a 13-byte IHDR";
  }
  if (BigEndian32(bytes, 16) == 0 || BigEndian32(bytes, 20) == 0) {
    return path.string() + ": zero width or height";
  }
  return "";
}

// A tiny plan folder in the contract's formats: four structure nodes (one
// unobservable), three roadmap nodes, a 4-step approximate walk with one
// connecting arc and a 3-step exact walk.
void WritePlanFolder(const TempDir& dir) {
  dir.Write("summary.json",
            R"({"format": "coverwalk-plan-summary", "version": 1, )"
            R"("name": "tiny", "config": "tiny.yaml", "seed": 1, )"
            R"("overrides": [], "roadmap": {"seconds_to_95": 0.2, )"
            R"("seconds_to_100": null}, "approx": {"subtours": 2}, )"
            R"("exact": {"subtours": 1}})");
  dir.Write("structure_nodes.csv",
            "node,x,y,z,nx,ny,nz,observed\n"
            "0,1,0,0,1,0,0,1\n"
            "1,0,1,0,0,1,0,1\n"
            "2,0,0,1,0,0,1,1\n"
            "3,-1,0,0,-1,0,0,0\n");
  dir.Write("roadmap_nodes.csv",
            "node,x,y,z,pitch_deg\n"
            "0,3,0,0,-10\n"
            "1,0,3,0,-20\n"
            "2,0,0,3,-90\n");
  dir.Write("roadmap_edges.csv",
            "arc,tail,head,cost\n"
            "0,0,1,4.24\n1,1,0,4.24\n2,1,2,4.24\n3,2,1,4.24\n"
            "4,2,0,4.24\n5,0,2,4.24\n");
  const std::string exact =
      "step,arc,x,y,z,yaw_deg,pitch_deg,length_m\n"
      "0,-1,3,0,0,135,-10,0\n"
      "1,0,0,3,0,135,-20,4.24\n"
      "2,2,0,0,3,-90,-90,8.48\n"
      "3,4,3,0,0,0,-10,12.72\n";
  dir.Write("walk_exact.csv", exact);
  dir.Write("walk.csv", exact);
  dir.Write("walk_approx.csv",
            "step,arc,x,y,z,yaw_deg,pitch_deg,length_m\n"
            "0,-1,3,0,0,135,-10,0\n"
            "1,0,0,3,0,135,-20,4.24\n"
            "2,1,3,0,0,-45,-10,8.48\n"
            "3,5,0,0,3,180,-90,12.72\n"
            "4,4,3,0,0,0,-10,16.96\n");
  dir.Write("walk_arcs.csv",
            "mode,step,arc,tail,head,kind\n"
            "approx,1,0,0,1,subtour\n"
            "approx,2,1,1,0,subtour\n"
            "approx,3,5,0,2,connecting\n"
            "approx,4,4,2,0,subtour\n"
            "exact,1,0,0,1,subtour\n"
            "exact,2,2,1,2,subtour\n"
            "exact,3,4,2,0,subtour\n");
  dir.Write("coverage.csv",
            "seconds,samples,graph_nodes,covered,fraction\n"
            "0,0,1,0,0\n"
            "0.1,2,2,2,0.5\n"
            "0.2,4,3,3,0.75\n");
}

const std::vector<std::string> kPlanFigures = {"structure.png", "roadmap.png",
                                               "walk.png", "coverage.png"};

std::vector<std::string> SweepFigures(const fs::path& figures) {
  std::vector<std::string> names;
  if (!fs::is_directory(figures)) return names;
  for (const auto& entry : fs::directory_iterator(figures)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("sweep_", 0) == 0) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(PlotCli, DrawsEveryFigureOfAPlanFolderAsAValidPng) {
  TempDir dir;
  WritePlanFolder(dir);
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  for (const std::string& figure : kPlanFigures) {
    EXPECT_EQ(PngProblem(dir.path() / "figures" / figure), "") << figure;
  }
  EXPECT_TRUE(SweepFigures(dir.path() / "figures").empty());
  EXPECT_FALSE(Contains(run.err, "skipped")) << Describe(run);
}

TEST(PlotCli, RedrawingIntoTheOutFolderGivesIdenticalBytes) {
  TempDir dir;
  WritePlanFolder(dir);
  const fs::path first = dir.path() / "first";
  const fs::path second = dir.path() / "second";
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()) +
                                  " --out " + ShellQuote(first.string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  const RunResult again = Coverwalk("plot " + ShellQuote(dir.path().string()) +
                                    " --out " + ShellQuote(second.string()));
  ASSERT_EQ(again.exit_code, 0) << Describe(again);
  EXPECT_FALSE(fs::exists(dir.path() / "figures"));
  for (const std::string& figure : kPlanFigures) {
    ASSERT_EQ(PngProblem(first / figure), "");
    EXPECT_EQ(ReadAll(first / figure), ReadAll(second / figure)) << figure;
  }
}

TEST(PlotCli, SweepFolderGivesOneFigurePerSweptParameter) {
  TempDir dir;
  // The sweep writer's layout: id, the parameters, then status and the
  // results. Parameters are the columns before "status" but id; seed is the
  // replicate, and "lp" takes one value only: neither is swept.
  dir.Write("results.csv",
            "id,samples,spacing,lp,seed,status,error,name,approx_cost,"
            "exact_cost,exact_status,total_seconds\n"
            "c0,100,0.5,clp,1,ok,,tiny,540,530,optimal,0.7\n"
            "c1,100,0.5,clp,2,ok,,tiny,560,531,optimal,0.8\n"
            "c2,200,0.5,clp,1,ok,,tiny,520,510,optimal,1.4\n"
            "c3,200,0.5,clp,2,ok,,tiny,525,,time_limit,1.5\n"
            "c4,100,1.0,clp,1,failed,exit 1,tiny,,,,\n"
            "c5,100,1.0,clp,2,ok,,tiny,500,490,optimal,0.3\n");
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  const fs::path figures = dir.path() / "figures";
  EXPECT_EQ(SweepFigures(figures),
            (std::vector<std::string>{"sweep_samples.png",
                                      "sweep_spacing.png"}));
  for (const std::string& figure : SweepFigures(figures)) {
    EXPECT_EQ(PngProblem(figures / figure), "");
  }
}

TEST(PlotCli, MissingFolderIsBadInput) {
  TempDir dir;
  const RunResult run =
      Coverwalk("plot " + ShellQuote((dir.path() / "absent").string()));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "no such folder")) << Describe(run);
}

TEST(PlotCli, FolderWithoutRecognisableFilesIsBadInput) {
  TempDir dir;
  dir.Write("notes.txt", "nothing to draw\n");
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "no recognisable result files"))
      << Describe(run);
}

TEST(PlotCli, FolderWithSomeFilesDrawsThoseAndSkipsTheOthers) {
  TempDir dir;
  WritePlanFolder(dir);
  for (const char* name : {"roadmap_nodes.csv", "roadmap_edges.csv",
                           "walk.csv", "walk_approx.csv", "walk_exact.csv",
                           "walk_arcs.csv", "summary.json"}) {
    fs::remove(dir.path() / name);
  }
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  const fs::path figures = dir.path() / "figures";
  EXPECT_EQ(PngProblem(figures / "structure.png"), "");
  EXPECT_EQ(PngProblem(figures / "coverage.png"), "");
  EXPECT_FALSE(fs::exists(figures / "roadmap.png"));
  EXPECT_FALSE(fs::exists(figures / "walk.png"));
  EXPECT_TRUE(Contains(run.err, "roadmap.png skipped")) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "walk.png skipped")) << Describe(run);
}

TEST(PlotCli, MalformedFileIsBadInputNamingItButTheRestIsDrawn) {
  TempDir dir;
  WritePlanFolder(dir);
  dir.Write("coverage.csv", "time,share\n0,0\n");
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "coverage.csv, line 1")) << Describe(run);
  EXPECT_EQ(PngProblem(dir.path() / "figures" / "structure.png"), "");
  EXPECT_FALSE(fs::exists(dir.path() / "figures" / "coverage.png"));
}

// mesh.obj as SceneObj writes it: a unit square inspected (2 triangles) and
// a closed box obstacle (12 triangles) beside it.
void WriteMeshObj(const TempDir& dir) {
  std::string obj = "# coverwalk scene: 12 vertices, 14 triangles\n";
  obj += "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n";
  for (int k = 0; k < 8; ++k) {
    obj += "v " + std::to_string(4 + (k & 1)) + " " +
           std::to_string((k >> 1) & 1) + " " + std::to_string(k >> 2) + "\n";
  }
  obj += "g inspected\nf 1 2 3\nf 1 3 4\ng obstacle\n";
  // The box's corners are vertices 5..12 (corner k at 5 + k).
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                            {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                            {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) {
    obj += "f " + std::to_string(5 + f[0]) + " " + std::to_string(5 + f[1]) +
           " " + std::to_string(5 + f[2]) + "\n";
  }
  dir.Write("mesh.obj", obj);
}

TEST(PlotCli, ObstacleTrianglesOfMeshObjAreDrawnInTheSceneFigures) {
  TempDir dir;
  WritePlanFolder(dir);
  WriteMeshObj(dir);
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.out,
                       "structure.png: 4 structure nodes (1 unobservable), "
                       "12 obstacle triangles\n"))
      << Describe(run);
  EXPECT_TRUE(Contains(run.out,
                       "roadmap.png: 3 roadmap nodes, 3 edges, 12 obstacle "
                       "triangles\n"))
      << Describe(run);
  EXPECT_TRUE(Contains(run.out,
                       "walk.png: approx 4 steps, exact 3 steps, 12 obstacle "
                       "triangles\n"))
      << Describe(run);
  for (const std::string& figure : kPlanFigures) {
    EXPECT_EQ(PngProblem(dir.path() / "figures" / figure), "") << figure;
  }
  // Without mesh.obj nothing is drawn for obstacles.
  fs::remove(dir.path() / "mesh.obj");
  const RunResult bare = Coverwalk("plot " + ShellQuote(dir.path().string()));
  ASSERT_EQ(bare.exit_code, 0) << Describe(bare);
  EXPECT_TRUE(Contains(bare.out, "(1 unobservable), 0 obstacle triangles\n"))
      << Describe(bare);
}

TEST(PlotCli, MalformedMeshObjIsBadInputNamingTheLine) {
  TempDir dir;
  WritePlanFolder(dir);
  dir.Write("mesh.obj", "v 0 0 0\nv 1 0 0\ng obstacle\nf 1 2 3\n");
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "mesh.obj, line 4")) << Describe(run);
  EXPECT_EQ(PngProblem(dir.path() / "figures" / "structure.png"), "");
}

// The sweep of SweepFolderGivesOneFigurePerSweptParameter: cell c4 failed.
const char kSweepResults[] =
    "id,samples,spacing,lp,seed,status,error,name,approx_cost,"
    "exact_cost,exact_status,total_seconds\n"
    "c0,100,0.5,clp,1,ok,,tiny,540,530,optimal,0.7\n"
    "c1,100,0.5,clp,2,ok,,tiny,560,531,optimal,0.8\n"
    "c2,200,0.5,clp,1,ok,,tiny,520,510,optimal,1.4\n"
    "c3,200,0.5,clp,2,ok,,tiny,525,,time_limit,1.5\n"
    "c4,100,1.0,clp,1,failed,exit 1,tiny,,,,\n"
    "c5,100,1.0,clp,2,ok,,tiny,500,490,optimal,0.3\n";

TEST(PlotCli, SweepFiguresNameTheFailedCellsTheyLeaveOut) {
  TempDir dir;
  dir.Write("results.csv", kSweepResults);
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  const std::string left_out =
      "1 cell: c4 failed (samples=100, spacing=1.0, lp=clp, seed=1)";
  EXPECT_TRUE(Contains(run.err, "note: sweep figures leave out " + left_out))
      << Describe(run);
  for (const char* figure : {"sweep_samples.png", "sweep_spacing.png"}) {
    EXPECT_TRUE(Contains(run.out, std::string(figure) + ": 2 values of "))
        << Describe(run);
  }
  EXPECT_TRUE(Contains(run.out, "5 of 6 cells")) << Describe(run);
  EXPECT_TRUE(Contains(run.out, "(left out: " + left_out + ")"))
      << Describe(run);
}

TEST(PlotCli, SweepFiguresSetTheApproxAndExactBarsApart) {
  TempDir dir;
  dir.Write("results.csv", kSweepResults);
  const RunResult run = Coverwalk("plot " + ShellQuote(dir.path().string()));
  SKIP_WITHOUT_MATPLOTLIB(run);
  ASSERT_EQ(run.exit_code, 0) << Describe(run);
  EXPECT_TRUE(Contains(run.out,
                       "sweep_spacing.png: 2 values of spacing, 5 of 6 cells "
                       "(bars offset: approx -4 pt, exact +4 pt)"))
      << Describe(run);
}

}  // namespace
