// run_sweep: the stages of a sweep in order. 1 the input, on every rank (job_input.cc); 2 rank 0's
// output folder and --resume's rows (job_output.cc); 3 the flights: this process's pool (pool.cc),
// maybe in a watched child (supervisor.cc), while the main thread serves the other ranks (rank 0:
// dispatcher.cc; another rank: outbox.cc); 4 on rank 0 the end: how the sweep ended decides
// sweep.json's status and the exit status, and the results are put in place.
#include "sweep/sweep_job.h"

#include <algorithm>

#include "flight/stop.h"
#include "platform/blas_threads.h"
#include "platform/cores.h"
#include "sweep/job.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

// The summary line's numbers, and the rows, of a finished sweep.
void fill_summary(const SweepJob& job, SweepReport& r, const std::string& status, bool written) {
  r.written = written;
  r.status = status;
  r.name = job.sweep.name;
  r.shown = job.shown;
  r.done = static_cast<long>(job.rows.size());
  r.flights = job.sweep.flights();
  r.failures = job.failures;
  r.flown = job.finished;
  r.wall_s = job.wall;
  r.jobs = job.jobs;
  r.ranks = job.ranks;
  std::error_code ec;
  r.flights_dir = job.flights_dir || fs::exists(job.folder->target() + "/flights", ec);
  r.plots = !job.plots_written.empty();
  r.kept_cap = static_cast<long>(kMaxKeptFailures);
  r.kept_capped = job.req.keep == "failures" && job.failures > r.kept_cap;
  for (const auto& [i, row] : job.rows) r.rows.push_back(row.text.substr(0, row.text.size() - 1));
}

// Rank 0, mutex held: "rank(s) N, M did not report ...", or "" when every rank did.
std::string missing_ranks(SweepJob& job) {
  std::string missing;
  for (int r = 1; r < job.ranks; ++r)
    if (!job.reported[r]) missing += (missing.empty() ? "" : ", ") + std::to_string(r);
  if (missing.empty()) return "";
  missing = "rank" + std::string(job.left > 1 ? "s " : " ") + missing +
            " did not report (killed or dead): the flights it had not sent are missing; --resume flies them";
  job.say(missing);
  job.warnings.push_back(missing);
  return missing;
}

// Rank 0, mutex held: a controller call is stuck here or on another rank. Writes what is done; the
// caller must end the process (the stuck thread cannot be joined), so the job is left to it.
SweepReport end_stuck(std::unique_ptr<SweepJob> owned) {
  SweepJob& job = *owned.release();
  const std::string message = !job.stuck.empty() ? job.stuck : job.remote_failure;
  job.say(message);
  const int signal = !job.stuck.empty() ? job.stuck_signal : 0;
  const std::string status = signal ? "interrupted" : "stopped";
  SweepReport report;
  fill_summary(job, report, status, finish(job, status, message));
  report.exit_status = signal ? 128 + signal : kSweepRunFailed;
  report.signal = signal;
  report.stopped = report.must_end_process = true;
  job.note.send();
  return report;
}

// Rank 0, mutex held, the pool joined: how the sweep ended.
SweepReport end_sweep(SweepJob& job, const std::string& missing) {
  if (job.output_error.empty() && !job.remote_failure.empty()) job.output_error = job.remote_failure;
  const int signal = stop_signal() ? stop_signal() : job.summary.signal;
  const long flights = job.sweep.flights();
  const bool cut = job.caller_stopped() && static_cast<long>(job.rows.size()) < flights;
  SweepReport report;
  if (signal || cut || !missing.empty()) {
    const std::string after = "after " + std::to_string(job.rows.size()) + " of " + std::to_string(flights) +
                              " flights; --resume flies the rest";
    const std::string message = signal ? stop_message(signal, after) : cut ? "stopped " + after : missing;
    if (signal || cut) job.say(message);
    fill_summary(job, report, "interrupted", finish(job, "interrupted", message));
    report.exit_status = signal && report.written ? 128 + signal : kSweepRunFailed;
    report.signal = signal;
    report.stopped = true;
  } else if (!job.output_error.empty()) {
    job.say(job.output_error);
    fill_summary(job, report, "output_error", finish(job, "output_error", job.output_error));
    report.exit_status = kSweepRunFailed;
  } else {
    fill_summary(job, report, "completed", finish(job, "completed", ""));
    report.exit_status = !report.written || !job.plugin_faults.empty()
                             ? kSweepRunFailed  // A plugin ended it.
                         : job.plot_signal ? 128 + job.plot_signal
                                           : 0;
  }
  return report;
}

// Stage 3 and 4: the flights, and the end.
SweepReport fly(std::unique_ptr<SweepJob> owned) {
  SweepJob& job = *owned;
  for (const auto& [i, r] : job.rows) job.failures += r.failure();
  job.start = std::chrono::steady_clock::now();
  job.jobs = job.req.jobs > 0 ? job.req.jobs : usable_cores();
  if (job.root) salvage_kept(job);
  make_scratch(job);
  set_up_pool(job);
  if (auto ended = supervise_flights(job)) return *ended;
  start_pool(job);
  // In the process that draws them (after any fork), once the flights fly: spawning is then off
  // the one-core start-up.
  if (job.root) start_map_gnuplots(job);
  if (!job.root) {
    SweepReport report = serve_rank(job);
    if (report.must_end_process) owned.release();  // Left to the stuck thread.
    return report;
  }
  dispatch(job);
  std::unique_lock<std::mutex> lock(job.mutex);
  const std::string missing = missing_ranks(job);
  if (!job.stuck.empty() || job.remote_stuck) {
    lock.release();  // Held for ever: the stuck threads must not touch the job again.
    return end_stuck(std::move(owned));
  }
  lock.unlock();
  job.pool.join();
  lock.lock();
  return end_sweep(job, missing);
}

}  // namespace

SweepReport run_sweep(const SweepRequest& request, const SweepCallbacks& callbacks) {
  // Flights on --jobs threads, BLAS on none of its own (a no-op in the CLI, whose BLAS started with one).
  const SingleThreadedBlas one_blas_thread;
  auto job = std::make_unique<SweepJob>(request, callbacks);
  if (auto stopped = check_input(*job)) return *stopped;
  if (auto stopped = open_output(*job)) return *stopped;
  return fly(std::move(job));
}

}  // namespace hummingbird
