// The sample-and-hold loop. Its cost is one controller call, one mixer bound and one Simbody stepTo
// per period; nothing here allocates per sample except the trajectory's growth.
#include "app/runner.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/signals.h"
#include "model/simbody_model.h"

namespace hummingbird {

std::string divergence(const State12& x, double t, const DivergenceLimits& limits) {
  std::ostringstream msg;
  msg.precision(6);
  msg << "diverged at t = " << t << " s: ";
  if (!x.allFinite()) {
    msg << "the state is not finite";
    return msg.str();
  }
  const double o = x.segment<3>(kO).norm(), v = x.segment<3>(kV).norm(), w = x.segment<3>(kW).norm();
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

namespace {

// Watches one controller call at a time: arm() before update(), disarm() after; if a call outlives
// the limit, the handler runs on the watchdog's thread. Arming costs two atomic stores.
class Watchdog {
 public:
  Watchdog(double limit_s, std::function<void()> on_expire)
      : limit_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit_s))),
        poll_(std::min(limit_ / 10, Clock::duration(std::chrono::milliseconds(20)))),
        on_expire_(std::move(on_expire)),
        thread_([this] { watch(); }) {}
  ~Watchdog() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  void arm() { armed_at_.store(Clock::now().time_since_epoch().count(), std::memory_order_release); }
  void disarm() { armed_at_.store(0, std::memory_order_release); }

 private:
  using Clock = std::chrono::steady_clock;
  void watch() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, poll_, [&] { return stop_; })) {
      const auto since = armed_at_.load(std::memory_order_acquire);
      if (since != 0 && Clock::now().time_since_epoch().count() - since > limit_.count()) on_expire_();
    }
  }
  Clock::duration limit_, poll_;
  std::function<void()> on_expire_;
  std::atomic<Clock::rep> armed_at_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace

RunResult simulate(const Scene& scene, ControllerPlugin::Instance& controller, RunObserver* observer,
                   const std::vector<double>& observe_times, const HangHandler& on_hang) {
  const auto start = std::chrono::steady_clock::now();
  const Mixer mixer(scene.vehicle);
  SimbodyModel model(scene.vehicle, scene.simulation.integrator, scene.simulation.accuracy);
  model.initialize(scene.x0);
  controller.reset();

  RunResult r;
  const double dt = scene.simulation.dt;
  const long N = scene.simulation.samples() - 1;
  r.trajectory.reserve(N + 1);
  std::array<long, 4> clipped{};
  size_t next_observe = 0;
  double t_now = 0;
  std::unique_ptr<Watchdog> watchdog;
  if (on_hang) {
    watchdog = std::make_unique<Watchdog>(scene.controller.time_limit, [&] {
      // The run's thread is stuck inside the plugin, so r is not changing under us.
      RunResult so_far = r;
      so_far.status = "controller_error";
      std::ostringstream msg;
      msg << "controller update() did not return within controller.time_limit = "
          << scene.controller.time_limit << " s at t = " << t_now << " s";
      so_far.message = msg.str();
      so_far.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      on_hang(so_far, so_far.message);
    });
  }

  for (long i = 0; i <= N; ++i) {
    const double t = i * dt;
    Sample s{t, model.state(), model.R_1in0(), {}};
    if (const std::string d = divergence(s.x, t, scene.limits); !d.empty()) {
      r.status = "diverged";
      r.message = d;
      break;
    }
    if (const int sig = interrupt_signal()) {
      r.status = "interrupted";
      r.signal = sig;
      r.message = "interrupted by signal " + std::to_string(sig) + " at t = " + std::to_string(t) + " s";
      break;
    }
    try {
      t_now = t;
      if (watchdog) watchdog->arm();
      const Eigen::Vector4d ubar = controller.update(t, s.x);
      if (watchdog) watchdog->disarm();
      s.input = mixer.bound(ubar);
    } catch (const ControllerError& e) {
      if (watchdog) watchdog->disarm();
      r.status = "controller_error";
      r.message = e.what();
      break;
    }
    for (int k = 0; k < 4; ++k) clipped[k] += s.input.clipped[k];
    model.hold(s.input.sigma);
    r.trajectory.push_back(s);
    if (observer) observer->on_sample(s);
    if (i == N) break;
    const double t_next = (i + 1) * dt;
    // Frames and other observations inside this period see the same held input; they peek at a copy
    // of the state, so the run's own integration is the same with or without them.
    while (next_observe < observe_times.size() && observe_times[next_observe] < t_next - 1e-12) {
      const double to = observe_times[next_observe++];
      const SimbodyModel::Snapshot snap = model.peek(to > t + 1e-12 ? to : t);
      if (observer) observer->on_observe(to, snap.x, s.input.sigma, snap.decorations);
    }
    try {
      model.advance_to(t_next);
    } catch (const std::exception& e) {
      // Simbody gave up (for example a state so violent no step meets the accuracy): stop here.
      r.status = "diverged";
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
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace hummingbird
