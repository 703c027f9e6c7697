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

FlightRecord flight_record(const Sweep& sweep, const FlightScenes& f, const RunResult& r) {
  FlightRecord rec;
  rec.index = f.index;
  rec.controller = f.controller;
  rec.values = f.values;
  rec.status = to_string(r.outcome);
  rec.message = r.message;
  rec.flown = true;
  rec.metrics = flight_metrics(r, flight_target(f.nominal), sweep.success);
  rec.verdict = flight_verdict(rec.status, rec.metrics, sweep.success);
  return rec;
}

RunnerSummary run_flights(const Sweep& sweep, const std::vector<const ControllerPlugin*>& plugins,
                          const std::vector<long>& indices, const RunnerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::atomic<size_t> next{0};
  std::atomic<long> done{0};
  std::mutex create_mutex;
  const long points = sweep.points();

  const auto worker = [&] {
    while (!stop_signal() && !(options.halt && *options.halt) && !(options.stop && *options.stop)) {
      long index = 0;
      if (options.next) {
        if (!options.next(&index)) break;
      } else {
        const size_t k = next.fetch_add(1);
        if (k >= indices.size()) break;
        index = indices[k];
      }
      FlightRecord rejected;
      rejected.index = index;
      rejected.controller = static_cast<int>(index / points);
      rejected.values = sweep.values(index % points);
      rejected.status = "rejected";
      rejected.verdict = flight_verdict(rejected.status, rejected.metrics, sweep.success);
      FlightScenes f;
      try {
        f = make_flight(sweep, index);
      } catch (const InputError& e) {
        rejected.message = e.what();
        options.on_done(rejected, nullptr, nullptr);
        ++done;
        continue;
      }
      // Declared before the controller, so its destroy() is watched too.
      FlightRecord crashed = rejected;
      crashed.status = to_string(Outcome::kControllerError);
      crashed.verdict = flight_verdict(crashed.status, crashed.metrics, sweep.success);
      const auto ended = [&](const PluginFault& fault) {
        RunResult so_far;
        so_far.outcome = Outcome::kControllerError;
        so_far.message = fault.what();
        crashed.message = so_far.message;
        options.on_hung(crashed, f, so_far, 0);
      };
      const PluginFaultScope fault_scope(options.fault_fd,
                                         options.fault_row ? options.fault_row(crashed) : "", ended,
                                         "flight " + std::to_string(index));
      std::unique_ptr<ControllerPlugin::Instance> controller;
      try {
        std::lock_guard<std::mutex> lock(create_mutex);
        // create() is held to controller.time_limit, and a stop request ends it, as update() is.
        ControllerWatchdog watchdog(
            f.nominal.controller.time_limit,
            [&](const std::string& message, int signal) {
              RunResult so_far;
              so_far.outcome = signal ? Outcome::kInterrupted : Outcome::kControllerError;
              so_far.signal = signal;
              so_far.message = message;
              options.on_hung(flight_record(sweep, f, so_far), f, so_far, signal);
            },
            "create()");
        watchdog.arm(0);
        controller = plugins[f.controller]->create(f.nominal.vehicle, f.nominal.controller.config_json,
                                                   f.nominal.simulation.dt);
        watchdog.disarm();
      } catch (const PluginLoadError& e) {
        rejected.message = e.what();
        options.on_done(rejected, nullptr, nullptr);
        ++done;
        continue;
      }
      const StuckHandler on_stuck = [&](const RunResult& so_far) {
        if (ended_the_process(so_far.message)) {  // The same row as the journal's: not flown.
          crashed.message = so_far.message;
          options.on_hung(crashed, f, so_far, 0);
        }
        options.on_hung(flight_record(sweep, f, so_far), f, so_far, so_far.signal);
      };
      // The mixer onboard is the nominal vehicle's, as the controller is: the error is all the plant's.
      FlightOptions flight;
      flight.on_stuck = on_stuck;
      flight.onboard = &f.nominal.vehicle;
      flight.stop = options.stop;  // The caller's stop flag ends a running flight too.
      const RunResult r = simulate(f.plant, *controller, flight);
      if (r.outcome == Outcome::kInterrupted) continue;  // Not done: --resume flies it again.
      options.on_done(flight_record(sweep, f, r), &f, &r);
      ++done;
    }
  };
  const int jobs = options.next ? std::max(1, options.jobs)
                                 : std::max(1, std::min<int>(options.jobs,
                                                             static_cast<int>(std::max<size_t>(indices.size(), 1))));
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  RunnerSummary s;
  s.done = done;
  s.signal = stop_signal();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace hummingbird
