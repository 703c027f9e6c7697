// `hummingbird sweep`: the request from the command line, run_sweep (src/sweep/sweep_job.h), and
// what it says printed: notes and warnings on stderr as "hummingbird sweep: ...", the progress line
// (on a terminal, at most five times a second), the summary on stdout. Bad input (an exception) is
// one message and exit status 2. A sweep that must end the process (a stuck controller) or that a
// watched child finished ends it here, where the process is the command's.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "app/commands.h"
#include "app/prepare.h"
#include "cluster/cluster.h"
#include "output/writers.h"
#include "platform/std_streams.h"
#include "scene/scene_error.h"
#include "sweep/sweep_job.h"

namespace hummingbird {
namespace {

constexpr const char* kWho = "hummingbird sweep: ";

// stderr as the sweep uses it: lines, and a progress line redrawn in place (closed before a line).
struct Console {
  bool progress = false;  // --quiet not given, and stderr is a terminal.
  bool open = false;      // A progress line is on screen, not ended.
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now() - std::chrono::seconds(1);

  void close() {
    if (open) std::fputc('\n', stderr);
    open = false;
  }
  void line(const std::string& prefix, const std::string& text) {
    close();
    std::fprintf(stderr, "%s%s%s\n", kWho, prefix.c_str(), text.c_str());
  }
  void draw(const SweepProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (!progress || (now - last <= std::chrono::milliseconds(200) && p.flown != p.to_fly)) return;
    last = now;
    const double rate = p.wall_s > 0 ? p.flown / p.wall_s : 0;
    const double eta = rate > 0 ? (p.to_fly - p.flown) / rate : 0;
    std::fprintf(stderr, "\r%s: %ld/%ld flights, %ld failures, %.1f flights/s, ETA %ldm %02lds   ",
                 p.name.c_str(), p.done, p.total, p.failures, rate, static_cast<long>(eta) / 60,
                 static_cast<long>(eta) % 60);
    open = true;
  }
};

// The summary of a sweep whose results are in place.
void print_summary(const SweepReport& r, Console& console) {
  if (r.kept_capped)
    console.line("", "flights/ keeps the " + std::to_string(r.kept_cap) +
                         " failing flights of lowest index of " + std::to_string(r.failures) +
                         " (--keep all keeps every one)");
  console.close();
  const std::string ranks = r.ranks > 1 ? " on each of " + std::to_string(r.ranks) + " ranks" : "";
  std::printf(
      "%s: %s, %ld of %ld flights (%ld failures), %ld flown in %.3f s wall (%.2f flights/s, %d jobs%s)\n",
      r.name.c_str(), r.status.c_str(), r.done, r.flights, r.failures, r.flown, r.wall_s,
      r.wall_s > 0 ? r.flown / r.wall_s : 0.0, r.jobs, ranks.c_str());
  std::printf("outputs: %s/results.csv, %s/sweep.json%s%s\n", r.shown.c_str(), r.shown.c_str(),
              r.flights_dir ? (", " + r.shown + "/flights/").c_str() : "",
              r.plots ? (", " + r.shown + "/plots/").c_str() : "");
  std::fflush(stdout);
}

}  // namespace

int cmd_sweep(const SweepArgs& args, const std::string& exe_dir) {
  SweepRequest request;
  request.sweep = find_installed(args.sweep, exe_dir, "sweep file");
  request.jobs = args.jobs;
  request.out = args.out;
  request.resume = args.resume;
  request.keep = args.keep;
  request.force = args.force;
  request.set = args.set;
  request.plugin_dir = exe_dir;
  request.data_dir = installed_data_dir(exe_dir);
  request.announce_size = args.progress;
  request.supervise = true;
  Console console;
  console.progress = args.progress && ::isatty(STDERR_FILENO);
  SweepCallbacks callbacks;
  callbacks.warning = [&](const std::string& w) { console.line("warning: ", w); };
  callbacks.note = [&](const std::string& n) { console.line("", n); };
  callbacks.progress_detail = [&](const SweepProgress& p) { console.draw(p); };
  SweepReport report;
  try {
    report = run_sweep(request, callbacks);
  } catch (const InputError& e) {
    console.line("", e.what());
    return kExitBadInput;
  } catch (const OutputError& e) {
    console.line("", e.what());
    return kExitBadInput;
  } catch (const SweepInputError& e) {
    if (*e.what()) console.line("", e.what());
    return kExitBadInput;
  }
  if (report.ended_in_child) std::_Exit(report.exit_status);  // The child said everything.
  if (!report.message.empty()) console.line("", report.message);
  if (report.written) print_summary(report, console);
  console.close();
  if (report.must_end_process) {  // A stuck thread cannot be joined.
    const int code = report.worker_rank ? kExitOk : checked_stdout(report.exit_status, "hummingbird sweep");
    Cluster::init().finalize();
    std::_Exit(code);
  }
  return report.exit_status;
}

}  // namespace hummingbird
