// hummingbird.Simulation: a flight one control period at a time (the library's Stepper), for
// learning and reinforcement-learning loops in the manner of Gymnasium: x = reset(seed),
// x, info = step(ubar), t, done.
#include <optional>

#include "bindings.h"
#include "controller.h"

namespace hummingbird::python {
namespace {

py::array_t<double> vec(const Eigen::VectorXd& v) { return to_numpy(v); }

py::dict info_of(const Stepper& s) {
  const Sample& x = s.sample();
  const BoundedInput& held = s.held();
  py::dict d;
  d["t"] = x.t;
  d["y"] = vec(x.y);
  d["ubar"] = vec(held.u_desired);
  d["u"] = vec(held.u);
  d["s"] = vec(held.s);
  d["sigma"] = vec(x.sigma);
  d["clipped"] = py::make_tuple(held.clipped[0], held.clipped[1], held.clipped[2], held.clipped[3]);
  const bool ended = s.ended() != Outcome::kCompleted;
  d["terminated"] = ended;
  d["truncated"] = !ended && s.done();
  d["outcome"] = s.done() ? to_string(s.ended()) : "flying";
  d["message"] = s.message();
  d["ref"] = reference_object(x.ref);  // The reference at the new sample's t.
  return d;
}

std::unique_ptr<Stepper> make(const py::object& scene) {
  const api::SceneFile f = scene_arg(scene);
  return std::make_unique<Stepper>(f.scene());
}

py::tuple step(Stepper& s, const py::array_t<double, py::array::c_style | py::array::forcecast>& ubar) {
  if (ubar.size() != 4) throw py::value_error("step(ubar): expected ubar's 4 numbers (u1, u2, u3 in N m, u4 in N)");
  const Eigen::Vector4d u = Eigen::Map<const Eigen::Vector4d>(ubar.data());
  {
    py::gil_scoped_release nogil;
    s.step(u);
  }
  return py::make_tuple(vec(s.sample().x), info_of(s));
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<Stepper>(m, "Simulation",
                      "A flight one control period at a time: x = sim.reset(seed=None); x, info = sim.step(ubar). "
                      "Each step bounds ubar through the mixer, holds it over one period dt and integrates "
                      "Simbody to the next sample, as fly() does, so stepping a controller's ubar gives fly()'s "
                      "samples.")
      .def(py::init(&make), py::arg("scene"), "A simulation of scene (a Scene or a path), at x0.")
      .def(
          "reset",
          [](Stepper& s, std::optional<uint64_t> seed) {
            {
              py::gil_scoped_release nogil;
              s.reset(seed);
            }
            return vec(s.sample().x);
          },
          py::arg("seed") = py::none(),
          "Back to x0 at t = 0; returns x (12). A seed replaces the scene's gust and sensor seeds.")
      .def("step", &step, py::arg("ubar"),
           "Holds ubar (u1, u2, u3 in N m, u4 in N; bounded through the mixer) for one control period; returns "
           "(x, info): the state at t + dt and a dict with t, y (what sensors hand a controller), ubar, u, s, "
           "sigma, clipped, terminated (diverged or crashed), truncated (t reached duration), outcome, message. "
           "Raises RuntimeError after the end: reset() first.")
      .def_property_readonly("t", &Stepper::t, "The time of the current sample (s).")
      .def_property_readonly("done", &Stepper::done, "t reached duration, or the flight diverged or crashed.")
      .def_property_readonly("x", [](const Stepper& s) { return vec(s.sample().x); }, "The current state (12).")
      .def_property_readonly("dt", [](const Stepper& s) { return s.scene().simulation.dt; }, "The control period (s).")
      .def_property_readonly("index", &Stepper::index, "The current sample's index i (t = i dt).");
}

}  // namespace hummingbird::python
