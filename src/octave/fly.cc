// hummingbird_fly's command: the scene loaded and checked, flown on the calling thread (Octave's own)
// with its own controller, a plugin or a function handle, Ctrl-C polled after every sample, and the
// samples returned as the flight struct.
#include <memory>

#include "commands.h"
#include "handle_controller.h"
#include "interrupt.h"

namespace hummingbird::octave {
namespace {

api::SceneFile load_scene(const mxArray* path, const mxArray* duration) {
  api::SceneFile file = api::SceneFile::load(api::shipped(string_arg(path, "scene_path")));
  if (duration && !mxIsEmpty(duration)) {
    if (!mxIsDouble(duration) || mxGetNumberOfElements(duration) != 1)
      throw UsageError("duration: expected [] or a number of seconds");
    file.set("simulation.duration", mxGetScalar(duration));
  }
  return file;
}

std::unique_ptr<ControllerPlugin::Instance> plugin_instance(const ControllerPlugin& plugin, const Scene& scene) {
  try {
    return plugin.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt, start_reference(scene));
  } catch (const PluginLoadError& e) {
    throw InputError(scene.path, "controller.config", scene.controller.config_line, 0, e.what());
  }
}

FlightFields fields_of(const api::Flight& flight, const api::FlightArrays& arrays) {
  FlightFields f;
  f.t = arrays.t();
  f.x = arrays.x();
  f.u = arrays.u();
  f.ubar = arrays.ubar();
  f.sigma = arrays.sigma();
  f.outcome = to_string(flight.result.outcome);
  f.message = flight.result.message;
  f.controller = flight.controller;
  f.summary_json = flight.summary().dump(2);
  return f;
}

}  // namespace

mxArray* fly_command(int nrhs, const mxArray* prhs[], AfterCall* after) {
  if (nrhs < 2) throw UsageError("hummingbird_fly(scene_path, controller, duration): scene_path is missing");
  const mxArray* controller = nrhs > 2 ? prhs[2] : nullptr;
  const api::SceneFile file = load_scene(prhs[1], nrhs > 3 ? prhs[3] : nullptr);
  const Scene& scene = file.scene();
  std::atomic<bool> stop{false};
  api::FlightArrays arrays;
  api::FlyOptions options;
  options.observers = {&arrays};
  options.stop = &stop;
  options.progress = [&stop](double, long, long) {
    if (interrupt_pending()) stop.store(true);
  };
  api::Flight flight;
  if (!controller || mxIsEmpty(controller)) {
    flight = api::fly(scene, options);
  } else if (is_string(controller)) {
    const std::shared_ptr<ControllerPlugin> plugin = api::load_plugin(string_arg(controller, "controller"));
    std::unique_ptr<ControllerPlugin::Instance> instance = plugin_instance(*plugin, scene);
    flight = api::fly(scene, *instance, plugin->name(), options);
    flight.plugin_path = plugin->path();
  } else if (mxIsClass(controller, "function_handle")) {
    HandleController handle(controller, &stop);
    flight = api::fly(scene, handle, handle.name(), options);
    after->pending = handle.pending();
  } else {
    throw UsageError("controller: expected [] (the scene's controller), a plugin name or .so path, or a "
                     "function handle @(t, x, ref) ubar");
  }
  // Ctrl-C: Octave interrupts the caller once the call returns; say where the flight stopped.
  if (flight.result.outcome == Outcome::kInterrupted || after->pending)
    after->warning = "hummingbird_fly: " + flight.result.message;
  return flight_struct(fields_of(flight, arrays));
}

mxArray* flight_struct(const FlightFields& f) {
  StructBuilder s;
  s.add("t", to_mx(Eigen::MatrixXd(f.t)));
  s.add("x", to_mx(f.x));
  s.add("u", to_mx(f.u));
  s.add("ubar", to_mx(f.ubar));
  s.add("sigma", to_mx(f.sigma));
  s.add("outcome", to_mx(f.outcome));
  s.add("message", to_mx(f.message));
  s.add("controller", to_mx(f.controller));
  s.add("summary", to_mx(f.summary_json));
  return s.release();
}

}  // namespace hummingbird::octave
