// The thread pool of a sweep: workers take the next index from an atomic counter, so the split of
// flights over threads never changes what a flight computes.
#include "sweep/runner.h"

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "flight/stop.h"
#include "host/plugin_fault.h"

namespace hummingbird {

FlightRecord flight_record(const Sweep& sweep, const FlightScenes& f, const RunResult& r,
                           const FlightMetrics& metrics) {
  FlightRecord rec;
  rec.index = f.index;
  rec.controller = f.controller;
  rec.values = f.values;
  rec.status = to_string(r.outcome);
  rec.message = r.message;
  rec.flown = true;
  rec.metrics = metrics;
  rec.verdict = flight_verdict(rec.status, rec.metrics, sweep.success);
  return rec;
}

FlightRecord flight_record(const Sweep& sweep, const FlightScenes& f, const RunResult& r) {
  return flight_record(sweep, f, r, flight_metrics(r, sweep.success, f.nominal.vehicle.g));
}

namespace {

// A flight's observers: its metrics, then the caller's (when it made one).
class FlightObservers : public RunObserver {
 public:
  FlightObservers(MetricsTracker* metrics, RunObserver* caller) : metrics_(metrics), caller_(caller) {}
  void on_sample(const Sample& s) override {
    metrics_->on_sample(s);
    if (caller_) caller_->on_sample(s);
  }

 private:
  MetricsTracker* metrics_;
  RunObserver* caller_;
};

}  // namespace

namespace {

// The workers' shared state; each worker thread runs work().
class Pool {
 public:
  Pool(const Sweep& sweep, const std::vector<const ControllerPlugin*>& plugins, const std::vector<long>& indices,
       const RunnerOptions& options)
      : sweep_(sweep), plugins_(plugins), indices_(indices), options_(options) {}
  void work();
  long done() const { return done_; }

 private:
  bool stopping() const {
    return stop_signal() || (options_.halt && *options_.halt) || (options_.stop && *options_.stop);
  }
  bool take(long* index);
  FlightRecord rejected_record(long index) const;
  void reject(FlightRecord record, const std::string& why);
  std::unique_ptr<ControllerPlugin::Instance> create(const FlightScenes& f);
  void fly(const FlightScenes& f, FlightRecord& crashed);
  void one(long index);

  const Sweep& sweep_;
  const std::vector<const ControllerPlugin*>& plugins_;
  const std::vector<long>& indices_;
  const RunnerOptions& options_;
  std::atomic<size_t> next_{0};
  std::atomic<long> done_{0};
  std::mutex create_mutex_;
};

// The next flight to fly: from options.next, else the next of indices; false when there is none.
bool Pool::take(long* index) {
  if (options_.next) return options_.next(index);
  const size_t k = next_.fetch_add(1);
  if (k >= indices_.size()) return false;
  *index = indices_[k];
  return true;
}

FlightRecord Pool::rejected_record(long index) const {
  FlightRecord rejected;
  rejected.index = index;
  rejected.controller = static_cast<int>(index / sweep_.points());
  rejected.values = sweep_.values(index % sweep_.points());
  rejected.status = "rejected";
  rejected.verdict = flight_verdict(rejected.status, rejected.metrics, sweep_.success);
  return rejected;
}

void Pool::reject(FlightRecord record, const std::string& why) {
  record.message = why;
  options_.on_done(record, nullptr, nullptr, nullptr);
  ++done_;
}

// The flight's controller, its create() held to controller.time_limit and ended by a stop request, as
// update() is. Throws PluginLoadError when the plugin refuses the flight's config.
std::unique_ptr<ControllerPlugin::Instance> Pool::create(const FlightScenes& f) {
  std::lock_guard<std::mutex> lock(create_mutex_);
  ControllerWatchdog watchdog(
      f.nominal.controller.time_limit,
      [&](const std::string& message, int signal) {
        RunResult so_far;
        so_far.outcome = signal ? Outcome::kInterrupted : Outcome::kControllerError;
        so_far.signal = signal;
        so_far.message = message;
        options_.on_hung(flight_record(sweep_, f, so_far), f, so_far, signal, nullptr);
      },
      "create()");
  watchdog.arm(0);
  auto controller =
      plugins_[f.controller]->create(f.nominal.vehicle, f.nominal.controller.config_json,
                                     f.nominal.simulation.dt, start_reference(f.nominal));
  watchdog.disarm();
  return controller;
}

// One flight flown; crashed is the row a plugin that ends the process leaves.
void Pool::fly(const FlightScenes& f, FlightRecord& crashed) {
  std::unique_ptr<ControllerPlugin::Instance> controller;
  try {
    controller = create(f);
  } catch (const PluginLoadError& e) {
    reject(rejected_record(f.index), e.what());
    return;
  }
  // Only the metrics are kept of the samples (and what the caller's observer takes).
  MetricsTracker metrics(sweep_.success, f.nominal.vehicle.g);
  const std::unique_ptr<RunObserver> caller = options_.observer ? options_.observer(f) : nullptr;
  FlightObservers observers(&metrics, caller.get());
  FlightOptions flight;
  flight.observer = &observers;
  flight.keep_trajectory = false;
  // The flight's thread is stuck inside the controller (or ending): the observers are not changing.
  flight.on_stuck = [&](const RunResult& so_far) {
    if (ended_the_process(so_far.message)) {  // The same row as the journal's: not flown.
      crashed.message = so_far.message;
      options_.on_hung(crashed, f, so_far, 0, caller.get());
    }
    options_.on_hung(flight_record(sweep_, f, so_far, metrics.metrics(so_far)), f, so_far, so_far.signal,
                     caller.get());
  };
  // The mixer onboard is the nominal vehicle's, as the controller is: the error is all the plant's.
  flight.onboard = &f.nominal.vehicle;
  flight.stop = options_.stop;  // The caller's stop flag ends a running flight too.
  const RunResult r = simulate(f.plant, *controller, flight);
  if (r.outcome == Outcome::kInterrupted) return;  // Not done: --resume flies it again.
  options_.on_done(flight_record(sweep_, f, r, metrics.metrics(r)), &f, &r, caller.get());
  ++done_;
}

void Pool::one(long index) {
  const FlightRecord rejected = rejected_record(index);
  FlightScenes f;
  try {
    f = make_flight(sweep_, index);
  } catch (const InputError& e) {
    reject(rejected, e.what());
    return;
  }
  // Declared before the controller, so its destroy() is watched too.
  FlightRecord crashed = rejected;
  crashed.status = to_string(Outcome::kControllerError);
  crashed.verdict = flight_verdict(crashed.status, crashed.metrics, sweep_.success);
  const auto ended = [&](const PluginFault& fault) {
    RunResult so_far;
    so_far.outcome = Outcome::kControllerError;
    so_far.message = fault.what();
    crashed.message = so_far.message;
    options_.on_hung(crashed, f, so_far, 0, nullptr);
  };
  const PluginFaultScope fault_scope(options_.fault_fd, options_.fault_row ? options_.fault_row(crashed) : "",
                                     ended, "flight " + std::to_string(index));
  fly(f, crashed);
}

void Pool::work() {
  long index = 0;
  while (!stopping() && take(&index)) one(index);
}

}  // namespace

RunnerSummary run_flights(const Sweep& sweep, const std::vector<const ControllerPlugin*>& plugins,
                          const std::vector<long>& indices, const RunnerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // One watching thread for every flight's watchdogs, kept from the first flight to the last.
  const ControllerWatchdog::KeepWatching keep;
  Pool pool(sweep, plugins, indices, options);
  const int jobs = options.next ? std::max(1, options.jobs)
                                : std::max(1, std::min<int>(options.jobs,
                                                            static_cast<int>(std::max<size_t>(indices.size(), 1))));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back([&pool] { pool.work(); });
  pool.work();
  for (auto& t : threads) t.join();
  RunnerSummary s;
  s.done = pool.done();
  s.signal = stop_signal();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace hummingbird
