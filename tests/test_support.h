// Small helpers shared by the test suites.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "core/inspection_problem.h"

namespace coverwalk::test {

// A fresh folder under the system temp dir, removed with its contents on
// destruction. Names are unique per process and instance.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "coverwalk_test") {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string File(const std::string& name) const {
    return (path_ / name).string();
  }
  // Writes `bytes` verbatim to `name` (sub-folders created); returns the path.
  std::string Write(const std::string& name, const std::string& bytes) const {
    const std::filesystem::path file = path_ / name;
    std::filesystem::create_directories(file.parent_path());
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file.string();
  }

 private:
  std::filesystem::path path_;
};

// The message of the InputError `fn` throws; fails the test when it throws
// nothing.
inline std::string ErrorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

// The inspection problem of `parts` at `spacing` with the default sonar and
// vehicle (heap-held: InspectionProblem is immovable).
inline std::unique_ptr<InspectionProblem> MakeProblem(
    std::vector<ScenePart> parts, double spacing) {
  StructureOptions structure;
  structure.spacing = spacing;
  return std::make_unique<InspectionProblem>(std::move(parts), structure,
                                             SonarOptions(), VehicleOptions());
}

inline bool StartsWith(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}
inline bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A graph of nodes at `positions` (pitch 0) with no arcs yet.
inline CoverageGraph MakeGraph(const std::vector<Vec3>& positions,
                               int32_t depot, int32_t num_targets = 0) {
  CoverageGraph g;
  g.num_targets = num_targets;
  for (const Vec3& p : positions) {
    Configuration q;
    q.position = p;
    g.AddNode(q);
  }
  g.depot = depot;
  return g;
}

// Adds arc tail -> head (yaw 0, Euclidean cost) observing `observed`.
inline int32_t Arc(CoverageGraph& g, int32_t tail, int32_t head,
                   std::vector<int32_t> observed = {}) {
  return g.AddArc(tail, head, 0.0, observed);
}

}  // namespace coverwalk::test
