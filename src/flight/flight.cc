// The sample-and-hold loop. Its cost is one controller call, one mixer bound and one Simbody stepTo
// per period; nothing here allocates per sample except the trajectory's growth.
#include "flight/flight.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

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
  std::ostringstream msg;
  msg.precision(6);
  msg << "diverged at t = " << t << " s: ";
  if (!x.allFinite()) {
    msg << "the state is not finite";
    return msg.str();
  }
  // stableNorm: |o| of 1e300 m is 1e300, not an overflowed inf.
  const double o = x.segment<3>(kO).stableNorm(), v = x.segment<3>(kV).stableNorm(),
               w = x.segment<3>(kW).stableNorm();
  if (o > limits.position) {
    msg << "|o| = " << o << " m exceeds limits.position = " << limits.position << " m";
  } else if (v > limits.speed) {
    msg << "|v| = " << v << " m/s exceeds limits.speed = " << limits.speed << " m/s";
  } else if (w > limits.angular_speed) {
    msg << "|w| = " << w << " rad/s exceeds limits.angular_speed = " << limits.angular_speed << " rad/s";
  } else {
    return "";
  }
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

struct ControllerWatchdog::Impl {
  using Clock = std::chrono::steady_clock;
  Clock::duration limit, poll;
  Handler on_stuck;
  double time_limit_s;
  std::string call;
  std::atomic<Clock::rep> armed_at{0};
  std::atomic<double> armed_t{0};
  std::mutex mutex;
  std::condition_variable wake;
  bool stop = false;
  std::thread thread;

  void watch() {
    std::unique_lock<std::mutex> lock(mutex);
    Clock::rep stop_seen_at = 0;
    while (!wake.wait_for(lock, poll, [&] { return stop; })) {
      const auto since = armed_at.load(std::memory_order_acquire);
      if (since == 0) {
        stop_seen_at = 0;
        continue;
      }
      const auto now = Clock::now().time_since_epoch().count();
      std::ostringstream msg;
      msg.precision(6);
      if (now - since > limit.count()) {
        msg << "controller " << call << " did not return within controller.time_limit = " << time_limit_s
            << " s at t = " << armed_t.load() << " s";
        on_stuck(msg.str(), 0);
        return;
      }
      if (const int sig = stop_signal()) {
        if (!stop_seen_at) stop_seen_at = now;
        const auto grace =
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kStopGrace));
        if (now - stop_seen_at > grace.count()) {
          msg << "at t = " << armed_t.load() << " s, inside the controller's " << call;
          on_stuck(stop_message(sig, msg.str()), sig);
          return;
        }
      }
    }
  }
};

ControllerWatchdog::ControllerWatchdog(double time_limit_s, Handler on_stuck, const char* call)
    : impl_(std::make_unique<Impl>()) {
  using Clock = Impl::Clock;
  impl_->call = call;
  // The scene caps time_limit far below what a nanosecond count can hold; clamp all the same.
  const double limit = std::min(std::max(time_limit_s, 1e-6), 1e7);
  impl_->time_limit_s = time_limit_s;
  impl_->limit = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit));
  impl_->poll = std::min(impl_->limit / 10, Clock::duration(std::chrono::milliseconds(20)));
  impl_->on_stuck = std::move(on_stuck);
  impl_->thread = std::thread([this] { impl_->watch(); });
}

ControllerWatchdog::~ControllerWatchdog() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stop = true;
  }
  impl_->wake.notify_one();
  impl_->thread.join();
}

void ControllerWatchdog::arm(double t) {
  impl_->armed_t.store(t);
  impl_->armed_at.store(Impl::Clock::now().time_since_epoch().count(), std::memory_order_release);
}
void ControllerWatchdog::disarm() { impl_->armed_at.store(0, std::memory_order_release); }

Eigen::Vector4d initial_sigma(const Scene& scene) {
  if (!scene.effects.motors.on()) return Eigen::Vector4d::Zero();
  const Mixer mixer(scene.vehicle);
  return hover_point(scene.vehicle, mixer).bounded.sigma;
}

RunResult simulate(const Scene& scene, ControllerPlugin::Instance& controller, RunObserver* observer,
                   const std::vector<double>& observe_times, const StuckHandler& on_stuck,
                   const Vehicle* onboard) {
  const auto start = std::chrono::steady_clock::now();
  // The onboard mixer knows the vehicle the controller was designed for; the rotors are the plant's.
  const Mixer mixer(onboard ? *onboard : scene.vehicle);
  const std::optional<Mixer> plant_mixer =
      onboard ? std::optional<Mixer>(std::in_place, scene.vehicle) : std::nullopt;
  SimbodyModel model(scene.vehicle, scene.simulation.integrator, scene.simulation.accuracy, scene.effects);
  model.initialize(scene.x0, initial_sigma(scene));
  Sensors sensors(scene.sensors);

  RunResult r;
  const double dt = scene.simulation.dt;
  const long N = scene.simulation.samples() - 1;
  r.trajectory.reserve(N + 1);
  std::array<long, 4> clipped{};
  size_t next_observe = 0;
  const auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::unique_ptr<ControllerWatchdog> watchdog;
  if (on_stuck) {
    watchdog = std::make_unique<ControllerWatchdog>(
        scene.controller.time_limit, [&](const std::string& message, int signal) {
          // The run's thread is stuck inside the plugin, so r is not changing under us.
          RunResult so_far = r;
          so_far.outcome = signal ? Outcome::kInterrupted : Outcome::kControllerError;
          so_far.signal = signal;
          so_far.message = message;
          so_far.wall_time_s = wall();
          on_stuck(so_far);
        });
  }
  // A plugin that ends the process (exit, abort, a fatal signal) is reported as a stuck one is:
  // on_stuck gets the run so far, as a controller error naming the call and t.
  std::optional<PluginFaultScope> fault_scope;
  if (on_stuck)
    fault_scope.emplace(-1, "", [&](const PluginFault& fault) {
      if (watchdog) watchdog->disarm();
      RunResult so_far = r;
      so_far.outcome = Outcome::kControllerError;
      so_far.message = fault.what();
      so_far.wall_time_s = wall();
      on_stuck(so_far);
    });
  controller.reset();
  const std::function<bool()> should_stop = [] { return stop_signal() != 0; };
  auto stopped = [&](double t, const char* where) {
    r.outcome = Outcome::kInterrupted;
    r.signal = stop_signal();
    std::ostringstream at;
    at.precision(6);
    at << where << " t = " << t << " s";
    r.message = stop_message(r.signal, at.str());
  };

  for (long i = 0; i <= N; ++i) {
    const double t = i * dt;
    Sample s{t, model.state(), model.R_1in0(), {}, model.sigma(), {}};
    if (const std::string d = divergence(s.x, t, scene.limits); !d.empty()) {
      r.outcome = Outcome::kDiverged;
      r.message = d;
      break;
    }
    if (const std::string c = ground_crash(scene, t, s.x, s.R_1in0); !c.empty()) {
      r.outcome = Outcome::kCrashed;
      r.message = c;
      break;
    }
    if (stop_signal()) {
      stopped(t, "during the flight, at");
      break;
    }
    try {
      if (watchdog) watchdog->arm(t);
      s.y = sensors.measure(i, s.x);
      const Eigen::Vector4d ubar = controller.update(t, s.y);
      if (watchdog) watchdog->disarm();
      s.input = mixer.bound(ubar);
      if (plant_mixer) {
        // A plant's rotor saturates at its own sigma_max; u is what its kF and kM make of s.
        for (int k = 0; k < 4; ++k)
          if (s.input.s[k] > plant_mixer->s_max()) {
            s.input.s[k] = plant_mixer->s_max();
            s.input.sigma[k] = std::sqrt(s.input.s[k]);
            s.input.clipped[k] = true;
          }
        s.input.u = plant_mixer->W() * s.input.s;
      }
      if (!model.motor_lag()) s.sigma = s.input.sigma;
    } catch (const ControllerError& e) {
      if (watchdog) watchdog->disarm();
      r.outcome = Outcome::kControllerError;
      r.message = e.what();
      break;
    }
    for (int k = 0; k < 4; ++k) clipped[k] += s.input.clipped[k];
    model.hold(s.input.sigma);
    r.trajectory.push_back(s);
    if (observer) {
      try {
        observer->on_sample(s);
      } catch (const std::exception& e) {
        r.outcome = Outcome::kOutputError;
        r.message = e.what();
        break;
      }
    }
    if (i == N) break;
    const double t_next = (i + 1) * dt;
    try {
      // Frames and other observations inside this period see the same held input; they peek at a
      // copy of the state, so the run's own integration is the same with or without them.
      while (next_observe < observe_times.size() && observe_times[next_observe] < t_next - 1e-12) {
        const double to = observe_times[next_observe++];
        const SimbodyModel::Snapshot snap = model.peek(to > t + 1e-12 ? to : t, should_stop);
        if (observer) observer->on_observe(to, snap.x, s.input.sigma, snap.decorations);
      }
      if (!model.advance_to(t_next, should_stop)) {
        stopped(t, "inside the integrator step after");
        break;
      }
    } catch (const std::exception& e) {
      // Simbody gave up (for example a state so violent no step meets the accuracy): stop here.
      r.outcome = Outcome::kDiverged;
      r.message = "Simbody's integrator failed between t = " + std::to_string(t) + " s and " +
                  std::to_string(t_next) + " s: " + e.what();
      break;
    }
  }
  // An observation at the very end (t = duration) falls on the last sample.
  while (r.ok() && observer && next_observe < observe_times.size()) {
    const double to = observe_times[next_observe++];
    const SimbodyModel::Snapshot snap = model.peek(model.time());
    observer->on_observe(to, snap.x, r.trajectory.back().input.sigma, snap.decorations);
  }
  const double n = std::max<size_t>(r.trajectory.size(), 1);
  for (int k = 0; k < 4; ++k) r.saturation_fraction[k] = clipped[k] / n;
  r.integrator_steps = model.steps_taken();
  r.wall_time_s = wall();
  return r;
}

}  // namespace hummingbird
