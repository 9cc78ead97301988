// coverwalk.plan: the whole experiment of `coverwalk plan` (ExecutePlan),
// its results as objects, and the plan folder when an output folder is
// given.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <exception>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/interrupt.h"
#include "experiments/plan_command.h"
#include "experiments/python/bindings.h"
#include "experiments/python/interruptible.h"

namespace coverwalk::python {
namespace {

// ExecutePlan's outcome split into the module's objects.
struct PyPlan {
  std::string out;
  PyProblem problem;
  PyGraph graph;
  std::optional<PySolution> approx;
  std::optional<PySolution> exact;
  std::string summary_json;
  std::string figures_line;
  std::string viewer_line;
};

std::optional<PySolution> Mode(std::optional<PlanModeRun>&& run,
                               const std::shared_ptr<const CoverageGraph>& g) {
  if (!run) return std::nullopt;
  PySolution s;
  s.solution = std::move(run->solution);
  s.verification = std::move(run->verification);
  s.graph = g;
  return s;
}

}  // namespace

void RegisterPlan(py::module_& m) {
  py::class_<PyPlan>(m, "PlanResult",
                     "Everything `coverwalk plan` computes and writes")
      .def_readonly("out", &PyPlan::out,
                    "The plan folder written, or '' when none was asked")
      .def_readonly("problem", &PyPlan::problem)
      .def_readonly("graph", &PyPlan::graph)
      .def_readonly("approx", &PyPlan::approx,
                    "The approximate mode's Solution (None when not run)")
      .def_readonly("exact", &PyPlan::exact,
                    "The exact mode's Solution (None when not run)")
      .def_readonly("figures", &PyPlan::figures_line)
      .def_readonly("viewer", &PyPlan::viewer_line,
                    "'viewer in DIR/viewer.html', or why there is none")
      .def_property_readonly(
          "summary",
          [](const PyPlan& p) { return JsonToPython(p.summary_json); },
          "summary.json as a dict (also when no folder was written; then "
          "its 'files' is empty)")
      .def("__repr__", [](const PyPlan& p) {
        std::string s = "<coverwalk.PlanResult:";
        for (const std::optional<PySolution>* run : {&p.approx, &p.exact}) {
          if (*run) s += " " + (*run)->solution.BriefReport() + ";";
        }
        return s + (p.out.empty() ? " no folder>" : " in " + p.out + ">");
      });

  m.def(
      "_plan",
      [](const std::string& input, std::vector<std::string> overrides,
         const std::string& out, std::optional<uint64_t> seed,
         const std::string& mode, int threads, bool figures,
         std::optional<bool> view, bool quiet,
         std::optional<py::function> progress) {
        PlanArgs args;
        args.input = input;
        args.overrides = std::move(overrides);
        args.out = out;
        args.seed = seed;
        args.mode = mode;
        args.threads = threads;
        args.figures = figures;
        args.view = view;
        args.quiet = quiet;
        std::exception_ptr callback_failure;
        args.on_roadmap_batch = ProgressCallback(progress, &callback_failure);
        std::ostringstream silent;
        std::ostream& err =
            quiet ? static_cast<std::ostream&>(silent) : std::cerr;
        auto run = RunInterruptible([&] { return ExecutePlan(args, err); });
        if (callback_failure) std::rethrow_exception(callback_failure);
        PlanOutcome& o = run.value;
        PyPlan p;
        p.out = out;
        p.problem.triangles = o.triangles;
        p.problem.q0 = o.q0;
        p.problem.config = o.experiment;
        p.problem.problem = std::move(o.problem);
        p.graph = GraphOfRoadmap(
            std::make_shared<RoadmapResult>(std::move(o.roadmap)));
        p.approx = Mode(std::move(o.approx), p.graph.graph);
        p.exact = Mode(std::move(o.exact), p.graph.graph);
        p.summary_json = std::move(o.summary_json);
        p.figures_line = std::move(o.figures_line);
        p.viewer_line = std::move(o.viewer_line);
        return py::make_tuple(std::move(p), run.interrupted);
      },
      py::arg("input"), py::arg("overrides"), py::arg("out"), py::arg("seed"),
      py::arg("mode"), py::arg("threads"), py::arg("figures"), py::arg("view"),
      py::arg("quiet"), py::arg("progress"));
}

}  // namespace coverwalk::python
