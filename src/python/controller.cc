// The Python controller adapter and the choice of controller behind fly(), compare().
#include "controller.h"

#include <sstream>

namespace hummingbird::python {
namespace {

std::string traceback_text(py::error_already_set& e) {
  try {
    const py::list lines = py::module_::import("traceback").attr("format_exception")(e.type(), e.value(), e.trace());
    std::string text;
    for (const py::handle line : lines) text += line.cast<std::string>();
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  } catch (const py::error_already_set&) {
    return e.what();
  }
}

}  // namespace

py::object reference_object(const FlatOutputs& ref) {
  const auto array = [](const Eigen::Vector3d& v) {
    py::array_t<double> a(3);
    std::copy(v.data(), v.data() + 3, a.mutable_data());
    return a;
  };
  static const py::object Reference = py::module_::import("hummingbird").attr("Reference");
  return Reference(array(ref.o), array(ref.v), array(ref.a), array(ref.jerk), array(ref.snap), ref.yaw,
                   ref.yaw_rate, ref.yaw_acceleration);
}

PyController::PyController(const py::object& object, SignalWatch* watch)
    : object_(object), update_(object.attr("update")), watch_(watch) {
  if (py::hasattr(object, "reset")) reset_ = object.attr("reset");
}

PyController::~PyController() {
  py::gil_scoped_acquire gil;
  update_ = py::object();
  reset_ = py::object();
  object_ = py::object();
}

void PyController::failed(py::error_already_set& e, const std::string& call, double t) {
  if (e.matches(PyExc_KeyboardInterrupt) && watch_) {
    watch_->keep(std::move(e));
    throw ControllerError("interrupted by KeyboardInterrupt inside the Python controller's " + call);
  }
  std::ostringstream msg;
  msg.precision(6);
  msg << "the Python controller's " << call << " raised";
  if (call == "update()") msg << " at t = " << t << " s";
  msg << ":\n" << traceback_text(e);
  throw ControllerError(msg.str());
}

void PyController::reset() {
  if (!reset_) return;
  py::gil_scoped_acquire gil;
  try {
    reset_();
  } catch (py::error_already_set& e) {
    failed(e, "reset()", 0);
  }
}

Eigen::Vector4d PyController::update(double t, const State12& y, const FlatOutputs& ref) {
  py::gil_scoped_acquire gil;
  Eigen::Vector4d ubar;
  try {
    py::array_t<double> x(12);
    std::copy(y.data(), y.data() + 12, x.mutable_data());
    const py::object out = update_(t, x, reference_object(ref));
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(out);
    if (!a || a.size() != 4) {
      std::ostringstream msg;
      msg.precision(6);
      msg << "the Python controller's update() returned " << py::repr(out).cast<std::string>() << " at t = " << t
          << " s; expected the 4 numbers of ubar (u1, u2, u3 in N m, u4 in N)";
      throw ControllerError(msg.str());
    }
    ubar = Eigen::Map<const Eigen::Vector4d>(a.data());
  } catch (py::error_already_set& e) {
    failed(e, "update()", t);
  }
  if (watch_) watch_->poll();
  return ubar;
}

ControllerChoice choose_controller(const py::object& controller) {
  ControllerChoice c;
  if (controller.is_none()) return c;
  if (py::isinstance<py::str>(controller) || py::hasattr(controller, "__fspath__")) {
    c.kind = ControllerChoice::kPlugin;
    const std::string name = py::module_::import("os").attr("fspath")(controller).cast<std::string>();
    c.plugin = api::load_plugin(name);
    c.name = c.plugin->name();
    return c;
  }
  if (!py::hasattr(controller, "update"))
    throw py::type_error("controller: expected None (the scene's), a plugin name or .so path, or an object with "
                         "update(t, x, ref) returning ubar's 4 numbers; got " +
                         py::repr(controller).cast<std::string>());
  c.kind = ControllerChoice::kPython;
  c.object = controller;
  const py::object type = PyType_Check(controller.ptr()) ? controller : py::object(py::type::of(controller));
  c.name = "python:" + py::str(type.attr("__name__")).cast<std::string>();
  return c;
}

std::unique_ptr<Controller> ControllerChoice::make(const Scene& scene, SignalWatch* watch) const {
  switch (kind) {
    case kScene:
      if (!plugin) plugin = api::scene_plugin(scene);
      [[fallthrough]];
    case kPlugin:
      try {
        return plugin->create(scene.vehicle, scene.controller.config_json, scene.simulation.dt);
      } catch (const PluginLoadError& e) {
        throw InputError(scene.path, "controller.config", scene.controller.config_line, 0, e.what());
      }
    case kPython: {
      py::gil_scoped_acquire gil;
      return std::make_unique<PyController>(PyType_Check(object.ptr()) ? object() : object, watch);
    }
  }
  return nullptr;
}

}  // namespace hummingbird::python
