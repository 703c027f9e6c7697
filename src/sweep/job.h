// Inside run_sweep (sweep_job.h): the state one sweep's units share, and the units themselves, each in
// its own file: job_input.cc (bad input, provenance, the ranks' agreement), job_output.cc (the output
// folder, --resume, the journal, results.csv and sweep.json at the end), pool.cc (this process's thread
// pool and what it does with a finished flight), dispatcher.cc (rank 0's messages), outbox.cc (another
// rank's), supervisor.cc (the flights in a watched child process). Not for use outside src/sweep/.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cluster/cluster.h"
#include "figures/gnuplot.h"
#include "output/output_folder.h"
#include "platform/supervise.h"
#include "provenance/provenance.h"
#include "sweep/results.h"
#include "sweep/runner.h"
#include "sweep/sweep.h"
#include "sweep/sweep_job.h"

namespace hummingbird {

// The exit statuses the report carries (the CLI's kExitRunFailed, kExitBadInput).
constexpr int kSweepRunFailed = 1;
constexpr int kSweepBadInput = 2;

// What the ranks say to each other (MPI tags): dispatcher.cc on rank 0, outbox.cc on the others.
enum Tag : int {
  kRowsTag = 1,  // rank -> 0: finished rows of results.csv, each ending in '\n'.
  kFileTag = 2,  // rank -> 0: "<index>\n<name>\n<bytes>", one file of flights/<index>/.
  kDoneTag = 3,  // rank -> 0: "<signal>\n<kind>\n<message>": the rank has sent everything and is leaving.
  kStopTag = 4,  // 0 -> rank: stop taking flights (a stop request, or a stuck controller elsewhere).
  kWantTag = 5,  // rank -> 0: "<n>": n more flights, please.
  kWorkTag = 6,  // 0 -> rank: the indices handed out, one per line; none: there are no more.
};

struct SweepJob {
  SweepJob(const SweepRequest& r, const SweepCallbacks& c)
      : req(r), cb(c), cluster(Cluster::init()), root(cluster.rank() == 0), ranks(cluster.size()) {}
  // Copies: a stuck controller's thread may outlive run_sweep's caller's objects.
  const SweepRequest req;
  const SweepCallbacks cb;
  Cluster& cluster;
  const bool root;
  const int ranks;

  // The input, the same on every rank.
  Sweep sweep;
  std::vector<std::unique_ptr<ControllerPlugin>> plugins;
  std::vector<std::string> row_names;  // Each controller's name as results.csv gives it.
  Provenance provenance;
  std::vector<nlohmann::json> flight_provenance;  // flights/<i>/summary.json's, per controller.

  // Rank 0's output.
  std::unique_ptr<OutputFolder> folder;
  std::unique_ptr<ReservedFile> sweep_json;
  std::string shown, header;
  std::map<long, Row> rows;  // The finished rows, resumed ones first.
  long resumed = 0;
  std::vector<long> todo;            // The flights left to fly, in index order.
  std::unique_ptr<RowFile> journal;  // Every finished row as it comes, for a --resume after a kill.
  long journaled = 0;                // Rows written to it.
  KeptFailures kept;                 // --keep failures: which of them have a folder.
  bool flights_dir = false;
  std::vector<std::string> warnings;       // sweep.json's, said at the end.
  std::vector<std::string> plugin_faults;  // The flights whose plugin ended the (child) process.
  int plot_signal = 0;                     // A stop request ended gnuplot (the flights are all written).
  std::vector<std::string> plots_written;
  std::vector<StartedGnuplot> map_gnuplots;  // Started as the flights begin (start_map_gnuplots).

  // The flights. mutex guards rows, the counters, flights/, the outbox and the progress callbacks.
  std::mutex mutex;
  long failures = 0, finished = 0;
  std::chrono::steady_clock::time_point start;
  double wall = 0;  // From start to the end's sweep.json.
  int jobs = 1;
  std::string output_error;       // The first flights/ record that could not be written (a full disk).
  std::atomic<size_t> cursor{0};  // Rank 0: the next of todo to hand out.
  std::atomic<bool> halt{false};  // Take no new flights (the stop flag, another rank's stuck controller).
  // A stuck controller call (its thread cannot be given back): the first one's message, and whether
  // a stop request caused it.
  std::string stuck;
  int stuck_signal = 0;
  std::condition_variable wake;  // The main thread: a flight ended, the pool ended, or one is stuck.
  bool flying = true;
  DoneNote note;  // A supervised child's word to its parent (supervisor.cc).
  RunnerOptions opts;
  RunnerSummary summary;
  std::thread pool;

  // Another rank: the flights rank 0 handed out, and what is not sent yet (outbox.cc).
  std::mutex work_mutex;
  std::condition_variable work_cv;
  std::deque<long> work;
  bool work_exhausted = false, work_asked = false;
  std::string scratch;  // Its flights/<index>/ until they are sent.
  std::string outbox_rows;
  std::vector<std::string> outbox_files;

  // Rank 0's view of the other ranks (dispatcher.cc).
  std::vector<char> reported;
  int left = 0;
  std::string remote_failure;  // A rank's output error or stuck controller, as it said it.
  bool remote_stuck = false;

  bool caller_stopped() const { return cb.stop && cb.stop->load(); }
  void warn(const std::string& w) const {
    if (cb.warning) cb.warning(w);
  }
  void say(const std::string& line) const {
    if (cb.note) cb.note(line);
  }
  const std::string& name_of(int controller) const { return plugins[controller]->name(); }
};

// job_input.cc: reads and checks the input on every rank (throws bad input, returns a stop before
// the first flight as a report with status and message), then the provenance every rank must share.
std::optional<SweepReport> check_input(SweepJob& job);
// Collective: rank 0's verdict of every rank's (code, message); code 0 goes on. Bad input throws
// (this rank's own `error` when rank 0 decides on it), a stop is a report.
std::optional<SweepReport> agreed(SweepJob& job, int code, const std::string& message,
                                  std::exception_ptr error);
// job_output.cc: rank 0 opens the output folder and takes the finished rows of --resume; every rank
// then knows the flights left (std::nullopt) or the stop that ended it.
std::optional<SweepReport> open_output(SweepJob& job);
// Rank 0, mutex held: writes results.csv, the maps and sweep.json and puts the folder in place;
// false (said, journal kept) when it cannot.
bool finish(SweepJob& job, const std::string& status, const std::string& message);
// Rank 0, as the flights begin: the gnuplots that will draw the maps, started now so that their
// start-up is not at the end (none when the sweep draws no maps).
void start_map_gnuplots(SweepJob& job);
// Rank 0: the folders kept by --resume count against the cap; the note of what flights/ may take.
void salvage_kept(SweepJob& job);
// Rank 0, mutex held: whether flight `index` (to keep) gets its folder; removes one it pushes out.
bool make_room(SweepJob& job, long index, const std::filesystem::path& flights);
// pool.cc: the pool's options (where flights come from, what a finished or stuck one does) and its
// thread; a finished row of rank 0 (mutex held).
void set_up_pool(SweepJob& job);
void start_pool(SweepJob& job);
void add_row(SweepJob& job, long index, Row row);
// supervisor.cc: with request.supervise, returns in the child that flies (or when none can be made);
// in the watching parent, returns the report of how the child ended.
std::optional<SweepReport> supervise_flights(SweepJob& job);
// dispatcher.cc: rank 0's main thread until every rank reported (or the wait after a stop is over).
void dispatch(SweepJob& job);
// outbox.cc: the scratch folders of dead ranks removed (every rank), this one's made (another rank).
void make_scratch(SweepJob& job);
// outbox.cc: another rank's main thread until it has sent everything; its report.
SweepReport serve_rank(SweepJob& job);

}  // namespace hummingbird
