// coverwalk.Config: a config or mesh file with --set overrides, loaded and
// checked exactly as the command line loads it (LoadExperimentInput), so the
// messages of bad keys and values are the CLI's.
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"
#include "experiments/experiment_config.h"
#include "experiments/python/bindings.h"

namespace coverwalk::python {
namespace {

PyConfig Load(const std::string& input, std::vector<std::string> overrides) {
  PyConfig c;
  c.config = LoadExperimentInput(input, overrides);
  c.input = input;
  c.overrides = std::move(overrides);
  return c;
}

}  // namespace

void RegisterConfig(py::module_& m) {
  py::class_<PyConfig>(m, "_Config")
      .def_static(
          "_load",
          [](const std::string& path, std::vector<std::string> overrides) {
            if (!IsConfigPath(path)) {
              throw InputError(path +
                               ": not a config (.yaml or .yml); for a mesh "
                               "file use Config.from_mesh");
            }
            return Load(path, std::move(overrides));
          },
          py::arg("path"), py::arg("overrides"))
      .def_static(
          "_from_mesh",
          [](const std::string& path, std::vector<std::string> overrides) {
            if (IsConfigPath(path)) {
              throw InputError(path +
                               ": a config, not a mesh file; use Config.load");
            }
            return Load(path, std::move(overrides));
          },
          py::arg("path"), py::arg("overrides"))
      // Appends "key=value" and reloads; on an error the config is unchanged.
      .def(
          "_set",
          [](PyConfig& c, const std::string& override_text) {
            std::vector<std::string> overrides = c.overrides;
            overrides.push_back(override_text);
            PyConfig next = Load(c.input, std::move(overrides));
            c = std::move(next);
          },
          py::arg("override"))
      .def_property_readonly("input", [](const PyConfig& c) { return c.input; })
      .def_property_readonly("overrides",
                             [](const PyConfig& c) { return c.overrides; })
      .def_property_readonly("seed",
                             [](const PyConfig& c) { return c.config.seed; })
      .def_property_readonly(
          "yaml",
          [](const PyConfig& c) { return ExperimentConfigYaml(c.config); },
          "The config with every value resolved, as plan writes "
          "DIR/config.yaml");
}

}  // namespace coverwalk::python
