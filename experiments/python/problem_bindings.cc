// coverwalk.InspectionProblem: the scene and structure of a config as numpy
// arrays (structure nodes, normals, triangles), built as build-graph builds
// them.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "experiments/python/bindings.h"
#include "experiments/scene_builder.h"

namespace coverwalk::python {

py::array_t<double> Points(const std::vector<Vec3>& points) {
  py::array_t<double> a(
      {static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto v = a.mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i) {
    for (int j = 0; j < 3; ++j) v(i, j) = points[i][j];
  }
  return a;
}

py::array_t<double> Configurations(const std::vector<Configuration>& q) {
  py::array_t<double> a({static_cast<py::ssize_t>(q.size()), py::ssize_t{4}});
  auto v = a.mutable_unchecked<2>();
  for (size_t i = 0; i < q.size(); ++i) {
    for (int j = 0; j < 3; ++j) v(i, j) = q[i].position[j];
    v(i, 3) = q[i].pitch;
  }
  return a;
}

py::array_t<double> ConfigurationArray(const Configuration& q) {
  py::array_t<double> a(4);
  auto v = a.mutable_unchecked<1>();
  for (int j = 0; j < 3; ++j) v(j) = q.position[j];
  v(3) = q.pitch;
  return a;
}

void RegisterProblem(py::module_& m) {
  py::class_<PyProblem>(m, "InspectionProblem",
                        "The scene, structure nodes, sonar and C-space box "
                        "of a config, and its start q0")
      .def(py::init([](const py::object& config) {
             // A coverwalk.Config (its native object), or a config / mesh
             // path.
             PyConfig loaded;
             const PyConfig* c = nullptr;
             if (py::hasattr(config, "_native")) {
               c = config.attr("_native").cast<const PyConfig*>();
             } else if (py::isinstance<PyConfig>(config)) {
               c = config.cast<const PyConfig*>();
             } else {
               const std::string path =
                   py::str(py::module_::import("os").attr("fspath")(config));
               loaded.config = LoadExperimentInput(path);
               loaded.input = path;
               c = &loaded;
             }
             py::gil_scoped_release release;
             BuiltScene built = BuildScene(c->config);
             PyProblem p;
             p.triangles = built.scene->num_inspected_triangles();
             std::shared_ptr<InspectionProblem> problem =
                 MakeInspectionProblem(c->config, std::move(built));
             p.q0 = StartConfiguration(c->config, *problem);
             p.problem = std::move(problem);
             p.config = c->config;
             return p;
           }),
           py::arg("config"))
      .def_property_readonly(
          "num_nodes",
          [](const PyProblem& p) { return p.problem->structure().size(); })
      .def_property_readonly(
          "nodes",
          [](const PyProblem& p) {
            std::vector<Vec3> x;
            for (const StructureNode& n : p.problem->structure().nodes) {
              x.push_back(n.position);
            }
            return Points(x);
          },
          "Structure node positions [m], N x 3 float64")
      .def_property_readonly(
          "normals",
          [](const PyProblem& p) {
            std::vector<Vec3> x;
            for (const StructureNode& n : p.problem->structure().nodes) {
              x.push_back(n.normal);
            }
            return Points(x);
          },
          "Structure node unit normals, N x 3 float64")
      .def_property_readonly(
          "node_triangles",
          [](const PyProblem& p) {
            std::vector<int32_t> t;
            for (const StructureNode& n : p.problem->structure().nodes) {
              t.push_back(n.triangle);
            }
            return Vector(t);
          },
          "The inspected triangle holding each node, N int32")
      .def_property_readonly(
          "vertices",
          [](const PyProblem& p) {
            return Points(p.problem->scene().mesh().vertices);
          },
          "Scene mesh vertices [m] (all parts merged), V x 3 float64")
      .def_property_readonly(
          "triangles",
          [](const PyProblem& p) {
            const auto& tris = p.problem->scene().mesh().triangles;
            py::array_t<int32_t> a(
                {static_cast<py::ssize_t>(tris.size()), py::ssize_t{3}});
            auto v = a.mutable_unchecked<2>();
            for (size_t i = 0; i < tris.size(); ++i) {
              for (int j = 0; j < 3; ++j) v(i, j) = tris[i][j];
            }
            return a;
          },
          "Scene triangles (vertex indices), T x 3 int32")
      .def_property_readonly(
          "inspected",
          [](const PyProblem& p) {
            const auto& mask = p.problem->scene().inspect_mask();
            py::array_t<bool> a(static_cast<py::ssize_t>(mask.size()));
            auto v = a.mutable_unchecked<1>();
            for (size_t i = 0; i < mask.size(); ++i) v(i) = mask[i] != 0;
            return a;
          },
          "True for triangles of inspected parts, T bool")
      .def_property_readonly(
          "triangle_parts",
          [](const PyProblem& p) {
            return Vector(p.problem->scene().triangle_part());
          },
          "Part index of each triangle, T int32")
      .def_property_readonly(
          "part_names",
          [](const PyProblem& p) {
            std::vector<std::string> names;
            for (const ScenePart& s : p.problem->scene().parts()) {
              names.push_back(s.name);
            }
            return names;
          })
      .def_property_readonly(
          "start", [](const PyProblem& p) { return ConfigurationArray(p.q0); },
          "Start configuration q0: x, y, z [m], pitch [rad]")
      .def_property_readonly(
          "cspace",
          [](const PyProblem& p) {
            const CspaceBox& c = p.problem->cspace();
            py::dict d;
            d["min"] = py::array_t<double>(3, c.box.min.data());
            d["max"] = py::array_t<double>(3, c.box.max.data());
            d["min_pitch"] = c.min_pitch;
            d["max_pitch"] = c.max_pitch;
            return d;
          },
          "The C-space box: min, max [m], min_pitch, max_pitch [rad]")
      .def_property_readonly("inspected_triangles",
                             [](const PyProblem& p) { return p.triangles; })
      .def("__repr__", [](const PyProblem& p) {
        return "<coverwalk.InspectionProblem: " +
               std::to_string(p.problem->structure().size()) +
               " structure nodes on " + std::to_string(p.triangles) +
               " inspected triangles>";
      });
}

}  // namespace coverwalk::python
