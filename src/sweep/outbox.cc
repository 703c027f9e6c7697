// A worker rank's outbox (a rank other than 0 of an MPI launch): its main thread asks rank 0 for
// flights (twice its threads' worth in hand), hands them to its pool, and sends rank 0 its finished
// rows (in batches, at least every 200 ms) and the files of its kept flights (from a scratch folder of
// its own). A stop from rank 0 ends its taking; when its pool is over it says how it ended and goes.
#include <cstdlib>
#include <sstream>

#include "flight/stop.h"
#include "sweep/job.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

// The messages from rank 0: a stop, or flights handed out.
void take_messages(SweepJob& job) {
  int from = 0, tag = 0;
  std::string bytes;
  while (job.cluster.poll(&from, &tag, &bytes)) {
    if (tag == kStopTag) {
      const int signal = std::atoi(bytes.c_str());
      if (signal) request_stop(signal);
      job.halt = true;
    } else if (tag == kWorkTag) {
      std::lock_guard<std::mutex> wl(job.work_mutex);
      std::istringstream in(bytes);
      long count = 0;
      for (long i; in >> i; ++count) job.work.push_back(i);
      if (count == 0) job.work_exhausted = true;
      job.work_asked = false;
      job.work_cv.notify_all();
    }
  }
}

// Mutex held (released while sending): asks for more flights, to keep twice its threads' in hand.
void ask_for_work(SweepJob& job, std::unique_lock<std::mutex>& lock) {
  std::unique_lock<std::mutex> wl(job.work_mutex);
  const long want = 2L * job.jobs - static_cast<long>(job.work.size());
  if (!job.work_asked && !job.work_exhausted && want > 0 && !job.halt && !stop_signal()) {
    job.work_asked = true;
    wl.unlock();
    lock.unlock();
    job.cluster.send(0, kWantTag, std::to_string(want));
    lock.lock();
  }
}

// Mutex held (released while sending): the rows and files not sent yet.
void send_outbox(SweepJob& job, std::unique_lock<std::mutex>& lock) {
  std::string rows_out = std::move(job.outbox_rows);
  std::vector<std::string> files_out = std::move(job.outbox_files);
  job.outbox_rows.clear();
  job.outbox_files.clear();
  lock.unlock();  // Sending may wait for rank 0; the flights go on meanwhile.
  if (!rows_out.empty()) job.cluster.send(0, kRowsTag, rows_out);
  for (const std::string& f : files_out) job.cluster.send(0, kFileTag, f);
  lock.lock();
}

// Mutex held (released): the rank has sent everything; says how it ended and goes.
SweepReport leave(SweepJob& job, std::unique_lock<std::mutex>& lock) {
  const std::string kind = !job.stuck.empty() ? "stuck" : !job.output_error.empty() ? "output_error" : "ok";
  const std::string message =
      !job.stuck.empty() ? "rank " + std::to_string(job.cluster.rank()) + ": " + job.stuck : job.output_error;
  job.cluster.send(0, kDoneTag, std::to_string(stop_signal()) + "\n" + kind + "\n" + message);
  const bool stuck_here = !job.stuck.empty();
  lock.unlock();
  std::error_code ec;
  if (!job.scratch.empty()) fs::remove_all(job.scratch, ec);
  SweepReport report;
  report.worker_rank = true;
  if (stuck_here) {  // The stuck thread cannot be joined.
    report.must_end_process = true;
    return report;
  }
  job.pool.join();
  report.signal = stop_signal();
  report.stopped = report.signal != 0;
  report.exit_status = stop_signal() && !job.halt ? 128 + stop_signal() : 0;
  return report;
}

}  // namespace

void make_scratch(SweepJob& job) {
  // Scratch folders of ranks that died (SIGKILL): whoever finds one removes it.
  std::error_code ec;
  const fs::path tmp = fs::temp_directory_path(ec);
  if (!ec) remove_dead_scratch(tmp.string(), "hummingbird-rank-");
  std::string tmpl = (tmp / "hummingbird-rank-XXXXXX").string();
  if (!job.root && !ec && ::mkdtemp(tmpl.data())) {
    job.scratch = tmpl;
    mark_scratch(job.scratch);
  }
}

SweepReport serve_rank(SweepJob& job) {
  auto last_send = std::chrono::steady_clock::now();
  for (;;) {
    std::unique_lock<std::mutex> lock(job.mutex);
    // 1 ms while an ask for flights is unanswered (the reply must come before the flights in hand
    // end), else 20 ms.
    bool asked = false;
    {
      std::lock_guard<std::mutex> wl(job.work_mutex);  // After job.mutex, as ask_for_work takes them.
      asked = job.work_asked;
    }
    job.wake.wait_for(lock, std::chrono::milliseconds(asked ? 1 : 20));
    const bool own_over = !job.flying || !job.stuck.empty();
    take_messages(job);
    ask_for_work(job, lock);
    if (job.halt || stop_signal()) job.work_cv.notify_all();
    const auto now = std::chrono::steady_clock::now();
    if (own_over || job.outbox_rows.size() > 64 * 1024 || !job.outbox_files.empty() ||
        (!job.outbox_rows.empty() && now - last_send > std::chrono::milliseconds(200))) {
      send_outbox(job, lock);
      last_send = now;
    }
    if (own_over && job.outbox_rows.empty() && job.outbox_files.empty()) return leave(job, lock);
  }
}

}  // namespace hummingbird
