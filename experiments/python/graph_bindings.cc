// coverwalk.CoverageGraph and coverwalk.build_graph: the roadmap as numpy
// arrays (nodes M x 4, arcs as tail / head / cost / yaw columns, observations
// as CSR offsets + ids), its file round trip, graphs from arrays, and the
// roadmap build of a problem (as `coverwalk build-graph` runs it).
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/buried_nodes.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "core/roadmap_builder.h"
#include "experiments/python/bindings.h"
#include "experiments/python/interruptible.h"
#include "experiments/solve_command.h"
#include "solvers/instance_generators.h"

namespace coverwalk::python {
namespace {

template <typename T>
std::vector<T> ToVector(
    const py::array_t<T, py::array::c_style | py::array::forcecast>& a,
    const char* name) {
  if (a.ndim() != 1) {
    throw InputError(std::string(name) + ": expected a 1-d array, got " +
                     std::to_string(a.ndim()) + " dimensions");
  }
  return std::vector<T>(a.data(), a.data() + a.size());
}

// CoverageGraph.from_arrays: a graph from another planner's arrays. Node
// positions (M x 4: x, y, z, pitch) are optional (zeros); costs are taken as
// given (Validate checks them: finite, >= 0, <= kMaxArcCost).
PyGraph FromArrays(
    const py::array_t<int32_t, py::array::c_style | py::array::forcecast>& tail,
    const py::array_t<int32_t, py::array::c_style | py::array::forcecast>& head,
    const py::array_t<double, py::array::c_style | py::array::forcecast>& cost,
    const py::array_t<int64_t, py::array::c_style | py::array::forcecast>&
        offsets,
    const py::array_t<int32_t, py::array::c_style | py::array::forcecast>& ids,
    std::optional<int32_t> num_targets, int32_t depot,
    const std::optional<
        py::array_t<double, py::array::c_style | py::array::forcecast>>& nodes,
    const std::optional<
        py::array_t<double, py::array::c_style | py::array::forcecast>>& yaw) {
  CoverageGraph g;
  const std::vector<int32_t> t = ToVector(tail, "tail");
  const std::vector<int32_t> h = ToVector(head, "head");
  const std::vector<double> c = ToVector(cost, "cost");
  if (h.size() != t.size() || c.size() != t.size()) {
    throw InputError(
        "from_arrays: tail, head and cost must have one entry "
        "per arc (got " +
        std::to_string(t.size()) + ", " + std::to_string(h.size()) + ", " +
        std::to_string(c.size()) + ")");
  }
  std::vector<double> y(t.size(), 0.0);
  if (yaw) {
    y = ToVector(*yaw, "yaw");
    if (y.size() != t.size()) {
      throw InputError("from_arrays: yaw must have one entry per arc (got " +
                       std::to_string(y.size()) + " for " +
                       std::to_string(t.size()) + " arcs)");
    }
  }
  int32_t num_nodes = 0;
  for (size_t a = 0; a < t.size(); ++a) {
    num_nodes = std::max({num_nodes, t[a] + 1, h[a] + 1});
  }
  num_nodes = std::max(num_nodes, depot + 1);
  if (nodes) {
    if (nodes->ndim() != 2 || nodes->shape(1) != 4) {
      throw InputError("from_arrays: nodes must be M x 4 (x, y, z, pitch)");
    }
    if (nodes->shape(0) < num_nodes) {
      throw InputError("from_arrays: nodes has " +
                       std::to_string(nodes->shape(0)) +
                       " rows but the arcs and depot use node " +
                       std::to_string(num_nodes - 1));
    }
    auto v = nodes->unchecked<2>();
    for (py::ssize_t i = 0; i < nodes->shape(0); ++i) {
      g.nodes.push_back(
          Configuration{Vec3(v(i, 0), v(i, 1), v(i, 2)), v(i, 3)});
    }
  } else {
    g.nodes.assign(num_nodes, Configuration{});
  }
  for (size_t a = 0; a < t.size(); ++a) {
    g.arcs.push_back(GraphArc{t[a], h[a], c[a], y[a]});
  }
  g.observation_offsets = ToVector(offsets, "offsets");
  g.observation_ids = ToVector(ids, "ids");
  int32_t targets = 0;
  for (int32_t id : g.observation_ids) targets = std::max(targets, id + 1);
  g.num_targets = num_targets.value_or(targets);
  g.depot = depot;
  g.SetMetadata("source", "coverwalk.CoverageGraph.from_arrays");
  g.Validate("from_arrays");
  PyGraph p;
  p.graph = std::make_shared<CoverageGraph>(std::move(g));
  return p;
}

}  // namespace

py::dict TracePointDict(const CoverageTracePoint& point) {
  py::dict d;
  d["seconds"] = point.seconds;
  d["samples"] = point.samples;
  d["nodes"] = point.nodes;
  d["edges"] = point.edges;
  d["coverage"] = point.coverage;
  return d;
}

std::function<void(const CoverageTracePoint&)> ProgressCallback(
    const std::optional<py::function>& progress, std::exception_ptr* failure) {
  if (!progress) return {};
  const py::function* callable = &*progress;
  return [callable, failure](const CoverageTracePoint& point) {
    if (*failure) return;
    py::gil_scoped_acquire acquire;
    try {
      (*callable)(TracePointDict(point));
    } catch (...) {
      *failure = std::current_exception();
      RequestStop();
    }
  };
}

py::dict RoadmapDict(const RoadmapResult& r) {
  py::dict d;
  d["status"] = RoadmapStatusName(r.status);
  d["message"] = r.message;
  d["coverage"] = r.coverage();
  d["coverage_exposed"] = r.exposed_coverage();
  d["samples"] = r.samples;
  d["free_samples"] = r.free_samples;
  d["edges_tested"] = r.edges_tested;
  d["view_searches"] = r.view_searches;
  d["views_added"] = r.views_added;
  d["seconds"] = r.seconds;
  const double nan = std::nan("");
  d["seconds_to_95"] = r.seconds_to_95 < 0.0 ? nan : r.seconds_to_95;
  d["seconds_to_100"] = r.seconds_to_100 < 0.0 ? nan : r.seconds_to_100;
  d["buried"] = r.buried;
  d["buried_observed"] = r.buried_observed;
  py::list trace;
  for (const CoverageTracePoint& p : r.trace) trace.append(TracePointDict(p));
  d["trace"] = trace;
  return d;
}

void RegisterGraph(py::module_& m) {
  py::class_<PyGraph>(m, "CoverageGraph",
                      "Roadmap nodes, directed arcs with cost and yaw, and "
                      "what each arc observes")
      .def_static(
          "load",
          [](const std::filesystem::path& path) {
            PyGraph p;
            p.graph = std::make_shared<CoverageGraph>(
                LoadGraphOrInstance(path.string()));
            return p;
          },
          py::arg("path"),
          "A .cwg graph (build-graph, plan) or a plain-text coverage "
          "instance, recognised by its first bytes")
      .def_static("from_arrays", &FromArrays, py::arg("tail"), py::arg("head"),
                  py::arg("cost"), py::arg("offsets"), py::arg("ids"),
                  py::arg("num_targets") = py::none(), py::arg("depot") = 0,
                  py::arg("nodes") = py::none(), py::arg("yaw") = py::none(),
                  "A graph from arrays: arcs tail -> head with their cost, "
                  "arc a observing ids[offsets[a]:offsets[a + 1]] (strictly "
                  "ascending); num_targets defaults to max(ids) + 1")
      .def_static(
          "random_geometric",
          [](uint64_t seed, int32_t nodes, int32_t targets, int32_t neighbours,
             double size_x, double size_y, double size_z, double sensing_radius,
             double observe_probability) {
            GeometricInstanceOptions o;
            o.num_nodes = nodes;
            o.num_targets = targets;
            o.neighbours = neighbours;
            o.size_x = size_x;
            o.size_y = size_y;
            o.size_z = size_z;
            o.sensing_radius = sensing_radius;
            o.observe_probability = observe_probability;
            PyGraph p;
            p.graph = std::make_shared<CoverageGraph>(
                RandomGeometricCoverageInstance(seed, o).graph);
            return p;
          },
          py::arg("seed"), py::arg("nodes") = 1000, py::arg("targets") = 3000,
          py::arg("neighbours") = 35, py::arg("size_x") = 100.0,
          py::arg("size_y") = 100.0, py::arg("size_z") = 20.0,
          py::arg("sensing_radius") = 2.5, py::arg("observe_probability") = 0.5,
          "A random roadmap-like coverage instance (the benchmarks' "
          "generate_instance --kind geometric; solvers/instance_generators.h)")
      .def(
          "save",
          [](const PyGraph& p, const std::filesystem::path& path) {
            SaveCoverageGraph(*p.graph, path.string());
          },
          py::arg("path"), "Writes the .cwg file (atomically)")
      .def_property_readonly(
          "num_nodes", [](const PyGraph& p) { return p.graph->num_nodes(); })
      .def_property_readonly(
          "num_arcs", [](const PyGraph& p) { return p.graph->num_arcs(); })
      .def_property_readonly(
          "num_targets", [](const PyGraph& p) { return p.graph->num_targets; })
      .def_property_readonly("depot",
                             [](const PyGraph& p) { return p.graph->depot; })
      .def_property_readonly(
          "nodes",
          [](const PyGraph& p) { return Configurations(p.graph->nodes); },
          "Node configurations: x, y, z [m], pitch [rad]; M x 4 float64")
      .def_property_readonly("tail",
                             [](const PyGraph& p) {
                               std::vector<int32_t> v;
                               for (const GraphArc& a : p.graph->arcs)
                                 v.push_back(a.tail);
                               return Vector(v);
                             })
      .def_property_readonly("head",
                             [](const PyGraph& p) {
                               std::vector<int32_t> v;
                               for (const GraphArc& a : p.graph->arcs)
                                 v.push_back(a.head);
                               return Vector(v);
                             })
      .def_property_readonly(
          "cost",
          [](const PyGraph& p) {
            std::vector<double> v;
            for (const GraphArc& a : p.graph->arcs) v.push_back(a.cost);
            return Vector(v);
          },
          "Arc costs [m]")
      .def_property_readonly(
          "yaw",
          [](const PyGraph& p) {
            std::vector<double> v;
            for (const GraphArc& a : p.graph->arcs) v.push_back(a.yaw);
            return Vector(v);
          },
          "Arc yaws [rad]")
      .def_property_readonly(
          "observation_offsets",
          [](const PyGraph& p) { return Vector(p.graph->observation_offsets); },
          "CSR offsets, num_arcs + 1 int64")
      .def_property_readonly(
          "observation_ids",
          [](const PyGraph& p) { return Vector(p.graph->observation_ids); },
          "CSR structure node ids, int32")
      .def(
          "observations",
          [](const PyGraph& p, int32_t arc) {
            if (arc < 0 || arc >= p.graph->num_arcs()) {
              throw py::index_error("arc " + std::to_string(arc) +
                                    " is out of range [0, " +
                                    std::to_string(p.graph->num_arcs()) + ")");
            }
            const auto s = p.graph->Observations(arc);
            return py::array_t<int32_t>(static_cast<py::ssize_t>(s.size()),
                                        s.data());
          },
          py::arg("arc"), "The structure nodes arc `arc` observes")
      .def_property_readonly(
          "unobservable",
          [](const PyGraph& p) {
            py::list l;
            for (const UnobservableNode& u : p.graph->unobservable) {
              py::dict d;
              d["node"] = u.node;
              d["position"] = py::array_t<double>(3, u.position.data());
              d["reason"] = u.reason;
              l.append(d);
            }
            return l;
          },
          "Structure nodes no arc observes: node, position, reason")
      .def_property_readonly(
          "metadata",
          [](const PyGraph& p) {
            py::dict d;
            for (const GraphMetadataEntry& e : p.graph->metadata) {
              d[py::str(e.key)] = e.value;
            }
            return d;
          })
      .def_property_readonly(
          "roadmap",
          [](const PyGraph& p) -> py::object {
            if (!p.roadmap) return py::none();
            return RoadmapDict(*p.roadmap);
          },
          "The roadmap build's report (status, coverage, samples, seconds, "
          "trace, ...) for graphs from build_graph or plan; None otherwise")
      .def("__repr__", [](const PyGraph& p) {
        return "<coverwalk.CoverageGraph: " +
               std::to_string(p.graph->num_nodes()) + " nodes, " +
               std::to_string(p.graph->num_arcs()) + " arcs, " +
               std::to_string(p.graph->num_targets) + " targets>";
      });

  m.def(
      "_build_graph",
      [](const PyProblem& problem, std::optional<uint64_t> seed, int threads,
         std::optional<py::function> progress, bool quiet) {
        if (threads < 0) {
          throw InputError("threads: " + std::to_string(threads) +
                           " is out of range (accepted: threads >= 0, 0 = "
                           "all cores)");
        }
        RoadmapOptions options = problem.config.planner;
        if (seed) options.seed = *seed;
        options.threads = threads;
        options.progress = !quiet;
        std::exception_ptr callback_failure;
        options.on_batch = ProgressCallback(progress, &callback_failure);
        auto run = RunInterruptible([&] {
          const InspectionProblem& p = *problem.problem;
          const BuriedNodes buried =
              ClassifyBuriedNodes(p, problem.config.buried, threads);
          const RoadmapBuilder builder(options, p.sonar(), p.validator());
          return std::make_shared<RoadmapResult>(
              builder.Build(problem.q0, &buried));
        });
        if (callback_failure) std::rethrow_exception(callback_failure);
        return py::make_tuple(GraphOfRoadmap(std::move(run.value)),
                              run.interrupted);
      },
      py::arg("problem"), py::arg("seed"), py::arg("threads"),
      py::arg("progress"), py::arg("quiet"));
}

}  // namespace coverwalk::python
