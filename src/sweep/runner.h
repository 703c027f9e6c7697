// The sweep's runner: the flights of a sweep on a pool of threads. Each flight is a pure function of
// (sweep, index): its scenes come from make_flight(), its controller instance is created (serialized:
// some plugins call LAPACK/SLICOT, which is not known to be reentrant) from the NOMINAL scene, and it
// flies the PLANT scene through simulate(). Results are handed back per index, in whatever order the
// flights end; the caller orders them. Writes no files.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "flight/flight.h"
#include "host/plugin_host.h"
#include "sweep/sweep.h"

namespace hummingbird {

struct FlightRecord {
  long index = 0;
  int controller = 0;
  std::vector<double> values;
  // to_string(Outcome) of the flight, or "rejected" when the scene schema or the plugin's create()
  // refused this flight's values (e.g. a random mass below 0).
  std::string status;
  std::string message;
  std::string verdict;  // flight_verdict() of status and metrics (sweep.h).
  bool flown = false;   // metrics hold what was flown.
  FlightMetrics metrics;
};

struct RunnerOptions {
  int jobs = 1;
  // When set and true, no new flight is taken (the running ones end normally and are reported).
  const std::atomic<bool>* halt = nullptr;
  // A caller's stop flag: as halt, and a running flight ends at its next sample (it is not done:
  // --resume flies it again).
  const std::atomic<bool>* stop = nullptr;
  // When set, the flights come from here instead of `indices`: the next index, or false when there
  // are no more (it may wait for one). Called on the worker threads, concurrently.
  std::function<bool(long* index)> next;
  // When set, made for each flight before it flies (on its worker thread): an observer that sees
  // every sample besides the flight's metrics, handed back to on_done and on_hung (the caller's
  // record of a flight it may keep; a flight keeps no trajectory). May return null.
  std::function<std::unique_ptr<RunObserver>(const FlightScenes&)> observer;
  // Called on the worker threads, concurrently, once per finished flight (not for one interrupted by
  // a stop request: it is not done). scenes and result are null for a rejected flight; observer is
  // the flight's own (null when none was made).
  std::function<void(const FlightRecord&, const FlightScenes* scenes, const RunResult* result,
                     RunObserver* observer)>
      on_done;
  // Called on a watchdog thread when a controller call hangs (past controller.time_limit: status
  // controller_error; or not returning within kStopGrace after a stop request: signal != 0). The
  // stuck thread cannot be given back, so this must end the process (after writing what is done).
  std::function<void(const FlightRecord&, const FlightScenes& scenes, const RunResult& so_far, int signal,
                     RunObserver* observer)>
      on_hung;
  // A plugin that ends the process during a flight (host/plugin_fault.h): before anything else,
  // fault_row(the flight's record as controller_error, not flown) is written to fault_fd with one
  // write(2) (both set at the flight's start, so nothing is allocated then; a journal of the
  // sweep). Then on_hung gets the same record (signal 0) on the flight's thread, best effort.
  std::function<std::string(const FlightRecord&)> fault_row;
  int fault_fd = -1;
};

struct RunnerSummary {
  long done = 0;   // Flights handed to on_done.
  int signal = 0;  // The stop request that ended the sweep early, if any.
  double wall_s = 0;
};

// plugins[c] flies controller c of the sweep. Runs the flights in `indices` (each once), or those
// options.next hands out; stops taking
// new flights after a stop request (flight/stop.h) or a halt, and lets the running ones end.
RunnerSummary run_flights(const Sweep& sweep, const std::vector<const ControllerPlugin*>& plugins,
                          const std::vector<long>& indices, const RunnerOptions& options);

// The record of a flown flight, with its metrics (a MetricsTracker's); without them from
// r.trajectory (flight_metrics).
FlightRecord flight_record(const Sweep& sweep, const FlightScenes& f, const RunResult& r,
                           const FlightMetrics& metrics);
FlightRecord flight_record(const Sweep& sweep, const FlightScenes& f, const RunResult& r);

}  // namespace hummingbird
