// hummingbird.Scene: a scene file as loaded and edited (api::SceneFile), with set() in the sweep
// file's key syntax and the scene's whole validation after every edit.
#include "bindings.h"

namespace hummingbird::python {
namespace {

// A Python value as YAML text for SceneFile::set: numbers exactly, bools and lists as YAML has them.
void set_value(api::SceneFile& f, const std::string& key, const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return f.set(key, value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::str>(value)) return f.set(key, value.cast<std::string>());
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value) ||
      py::hasattr(value, "__float__"))
    return f.set(key, value.cast<double>());
  // A list or dict: JSON is YAML.
  f.set(key, to_json(value).dump());
}

}  // namespace

void bind_scene(py::module_& m) {
  py::class_<api::SceneFile>(m, "Scene",
                             "A scene: the YAML document as read and the checked scene it makes. Load one "
                             "with load_scene(path); edit it with set(key, value).")
      .def(py::init([](const py::object& path) { return scene_arg(path); }), py::arg("path"),
           "The scene file at path (found as load_scene finds it).")
      .def("set", &set_value, py::arg("key"), py::arg("value"),
           "Sets one scalar key with the sweep file's key syntax (simulation.duration, "
           "initial_state.theta_deg[1], controller.config.Q_diag[0], vehicle.m) to value (a number, a "
           "bool, or YAML text as a str), then checks the whole scene again. Raises InputError naming the "
           "file and the key (and line); the scene is then unchanged.")
      .def("copy", [](const api::SceneFile& f) { return f; }, "An independent copy of this scene.")
      .def_property_readonly("path", [](const api::SceneFile& f) { return f.scene().path; },
                             "The file it was read from.")
      .def_property_readonly("yaml", &api::SceneFile::yaml, "The document as it now stands, as YAML text.")
      .def_property_readonly("duration", [](const api::SceneFile& f) { return f.scene().simulation.duration; },
                             "simulation.duration (s).")
      .def_property_readonly("dt", [](const api::SceneFile& f) { return f.scene().simulation.dt; },
                             "The control period simulation.dt (s).")
      .def_property_readonly("samples", [](const api::SceneFile& f) { return f.scene().simulation.samples(); },
                             "Control samples of a whole flight: t = 0, dt, ..., duration.")
      .def_property_readonly("controller", [](const api::SceneFile& f) { return f.scene().controller.plugin; },
                             "controller.plugin: the scene's own controller.")
      .def_property_readonly("x0", [](const api::SceneFile& f) { return to_numpy(Eigen::VectorXd(f.scene().x0)); },
                             "The initial state (o, theta, v, w), 12 numbers.")
      .def("__copy__", [](const api::SceneFile& f) { return f; })
      .def("__deepcopy__", [](const api::SceneFile& f, py::dict) { return f; })
      .def("__repr__", [](const api::SceneFile& f) { return "<hummingbird.Scene '" + f.scene().path + "'>"; });
  m.def("load_scene", &scene_arg, py::arg("path"),
        "Reads and checks a scene file. A relative path that is not there is looked for among the shipped "
        "scenes (the source tree's scenes/ for a build, <prefix>/share/hummingbird when installed), so "
        "load_scene('scenes/hover.yaml') works from any folder. Raises InputError (with .file, .key, "
        ".line).");
  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& path) { return api::SceneFile::parse(text, path); },
      py::arg("yaml_text"), py::arg("path") = "<string>",
      "A scene from YAML text; path names it in messages and anchors a relative controller.plugin.");
  m.def("shipped", &api::shipped, py::arg("path"),
        "A shipped file (e.g. 'scenes/hover.yaml', 'sweeps/tiny.yaml') as the library finds it.");
  m.def("home", &api::home, "The folder of the library's own file (this module's).");
}

}  // namespace hummingbird::python
