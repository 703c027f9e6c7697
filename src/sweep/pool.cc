// This process's thread pool of flights (the runner, runner.h) and what a finished flight becomes: its
// row (journaled on rank 0, in the outbox on another rank) and, when kept, its flights/<index>/. A
// controller call that hangs ends the sweep here with every finished flight: its thread cannot be
// given back, so the watchdog's thread waits for ever and run_sweep's caller ends the process.
#include <unistd.h>

#include "flight/stop.h"
#include "host/plugin_fault.h"
#include "sweep/job.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

// Where flights/<index>/ is made: rank 0's staging folder, another rank's scratch folder.
fs::path kept_flights_dir(const SweepJob& job) {
  return job.root ? fs::path(job.folder->staging()) / "flights" : fs::path(job.scratch);
}

bool keeps(const SweepJob& job, const Row& row) {
  return job.req.keep == "all" || (job.req.keep == "failures" && row.failure());
}

// Mutex held: flights/<index>/ of a kept flight, on rank 0 in the staging folder, on another rank in
// its scratch folder and then its outbox. A record that cannot be written whole is not left half there.
void keep_flight(SweepJob& job, const FlightRecord& rec, const FlightScenes& f, const RunResult& r,
                 FlightTape* tape) {
  const std::string name = std::to_string(rec.index);
  const fs::path flights = kept_flights_dir(job);
  const fs::path dir = flights / name;
  try {
    std::error_code ec;
    if (job.root && !job.flights_dir) fs::create_directory(flights, ec);
    job.flights_dir = true;
    if (!job.root && job.scratch.empty()) throw OutputError("cannot make a scratch folder for kept flights");
    write_flight_record(dir, f, job.name_of(rec.controller), r, job.flight_provenance[rec.controller], tape);
    if (!job.root)
      for (const char* file : {"state.csv", "summary.json"})
        job.outbox_files.push_back(name + "\n" + file + "\n" + read_whole(dir / file));
  } catch (const OutputError& e) {  // The sweep fails.
    if (job.output_error.empty())
      job.output_error = job.root ? job.folder->display(e.what())
                                  : "rank " + std::to_string(job.cluster.rank()) + ": " + e.what();
  }
  std::error_code ec;
  if (!job.root || !job.output_error.empty()) fs::remove_all(dir, ec);
}

// Mutex held: a finished flight of this rank; tape: its samples (pool's observer), when it may be kept.
void record(SweepJob& job, const FlightRecord& rec, const FlightScenes* f, const RunResult* r,
            RunObserver* tape) {
  Row row = make_row(rec, job.row_names[rec.controller], job.sweep.tracks);
  if (f && r && keeps(job, row) && make_room(job, rec.index, kept_flights_dir(job)))
    keep_flight(job, rec, *f, *r, static_cast<FlightTape*>(tape));
  if (job.root) {
    add_row(job, rec.index, std::move(row));
  } else {
    job.outbox_rows += row.text;
    ++job.finished;
  }
}

// In a supervised child (supervisor.cc), a plugin ended the process (the fault handler's last
// words): the row is journaled already; the child says so, to the user and to its parent, which flies
// the flights left. A worker process's end, on the flight's thread.
[[noreturn]] void child_fault(SweepJob& job, const FlightRecord& rec, const RunResult& so_far) {
  const std::string message = "flight " + std::to_string(rec.index) + ": controller '" +
                              job.name_of(rec.controller) + "' " + so_far.message +
                              "; recorded as controller_error";
  const std::string line = "hummingbird sweep: " + message + ", the flights left are flown on\n";
  if (::write(STDERR_FILENO, line.data(), line.size()) < 0) {
  }
  job.note.fault(message);
  ::_exit(kPluginFaultExit);
}

// A controller call that hangs, or a plugin that ended the process: the first one's message for the
// main thread, which ends the sweep; this thread never returns.
[[noreturn]] void hung(SweepJob& job, const FlightRecord& rec, const FlightScenes& f, const RunResult& so_far,
                       int signal, RunObserver* tape) {
  if (!signal && job.note.fd >= 0 && ended_the_process(so_far.message)) child_fault(job, rec, so_far);
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    std::string message = "flight " + std::to_string(rec.index) + ": ";
    if (signal) {
      message += so_far.message;
    } else if (ended_the_process(so_far.message)) {
      record(job, rec, &f, &so_far, tape);
      message +=
          "controller '" + job.name_of(rec.controller) + "' " + so_far.message +
          "; recorded as controller_error and the sweep stops here: --resume flies the remaining flights";
    } else {
      record(job, rec, &f, &so_far, tape);
      message +=
          "controller '" + job.name_of(rec.controller) + "': " + so_far.message +
          "; the sweep stops here (the stuck call cannot be ended): --resume flies the remaining flights";
    }
    if (job.stuck.empty()) {
      job.stuck = message;
      job.stuck_signal = signal;
    }
    job.wake.notify_one();
  }
  for (;;) ::pause();  // The main thread writes what is done; the caller ends the process.
}

// Another rank: the next of the flights rank 0 handed to it (it may wait for more).
bool next_handed_out(SweepJob& job, long* index) {
  std::unique_lock<std::mutex> lock(job.work_mutex);
  for (;;) {
    if (!job.work.empty()) {
      *index = job.work.front();
      job.work.pop_front();
      return true;
    }
    if (job.work_exhausted || stop_signal() || job.halt) return false;
    job.work_cv.wait_for(lock, std::chrono::milliseconds(20));
  }
}

}  // namespace

void add_row(SweepJob& job, long index, Row row) {
  if (job.journal) {
    try {
      job.journal->write_row(row.text.data(), row.text.size());
      ++job.journaled;
    } catch (const OutputError& e) {  // results.csv is still written at the end, if it can be.
      job.warnings.push_back(job.folder->display(e.what()) + "; finished flights are no longer journaled");
      job.journal.reset();
    }
  }
  job.failures += row.failure();
  ++job.finished;
  job.rows[index] = std::move(row);
  const long done = static_cast<long>(job.rows.size()), total = job.sweep.flights();
  if (job.cb.progress) job.cb.progress(done, total);
  if (job.cb.progress_detail) {
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
    job.cb.progress_detail(
        {job.sweep.name, done, total, job.failures, job.finished, static_cast<long>(job.todo.size()), wall});
  }
}

void set_up_pool(SweepJob& job) {
  RunnerOptions& opts = job.opts;
  opts.jobs = job.jobs;
  opts.halt = &job.halt;
  opts.stop = job.cb.stop;
  if (job.root)
    opts.next = [&job](long* index) {
      if (job.caller_stopped()) return false;
      const size_t k = job.cursor.fetch_add(1);
      if (k >= job.todo.size()) return false;
      *index = job.todo[k];
      return true;
    };
  else
    opts.next = [&job](long* index) { return next_handed_out(job, index); };
  // A flight that may be kept tapes its samples beside the folder its record would go to: whether it
  // is kept is known only at its end, and it keeps no trajectory in memory. Every observer made here
  // is a FlightTape.
  if (job.req.keep != "none")
    opts.observer = [&job](const FlightScenes& f) -> std::unique_ptr<RunObserver> {
      return std::make_unique<FlightTape>(job.root ? job.folder->staging() : job.scratch, f.plant);
    };
  opts.on_done = [&job](const FlightRecord& rec, const FlightScenes* f, const RunResult* r,
                        RunObserver* tape) {
    std::lock_guard<std::mutex> lock(job.mutex);
    record(job, rec, f, r, tape);
    job.wake.notify_one();
  };
  opts.on_hung = [&job](const FlightRecord& rec, const FlightScenes& f, const RunResult& so_far, int signal,
                        RunObserver* tape) { hung(job, rec, f, so_far, signal, tape); };
  // A plugin that ends the process: its flight's row goes into the journal first (a dup of the
  // journal's descriptor, so it stays valid even if the journal is closed after an error).
  opts.fault_fd = job.root && job.journal ? ::dup(job.journal->fd()) : -1;
  opts.fault_row = [&job](const FlightRecord& rec) {
    return make_row(rec, job.row_names[rec.controller], job.sweep.tracks).text;
  };
}

void start_pool(SweepJob& job) {
  std::vector<const ControllerPlugin*> raw;
  for (const auto& p : job.plugins) raw.push_back(p.get());
  job.pool = std::thread([&job, raw] {
    RunnerSummary summary = run_flights(job.sweep, raw, {}, job.opts);
    std::lock_guard<std::mutex> lock(job.mutex);
    job.summary = summary;
    job.flying = false;
    job.wake.notify_one();
  });
}

}  // namespace hummingbird
