// The gnuplot runner every figure goes through, and the comparator's error plot.
#include "figures/gnuplot.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "flight/stop.h"
#include "output/picture_files.h"
#include "platform/child_process.h"
#include "platform/cores.h"

namespace hummingbird {
namespace fs = std::filesystem;

namespace {

constexpr const char* kTerminal = "set terminal pngcairo size 1000,600 enhanced font 'sans,11'\n";
// nofpe_trap: gnuplot otherwise sets and clears a SIGFPE handler, and saves the signal mask, around
// every `using` expression of every data row, three system calls each: 108,000 of the 134,000 of a
// `run`'s six plots (strace -c). Our expressions cannot raise SIGFPE: their one integer division is
// the 1/0 that means "no point", which gnuplot checks itself, and x86-64 masks the floating-point
// traps. `reset` keeps the setting (gnuplot 5.4), so every picture of a started gnuplot has it.
constexpr const char* kLook =
    "set datafile separator ','\nset datafile nofpe_trap\nset key outside right top\nset grid\n"
    "set xlabel 'time t (s)'\n";
// A started gnuplot's first picture, a letter on 64 x 48 pixels to /dev/null: it loads the fonts and
// the cairo terminal's code (about 12 ms of a later picture, for 2 ms), then starts afresh.
constexpr const char* kWarmUp =
    "set terminal pngcairo size 64,48 enhanced font 'sans,11'\nset output '/dev/null'\n"
    "unset border\nunset tics\nunset key\nset yrange [0:1]\nset label 1 'x' at graph 0.5, 0.5\n"
    "plot 0 notitle\nunset output\nreset\n";

}  // namespace

StartedGnuplot::StartedGnuplot(const std::string& dir) : dir_(dir) {
  if (!on_path("gnuplot")) return;
  try {
    gp_ = std::make_unique<ChildProcess>(std::vector<std::string>{"gnuplot"}, dir);
    const std::string start = std::string(kWarmUp) + kTerminal + kLook;
    if (gp_->write(start.data(), start.size()) != ChildProcess::Result::kOk) gp_.reset();
  } catch (const std::exception&) {
    gp_.reset();
  }
}

namespace {

// What gnuplot prints when it has read what came before: the handshake of a gnuplot that shares the
// pictures, then once it has drawn each one.
constexpr const char* kReady = "hummingbird: gnuplot ready";
constexpr const char* kDrawn = "hummingbird: picture drawn";
// How long a gnuplot sharing the pictures may take to answer the handshake (Debian's takes about
// 35 ms to load) before it is fed the rest at once and ended by the end of its input: a program that
// does not answer `print` (not gnuplot, or one that prints elsewhere) is never waited for for ever.
constexpr int kReadyLimitMs = 2000;

PlotResult no_gnuplot(const std::string& what) {
  PlotResult r;
  r.warnings.push_back("gnuplot is not on PATH; no " + what);
  return r;
}

// Feeds gnuplot (gp, or one started here) the pictures next() hands out, as `feed` says, then ends
// its input and waits for it; the files they write are added to *files.
ChildProcess::Result feed_pictures(std::unique_ptr<ChildProcess>& gp, const std::string& dir,
                                   const NextPicture& next, Feed feed, std::vector<std::string>* files) {
  bool paced = feed == Feed::kEachWhenDrawn;
  ChildProcess::Result res = ChildProcess::Result::kOk;
  if (paced) {
    std::string hello = std::string("print '") + kReady + "'\n";
    if (!gp) {
      gp = std::make_unique<ChildProcess>(std::vector<std::string>{"gnuplot"}, dir);
      hello = kTerminal + (kLook + hello);
    }
    res = gp->write(hello.data(), hello.size());
    if (res == ChildProcess::Result::kOk) res = gp->wait_for(kReady, kReadyLimitMs);
    if (res == ChildProcess::Result::kSilent) {
      paced = false;
      res = ChildProcess::Result::kOk;
    }
  }
  GnuplotPicture p;
  while (res == ChildProcess::Result::kOk && next(&p)) {
    std::string script = paced ? p.script + "print '" + kDrawn + "'\n" : p.script;
    if (!gp) {
      gp = std::make_unique<ChildProcess>(std::vector<std::string>{"gnuplot"}, dir);
      script = kTerminal + (kLook + script);
    }
    files->insert(files->end(), p.files.begin(), p.files.end());
    res = gp->write(script.data(), script.size());
    if (res == ChildProcess::Result::kOk && paced) res = gp->wait_for(kDrawn);
  }
  if (res == ChildProcess::Result::kOk && gp) res = gp->finish();
  return res;
}

}  // namespace

PlotResult run_gnuplot_pictures(const std::string& dir, const NextPicture& next, const std::string& what,
                                Feed feed, StartedGnuplot* started) {
  if (!on_path("gnuplot")) return no_gnuplot(what);
  PlotResult r;
  std::error_code ec;
  fs::create_directories(dir + "/plots", ec);
  std::vector<std::string> files;
  try {
    std::unique_ptr<ChildProcess> gp = started && started->dir() == dir ? started->take() : nullptr;
    const ChildProcess::Result res = feed_pictures(gp, dir, next, feed, &files);
    if (res == ChildProcess::Result::kStopped) {
      r.stop_signal = stop_signal();
    } else if (res == ChildProcess::Result::kFailed) {
      gp->finish();
      const std::string how = gp->how_it_ended();
      r.warnings.push_back((how == "exit status 0" ? "gnuplot ended before its input did (" + how + ")"
                                                   : "gnuplot failed (" + how + ")") +
                           (gp->output().empty() ? "" : ": " + gp->output()) + "; the " + what +
                           " may be incomplete");
    }
  } catch (const std::exception& e) {
    r.warnings.push_back(std::string("could not start gnuplot: ") + e.what() + "; no " + what);
    return r;
  }
  // gnuplot does not report a failed write: check every picture is whole.
  if (r.stop_signal || !r.warnings.empty()) return r;
  for (const std::string& f : files) {
    const std::string path = dir + "/" + f;
    if (picture_complete(path)) continue;
    std::error_code ec;
    const bool there = fs::exists(path, ec);
    const std::string full = disk_full_cause(path);
    std::remove(path.c_str());  // Every cut picture goes; the first one names the failure.
    if (!full.empty()) {
      if (r.error.empty()) r.error = "cannot write '" + path + "': " + full;
    } else {
      r.warnings.push_back(there ? "gnuplot left '" + path + "' incomplete; removed it"
                                 : "gnuplot did not draw '" + path + "'");
    }
  }
  return r;
}

std::string datablock(const std::string& name, const std::string& text) {
  const auto begins_a_line = [&](const std::string& term) {
    for (size_t at = 0; at < text.size();) {
      if (text.compare(at, term.size(), term) == 0) return true;
      const size_t end = text.find('\n', at);
      if (end == std::string::npos) break;
      at = end + 1;
    }
    return false;
  };
  std::string term = "EOD";
  for (int k = 1; begins_a_line(term); ++k) term = "EOD" + std::to_string(k);
  return name + " << " + term + "\n" + text + (text.empty() || text.back() != '\n' ? "\n" : "") + term + "\n";
}

std::string standalone_picture_start() { return std::string("reset\n") + kTerminal + kLook; }

int gnuplot_processes(size_t pictures, int asked) {
  const size_t cores = static_cast<size_t>(usable_cores());
  return static_cast<int>(
      std::max<size_t>(1, std::min({asked > 0 ? static_cast<size_t>(asked) : cores, cores, pictures})));
}

namespace {

bool is_png(const GnuplotPicture& p) {
  for (const std::string& f : p.files)
    if (f.size() >= 4 && f.compare(f.size() - 4, 4, ".png") == 0) return true;
  return false;
}

// The pictures, the costliest first (measured on roa_tilt's maps: the PNGs 0.15 s, the same pictures
// as PDF 0.07 s); equal ones keep their order.
std::vector<const GnuplotPicture*> costliest_first(const std::vector<GnuplotPicture>& pictures) {
  std::vector<const GnuplotPicture*> order;
  for (const GnuplotPicture& p : pictures) order.push_back(&p);
  const auto cost = [](const GnuplotPicture* p) { return p->script.size() * (is_png(*p) ? 2 : 1); };
  std::stable_sort(order.begin(), order.end(),
                   [&](const auto* a, const auto* b) { return cost(a) > cost(b); });
  return order;
}

// b's findings after a's, once each (every gnuplot reads the same data: a warning may come twice).
void merge(PlotResult& a, const PlotResult& b) {
  for (const std::string& w : b.warnings)
    if (std::find(a.warnings.begin(), a.warnings.end(), w) == a.warnings.end()) a.warnings.push_back(w);
  if (a.error.empty()) a.error = b.error;
  if (!a.stop_signal) a.stop_signal = b.stop_signal;
}

}  // namespace

PlotResult run_gnuplots(const std::string& dir, const std::vector<GnuplotPicture>& pictures,
                        const std::string& what, int processes, std::vector<StartedGnuplot>* started) {
  if (!on_path("gnuplot")) return no_gnuplot(what);  // One warning says so; no picture is named.
  std::vector<PlotResult> results(static_cast<size_t>(gnuplot_processes(pictures.size(), processes)));
  const Feed feed = results.size() > 1 ? Feed::kEachWhenDrawn : Feed::kAllAtOnce;
  const std::vector<const GnuplotPicture*> order =
      feed == Feed::kEachWhenDrawn ? costliest_first(pictures) : std::vector<const GnuplotPicture*>();
  std::atomic<size_t> taken{0};
  const NextPicture next = [&](GnuplotPicture* p) {
    const size_t k = taken++;
    if (k >= pictures.size()) return false;
    *p = order.empty() ? pictures[k] : *order[k];
    return true;
  };
  const auto draw = [&](size_t g) {
    StartedGnuplot* ahead = started && g < started->size() ? &(*started)[g] : nullptr;
    results[g] = run_gnuplot_pictures(dir, next, what, feed, ahead);
  };
  std::vector<std::thread> others;
  for (size_t g = 1; g < results.size(); ++g) others.emplace_back(draw, g);
  draw(0);
  for (std::thread& t : others) t.join();
  PlotResult result = results[0];
  for (size_t g = 1; g < results.size(); ++g) merge(result, results[g]);
  // run_gnuplot_pictures checks the pictures only when gnuplot succeeded: a failed or stopped one may
  // leave an empty or cut picture, which must not pass for a whole one. After a failure each picture
  // not there is named once (one found cut was named when removed; a stop says itself that the
  // pictures are incomplete).
  const auto named = [&](const std::string& path) {
    return std::any_of(result.warnings.begin(), result.warnings.end(),
                       [&](const std::string& w) { return w.find("'" + path + "'") != std::string::npos; });
  };
  if (!result.warnings.empty() || result.stop_signal)
    for (const GnuplotPicture& p : pictures)
      for (const std::string& f : p.files) {
        const std::string path = dir + "/" + f;
        std::error_code ec;
        if (fs::exists(path, ec) && !picture_complete(path)) fs::remove(path, ec);
        if (!result.stop_signal && !fs::exists(path, ec) && !named(path))
          merge(result, PlotResult{{"gnuplot did not draw '" + path + "'"}, 0, ""});
      }
  return result;
}

PlotResult write_compare_plot(const std::string& dir, double tolerance) {
  // compare.csv: t, 12 simulated and 12 reference state columns, then the four errors.
  constexpr int kFirstErrorColumn = 1 + 2 * 12 + 1;
  std::ostringstream gp;
  gp << "set logscale y\nset format y '10^{%L}'\nset ylabel 'error (m, rad, m/s, rad/s)'\n"
     << "set title 'Simbody against the hand-derived Euler-angle ODEs'\n"
     << "f(x) = x > 0 ? x : 1/0\n";
  std::ostringstream plot;
  plot << "plot ";
  const char* names[] = {"|{/Symbol D}o| (m)", "attitude angle (rad)", "|{/Symbol D}v| (m/s)",
                         "|{/Symbol D}w| (rad/s)"};
  for (int k = 0; k < 4; ++k)
    plot << (k ? ", " : "") << "'compare.csv' using 1:(f($" << kFirstErrorColumn + k
         << ")) skip 1 with lines lw 2 title '" << names[k] << "'";
  plot << ", " << tolerance << " with lines dt 2 lc 'black' title 'tolerance'\n";
  // The same plot as PNG and as PDF.
  gp << "set output 'plots/compare_errors.png'\n"
     << plot.str() << "set terminal pdfcairo size 10in,6in enhanced font 'sans,11'\n"
     << "set output 'plots/compare_errors.pdf'\n"
     << plot.str() << "unset output\n";
  return run_gnuplots(dir, {{gp.str(), {"plots/compare_errors.png", "plots/compare_errors.pdf"}}},
                      "error plot", 1);
}

}  // namespace hummingbird
