// hummingbird.fly and hummingbird.Flight: one flight of a scene with its own controller, a plugin or
// a Python object, flown with the GIL released (taken only around a Python controller's calls and a
// Ctrl-C poll every few samples), its samples as numpy arrays, summary.json's dict and save().
#include <optional>

#include "bindings.h"
#include "controller.h"

namespace hummingbird::python {
namespace {

// How often (samples) a flight without a Python controller takes the GIL to look for Ctrl-C.
constexpr long kPollEvery = 10;

struct PyFlight {
  api::Flight flight;
  py::array_t<double> t, x, y, u, ubar, s, sigma;
  py::object summary;
};

PyFlight fly(const py::object& scene_in, const py::object& controller, const std::optional<double>& duration,
             bool frames) {
  api::SceneFile file = scene_arg(scene_in);
  if (duration) file.set("simulation.duration", *duration);
  const ControllerChoice choice = choose_controller(controller);
  SignalWatch watch;
  api::FlightArrays arrays;
  api::FlyOptions options;
  options.observers = {&arrays};
  options.frames = frames;
  options.stop = &watch.stop;
  options.progress = [&watch](double, long done, long) {
    if (done % kPollEvery) return;
    py::gil_scoped_acquire gil;
    watch.poll();
  };
  std::unique_ptr<Controller> instance = choice.make(file.scene(), &watch);
  PyFlight f;
  {
    py::gil_scoped_release nogil;
    f.flight = api::fly(file.scene(), *instance, choice.kind == ControllerChoice::kPython
                                                     ? choice.name : choice.plugin->name(), options);
    instance.reset();
  }
  if (choice.plugin) f.flight.plugin_path = choice.plugin->path();
  watch.rethrow();
  f.t = to_numpy(arrays.t());
  f.x = to_numpy(arrays.x());
  f.y = to_numpy(arrays.y());
  f.u = to_numpy(arrays.u());
  f.ubar = to_numpy(arrays.ubar());
  f.s = to_numpy(arrays.s());
  f.sigma = to_numpy(arrays.sigma());
  f.summary = to_python(f.flight.summary());
  return f;
}

py::dict save(const PyFlight& f, const std::string& folder, bool frames, bool movie, bool plots) {
  if ((frames || movie) && f.flight.frames.empty())
    throw py::value_error("save(frames=True) and save(movie=True) need a flight flown with fly(..., frames=True)");
  api::OutputSet outputs;
  outputs.frames = frames || movie;
  outputs.movie = movie;
  outputs.plots = plots;
  api::Written w;
  {
    py::gil_scoped_release nogil;
    w = api::write_flight(f.flight, folder, outputs);
  }
  py::dict d;
  d["frames"] = w.frames;
  d["movie"] = w.movie;
  d["plots"] = w.plots;
  d["warnings"] = py::cast(w.warnings);
  return d;
}

py::object to_pandas(const PyFlight& f) {
  py::module_ pandas;
  try {
    pandas = py::module_::import("pandas");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    PyErr_SetString(PyExc_ImportError,
                    "Flight.to_pandas() needs pandas, which is not installed (Debian: apt-get install "
                    "python3-pandas); the flight's numpy arrays t, x, u, ubar, sigma need nothing more");
    throw py::error_already_set();
  }
  py::dict columns;
  columns["t"] = f.t;
  const char* x_names[] = {"o1", "o2", "o3", "theta1", "theta2", "theta3", "v1", "v2", "v3", "w1", "w2", "w3"};
  for (int j = 0; j < 12; ++j) columns[x_names[j]] = f.x[py::make_tuple(py::slice(0, f.x.shape(0), 1), j)];
  const std::pair<const char*, const py::array_t<double>*> inputs[] = {{"ubar", &f.ubar}, {"u", &f.u}, {"sigma", &f.sigma}};
  for (const auto& [name, a] : inputs)
    for (int j = 0; j < 4; ++j)
      columns[py::str(std::string(name) + std::to_string(j + 1))] = (*a)[py::make_tuple(py::slice(0, a->shape(0), 1), j)];
  return pandas.attr("DataFrame")(columns);
}

}  // namespace

void bind_fly(py::module_& m) {
  py::class_<PyFlight>(m, "Flight",
                       "One flight: numpy arrays with one row per control sample t_i = i dt, the outcome and "
                       "summary.json's content.")
      .def_readonly("t", &PyFlight::t, "Sample times (s), shape (N,).")
      .def_readonly("x", &PyFlight::x, "The state (o, theta, v, w) at each sample, shape (N, 12): o in m (frame 0, "
                                       "z down), theta = ZYX angles (rad), v in m/s (frame 0), w in rad/s (frame 1).")
      .def_readonly("y", &PyFlight::y, "What the controller was handed (x itself without sensors), (N, 12).")
      .def_readonly("ubar", &PyFlight::ubar, "ubar the controller asked for (u1, u2, u3 in N m, u4 in N), (N, 4).")
      .def_readonly("u", &PyFlight::u, "The input held after the mixer's bound, (N, 4).")
      .def_readonly("s", &PyFlight::s, "s = sigma^2 held ((rad/s)^2), (N, 4).")
      .def_readonly("sigma", &PyFlight::sigma, "The rotors' spin rates at each sample (rad/s), (N, 4).")
      .def_readonly("summary", &PyFlight::summary, "summary.json's content as a dict.")
      .def_property_readonly("outcome", [](const PyFlight& f) { return to_string(f.flight.result.outcome); },
                             "completed, diverged, controller_error, interrupted, output_error or crashed.")
      .def_property_readonly("message", [](const PyFlight& f) { return f.flight.result.message; },
                             "Why it ended early ('' when completed); a Python controller's traceback.")
      .def_property_readonly("ok", [](const PyFlight& f) { return f.flight.result.ok(); }, "outcome == 'completed'.")
      .def_property_readonly("controller", [](const PyFlight& f) { return f.flight.controller; },
                             "The controller's name as summary.json has it.")
      .def("save", &save, py::arg("folder"), py::arg("frames") = false, py::arg("movie") = false,
           py::arg("plots") = true,
           "Writes what `hummingbird run` writes into folder: state.csv, summary.json, and the six plots "
           "(gnuplot), frames and movie.mp4 (ffmpeg; both need fly(..., frames=True)). Returns a dict: "
           "frames written, movie and plots (bools), warnings (e.g. gnuplot not on PATH). Raises OutputError.")
      .def("to_pandas", &to_pandas, "The samples as a pandas DataFrame (t, o1.., theta1.., v1.., w1.., ubar1.., "
                                    "u1.., sigma1..); raises ImportError when pandas is not installed.")
      .def("__len__", [](const PyFlight& f) { return f.t.size(); })
      .def("__repr__", [](const PyFlight& f) {
        return "<hummingbird.Flight " + f.flight.controller + " " + to_string(f.flight.result.outcome) + ", " +
               std::to_string(f.t.size()) + " samples>";
      });
  m.def("fly", &fly, py::arg("scene"), py::arg("controller") = py::none(), py::arg("duration") = py::none(),
        py::arg("frames") = false,
        "Flies scene (a Scene or a path) in Simbody and returns a Flight.\n\n"
        "controller: None (the scene's controller.plugin with its config), a plugin name or .so path (with "
        "the scene's controller.config), or any object with update(t, x, ref) returning ubar's 4 numbers "
        "(u1, u2, u3 in N m, u4 in N) and optionally reset(); x is a numpy array of 12, ref is None until "
        "flights carry a reference. A Python controller's exception ends the flight as controller_error "
        "with the traceback in Flight.message. duration: simulation.duration for this flight (s). frames: "
        "record the frames Flight.save(frames=True) draws.\n\n"
        "The GIL is released while Simbody integrates. Ctrl-C stops the flight cleanly and raises "
        "KeyboardInterrupt after it.");
}

}  // namespace hummingbird::python
