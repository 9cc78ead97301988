// coverwalk.solve and coverwalk.Solution: the postman solvers on a coverage
// graph with the options `coverwalk solve` takes (SolveOptions: the same
// checks and messages), run interruptibly with the GIL released.
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "experiments/json_files.h"
#include "experiments/python/bindings.h"
#include "experiments/python/interruptible.h"
#include "experiments/solve_command.h"
#include "experiments/walk_csv.h"

namespace coverwalk::python {

py::object JsonToPython(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

void RegisterSolve(py::module_& m) {
  py::class_<PySolution>(m, "Solution",
                         "One mode's postman walk with its cost, proven "
                         "bound and gap")
      .def_property_readonly(
          "mode",
          [](const PySolution& s) { return PostmanModeName(s.solution.mode); })
      .def_property_readonly("status",
                             [](const PySolution& s) {
                               return PostmanStatusName(s.solution.status);
                             })
      .def_property_readonly(
          "message", [](const PySolution& s) { return s.solution.message; })
      .def_property_readonly(
          "lp",
          [](const PySolution& s) { return LpBackendKindName(s.solution.lp); })
      .def_property_readonly(
          "has_walk", [](const PySolution& s) { return s.solution.has_walk(); })
      .def_property_readonly(
          "cost", [](const PySolution& s) { return s.solution.cost; },
          "Walk length [m] (NaN without a walk)")
      .def_property_readonly(
          "bound", [](const PySolution& s) { return s.solution.bound; },
          "Proven lower bound on the cheapest connected covering walk [m]")
      .def_property_readonly(
          "gap", [](const PySolution& s) { return s.solution.gap; },
          "(cost - bound) / cost")
      .def_property_readonly(
          "ip1_objective",
          [](const PySolution& s) { return s.solution.ip1_objective; })
      .def_property_readonly(
          "walk",
          [](const PySolution& s) { return Vector(s.solution.walk.arcs); },
          "Arc ids of the closed walk from the depot, int32")
      .def_property_readonly(
          "waypoints",
          [](const PySolution& s) {
            std::vector<Configuration> q;
            for (const WalkWaypoint& w :
                 WalkWaypoints(*s.graph, s.solution.walk)) {
              q.push_back(w.pose);
            }
            return Configurations(q);
          },
          "The configurations along the walk, q0 first and last: x, y, z "
          "[m], pitch [rad]; (len(walk) + 1) x 4 float64")
      .def_property_readonly(
          "connecting",
          [](const PySolution& s) { return Vector(s.solution.connecting); },
          "Per walk arc: 1 on a connecting path of Algorithm 5, uint8")
      .def_property_readonly(
          "subtours", [](const PySolution& s) { return s.solution.subtours; })
      .def_property_readonly(
          "subtour_steps",
          [](const PySolution& s) { return s.solution.subtour_steps; })
      .def_property_readonly(
          "total_steps",
          [](const PySolution& s) { return s.solution.total_steps; })
      .def_property_readonly(
          "covered_targets",
          [](const PySolution& s) { return s.solution.covered_targets; })
      .def_property_readonly(
          "observable_targets",
          [](const PySolution& s) { return s.solution.observable_targets; })
      .def_property_readonly(
          "seconds", [](const PySolution& s) { return s.solution.seconds; })
      .def_property_readonly(
          "summary",
          [](const PySolution& s) {
            return JsonToPython(PostmanSolutionJson(s.solution).dump());
          },
          "The mode's block of summary.json as a dict (status, cost, bound, "
          "gap, times, search counters, ...)")
      .def_property_readonly(
          "verification",
          [](const PySolution& s) -> py::object {
            if (!s.verification) return py::none();
            return py::cast(*s.verification);
          },
          "The VerifyReport of the walk when plan verified it, else None")
      .def("report",
           [](const PySolution& s) { return s.solution.FullReport(); })
      .def("__repr__", [](const PySolution& s) {
        return "<coverwalk.Solution: " + s.solution.BriefReport() + ">";
      });

  m.def(
      "_solve",
      [](const PyGraph& graph, const std::string& mode, const std::string& lp,
         double time_limit, double gap, int threads,
         std::vector<std::string> options, const PySolution* incumbent,
         bool log) {
        if (mode != "exact" && mode != "approx") {
          throw InputError("mode: '" + mode +
                           "' is not a mode (accepted: exact, approx)");
        }
        SolveArgs args;
        args.mode = mode;
        args.lp = lp;
        args.time_limit = time_limit;
        args.gap = gap;
        args.threads = threads;
        args.overrides = std::move(options);
        args.quiet = !log;
        const PostmanSolverOptions solver = SolveOptions(args);
        if (incumbent != nullptr) {
          if (incumbent->graph != graph.graph) {
            throw InputError("incumbent: a solution of another graph");
          }
          if (incumbent->solution.mode != PostmanMode::kApproximate) {
            throw InputError("incumbent: an approximate solution is needed");
          }
        }
        auto run = RunInterruptible([&] {
          return mode == "approx"
                     ? SolveApproximatePostman(*graph.graph, solver)
                     : SolveExactPostman(
                           *graph.graph, solver,
                           incumbent ? &incumbent->solution : nullptr);
        });
        PySolution s;
        s.solution = std::move(run.value);
        s.graph = graph.graph;
        return py::make_tuple(std::move(s), run.interrupted);
      },
      py::arg("graph"), py::arg("mode"), py::arg("lp"), py::arg("time_limit"),
      py::arg("gap"), py::arg("threads"), py::arg("options"),
      py::arg("incumbent"), py::arg("log"));
}

void RegisterVerify(py::module_& m) {
  py::class_<WalkVerifyResult>(m, "VerifyReport",
                               "A walk re-simulated against the models: "
                               "structure, motion, coverage and cost checks")
      .def_property_readonly("verified", &WalkVerifyResult::verified)
      .def_property_readonly("status",
                             [](const WalkVerifyResult& r) {
                               return WalkVerifyStatusName(r.status);
                             })
      .def_readonly("message", &WalkVerifyResult::message)
      .def_readonly("problems", &WalkVerifyResult::problems)
      .def_readonly("num_problems", &WalkVerifyResult::num_problems)
      .def_readonly("warnings", &WalkVerifyResult::warnings)
      .def_readonly("num_warnings", &WalkVerifyResult::num_warnings)
      .def_readonly("walk_arcs", &WalkVerifyResult::walk_arcs)
      .def_readonly("distinct_arcs", &WalkVerifyResult::distinct_arcs)
      .def_readonly("invalid_arc_ids", &WalkVerifyResult::invalid_arc_ids)
      .def_readonly("breaks", &WalkVerifyResult::breaks)
      .def_readonly("closed_at_depot", &WalkVerifyResult::closed_at_depot)
      .def_readonly("collision_arcs", &WalkVerifyResult::collision_arcs)
      .def_readonly("outside_cspace_arcs",
                    &WalkVerifyResult::outside_cspace_arcs)
      .def_readonly("yaw_mismatch_arcs", &WalkVerifyResult::yaw_mismatch_arcs)
      .def_readonly("num_targets", &WalkVerifyResult::num_targets)
      .def_readonly("unobservable_targets",
                    &WalkVerifyResult::unobservable_targets)
      .def_readonly("observable_targets", &WalkVerifyResult::observable_targets)
      .def_readonly("covered_targets", &WalkVerifyResult::covered_targets)
      .def_property_readonly(
          "uncovered_targets",
          [](const WalkVerifyResult& r) { return Vector(r.uncovered_targets); })
      .def_readonly("arcs_with_set_mismatch",
                    &WalkVerifyResult::arcs_with_set_mismatch)
      .def_readonly("walk_cost", &WalkVerifyResult::walk_cost)
      .def_readonly("length", &WalkVerifyResult::length)
      .def_readonly("seconds", &WalkVerifyResult::seconds)
      .def("coverage", &WalkVerifyResult::coverage)
      .def("report", &WalkVerifyResult::FullReport)
      .def("__repr__", [](const WalkVerifyResult& r) {
        return "<coverwalk.VerifyReport: " + r.BriefReport() + ">";
      });

  m.def(
      "_verify",
      [](const PyProblem& problem, const PyGraph& graph,
         const py::array_t<int32_t, py::array::c_style | py::array::forcecast>&
             arcs,
         std::optional<double> cost, int threads) {
        if (arcs.ndim() != 1) {
          throw InputError("walk: expected a 1-d array of arc ids");
        }
        Walk walk;
        walk.arcs.assign(arcs.data(), arcs.data() + arcs.size());
        if (cost) {
          walk.cost = *cost;
        } else {
          // The cost of the ids that exist; the verifier reports the others.
          for (int32_t a : walk.arcs) {
            if (a >= 0 && a < graph.graph->num_arcs()) {
              walk.cost += graph.graph->arcs[a].cost;
            }
          }
        }
        if (threads < 0) {
          throw InputError("threads: " + std::to_string(threads) +
                           " is out of range (accepted: threads >= 0)");
        }
        WalkVerifyOptions options;
        options.threads = threads;
        py::gil_scoped_release release;
        return VerifyWalk(*problem.problem, *graph.graph, walk, options);
      },
      py::arg("problem"), py::arg("graph"), py::arg("arcs"), py::arg("cost"),
      py::arg("threads"));
}

}  // namespace coverwalk::python
