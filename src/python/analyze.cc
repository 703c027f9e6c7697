// hummingbird.analyze (homework problems 1, 3 and 4 for a scene: W, det_W, hover, Ac, Bc, Ad, Bd, Kd
// as numpy arrays) and hummingbird.compare (Simbody's flight against the hand-derived ODEs, with the
// scene's controller, a plugin or a Python controller).
#include <csignal>

#include "bindings.h"
#include "controller.h"
#include "flight/stop.h"

namespace hummingbird::python {
namespace {

template <typename M>
py::array_t<double> np(const M& m) {
  return to_numpy(Eigen::MatrixXd(m));
}

void bind_analysis_class(py::module_& m) {
  py::class_<HoverPoint>(m, "HoverPoint", "Hover with zero yaw: the state, input and rotor speeds there.")
      .def_property_readonly("x", [](const HoverPoint& h) { return to_numpy(Eigen::VectorXd(h.x)); }, "x_hover (12).")
      .def_property_readonly("u", [](const HoverPoint& h) { return to_numpy(Eigen::VectorXd(h.u)); },
                             "u_hover = (0, 0, 0, m g) (N m, N).")
      .def_property_readonly("s", [](const HoverPoint& h) { return to_numpy(Eigen::VectorXd(h.bounded.s)); },
                             "s = W^-1 u_hover ((rad/s)^2).")
      .def_property_readonly("sigma", [](const HoverPoint& h) { return to_numpy(Eigen::VectorXd(h.bounded.sigma)); },
                             "sigma = sqrt(s) (rad/s).")
      .def_readonly("feasible", &HoverPoint::feasible, "Every s_i inside [0, sigma_max^2].");
  py::class_<Analysis>(m, "Analysis", "Homework problems 1, 3 and 4 for a scene's vehicle, as numbers.")
      .def_property_readonly("W", [](const Analysis& a) { return np(a.W); }, "The mixer u = W s (4 x 4).")
      .def_property_readonly("W_inv", [](const Analysis& a) { return np(a.W_inv); }, "W^-1.")
      .def_readonly("det_W", &Analysis::det_W, "det W.")
      .def_property_readonly("hover", [](const Analysis& a) { return a.design.hover; }, "The HoverPoint.")
      .def_property_readonly("Ac", [](const Analysis& a) { return np(a.design.continuous.Ac); }, "Ac (12 x 12).")
      .def_property_readonly("Bc", [](const Analysis& a) { return np(a.design.continuous.Bc); }, "Bc (12 x 4).")
      .def_property_readonly("Ad", [](const Analysis& a) { return np(a.design.discrete.Ad); }, "Ad (12 x 12).")
      .def_property_readonly("Bd", [](const Analysis& a) { return np(a.design.discrete.Bd); }, "Bd (12 x 4).")
      .def_property_readonly("Kd", [](const Analysis& a) { return np(a.design.lqr.Kd); },
                             "The dlqr gain Kd (4 x 12): ubar = u_hover - Kd (x - x_hover).")
      .def_property_readonly("P", [](const Analysis& a) { return np(a.design.lqr.P); }, "The Riccati solution.")
      .def_property_readonly("Qd", [](const Analysis& a) { return np(a.settings.Qd); }, "The state weight.")
      .def_property_readonly("Rd", [](const Analysis& a) { return np(a.settings.Rd); }, "The input weight.")
      .def_property_readonly("dt", [](const Analysis& a) { return a.scene.simulation.dt; }, "The control period (s).")
      .def("to_dict", [](const Analysis& a) { return to_python(analysis_json(a)); },
           "`hummingbird analyze --json`'s object.");
}

void bind_compare_class(py::module_& m) {
  py::class_<CompareResult>(m, "Comparison", "Simbody's flight against the hand-derived reference ODEs.")
      .def_readonly("mode", &CompareResult::mode, "replay or closed-loop.")
      .def_readonly("status", &CompareResult::status, "completed, singular, sim_failed or interrupted.")
      .def_readonly("message", &CompareResult::message)
      .def_readonly("tolerance", &CompareResult::tolerance)
      .def_property_readonly("passed", &CompareResult::passed, "Completed with every maximum error within tolerance.")
      .def_property_readonly("max_error", [](const CompareResult& c) {
        py::dict d;
        for (int k = 0; k < kMeasures; ++k) d[kMeasureNames[k]] = c.max_error[k];
        return d;
      }, "The largest error of each measure: position (m), attitude (rad), velocity (m/s), angular_velocity (rad/s).")
      .def_property_readonly("t_max_error", [](const CompareResult& c) {
        py::dict d;
        for (int k = 0; k < kMeasures; ++k) d[kMeasureNames[k]] = c.t_max_error[k];
        return d;
      }, "When each maximum happened (s).")
      .def_property_readonly("t", [](const CompareResult& c) {
        Eigen::VectorXd t(static_cast<Eigen::Index>(c.rows.size()));
        for (size_t i = 0; i < c.rows.size(); ++i) t(static_cast<Eigen::Index>(i)) = c.rows[i].t;
        return to_numpy(t);
      }, "Sample times (s).")
      .def_property_readonly("errors", [](const CompareResult& c) {
        Eigen::MatrixXd e(static_cast<Eigen::Index>(c.rows.size()), kMeasures);
        for (size_t i = 0; i < c.rows.size(); ++i)
          for (int k = 0; k < kMeasures; ++k) e(static_cast<Eigen::Index>(i), k) = c.rows[i].error[k];
        return to_numpy(e);
      }, "Each sample's errors, (N, 4): position, attitude, velocity, angular_velocity.")
      .def("__repr__", [](const CompareResult& c) {
        return "<hummingbird.Comparison " + c.mode + " " + c.status + (c.passed() ? " passed>" : " failed>");
      });
}

CompareResult compare(const py::object& scene_in, const py::object& controller, const std::string& mode,
                      double tolerance) {
  const api::SceneFile file = scene_arg(scene_in);
  const ControllerChoice choice = choose_controller(controller);
  SignalWatch watch;
  const ControllerFactory create = [&](const Scene& s) { return choice.make(s, &watch); };
  CompareResult c;
  // The comparator polls the process-wide stop request: made on Ctrl-C, forgotten however it ends.
  try {
    run_interruptible([&] { c = api::compare(file.scene(), create, mode, tolerance); },
                      [] { request_stop(SIGINT); });
  } catch (...) {
    clear_stop();
    throw;
  }
  clear_stop();
  watch.rethrow();
  return c;
}

}  // namespace

void bind_analyze(py::module_& m) {
  bind_analysis_class(m);
  bind_compare_class(m);
  m.def(
      "analyze",
      [](const py::object& scene) {
        const api::SceneFile f = scene_arg(scene);
        return api::analyze(f.scene());
      },
      py::arg("scene"),
      "Homework problems 1, 3 and 4 for the scene's vehicle: W, det_W, the hover point, Ac, Bc, Ad, Bd and "
      "the dlqr gain Kd (from the scene's lqr_hover config, if any), as `hummingbird analyze` prints them.");
  m.def("compare", &compare, py::arg("scene"), py::arg("controller") = py::none(), py::arg("mode") = "replay",
        py::arg("tolerance") = 1e-6,
        "Flies the scene in Simbody and beside it the hand-derived Euler-angle ODEs of homework problem 2: "
        "mode 'replay' hands the reference the very input Simbody held, 'closed-loop' runs a second "
        "controller on the reference's own state. controller as for fly(): a Python class is instantiated "
        "once per side; any other Python object serves both sides in turn (reset() before each). Returns a "
        "Comparison (max_error, passed, errors). Ctrl-C stops it and raises KeyboardInterrupt.");
}

}  // namespace hummingbird::python
