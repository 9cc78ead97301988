// Shared pieces of the Python module's bindings (experiments/python/): the
// objects the Python classes hold, numpy conversions, and the registration
// functions of each binding file (module.cc calls them in order).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/coverage_graph.h"
#include "core/inspection_problem.h"
#include "core/roadmap_builder.h"
#include "experiments/experiment_config.h"
#include "experiments/walk_verifier.h"
#include "solvers/postman_solver.h"

namespace coverwalk::python {

namespace py = pybind11;

// coverwalk.Config: an experiment config as `plan` would run it: the input
// (config or mesh file), the --set overrides in order, and the validated
// ExperimentConfig they give.
struct PyConfig {
  std::string input;
  std::vector<std::string> overrides;
  ExperimentConfig config;
};

// coverwalk.InspectionProblem: the scene, structure, sonar and C-space of a
// config (MakeInspectionProblem), and its start q0 (StartConfiguration).
struct PyProblem {
  std::shared_ptr<const InspectionProblem> problem;
  ExperimentConfig config;
  Configuration q0;
  int32_t triangles = 0;  // inspected
};

// coverwalk.CoverageGraph: the graph, and the roadmap build's report when it
// came from build_graph or plan (None otherwise).
struct PyGraph {
  std::shared_ptr<const CoverageGraph> graph;
  std::shared_ptr<const RoadmapResult> roadmap;  // may be null; when set,
                                                 // graph points into it
};

// The PyGraph of a roadmap build: its graph (an aliasing pointer into
// `roadmap`) and the report.
inline PyGraph GraphOfRoadmap(std::shared_ptr<const RoadmapResult> roadmap) {
  PyGraph g;
  g.graph = std::shared_ptr<const CoverageGraph>(roadmap, &roadmap->graph);
  g.roadmap = std::move(roadmap);
  return g;
}

// coverwalk.Solution: one mode's PostmanSolution on `graph`, and the
// verification of its walk when plan verified it.
struct PySolution {
  PostmanSolution solution;
  std::shared_ptr<const CoverageGraph> graph;
  std::optional<WalkVerifyResult> verification;
};

// numpy copies.
template <typename T>
py::array_t<T> Vector(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}
py::array_t<double> Points(const std::vector<Vec3>& points);  // N x 3
py::array_t<double> Configurations(
    const std::vector<Configuration>& q);                        // N x 4
py::array_t<double> ConfigurationArray(const Configuration& q);  // (4,)
py::dict TracePointDict(const CoverageTracePoint& point);
// The roadmap builder's on_batch for a Python progress callable (empty
// without one): called on the building thread, it takes the GIL and passes
// TracePointDict(point). An exception from the callable is stored in
// *failure and stops the build (RequestStop); the caller rethrows it.
std::function<void(const CoverageTracePoint&)> ProgressCallback(
    const std::optional<py::function>& progress, std::exception_ptr* failure);
py::dict RoadmapDict(const RoadmapResult& roadmap);
// JSON text to Python objects (json.loads).
py::object JsonToPython(const std::string& text);

void RegisterConfig(py::module_& m);
void RegisterProblem(py::module_& m);
void RegisterGraph(py::module_& m);
void RegisterSolve(py::module_& m);
void RegisterVerify(py::module_& m);
void RegisterPlan(py::module_& m);

}  // namespace coverwalk::python
