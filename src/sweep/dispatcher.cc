// Rank 0's dispatcher: its main thread, while its own pool flies, hands the flights left to the other
// ranks as they ask (a few at a time, kept ahead of each rank's threads, so a rank whose flights end
// early takes more: the split never changes what a flight computes, only who flies it), adds the rows
// and flights/<index>/ files they send, and passes a stop on. It returns once every rank has reported
// and its own pool is over, or the wait after a stop is over (a rank that never reports, because it
// died, leaves its unfinished flights missing). Without MPI it only waits for the pool.
#include <algorithm>
#include <sstream>

#include "flight/stop.h"
#include "sweep/job.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

constexpr auto kGatherGrace = std::chrono::seconds(3);

// Mutex held: one file of a kept flight another rank sent.
void take_file(SweepJob& job, const std::string& bytes) {
  const size_t a = bytes.find('\n'), b = bytes.find('\n', a + 1);
  const std::string index = bytes.substr(0, a), file = bytes.substr(a + 1, b - a - 1);
  const fs::path dir = fs::path(job.folder->staging()) / "flights" / index;
  if (!make_room(job, std::atol(index.c_str()), dir.parent_path())) return;
  try {
    std::error_code ec;
    fs::create_directories(dir, ec);
    job.flights_dir = true;
    ReservedFile out(dir.string(), file, bytes.size() - b - 1);
    out.write(bytes.substr(b + 1));
  } catch (const OutputError& e) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    if (job.output_error.empty()) job.output_error = job.folder->display(e.what());
  }
}

// Mutex held: a rank has sent everything and is leaving.
void take_done(SweepJob& job, int from, const std::string& bytes) {
  if (from <= 0 || job.reported[from]) return;
  job.reported[from] = 1;
  --job.left;
  std::istringstream in(bytes);
  std::string signal_text, kind, message;
  std::getline(in, signal_text);
  std::getline(in, kind);
  std::getline(in, message, '\0');
  if (kind != "ok" && job.remote_failure.empty()) {
    job.remote_failure = message;
    job.remote_stuck = kind == "stuck";
  }
}

// Mutex held (released while sending): the messages waiting from the other ranks; true when there
// was one.
bool take_messages(SweepJob& job, std::unique_lock<std::mutex>& lock, bool stop_sent) {
  int from = 0, tag = 0;
  std::string bytes;
  bool any = false;
  while (job.cluster.poll(&from, &tag, &bytes)) {
    any = true;
    if (tag == kRowsTag) {
      std::istringstream in(bytes);
      for (std::string line; std::getline(in, line);)
        if (std::optional<Row> r = parse_row(line, job.sweep, job.row_names))
          add_row(job, row_index(line), std::move(*r));
    } else if (tag == kFileTag) {
      take_file(job, bytes);
    } else if (tag == kWantTag) {
      // A rank asks for n more flights: none once a stop went out.
      std::string reply;
      const long n = std::max(1L, std::atol(bytes.c_str()));
      long index = 0;
      for (long k = 0; k < n && !stop_sent && !job.halt && !stop_signal() && job.opts.next(&index); ++k)
        reply += std::to_string(index) + "\n";
      lock.unlock();
      job.cluster.send(from, kWorkTag, reply);
      lock.lock();
    } else if (tag == kDoneTag) {
      take_done(job, from, bytes);
    }
  }
  return any;
}

}  // namespace

void dispatch(SweepJob& job) {
  job.reported.assign(static_cast<size_t>(job.ranks), 0);
  job.reported[0] = 1;
  job.left = job.ranks - 1;
  bool stop_sent = false;
  std::chrono::steady_clock::time_point deadline{};
  // The wait between looks at the other ranks: 1 ms after a message (a rank asking for flights is
  // answered before its last one ends), doubling to 20 ms while none comes (an idle rank 0 costs
  // nothing).
  auto nap = std::chrono::microseconds(1000);
  for (;;) {
    std::unique_lock<std::mutex> lock(job.mutex);
    job.wake.wait_for(lock, nap);
    if (job.caller_stopped()) job.halt = true;
    const bool own_over = !job.flying || !job.stuck.empty();
    nap = take_messages(job, lock, stop_sent) ? std::chrono::microseconds(1000)
                                              : std::min(nap * 2, std::chrono::microseconds(20000));
    if (job.cluster.distributed() && !stop_sent &&
        (stop_signal() || job.halt || !job.stuck.empty() || job.remote_stuck)) {
      stop_sent = true;
      deadline = std::chrono::steady_clock::now() + kGatherGrace;
      if (job.remote_stuck) job.halt = true;
      for (int r = 1; r < job.ranks; ++r)
        if (!job.reported[r])
          job.cluster.send(r, kStopTag, std::to_string(job.stuck.empty() ? stop_signal() : 0));
    }
    if (own_over && job.left == 0) break;
    if (stop_sent && std::chrono::steady_clock::now() > deadline) break;
  }
}

}  // namespace hummingbird
