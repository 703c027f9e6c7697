// A whole sweep as one library call, for the CLI and for every other front end: run_sweep() reads the
// sweep file, loads each controller plugin once, checks everything that can be bad input before the
// first flight (then it throws and writes nothing), flies the flights (a thread pool; under mpirun the
// ranks share them, see dispatcher.h and outbox.h) and writes results.csv, sweep.json and flights/
// into an output folder that is put in place whole at the end. It prints nothing, never exits and
// installs no signal handler: what it has to say goes to the callbacks, how it ended is the report.
#pragma once

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hummingbird {

struct SweepRequest {
  std::string sweep;              // The sweep file (already resolved to the installed copy if wanted).
  int jobs = 0;                   // Threads of flights; 0: usable_cores() (platform/cores.h).
  std::string out;                // The output folder; default output/<sweep name>.
  bool resume = false;            // Fly only the flights the folder's results (or journals) lack.
  std::string keep = "failures";  // failures | all | none: which flights get flights/<index>/.
  bool force = false;             // Write beside files an earlier sweep did not write.
  std::string plugin_dir;         // Where plugins are looked for first (the CLI: its executable's folder).
  std::string data_dir;           // Installed scenes, for a scene: that is not there; "" for none.
  // --set KEY=VALUE overrides of the base scene (scene/scene_overrides.h); part of the fingerprint a
  // --resume must match, and of sweep.json.
  std::vector<std::string> set;
  bool announce_size = true;      // A note before the flights: how much flights/ may take.
  // Fly in a child process this one watches, so a plugin that ends the process (exit, abort, a fatal
  // signal, SIGKILL) only costs its flight. Forks: only for a caller that ends when run_sweep returns
  // (the CLI), since the child returns from run_sweep too. Never under MPI.
  bool supervise = false;
};

// Where a sweep is, each time a row is added (mutex held: keep it short).
struct SweepProgress {
  std::string name;   // The sweep's.
  long done = 0;      // Rows of results.csv there are (resumed ones included).
  long total = 0;     // Flights of the sweep.
  long failures = 0;  // Of the done rows: not completed, or completed without success.
  long flown = 0;     // Flights flown by this call.
  long to_fly = 0;    // Flights this call set out to fly.
  double wall_s = 0;  // Since the flights began.
};

struct SweepCallbacks {
  std::function<void(long done, long total)> progress;        // After each finished row.
  std::function<void(const SweepProgress&)> progress_detail;  // The same moments, with the counts.
  std::function<void(const std::string&)> warning;  // The CLI prints "hummingbird sweep: warning: " + it.
  std::function<void(const std::string&)> note;     // Every other line: "hummingbird sweep: " + it.
  // When set and true: no new flight is taken; the running ones end, every finished row is kept, and
  // the report says stopped. A stop request to the process (flight/stop.h) does the same.
  const std::atomic<bool>* stop = nullptr;
};

// Bad input of no file of its own: seen by another rank of an MPI launch (what(): "rank N: <its
// message>" on rank 0, "" elsewhere), or a plugin's create() that did not return within
// controller.time_limit (it is left to a thread of its own, with the plugin). Bad input of this
// process otherwise throws InputError (file, key, line: the sweep file, its scene, a plugin, its
// config) or OutputError (the output folder, a --resume that cannot continue).
struct SweepInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SweepReport {
  int exit_status = 0;   // What the command returns: 0, 1 (a failure at the end), 128 + a signal.
  int signal = 0;        // The stop request that ended it early, or 0.
  bool stopped = false;  // Ended early: a signal, the stop flag, a stuck controller or a lost rank.
  std::string message;   // Nothing written (a stop before the first flight): why, else "".
  bool written = false;  // results.csv and sweep.json are in place: the summary below holds.
  std::string status;    // sweep.json's: completed | interrupted | stopped | output_error.
  // The summary line.
  std::string name;   // The sweep's.
  std::string shown;  // The output folder as the user gave it.
  long done = 0, flights = 0, failures = 0, flown = 0;
  double wall_s = 0;
  int jobs = 0, ranks = 1;
  bool flights_dir = false;  // <shown>/flights/ exists.
  bool plots = false;        // <shown>/plots/ was written.
  bool kept_capped = false;  // --keep failures kept only the kMaxKeptFailures of lowest index.
  long kept_cap = 0;
  std::vector<std::string> rows;  // results.csv's rows in index order, each without its '\n'.
  // A controller call is stuck and its thread cannot be given back: the caller must end the process
  // now (std::_Exit(exit_status), after printing); run_sweep left its state to that thread.
  bool must_end_process = false;
  // supervise: this is the watching parent and the child ran the sweep to its end (it said
  // everything), or the parent said why it gave up: return exit_status, say nothing more.
  bool ended_in_child = false;
  // Another rank of an MPI launch: rank 0 writes and says everything.
  bool worker_rank = false;
};

// Throws InputError, OutputError or SweepInputError for bad input (nothing written, the output
// folder as it was). Every other end is in the report.
SweepReport run_sweep(const SweepRequest& request, const SweepCallbacks& callbacks);

}  // namespace hummingbird
