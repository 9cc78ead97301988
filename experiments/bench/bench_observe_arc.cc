// Arc observation kernel vs. raw Embree occlusion on the same sight lines.
//
// For each structure, one fixed set of random roadmap-like arcs (seeded) is
// observed with SonarModel::ObserveArc (candidates from the KD-tree, fan
// crossing, range and field of view, batched sight lines), and the very
// sight lines ObserveArc casts are replayed through RayCaster::OccludedBatch
// alone. The kernel's ray rate over the raw ray rate, printed at the end, is
// the figure of merit (goal >= 0.5: at most half the time outside Embree).
//
//   build/experiments/bench/bench_observe_arc [--benchmark_min_time=1]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <random>

#include "core/mesh_loader.h"
#include "core/inspection_problem.h"
#include "core/procedural_structures.h"
#include "core/scene.h"
#include "core/sonar_model.h"
#include "core/structure.h"

namespace coverwalk {
namespace {

struct Workload {
  std::string name;
  std::unique_ptr<InspectionProblem> problem;
  std::vector<std::pair<Configuration, Configuration>> arcs;
  // The sight lines ObserveArc casts, arc by arc.
  std::vector<std::vector<Vec3>> ray_from, ray_to;
  // FNV-1a over every arc's observed ids: a change of the kernel that keeps
  // the answers keeps this figure.
  uint64_t checksum = 14695981039346656037ull;
  int64_t observed = 0;
};

std::map<std::string, const Workload*>& Workloads() {
  static std::map<std::string, const Workload*> workloads;
  return workloads;
}

std::unique_ptr<Workload> MakeWorkload(const std::string& name,
                                       TriangleMesh mesh, double spacing,
                                       int num_arcs, uint64_t seed) {
  auto w = std::make_unique<Workload>();
  w->name = name;
  std::vector<ScenePart> parts(1);
  parts[0].name = name;
  parts[0].mesh = std::move(mesh);
  StructureOptions structure_options;
  structure_options.spacing = spacing;
  w->problem = std::make_unique<InspectionProblem>(
      std::move(parts), structure_options, SonarOptions(), VehicleOptions());
  const Scene& scene = w->problem->scene();
  const SonarModel& sonar = w->problem->sonar();

  // Arcs of 1-5 m starting 1-8 m from the structure, random pitch.
  std::mt19937_64 rng(seed);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  const Aabb box = scene.Bounds().Grown(8.0);
  while (static_cast<int>(w->arcs.size()) < num_arcs) {
    Configuration from, to;
    from.position = Vec3(uniform(box.min.x(), box.max.x()),
                         uniform(box.min.y(), box.max.y()),
                         uniform(box.min.z(), box.max.z()));
    const double clearance =
        scene.collisions().Clearance(from.position, 8.0);
    if (clearance < 1.0 || clearance >= 8.0) continue;
    const Vec3 dir(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    to.position = from.position + uniform(1.0, 5.0) * dir.normalized();
    to.pitch = uniform(-kPi / 2, kPi / 2);
    w->arcs.emplace_back(from, to);
  }
  std::vector<int32_t> nodes;
  for (const auto& [from, to] : w->arcs) {
    std::vector<Vec3> positions, targets;
    sonar.SweptFanPoses(from, to, ArcYaw(from.position, to.position, 0.0),
                        &nodes, &positions, nullptr, &targets);
    w->ray_from.push_back(std::move(positions));
    w->ray_to.push_back(std::move(targets));
    const std::vector<int32_t> seen = sonar.ObserveArc(from, to);
    w->observed += static_cast<int64_t>(seen.size());
    for (int64_t value : seen) {
      w->checksum = (w->checksum ^ static_cast<uint64_t>(value)) * 1099511628211ull;
    }
    w->checksum = (w->checksum ^ 0xffffffffull) * 1099511628211ull;  // arc end
  }
  return w;
}

const Workload& Get(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Workload>> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return *it->second;
  std::unique_ptr<Workload> w;
  if (name == "sphere") {
    w = MakeWorkload(name, MakeUvSphere(UvSphereOptions()), 0.25, 2000, 1);
  } else {
    // The DTC container-ship stern section, at full scale (1:59.407).
    MeshLoadOptions load;
    load.scale = 59.407;
    const std::string path = std::string(COVERWALK_SHARED_DIR) +
                             "/meshes/dtc_hull_stern_section.stl";
    w = MakeWorkload(name, LoadMesh(path, load).mesh, 0.5, 2000, 2);
  }
  Workloads()[name] = w.get();
  return *cache.emplace(name, std::move(w)).first->second;
}

void BM_ObserveArc(benchmark::State& state, const std::string& name) {
  const Workload& w = Get(name);
  ObserveStats stats;
  for (auto _ : state) {
    for (const auto& [from, to] : w.arcs) {
      benchmark::DoNotOptimize(w.problem->sonar().ObserveArc(from, to, &stats));
    }
  }
  state.counters["arcs/s"] = benchmark::Counter(
      static_cast<double>(stats.arcs), benchmark::Counter::kIsRate);
  state.counters["candidates/s"] = benchmark::Counter(
      static_cast<double>(stats.candidates), benchmark::Counter::kIsRate);
  state.counters["rays/s"] = benchmark::Counter(
      static_cast<double>(stats.rays), benchmark::Counter::kIsRate);
  state.counters["nodes"] = static_cast<double>(w.problem->structure().size());
  state.counters["triangles"] = static_cast<double>(w.problem->scene().mesh().num_triangles());
}

// The candidate stage alone (tree walk, crossing, range, field of view).
void BM_SweptFanPoses(benchmark::State& state, const std::string& name) {
  const Workload& w = Get(name);
  ObserveStats stats;
  std::vector<int32_t> nodes;
  std::vector<Vec3> positions;
  for (auto _ : state) {
    for (const auto& [from, to] : w.arcs) {
      w.problem->sonar().SweptFanPoses(from, to, ArcYaw(from.position, to.position, 0.0),
                             &nodes, &positions, &stats);
      benchmark::DoNotOptimize(nodes.data());
    }
  }
  state.counters["arcs/s"] = benchmark::Counter(
      static_cast<double>(w.arcs.size() * state.iterations()),
      benchmark::Counter::kIsRate);
  state.counters["candidates/s"] = benchmark::Counter(
      static_cast<double>(stats.candidates), benchmark::Counter::kIsRate);
}

void BM_RawOcclusion(benchmark::State& state, const std::string& name) {
  const Workload& w = Get(name);
  int64_t rays = 0;
  std::vector<uint8_t> occluded;
  for (auto _ : state) {
    for (size_t a = 0; a < w.arcs.size(); ++a) {
      occluded.assign(w.ray_from[a].size(), 0);
      w.problem->scene().rays().OccludedBatch(w.ray_from[a], w.ray_to[a], occluded);
      benchmark::DoNotOptimize(occluded.data());
      rays += static_cast<int64_t>(occluded.size());
    }
  }
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}

// Prints the kernel/raw ratio of rays/s for each structure after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const std::string name = run.benchmark_name();
      auto it = run.counters.find("rays/s");
      if (it != run.counters.end()) rays_per_second_[name] = it->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const std::string structure : {"sphere", "dtc_stern"}) {
      const auto kernel = rays_per_second_.find("BM_ObserveArc/" + structure);
      const auto raw = rays_per_second_.find("BM_RawOcclusion/" + structure);
      if (kernel == rays_per_second_.end() || raw == rays_per_second_.end()) {
        continue;
      }
      std::printf("ratio %-10s kernel rays/s / raw rays/s = %.3f (goal >= 0.5)\n",
                  structure.c_str(), kernel->second / raw->second);
    }
    for (const auto& [name, w] : Workloads()) {
      std::printf("answers %-10s %zu arcs, %lld observations, checksum %016llx\n",
                  name.c_str(), w->arcs.size(), static_cast<long long>(w->observed),
                  static_cast<unsigned long long>(w->checksum));
    }
  }

 private:
  std::map<std::string, double> rays_per_second_;
};

}  // namespace
}  // namespace coverwalk

int main(int argc, char** argv) {
  using namespace coverwalk;
  for (const std::string name : {"sphere", "dtc_stern"}) {
    benchmark::RegisterBenchmark(("BM_ObserveArc/" + name).c_str(),
                                 BM_ObserveArc, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_SweptFanPoses/" + name).c_str(),
                                 BM_SweptFanPoses, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_RawOcclusion/" + name).c_str(),
                                 BM_RawOcclusion, name)
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
