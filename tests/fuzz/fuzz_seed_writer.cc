// fuzz_seed_writer OUT_DIR SHARED_MESHES_DIR: writes the generated part of
// the seed corpora, OUT_DIR/<harness>/<file>, with the project's own
// writers (the files the tests and commands write): coverage instances and
// .cwg graphs of generated instances and of the walk harness's roadmap,
// walk CSVs on that roadmap, and binary STL and PLY meshes, among them the
// first triangles of each public mesh (the whole files exceed the
// harnesses' -max_len). gather_seeds.sh adds the files kept in the source
// tree. Deterministic.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/procedural_structures.h"
#include "experiments/walk_csv.h"
#include "solvers/coverage_instance.h"
#include "solvers/instance_generators.h"
#include "solvers/walk.h"
#include "tests/mesh_bytes.h"
#include "tests/walk_world.h"

namespace {

namespace fs = std::filesystem;
using namespace coverwalk;

fs::path out_dir;

void Write(const std::string& harness, const std::string& name,
           const std::string& bytes) {
  const fs::path folder = out_dir / harness;
  fs::create_directories(folder);
  std::ofstream out(folder / name, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string InstanceText(const CoverageGraph& graph) {
  std::ostringstream out;
  WriteCoverageInstance(graph, out);
  return out.str();
}

std::string GraphBytes(const CoverageGraph& graph) {
  const fs::path tmp = out_dir / "graph.cwg.tmp";
  SaveCoverageGraph(graph, tmp.string());
  std::ifstream in(tmp, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)),
                    std::istreambuf_iterator<char>());
  fs::remove(tmp);
  return bytes;
}

// Three nodes, four arcs, an unobservable target and metadata: every
// section of the cwg format non-empty.
CoverageGraph TinyGraph() {
  CoverageGraph g;
  g.num_targets = 4;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(0, 4, 1)}) {
    Configuration q;
    q.position = p;
    q.pitch = -0.5;
    g.AddNode(q);
  }
  const std::vector<int32_t> seen0 = {0, 2};
  const std::vector<int32_t> seen1 = {1};
  const std::vector<int32_t> none = {};
  g.AddArc(0, 1, 0.0, seen0);
  g.AddArc(1, 2, 2.2, seen1);
  g.AddArc(2, 0, -1.5, none);
  g.AddArc(1, 0, 3.14159, seen0);
  UnobservableNode u;
  u.node = 3;
  u.position = Vec3(1, 1, 1);
  u.reason = "always occluded";
  g.unobservable.push_back(u);
  g.SetMetadata("seed", "7");
  g.SetMetadata("config", "configs/sphere.yaml");
  return g;
}

std::string BinaryPly(const TriangleMesh& mesh) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\ncomment fuzz seed\nelement "
      "vertex " +
      std::to_string(mesh.num_vertices()) +
      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
      std::to_string(mesh.num_triangles()) +
      "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Vec3& p : mesh.vertices) {
    const float xyz[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                          static_cast<float>(p.z())};
    bytes.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
  }
  for (const Triangle& tri : mesh.triangles) {
    bytes.push_back(3);
    bytes.append(reinterpret_cast<const char*>(tri.data()),
                 3 * sizeof(int32_t));
  }
  return bytes;
}

// The first `triangles` facets of a binary STL, with the count patched.
std::string BinaryStlHead(const fs::path& path, uint32_t triangles) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)),
                    std::istreambuf_iterator<char>());
  if (bytes.size() < 84) return std::string();
  uint32_t count = 0;
  std::memcpy(&count, bytes.data() + 80, 4);
  if (bytes.size() != 84 + 50 * static_cast<size_t>(count)) {
    return std::string();  // not binary
  }
  if (count > triangles) count = triangles;
  bytes.resize(84 + 50 * static_cast<size_t>(count));
  std::memcpy(bytes.data() + 80, &count, 4);
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_seed_writer OUT_DIR SHARED_MESHES_DIR\n");
    return 2;
  }
  out_dir = argv[1];
  const fs::path shared_meshes = argv[2];
  fs::create_directories(out_dir);

  // Coverage instances and graphs.
  const CoverageGraph tiny = TinyGraph();
  RppInstanceOptions rpp;
  rpp.min_nodes = 8;
  rpp.max_nodes = 12;
  const CoverageGraph rounded = RandomUndirectedRppInstance(1, rpp).graph;
  rpp.costs = RppCostKind::kUniformInteger;  // written without coords
  const CoverageGraph integer = RandomUndirectedRppInstance(2, rpp).graph;
  rpp.costs = RppCostKind::kEuclidean;
  const CoverageGraph euclidean = RandomUndirectedRppInstance(3, rpp).graph;
  GeometricInstanceOptions geometric;
  geometric.num_nodes = 12;
  geometric.neighbours = 3;
  geometric.num_targets = 20;
  const CoverageGraph geo = RandomGeometricCoverageInstance(4, geometric).graph;
  const std::vector<std::pair<std::string, const CoverageGraph*>> graphs = {
      {"tiny", &tiny},
      {"rpp_rounded", &rounded},
      {"rpp_integer", &integer},
      {"rpp_euclidean", &euclidean},
      {"geometric", &geo}};
  for (const auto& [name, graph] : graphs) {
    Write("coverage_instance_fuzzer", name + ".txt", InstanceText(*graph));
    Write("coverage_graph_fuzzer", name + ".cwg", GraphBytes(*graph));
  }

  // The walk harness's roadmap, and walks on it.
  const test::WalkWorld& world = test::TheWalkWorld();
  const CoverageGraph& g = world.graph;
  Write("coverage_graph_fuzzer", "sphere_roadmap.cwg", GraphBytes(g));
  const Walk every_arc = ExtractWalk(g, std::vector<int32_t>(g.arcs.size(), 1));
  Write("walk_csv_fuzzer", "every_arc.csv", WalkCsv(g, every_arc));
  Write("walk_csv_fuzzer", "depot_only.csv", WalkCsv(g, Walk{}));
  for (int32_t a = 0; a < g.num_arcs(); ++a) {  // depot -> v -> depot
    if (g.arcs[a].tail != g.depot) continue;
    for (int32_t b = 0; b < g.num_arcs(); ++b) {
      if (g.arcs[b].tail == g.arcs[a].head && g.arcs[b].head == g.depot) {
        Walk there_and_back;
        there_and_back.arcs = {a, b};
        there_and_back.cost = g.arcs[a].cost + g.arcs[b].cost;
        Write("walk_csv_fuzzer", "there_and_back.csv",
              WalkCsv(g, there_and_back));
        a = g.num_arcs();
        break;
      }
    }
  }

  // Meshes.
  UvSphereOptions small_sphere;
  small_sphere.segments = 6;
  small_sphere.rings = 3;
  const TriangleMesh sphere = MakeUvSphere(small_sphere);
  Write("mesh_stl_fuzzer", "sphere_binary.stl",
        test::BinaryStl(sphere, static_cast<uint32_t>(sphere.num_triangles()),
                        "binary stl seed"));
  Write("mesh_ply_fuzzer", "sphere_binary.ply", BinaryPly(sphere));
  std::error_code ec;
  for (const fs::directory_entry& entry :
       fs::directory_iterator(shared_meshes, ec)) {
    if (entry.path().extension() != ".stl") continue;
    const std::string head = BinaryStlHead(entry.path(), 200);
    if (!head.empty()) {
      Write("mesh_stl_fuzzer", entry.path().stem().string() + "_head.stl",
            head);
    }
  }
  return 0;
}
