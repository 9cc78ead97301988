// Long calls of the Python module: run with the GIL released, stoppable by
// Ctrl-C.
//
// RunInterruptible(f) runs f() on a worker thread while the calling thread
// (Python's main thread) waits without the GIL and, every 50 ms, takes the
// GIL to run Python's signal handlers (PyErr_CheckSignals). When a handler
// raises (Ctrl-C: KeyboardInterrupt), coverwalk's process-wide stop flag is
// set (core/interrupt.h, RequestStop(SIGINT)): f's searches end at their
// next safe point as on the command line and f returns what it found. The
// result says whether that happened; the Python side then raises
// coverwalk.Interrupted (a KeyboardInterrupt) carrying it. A handler that
// raises anything else stops f the same way and that exception is raised
// once f has returned. An exception thrown by f is rethrown on the calling
// thread (pybind11 translates it: InputError -> coverwalk.InputError).
//
// The stop flag is cleared before f starts and after it ends. It is one flag
// per process: two calls running at once from two Python threads stop
// together.
#pragma once

#include <pybind11/pybind11.h>

#include <chrono>
#include <csignal>
#include <exception>
#include <future>
#include <optional>
#include <thread>
#include <utility>

#include "core/interrupt.h"

namespace coverwalk::python {

template <typename R>
struct Interruptible {
  R value;
  bool interrupted = false;
};

template <typename F>
auto RunInterruptible(F&& f) -> Interruptible<decltype(f())> {
  namespace py = pybind11;
  using R = decltype(f());
  ClearStopRequest();
  std::optional<R> value;
  std::exception_ptr failure;
  bool interrupted = false;
  py::object pending_type, pending_value, pending_trace;
  {
    std::promise<void> done;
    std::future<void> finished = done.get_future();
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        value.emplace(f());
      } catch (...) {
        failure = std::current_exception();
      }
      done.set_value();
    });
    while (finished.wait_for(std::chrono::milliseconds(50)) !=
           std::future_status::ready) {
      if (interrupted) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        PyObject *type = nullptr, *val = nullptr, *trace = nullptr;
        PyErr_Fetch(&type, &val, &trace);
        if (type != nullptr &&
            !PyErr_GivenExceptionMatches(type, PyExc_KeyboardInterrupt)) {
          pending_type = py::reinterpret_steal<py::object>(type);
          pending_value = py::reinterpret_steal<py::object>(val);
          pending_trace = py::reinterpret_steal<py::object>(trace);
        } else {
          Py_XDECREF(type);
          Py_XDECREF(val);
          Py_XDECREF(trace);
        }
        RequestStop(SIGINT);
      }
    }
    worker.join();
  }
  ClearStopRequest();
  if (pending_type) {
    PyErr_Restore(pending_type.release().ptr(), pending_value.release().ptr(),
                  pending_trace.release().ptr());
    throw py::error_already_set();
  }
  if (failure) std::rethrow_exception(failure);
  return Interruptible<R>{std::move(*value), interrupted};
}

}  // namespace coverwalk::python
