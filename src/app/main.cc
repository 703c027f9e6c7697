// The `hummingbird` command: run a scene, analyze its hover LQR, compare Simbody with the hand-derived
// ODE, sweep many flights, draw output folders together, list plugins. Only wiring lives here; each subcommand is in its own file.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/commands.h"
#include "output/writers.h"
#include "platform/blas_threads.h"
#include "platform/signals.h"
#include "platform/std_streams.h"
#include "cluster/cluster.h"
#include "flight/stop.h"
#include "host/home.h"
#include "scene/scene_schema.h"


namespace {

// A positive, finite number (CLI11's own range check prints its 310-digit bound and lets NaN through).
const CLI::Validator positive_finite(
    [](std::string& text) -> std::string {
      try {
        size_t used = 0;
        const double x = std::stod(text, &used);
        if (used != text.size()) return "expected a number, got '" + text + "'";
        if (!std::isfinite(x) || !(x > 0)) return "expected a positive finite number, got '" + text + "'";
        if (x < 1e-300) return "expected a positive finite number of normal size, got '" + text + "'";
        return "";
      } catch (const std::out_of_range&) {
        return "'" + text + "' is outside what a double can hold (magnitudes from about 2.2e-308 to 1.8e308)";
      } catch (const std::exception&) {
        return "expected a number, got '" + text + "'";
      }
    },
    "POSITIVE");

// An output folder: not empty (an empty --out would silently mean the default folder).
const CLI::Validator folder_name(
    [](std::string& text) -> std::string {
      return text.empty() ? "expected a folder name, got an empty text (leave --out out for the default)"
                          : "";
    },
    "FOLDER");

// A whole number of threads in [1, kMaxJobs] (CLI11's Range says "not in range" for "abc").
constexpr int kMaxJobs = 1024;
const CLI::Validator job_count(
    [](std::string& text) -> std::string {
      const std::string want = "expected a whole number of threads from 1 to " + std::to_string(kMaxJobs);
      char* end = nullptr;
      const double x = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(x)) return "'" + text + "' is not a number; " + want;
      if (x != std::floor(x)) return "'" + text + "' is not a whole number; " + want;
      if (x < 1 || x > kMaxJobs) return "'" + text + "' is out of range; " + want;
      return "";
    },
    "JOBS");

// --set KEY=VALUE, repeatable, one KEY=VALUE per --set (so it never takes the scene argument).
constexpr const char* kSetHelp =
    "set a scene value, as if the file said so (repeatable): KEY in a sweep axis's syntax "
    "(simulation.duration, initial_state.theta_deg[1], controller.config.Q), VALUE a YAML flow value "
    "(2, pd_hover, [1, 2, 3])";
void add_set(CLI::App* sub, std::vector<std::string>* set, const char* help = kSetHelp) {
  sub->add_option("--set", *set, help)->type_name("KEY=VALUE")->allow_extra_args(false);
}

// Every subcommand's arguments, as CLI11 fills them.
struct Options {
  hummingbird::RunArgs run;
  double duration = 0;
  bool no_frames = false, no_movie = false, no_plots = false, quiet = false;
  hummingbird::AnalyzeArgs analyze;
  hummingbird::CompareArgs compare;
  bool compare_no_plots = false;
  bool show_skipped = false;
  hummingbird::SweepArgs sweep;
  bool sweep_quiet = false;
  hummingbird::PlotArgs plot;
  CLI::App *r = nullptr, *a = nullptr, *c = nullptr, *sw = nullptr, *keys = nullptr, *pt = nullptr;
  CLI::Option* dur = nullptr;
};

void add_run(CLI::App& app, Options& o) {
  auto* r = o.r =
      app.add_subcommand("run", "simulate a scene; write state.csv, summary.json, frames, movie, plots");
  r->add_option("scene", o.run.scene, "scene file (YAML)")->required();
  r->add_option("--out", o.run.out, "output folder (default output/<scene name>)")->check(folder_name);
  r->add_option("--controller", o.run.controller, "controller plugin name or path (overrides the scene)");
  o.dur = r->add_option("--duration", o.duration, "flight time in s (overrides the scene)")->check(positive_finite);
  r->add_flag("--no-frames", o.no_frames, "do not write frames/ (the movie is still made unless --no-movie)");
  r->add_flag("--no-movie", o.no_movie, "do not encode movie.mp4");
  r->add_flag("--no-plots", o.no_plots, "do not draw the six plots");
  add_set(r, &o.run.set);
  r->add_flag("--quiet", o.quiet, "no progress bar");
  r->add_flag("--force", o.run.force,
              "write into a folder that holds other files (they are left untouched; only an earlier run's "
              "own files are replaced)");
}

void add_analyze_compare(CLI::App& app, Options& o) {
  auto* a = o.a = app.add_subcommand("analyze", "walk through homework problems 1, 3 and 4 for a scene");
  a->add_option("scene", o.analyze.scene, "scene file (YAML)")->required();
  a->add_flag("--json", o.analyze.json, "print one JSON object instead of the walk-through");
  add_set(a, &o.analyze.set);

  auto* c = o.c = app.add_subcommand("compare", "check Simbody's flight against the hand-derived Euler-angle ODEs");
  c->add_option("scene", o.compare.scene, "scene file (YAML)")->required();
  c->add_option("--mode", o.compare.mode, "replay (same inputs) or closed-loop (own controller)")
      ->check(CLI::IsMember({"replay", "closed-loop"}));
  c->add_option("--tolerance", o.compare.tolerance, "largest error allowed in each measure's unit")
      ->check(positive_finite);
  c->add_option("--out", o.compare.out, "output folder (default output/<scene name>-compare-<mode>)")
      ->check(folder_name);
  c->add_option("--controller", o.compare.controller, "controller plugin name or path (overrides the scene)");
  add_set(c, &o.compare.set);
  c->add_flag("--no-plots", o.compare_no_plots, "do not draw the error plot");
  c->add_flag("--force", o.compare.force, "write into a folder that holds other files (left untouched)");
}

void add_plugins_sweep(CLI::App& app, Options& o) {
  // Hidden (no group): the scene's key paths, one a line, for the shell completion (cmake/cli_docs.py).
  o.keys = app.add_subcommand("completion-keys", "print the scene's key paths for --set, one a line")->group("");
  auto* pl = app.add_subcommand("plugins", "list the controller plugins found, and where");
  pl->add_flag("--skipped", o.show_skipped, "also list the .so files that are not plugins, and why");

  auto* sw = o.sw =
      app.add_subcommand("sweep", "fly many flights of a scene (a grid or random samples); results.csv");
  sw->add_option("sweep", o.sweep.sweep, "sweep file (YAML)")->required();
  sw->add_option("--jobs", o.sweep.jobs, "threads (default: every core this process may use)")
      ->check(job_count);
  sw->add_option("--out", o.sweep.out, "output folder (default output/<sweep name>)")->check(folder_name);
  sw->add_flag("--resume", o.sweep.resume, "keep the finished flights of the folder's results; fly the rest");
  sw->add_option("--keep", o.sweep.keep, "which flights get flights/<index>/ (default failures)")
      ->check(CLI::IsMember({"failures", "all", "none"}));
  add_set(sw, &o.sweep.set,
          "set a value of the base scene (repeatable; refused for a value an axis varies): KEY=VALUE as "
          "for run");
  sw->add_flag("--quiet", o.sweep_quiet, "no progress line");
  sw->add_flag("--force", o.sweep.force, "write into a folder that holds other files (left untouched)");
}

void add_plot(CLI::App& app, Options& o) {
  auto* pt = o.pt = app.add_subcommand(
      "plot", "draw run folders' flights together, or sweep folders' curves and maps (PNG and PDF)");
  pt->add_option("folders", o.plot.folders, "output folders of `run` (flights), or of `sweep`; all of one kind")
      ->required()
      ->type_name("DIR");
  pt->add_option("--out", o.plot.out, "output folder (default output/plot)")->check(folder_name);
  pt->add_option("--labels", o.plot.labels, "legend names, one per folder in order (default the folders' names)")
      ->delimiter(',')
      ->type_name("A,B,...");
  pt->add_flag("--force", o.plot.force, "write into a folder that holds other files (left untouched)");
}

// The parsed subcommand, run; its exit status.
int dispatch(Options& o, const std::string& dir, std::string& who) {
  using namespace hummingbird;
  if (o.r->parsed()) {
    who += " run";
    if (*o.dur) o.run.duration = o.duration;
    o.run.frames = !o.no_frames;
    o.run.movie = !o.no_movie;
    o.run.plots = !o.no_plots;
    o.run.progress = !o.quiet;
    return checked_stdout(cmd_run(o.run, dir), who.c_str());
  }
  if (o.a->parsed()) return checked_stdout(cmd_analyze(o.analyze, dir), "hummingbird analyze");
  if (o.c->parsed()) {
    who += " compare";
    o.compare.plots = !o.compare_no_plots;
    return checked_stdout(cmd_compare(o.compare, dir), who.c_str());
  }
  if (o.sw->parsed()) {
    who += " sweep";
    o.sweep.progress = !o.sweep_quiet;
    return checked_stdout(cmd_sweep(o.sweep, dir), who.c_str());
  }
  if (o.pt->parsed()) return checked_stdout(cmd_plot(o.plot), "hummingbird plot");
  if (o.keys->parsed()) {
    for (const std::string& k : scene_key_paths()) std::printf("%s\n", k.c_str());
    return checked_stdout(kExitOk, "hummingbird completion-keys");
  }
  who += " plugins";
  return checked_stdout(cmd_plugins(dir, o.show_skipped), who.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hummingbird;
  // Before anything is opened: a closed stdout or stderr must not become our next file.
  open_closed_std_descriptors();
  // Stop requests are recorded from the first moment (unless inherited ignored); SIGPIPE never
  // kills the program.
  install_stop_handlers();
  // BLAS inside the program stays on one thread: a worker spinning on the other core takes it from a
  // sweep's flights (a user's explicit OPENBLAS_NUM_THREADS wins).
  single_threaded_blas();
  CLI::App app{"Hummingbird: a Simbody quadrotor simulator for AE483 Homework 2"};
  const std::string mpi = Cluster::library();
  app.set_version_flag("--version", std::string("hummingbird ") + version() +
                                        (mpi.empty() ? "" : " (sweeps across MPI ranks: " + mpi + ")"));
  app.require_subcommand(1);
  Options o;
  add_run(app, o);
  add_analyze_compare(app, o);
  add_plugins_sweep(app, o);
  add_plot(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return checked_stdout(app.exit(e), "hummingbird");
  } catch (const CLI::CallForAllHelp& e) {
    return checked_stdout(app.exit(e), "hummingbird");
  } catch (const CLI::CallForVersion& e) {
    return checked_stdout(app.exit(e), "hummingbird");
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return checked_stdout(kExitBadInput, "hummingbird");
  }

  const std::string dir = library_dir();  // Plugins, scenes and the render module are found from it.
  std::string who = "hummingbird";
  try {
    return dispatch(o, dir, who);
  } catch (const std::exception& e) {
    // Nothing should reach here; if something does, say what rather than abort.
    std::fprintf(stderr, "%s: internal error: %s\n", who.c_str(), e.what());
    return checked_stdout(kExitRunFailed, who.c_str());
  }
}
