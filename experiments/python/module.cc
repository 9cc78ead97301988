// The C++ part of the Python package `coverwalk` (experiments/python/
// coverwalk/__init__.py wraps it): PYBIND11_MODULE and the exception
// translation. coverwalk::InputError becomes coverwalk.InputError (a
// ValueError) with the CLI's message.
#include <pybind11/pybind11.h>

#include "core/errors.h"
#include "experiments/python/bindings.h"

PYBIND11_MODULE(_coverwalk, m) {
  namespace py = pybind11;
  using namespace coverwalk::python;
  m.doc() = "coverwalk's C++ pipeline; use the package `coverwalk`";
  py::register_exception<coverwalk::InputError>(m, "InputError",
                                                PyExc_ValueError);
  RegisterConfig(m);
  RegisterProblem(m);
  RegisterGraph(m);
  RegisterSolve(m);
  RegisterVerify(m);
  RegisterPlan(m);
#ifdef COVERWALK_VERSION
  m.attr("__version__") = COVERWALK_VERSION;
#endif
}
