// One flight: the sample-and-hold loop that joins the controller, the mixer and the Simbody model.
// At every control sample t_i = i dt: read the state, stop if it diverged, ask the controller for
// ubar, bound it through the mixer, hold sigma over [t_i, t_i+1), integrate. Observers see every
// sample (CSV) and, optionally, the state at extra times inside a period (rendered frames).
// This is the room both `hummingbird run` (src/app) and the sweeps stand on; it writes no files.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "core/mixer.h"
#include "core/primitive.h"
#include "flight/watchdog.h"
#include "host/plugin_host.h"
#include "scene/scene.h"

namespace hummingbird {

// How a flight ended.
enum class Outcome {
  kCompleted,        // Every sample to the end of simulation.duration.
  kDiverged,         // A divergence limit was crossed, or Simbody's integrator gave up.
  kControllerError,  // The plugin reported an error, returned non-finite ubar, threw, or hung.
  kInterrupted,      // SIGINT or SIGTERM.
  kOutputError,      // An observer could not record a sample (a file could not be written).
  kCrashed,          // The hub centre or a rotor centre went below the scene's ground.
};
// "completed", "diverged", "controller_error", "interrupted", "output_error", "crashed" (summary.json's
// status).
const char* to_string(Outcome outcome);

struct Sample {
  double t;
  State12 x;               // State at t.
  Eigen::Matrix3d R_1in0;  // Orientation at t from Simbody's quaternion (not from theta).
  BoundedInput input;      // ubar asked at t, and the s, sigma, u held over [t, t + dt) (with motor
                           // lag: the command sigma_cmd and its s, u).
  Eigen::Vector4d sigma;   // The rotors' achieved spin rates at t (rad/s); input.sigma without lag.
  State12 y;               // What the controller was handed at t (sensors; x without them).
  FlatOutputs ref;         // The scene's reference at t, as the controller was handed it.
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // May throw (std::exception) when it cannot record the sample: the flight stops as kOutputError.
  virtual void on_sample(const Sample&) {}
  // The state at one of the observe times (sigma: held then), with what the model draws there.
  virtual void on_observe(double t, const State12& x, const Eigen::Vector4d& sigma,
                          const std::vector<Primitive>& decorations) {}
};

struct RunResult {
  Outcome outcome = Outcome::kCompleted;
  std::string message;
  int signal = 0;                  // The signal that interrupted the run, if any.
  std::vector<Sample> trajectory;  // Every sample computed (the last one may be the one that failed),
                                   // when FlightOptions::keep_trajectory.
  long samples = 0;                // Samples computed, kept or not.
  std::array<double, 4> saturation_fraction{};  // Share of samples in which s_i was clipped.
  long integrator_steps = 0;
  double wall_time_s = 0;
  bool ok() const { return outcome == Outcome::kCompleted; }
};

// Called from the watchdog thread when the run's thread is stuck inside one controller update():
// it outlived controller.time_limit (so_far.outcome == kControllerError) or a stop was requested
// and the call has not returned within kStopGrace (kInterrupted). It gets the run so far with its
// message and must end the process: the stuck thread cannot be given back to the run.
// It is also called on the flight's own thread when the plugin ends the process from inside a call
// (exit, abort, a fatal signal: host/plugin_fault.h); then outcome is kControllerError, the message
// is PluginFault::what() and the handler runs in signal or exit context (best effort).
using StuckHandler = std::function<void(const RunResult& so_far)>;

// What a flight is given besides its scene and controller.
struct FlightOptions {
  // Sees every sample, and the state at each of observe_times (increasing, inside [0, duration]).
  RunObserver* observer = nullptr;
  std::vector<double> observe_times;
  // Without on_stuck no watchdog runs (the controller's time limit is then not enforced) and a plugin
  // that ends the process ends it: both act on the whole process, so only a command sets it.
  StuckHandler on_stuck;
  // The vehicle the onboard mixer (W^-1 and the bound on s) believes in, when it is not the one flown,
  // scene.vehicle (model error: a sweep's plant); the plant's rotors still saturate at its own
  // sigma_max, and u is W_plant s.
  const Vehicle* onboard = nullptr;
  // A caller's stop flag, polled as a stop request (flight/stop.h) is: set, the flight ends as
  // kInterrupted with signal 0 at the next sample or inside the integrator step.
  const std::atomic<bool>* stop = nullptr;
  // Keep every sample in RunResult::trajectory. Without it memory is flat in the flight's length:
  // what the caller wants of the samples, its observer takes as they come.
  bool keep_trajectory = true;
};

RunResult simulate(const Scene& scene, Controller& controller, const FlightOptions& options);
// The same, the options given one by one.
RunResult simulate(const Scene& scene, Controller& controller, RunObserver* observer = nullptr,
                   const std::vector<double>& observe_times = {}, const StuckHandler& on_stuck = nullptr,
                   const Vehicle* onboard = nullptr);

// The rotors' spin rates at t = 0: with motor lag the vehicle's hover spin rates (it was hovering
// before the flight began), else zero (the held command takes over at once).
Eigen::Vector4d initial_sigma(const Scene& scene);

// The scene's reference at t = 0, which a controller is created with (ControllerPlugin::create).
FlatOutputs start_reference(const Scene& scene);

// The first sample that breaks a divergence limit, as a message naming time, quantity and value, or "".
std::string divergence(const State12& x, double t, const DivergenceLimits& limits);

// With the scene's ground on: when the hub centre or a rotor centre of sample s is below it (o3 >
// ground.height), a message naming the time, the point, its depth and its impact speed (the speed of
// that point, m/s); else "". R_1in0 is the sample's attitude.
std::string ground_crash(const Scene& scene, double t, const State12& x, const Eigen::Matrix3d& R_1in0);

// The message and signal for a stop request seen at time t of the named stage, or "" when none.
std::string stop_message(int signal, const std::string& where);

}  // namespace hummingbird
