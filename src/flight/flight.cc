// The sample-and-hold loop. Its cost is one controller call, one mixer bound and one Simbody stepTo
// per period; nothing here allocates per sample except the trajectory's growth (none without it).
// Against a bare Simbody loop on the same flight (tests/bench/overhead_bench.cc) it costs 0.6-0.8 %
// more instructions (docs/performance.md, "Our share of a flight").
#include "flight/flight.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <optional>
#include <sstream>

#include "core/linearize.h"
#include "flight/sensors.h"
#include "flight/stop.h"
#include "host/plugin_fault.h"
#include "model/simbody_model.h"

namespace hummingbird {

const char* to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::kCompleted:
      return "completed";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kControllerError:
      return "controller_error";
    case Outcome::kInterrupted:
      return "interrupted";
    case Outcome::kOutputError:
      return "output_error";
    case Outcome::kCrashed:
      return "crashed";
  }
  return "unknown";
}

std::string divergence(const State12& x, double t, const DivergenceLimits& limits) {
  // Asked at every sample: the message (a stream, and its locale) is made only for a state that
  // breaks a limit.
  const bool finite = x.allFinite();
  // stableNorm: |o| of 1e300 m is 1e300, not an overflowed inf.
  const double o = finite ? x.segment<3>(kO).stableNorm() : 0, v = finite ? x.segment<3>(kV).stableNorm() : 0,
               w = finite ? x.segment<3>(kW).stableNorm() : 0;
  if (finite && !(o > limits.position) && !(v > limits.speed) && !(w > limits.angular_speed)) return "";
  std::ostringstream msg;
  msg.precision(6);
  msg << "diverged at t = " << t << " s: ";
  if (!finite)
    msg << "the state is not finite";
  else if (o > limits.position)
    msg << "|o| = " << o << " m exceeds limits.position = " << limits.position << " m";
  else if (v > limits.speed)
    msg << "|v| = " << v << " m/s exceeds limits.speed = " << limits.speed << " m/s";
  else
    msg << "|w| = " << w << " rad/s exceeds limits.angular_speed = " << limits.angular_speed << " rad/s";
  return msg.str();
}

std::string ground_crash(const Scene& scene, double t, const State12& x, const Eigen::Matrix3d& R_1in0) {
  if (!scene.ground.on) return "";
  // The deepest of the hub centre (point 0) and the rotor centres (points 1..4), frame 0.
  const Eigen::Vector3d o = x.segment<3>(kO), v = x.segment<3>(kV), w_in1 = x.segment<3>(kW);
  size_t deepest = 0;
  double depth = o(2) - scene.ground.height;
  Eigen::Vector3d v_point = v;
  const auto& rotors = scene.vehicle.rotors;
  for (size_t k = 0; k < rotors.size(); ++k) {
    const double d = o(2) + (R_1in0 * rotors[k].position)(2) - scene.ground.height;
    if (d > depth) {
      depth = d;
      deepest = k + 1;
      // The velocity of a point fixed in the body: v + R (w x p), w in frame 1.
      v_point = v + R_1in0 * w_in1.cross(rotors[k].position);
    }
  }
  if (!(depth > 0)) return "";
  std::ostringstream msg;
  msg.precision(6);
  msg << "crashed at t = " << t << " s: the "
      << (deepest ? "centre of rotor " + std::to_string(deepest) : "hub centre") << " is " << depth
      << " m below the ground (ground.height = " << scene.ground.height << " m, z down), impact speed "
      << v_point.norm() << " m/s";
  return msg.str();
}

std::string stop_message(int signal, const std::string& where) {
  if (!signal) return "";
  return "interrupted by " + signal_description(signal) + " " + where;
}

Eigen::Vector4d initial_sigma(const Scene& scene) {
  if (!scene.effects.motors.on()) return Eigen::Vector4d::Zero();
  const Mixer mixer(scene.vehicle);
  return hover_point(scene.vehicle, mixer).bounded.sigma;
}

FlatOutputs start_reference(const Scene& scene) { return make_reference(scene.reference)->at(0); }

namespace {

// One flight in the making: the model, the onboard and plant mixers, the sensors, the watchdog and
// the result so far. run() is the sample loop; each step of a sample is a method of its own.
class FlightLoop {
 public:
  FlightLoop(const Scene& scene, Controller& controller, const FlightOptions& options);
  RunResult run();

 private:
  double wall() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool stop_requested() const { return stop_signal() || (options_.stop && options_.stop->load()); }
  void guard_controller();
  void stopped(double t, const char* where);
  bool ended_before_control(const Sample& s);
  bool control(long i, Sample& s);
  bool record(const Sample& s);
  bool advance(double t, double t_next, const Sample& s);
  void observe_last();

  const Scene& scene_;
  Controller& controller_;
  const FlightOptions& options_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  const Mixer mixer_;                   // The vehicle the controller was designed for.
  const std::optional<Mixer> plant_;    // The rotors flown, when they differ.
  SimbodyModel model_;
  Sensors sensors_;
  const std::shared_ptr<const Reference> reference_;
  RunResult r_;
  std::array<long, 4> clipped_{};
  size_t next_observe_ = 0;
  Eigen::Vector4d last_sigma_ = Eigen::Vector4d::Zero();  // The last sample's held sigma.
  std::unique_ptr<ControllerWatchdog> watchdog_;
  std::optional<PluginFaultScope> fault_scope_;
  const std::function<bool()> should_stop_ = [this] { return stop_requested(); };
};

FlightLoop::FlightLoop(const Scene& scene, Controller& controller, const FlightOptions& options)
    : scene_(scene),
      controller_(controller),
      options_(options),
      mixer_(options.onboard ? *options.onboard : scene.vehicle),
      plant_(options.onboard ? std::optional<Mixer>(std::in_place, scene.vehicle) : std::nullopt),
      model_(scene.vehicle, scene.simulation.integrator, scene.simulation.accuracy, scene.effects),
      sensors_(scene.sensors),
      reference_(make_reference(scene.reference)) {
  model_.initialize(scene.x0, initial_sigma(scene));
  if (options.keep_trajectory) r_.trajectory.reserve(scene.simulation.samples());
  if (options.on_stuck) guard_controller();
}

// The watchdog, and the fault scope: a plugin that ends the process (exit, abort, a fatal signal) is
// reported as a stuck one is, on_stuck getting the run so far as a controller error naming the call
// and t.
void FlightLoop::guard_controller() {
  watchdog_ = std::make_unique<ControllerWatchdog>(
      scene_.controller.time_limit, [this](const std::string& message, int signal) {
        // The run's thread is stuck inside the plugin, so r_ is not changing under us.
        RunResult so_far = r_;
        so_far.outcome = signal ? Outcome::kInterrupted : Outcome::kControllerError;
        so_far.signal = signal;
        so_far.message = message;
        so_far.wall_time_s = wall();
        options_.on_stuck(so_far);
      });
  fault_scope_.emplace(-1, "", [this](const PluginFault& fault) {
    if (watchdog_) watchdog_->disarm();
    RunResult so_far = r_;
    so_far.outcome = Outcome::kControllerError;
    so_far.message = fault.what();
    so_far.wall_time_s = wall();
    options_.on_stuck(so_far);
  });
}

void FlightLoop::stopped(double t, const char* where) {
  r_.outcome = Outcome::kInterrupted;
  r_.signal = stop_signal();
  std::ostringstream at;
  at.precision(6);
  at << where << " t = " << t << " s";
  r_.message = r_.signal ? stop_message(r_.signal, at.str()) : "stopped on request " + at.str();
}

// Divergence, the ground and a stop request, checked on the sample before the controller sees it.
bool FlightLoop::ended_before_control(const Sample& s) {
  if (const std::string d = divergence(s.x, s.t, scene_.limits); !d.empty()) {
    r_.outcome = Outcome::kDiverged;
    r_.message = d;
  } else if (const std::string c = ground_crash(scene_, s.t, s.x, s.R_1in0); !c.empty()) {
    r_.outcome = Outcome::kCrashed;
    r_.message = c;
  } else if (stop_requested()) {
    stopped(s.t, "during the flight, at");
  } else {
    return false;
  }
  return true;
}

// The sensors, the controller's ubar and its bound through the mixer; false on a controller error.
bool FlightLoop::control(long i, Sample& s) {
  try {
    if (watchdog_) watchdog_->arm(s.t);
    s.y = sensors_.measure(i, s.x);
    const Eigen::Vector4d ubar = controller_.update(s.t, s.y, s.ref);
    if (watchdog_) watchdog_->disarm();
    if (!ubar.allFinite()) {
      std::ostringstream msg;
      msg.precision(6);
      msg << "update() returned a non-finite ubar at t = " << s.t << " s";
      throw ControllerError(msg.str());
    }
    s.input = mixer_.bound(ubar);
  } catch (const std::exception& e) {
    if (watchdog_) watchdog_->disarm();
    r_.outcome = Outcome::kControllerError;
    r_.message = e.what();
    return false;
  }
  if (plant_) {
    // A plant's rotor saturates at its own sigma_max; u is what its kF and kM make of s.
    for (int k = 0; k < 4; ++k)
      if (s.input.s[k] > plant_->s_max()) {
        s.input.s[k] = plant_->s_max();
        s.input.sigma[k] = std::sqrt(s.input.s[k]);
        s.input.clipped[k] = true;
      }
    s.input.u = plant_->W() * s.input.s;
  }
  if (!model_.motor_lag()) s.sigma = s.input.sigma;
  return true;
}

// The sample into the result and to the observer; false when the observer could not record it.
bool FlightLoop::record(const Sample& s) {
  for (int k = 0; k < 4; ++k) clipped_[k] += s.input.clipped[k];
  model_.hold(s.input.sigma);
  ++r_.samples;
  last_sigma_ = s.input.sigma;
  if (options_.keep_trajectory) r_.trajectory.push_back(s);
  if (!options_.observer) return true;
  try {
    options_.observer->on_sample(s);
  } catch (const std::exception& e) {
    r_.outcome = Outcome::kOutputError;
    r_.message = e.what();
    return false;
  }
  return true;
}

// The observations inside [t, t_next) and the integration to t_next; false when it ended the flight.
bool FlightLoop::advance(double t, double t_next, const Sample& s) {
  const std::vector<double>& times = options_.observe_times;
  try {
    // Frames and other observations inside this period see the same held input; they peek at a
    // copy of the state, so the run's own integration is the same with or without them.
    while (next_observe_ < times.size() && times[next_observe_] < t_next - 1e-12) {
      const double to = times[next_observe_++];
      const SimbodyModel::Snapshot snap = model_.peek(to > t + 1e-12 ? to : t, should_stop_);
      if (options_.observer) options_.observer->on_observe(to, snap.x, s.input.sigma, snap.decorations);
    }
    if (!model_.advance_to(t_next, should_stop_)) {
      stopped(t, "inside the integrator step after");
      return false;
    }
  } catch (const std::exception& e) {
    // Simbody gave up (for example a state so violent no step meets the accuracy): stop here.
    r_.outcome = Outcome::kDiverged;
    r_.message = "Simbody's integrator failed between t = " + std::to_string(t) + " s and " +
                 std::to_string(t_next) + " s: " + e.what();
    return false;
  }
  return true;
}

// An observation at the very end (t = duration) falls on the last sample.
void FlightLoop::observe_last() {
  const std::vector<double>& times = options_.observe_times;
  while (r_.ok() && options_.observer && next_observe_ < times.size()) {
    const double to = times[next_observe_++];
    const SimbodyModel::Snapshot snap = model_.peek(model_.time());
    options_.observer->on_observe(to, snap.x, last_sigma_, snap.decorations);
  }
}

RunResult FlightLoop::run() {
  controller_.reset();
  const double dt = scene_.simulation.dt;
  const long N = scene_.simulation.samples() - 1;
  for (long i = 0; i <= N; ++i) {
    const double t = i * dt;
    Sample s{t, model_.state(), model_.R_1in0(), {}, model_.sigma(), {}, reference_->at(t)};
    if (ended_before_control(s) || !control(i, s) || !record(s) || i == N) break;
    if (!advance(t, (i + 1) * dt, s)) break;
  }
  observe_last();
  const double n = static_cast<double>(std::max<long>(r_.samples, 1));
  for (int k = 0; k < 4; ++k) r_.saturation_fraction[k] = clipped_[k] / n;
  r_.integrator_steps = model_.steps_taken();
  r_.wall_time_s = wall();
  // Moved, not copied: a kept trajectory is not copied again (nor its pages touched twice). The
  // watchdog is disarmed now, so it no longer reads r_.
  return std::move(r_);
}

}  // namespace

RunResult simulate(const Scene& scene, Controller& controller, const FlightOptions& options) {
  return FlightLoop(scene, controller, options).run();
}

RunResult simulate(const Scene& scene, Controller& controller, RunObserver* observer,
                   const std::vector<double>& observe_times, const StuckHandler& on_stuck,
                   const Vehicle* onboard) {
  FlightOptions options;
  options.observer = observer;
  options.observe_times = observe_times;
  options.on_stuck = on_stuck;
  options.onboard = onboard;
  return simulate(scene, controller, options);
}

}  // namespace hummingbird
