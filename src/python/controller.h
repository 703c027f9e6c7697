// A Python object as the library's Controller: update(t, x, ref) returning ubar's 4 numbers, and
// reset() when it has one. The flight calls it with the GIL released; each call takes the GIL, hands
// x over as a fresh numpy array, turns a Python exception into a ControllerError whose message is the
// traceback, and polls Ctrl-C (a KeyboardInterrupt stops the flight and is raised after it).
#pragma once

#include <string>

#include "bindings.h"

namespace hummingbird::python {

class PyController : public Controller {
 public:
  // GIL held. watch (may be null) gets a KeyboardInterrupt raised in the controller or seen after it.
  PyController(const py::object& object, SignalWatch* watch);
  ~PyController() override;
  void reset() override;
  Eigen::Vector4d update(double t, const State12& y, const FlatOutputs& ref) override;

 private:
  [[noreturn]] void failed(py::error_already_set& e, const std::string& call, double t);
  py::object object_, update_, reset_;
  SignalWatch* watch_;
};

// The `ref` argument of update(t, x, ref): the flight's reference at t as a hummingbird.Reference
// (o, v, a, jerk, snap as arrays, yaw, yaw_rate, yaw_acceleration as floats). Needs the GIL.
py::object reference_object(const FlatOutputs& ref);

// A controller argument as the library needs it: None (the scene's own), a plugin name or .so path,
// or a Python object with update(). make() gives one instance, with or without the GIL (a Python
// class is instantiated per instance, any other object is shared).
struct ControllerChoice {
  enum Kind { kScene, kPlugin, kPython } kind = kScene;
  mutable std::shared_ptr<ControllerPlugin> plugin;  // kPlugin; kScene's once make() loaded it.
  py::object object;                         // kPython.
  std::string name;                          // As summary.json names it.
  std::unique_ptr<Controller> make(const Scene& scene, SignalWatch* watch) const;
};
// Throws TypeError for an object without update(); PluginLoadError for a plugin that cannot be loaded.
ControllerChoice choose_controller(const py::object& controller);

}  // namespace hummingbird::python
