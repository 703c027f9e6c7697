// One flight: the sample-and-hold loop that joins the controller, the mixer and the Simbody model.
// At every control sample t_i = i dt: read the state, stop if it diverged, ask the controller for
// ubar, bound it through the mixer, hold sigma over [t_i, t_i+1), integrate. Observers see every
// sample (CSV) and, optionally, the state at extra times inside a period (rendered frames).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/mixer.h"
#include "core/primitive.h"
#include "host/plugin_host.h"
#include "scene/scene.h"

namespace hummingbird {

struct Sample {
  double t;
  State12 x;               // State at t.
  Eigen::Matrix3d R_1in0;  // Orientation at t from Simbody's quaternion (not from theta).
  BoundedInput input;      // ubar asked at t, and the s, sigma, u held over [t, t + dt).
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_sample(const Sample&) {}
  // The state at one of the observe times (sigma: held then), with what the model draws there.
  virtual void on_observe(double t, const State12& x, const Eigen::Vector4d& sigma,
                          const std::vector<Primitive>& decorations) {}
};

struct RunResult {
  std::string status = "completed";  // completed | diverged | controller_error | interrupted
  std::string message;
  int signal = 0;                  // The signal that interrupted the run, if any.
  std::vector<Sample> trajectory;  // Every sample computed (the last one may be the one that failed).
  std::array<double, 4> saturation_fraction{};  // Share of samples in which s_i was clipped.
  long integrator_steps = 0;
  double wall_time_s = 0;
  bool ok() const { return status == "completed"; }
};

// Called from a watchdog thread when one controller update() has not returned within
// controller.time_limit: gets the run so far and a message; it must end the process (it cannot
// return the stuck thread to the run).
using HangHandler = std::function<void(const RunResult& so_far, const std::string& message)>;

// observe_times must be increasing and inside [0, duration]. Without on_hang no watchdog runs.
RunResult simulate(const Scene& scene, ControllerPlugin::Instance& controller,
                   RunObserver* observer = nullptr, const std::vector<double>& observe_times = {},
                   const HangHandler& on_hang = nullptr);

// The first sample that breaks a divergence limit, as a message naming time, quantity and value, or "".
std::string divergence(const State12& x, double t, const DivergenceLimits& limits);

}  // namespace hummingbird
