// `hummingbird run` and `hummingbird plugins`. run: load and check everything that can be bad input
// (scene, plugin, its config, the output folder) before simulating, so exit 2 never leaves a result.
// Then the flight, the frames and movie, the plots and summary.json are all written into a staging
// folder that is put in place at the end: the output folder holds either the previous result or
// this one, whole.
#include "app/commands.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "figures/gnuplot.h"
#include "output/picture_files.h"
#include "platform/child_process.h"
#include "render/media.h"
#include "output/writers.h"
#include "figures/plots.h"
#include "app/prepare.h"
#include "platform/supervise.h"
#include "flight/flight.h"
#include "flight/stop.h"
#include "host/plugin_fault.h"
#include "provenance/provenance.h"

namespace hummingbird {
namespace fs = std::filesystem;

std::string installed_data_dir(const std::string& exe_dir) {
  return (fs::path(exe_dir) / ".." / "share" / "hummingbird").lexically_normal().string();
}

std::string find_installed(const std::string& path, const std::string& exe_dir, const std::string& noun) {
  std::error_code ec;
  if (path.empty() || path[0] == '/' || fs::exists(path, ec)) return path;
  const fs::path installed = fs::path(installed_data_dir(exe_dir)) / path;
  if (fs::is_regular_file(installed, ec)) {
    const std::string p = installed.lexically_normal().string();
    std::fprintf(stderr, "hummingbird: '%s' is not here; using the installed %s %s\n", path.c_str(),
                 noun.c_str(), p.c_str());
    return p;
  }
  return path;
}

std::string find_scene(const std::string& path, const std::string& exe_dir) {
  return find_installed(path, exe_dir, "scene");
}

std::string folder_safe(const std::string& name) {
  std::string out;
  for (char c : name)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ? c : '_';
  return out.empty() ? "controller" : out;
}

namespace {

// The --duration override, checked as simulation.duration is (a whole number of periods, at most
// kMaxSamples samples), in floating point before anything is converted to an integer.
void apply_duration(Scene* scene, double duration) {
  try {
    checked_sample_count(duration, scene->simulation.dt);
  } catch (const std::invalid_argument& e) {
    throw InputError("--duration", "", 0, 0, e.what());
  }
  scene->simulation.duration = duration;
}

// The number of frames a run will render, refused beyond kMaxFrames.
void check_frame_count(const Scene& scene, bool duration_overridden) {
  const double frames = std::floor(scene.simulation.duration * scene.output.fps + 1e-9) + 1;
  if (frames > kMaxFrames)
    throw InputError(
        scene.path,
        scene.output.fps_line || !scene.simulation.duration_line ? "output.fps" : "simulation.duration",
        scene.output.fps_line ? scene.output.fps_line : scene.simulation.duration_line, 0,
        std::string("duration x fps asks for ") + format_double(frames) + " frames" +
            (duration_overridden ? " (with --duration)" : "") + "; at most " + format_double(kMaxFrames) +
            " are rendered (10 minutes at 30 frames/s): lower output.fps or the duration, or pass "
            "--no-frames --no-movie");
}

// "reached the target at t = ... s", or "did not reach the target (final distance ... m)".
std::string target_line(const TargetReport& t) {
  char buf[128];
  if (t.reached)
    std::snprintf(buf, sizeof buf, "reached the target at t = %g s", *t.settle_time);
  else if (t.final_position_error)
    std::snprintf(buf, sizeof buf, "did not reach the target (final distance %.4g m)",
                  *t.final_position_error);
  else
    std::snprintf(buf, sizeof buf, "did not reach the target (no sample was flown)");
  return buf;
}

// The run's child died where no handler could see it (SIGKILL, a plugin's _exit()): the summary
// says so with what is known (the samples are in state.csv as far as they were written).
template <typename Finish>
int died_unseen(const Scene& scene, const std::string& controller, const ChildEnd& end, Finish& finish) {
  RunResult died;
  died.outcome = Outcome::kControllerError;
  died.message = "controller '" + controller + "' ended the process during the flight (" + end.how() +
                 "; a plugin's _exit() or SIGKILL cannot be caught, so t is not known; state.csv holds the "
                 "samples written before)";
  nlohmann::json summary = summary_json(scene, controller, died);
  summary["stage"] = "flight";
  std::fprintf(stderr, "hummingbird run: %s\n", died.message.c_str());
  finish(summary);
  return kExitRunFailed;
}

}  // namespace

std::unique_ptr<ControllerPlugin::Instance> guarded_create(const ControllerPlugin& plugin, const Scene& scene,
                                                           const char* command) {
  // create() is held to controller.time_limit like update(), and a stop request ends it too.
  ControllerWatchdog watchdog(
      scene.controller.time_limit,
      [command](const std::string& message, int signal) {
        std::fprintf(stderr, "hummingbird %s: %s\n", command, message.c_str());
        std::_Exit(signal ? 128 + signal : kExitBadInput);
      },
      "create()");
  watchdog.arm(0);
  auto instance = plugin.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt);
  watchdog.disarm();
  return instance;
}

int prepare(const PrepareArgs& args, const std::string& exe_dir, Prepared* p) {
  const std::string who = std::string("hummingbird ") + args.command + ": ";
  // A stop request during preparation ends it: nothing was started, nothing is written. The message
  // names the stage it stopped.
  const char* stage = "while reading the scene";
  auto stopped = [&]() -> int {
    const int sig = stop_signal();
    if (sig)
      std::cerr << who
                << stop_message(sig, std::string(stage) + ", before the flight started; nothing was written")
                << "\n";
    return sig ? 128 + sig : 0;
  };
  // Where a plugin problem is blamed: the option that named it, or the scene's key.
  std::string plugin_key;
  try {
    p->scene = load_scene(args.scene);
    Scene& scene = p->scene;
    for (const auto& w : scene.warnings) std::cerr << who << "warning: " << w << "\n";
    const std::string scene_plugin = scene.controller.plugin;
    plugin_key = args.controller.empty() ? scene.path + ": controller.plugin: " : "--controller: ";
    if (!args.controller.empty()) scene.controller.plugin = args.controller;
    if (args.duration) apply_duration(&scene, *args.duration);
    if (args.frames) check_frame_count(scene, args.duration.has_value());
    stage = "while loading the controller plugin";
    p->plugin = std::make_unique<ControllerPlugin>(resolve_plugin(scene.controller.plugin, exe_dir));
    stage = "inside the controller's create()";
    try {
      p->controller = guarded_create(*p->plugin, scene, args.command);
    } catch (const PluginLoadError& e) {
      if (const int code = stopped()) return code;
      // create() refuses only its config: blame controller.config, at its line.
      std::cerr << who << scene.path;
      if (scene.controller.config_line > 0) std::cerr << ":" << scene.controller.config_line;
      std::cerr << ": controller.config: " << e.what() << "\n";
      return kExitBadInput;
    }
    if (const int code = stopped()) return code;
    stage = "while examining the output folder";
    std::string out = args.out;
    if (out.empty()) {
      out = "output/" + scene.name;
      // Another controller than the scene's gets its own folder, so it never replaces the scene's.
      if (!args.controller.empty() && args.controller != scene_plugin)
        out += "-" + folder_safe(p->plugin->name());
      out += args.out_suffix;
    }
    size_t files = 64;
    if (args.frames)
      files += static_cast<size_t>(std::floor(scene.simulation.duration * scene.output.fps)) + 1;
    p->folder = std::make_unique<OutputFolder>(out, args.command, args.force, args.writes, files);
    if (const int code = stopped()) return code;
    return kExitOk;
  } catch (const StopRequested& e) {
    return stopped();
  } catch (const InputError& e) {
    if (const int code = stopped()) return code;  // A read cut short by the signal is not bad input.
    std::cerr << who << e.what() << "\n";
  } catch (const PluginLoadError& e) {
    if (const int code = stopped()) return code;
    std::cerr << who << plugin_key << e.what() << "\n";
  } catch (const OutputError& e) {
    if (const int code = stopped()) return code;
    std::cerr << who << e.what() << "\n";
  }
  return kExitBadInput;
}

int cmd_run(const RunArgs& args, const std::string& exe_dir) {
  Prepared prep;
  PrepareArgs pa{"run",
                 find_scene(args.scene, exe_dir),
                 args.controller,
                 args.duration,
                 args.out,
                 "",
                 args.force,
                 args.frames || args.movie,
                 {"state.csv", "measured.csv", "summary.json", "movie.mp4", "frames/", "plots/"}};
  if (const int code = prepare(pa, exe_dir, &prep)) return code;
  const Scene& scene = prep.scene;
  OutputFolder& folder = *prep.folder;
  const std::string& shown = folder.shown();
  const std::string out = folder.staging();
  ControllerPlugin::Instance* controller = prep.controller.get();
  const std::string controller_name = prep.plugin->name();
  // What the result was computed with (numeric environment, the plugin's sha256): in summary.json.
  const nlohmann::json provenance = to_json(collect_provenance({{controller_name, prep.plugin->path()}}));

  std::unique_ptr<ReservedFile> summary_file;
  std::unique_ptr<CsvWriter> csv;
  std::unique_ptr<MeasuredCsvWriter> measured;
  try {
    // The summary holds the scene and its controller config: reserve room for them twice over.
    summary_file = std::make_unique<ReservedFile>(
        out, "summary.json",
        ReservedFile::kMinBytes + 2 * (scene.controller.config_json.size() + scene.path.size()));
    csv = std::make_unique<CsvWriter>(out + "/state.csv", scene.effects.motors.on());
    if (scene.sensors.on()) measured = std::make_unique<MeasuredCsvWriter>(out + "/measured.csv");
  } catch (const OutputError& e) {
    std::cerr << "hummingbird run: output folder '" << shown << "': " << folder.display(e.what()) << "\n";
    return kExitBadInput;
  }

  // Writes summary.json and puts the folder in place; false (with the message printed) when the
  // summary cannot be written, in which case nothing is put in place.
  auto finish = [&](nlohmann::json summary) {
    summary["provenance"] = provenance;
    try {
      summary_file->write(summary);
    } catch (const OutputError& e) {
      std::fprintf(stderr, "hummingbird run: %s; nothing was put in place, '%s' is as before\n",
                   folder.display(e.what()).c_str(), shown.c_str());
      return false;
    }
    try {
      for (const auto& w : folder.commit()) std::fprintf(stderr, "hummingbird run: warning: %s\n", w.c_str());
      // A re-run that writes less (--no-movie, --no-frames, --no-plots) says what went with the old.
      std::string gone;
      for (const std::string& r : folder.removed()) gone += (gone.empty() ? "" : ", ") + r;
      if (!gone.empty())
        std::fprintf(stderr, "hummingbird run: replaced the previous results in %s; this run has no %s\n",
                     shown.c_str(), gone.c_str());
    } catch (const OutputError& e) {
      std::fprintf(stderr, "hummingbird run: %s\n", e.what());
      return false;
    }
    return true;
  };

  RunResult result;
  // One observer writes the CSV, the other keeps the state at each frame time for rendering.
  struct Both : RunObserver {
    CsvWriter* csv;
    MeasuredCsvWriter* measured;
    FrameRecorder* frames;
    void on_sample(const Sample& s) override {
      csv->on_sample(s);
      if (measured) measured->on_sample(s);
    }
    void on_observe(double t, const State12& x, const Eigen::Vector4d& sigma,
                    const std::vector<Primitive>& d) override {
      if (frames) frames->on_observe(t, x, sigma, d);
    }
  };
  FrameRecorder recorder;
  const bool render = args.frames || args.movie;
  Both both;
  both.csv = csv.get();
  both.measured = measured.get();
  both.frames = render ? &recorder : nullptr;
  // Watched (app/supervise.h): the flight and all after it happen in a child process, so a plugin
  // that ends it where no handler sees (SIGKILL, _exit) still leaves a summary and exit status 1.
  DoneNote note;
  {
    ChildEnd end;
    if (!fork_watched(&note, &end)) {
      if (end.done) {
        folder.keep_staging();  // The child put its result in place.
        std::_Exit(end.code);
      }
      csv.reset();
      measured.reset();
      return died_unseen(scene, controller_name, end, finish);
    }
  }
  // A controller stuck in update() (past its time limit, or after a stop request), or a plugin that
  // ends the process (host/plugin_fault.h): the summary is written from the watchdog's (or the
  // flight's) thread, the folder put in place, then the process ends.
  const StuckHandler on_stuck = [&](const RunResult& so_far) {
    nlohmann::json summary = summary_json(scene, controller_name, so_far);
    summary["stage"] = "flight";
    summary["message"] = so_far.signal ? so_far.message
                         : ended_the_process(so_far.message)
                             ? "controller '" + controller_name + "' " + so_far.message
                             : "controller '" + controller_name + "': " + so_far.message;
    std::fprintf(stderr, "hummingbird run: %s\n", summary["message"].get<std::string>().c_str());
    const bool ok = finish(summary);
    (void)ok;
    note.send();
    std::_Exit(so_far.signal ? 128 + so_far.signal : kExitRunFailed);
  };
  result = simulate(scene, *controller, &both,
                    render ? FrameRecorder::frame_times(scene.simulation.duration, scene.output.fps)
                           : std::vector<double>{},
                    on_stuck);
  csv.reset();
  measured.reset();

  // Frames, movie and plots show whatever was flown, also when the run stopped early; not after a
  // stop request or a write error.
  Outcome outcome = result.outcome;
  std::string message = result.message, stage = result.ok() ? "" : "flight";
  int signal = result.signal;
  std::vector<std::string> warnings;
  MediaResult media;
  const bool progress = args.progress && ::isatty(STDERR_FILENO);
  const bool go_on = [&] { return outcome != Outcome::kInterrupted && outcome != Outcome::kOutputError; }();
  if (go_on && render && !recorder.frames().empty()) {
    try {
      media = render_frames(scene, recorder.frames(), out, {args.frames, args.movie, progress, controller_name});
      warnings = media.warnings;
      if (media.stop_signal) {
        outcome = Outcome::kInterrupted;
        signal = media.stop_signal;
        stage = media.stage;
        message = stop_message(signal, "while " + media.stage + " frames, after " +
                                           std::to_string(media.frames_written) + " frames");
      } else if (!media.error.empty()) {
        outcome = Outcome::kOutputError;
        stage = media.stage;
        message = media.error;
      }
    } catch (const std::exception& e) {
      warnings.push_back(std::string("rendering failed: ") + e.what());
    }
  }
  bool plots_written = false;
  if (args.plots && outcome != Outcome::kInterrupted && outcome != Outcome::kOutputError) {
    const PlotResult p = write_plots(scene, out, controller_name);
    if (p.stop_signal) {
      outcome = Outcome::kInterrupted;
      signal = p.stop_signal;
      stage = "plotting";
      message = stop_message(signal, "while plotting");
    } else if (!p.error.empty()) {
      outcome = Outcome::kOutputError;
      stage = "plotting";
      message = p.error;
    }
    plots_written = p.warnings.empty() && !p.stop_signal && p.error.empty();
    warnings.insert(warnings.end(), p.warnings.begin(), p.warnings.end());
  }
  // A stop before the first sample was flown: nothing to show, so the previous results stay.
  if (outcome == Outcome::kInterrupted && result.trajectory.empty()) {
    std::fprintf(stderr, "hummingbird run: %s; nothing was put in place\n", message.c_str());
    return 128 + signal;
  }
  RunResult final_result = result;
  final_result.outcome = outcome;
  message = folder.display(message);
  for (std::string& w : warnings) w = folder.display(w);
  final_result.message = message;
  nlohmann::json summary = summary_json(scene, controller_name, final_result);
  // The target as the flight left it: a failure to render or plot afterwards does not undo it.
  const TargetReport target = target_report(scene, result);
  summary["target"] = target_json(target);
  if (!stage.empty()) summary["stage"] = stage;
  summary["frames"] = media.frames_written;
  summary["movie"] = media.movie_written;
  summary["warnings"] = warnings;
  summary["render_wall_time_s"] = media.wall_time_s;
  for (const auto& w : warnings) std::fprintf(stderr, "hummingbird run: warning: %s\n", w.c_str());
  if (!final_result.ok()) std::fprintf(stderr, "hummingbird run: %s\n", message.c_str());
  if (!finish(summary)) return kExitRunFailed;

  std::printf("%s: %s with %s, %s; %zu samples in %.3f s wall\n", scene.name.c_str(), to_string(outcome),
              controller_name.c_str(), target_line(target).c_str(), result.trajectory.size(),
              result.wall_time_s);
  std::printf("outputs: %s/state.csv, %s/summary.json", shown.c_str(), shown.c_str());
  if (media.frames_written) std::printf(", %s/frames/ (%d frames)", shown.c_str(), media.frames_written);
  if (media.movie_written) std::printf(", %s/movie.mp4", shown.c_str());
  if (plots_written) std::printf(", %s/plots/", shown.c_str());
  std::printf("\n");
  if (outcome == Outcome::kInterrupted) return 128 + signal;
  return final_result.ok() ? kExitOk : kExitRunFailed;
}

int cmd_plugins(const std::string& exe_dir, bool show_skipped) {
  std::vector<SkippedPlugin> skipped;
  const auto found = list_plugins(exe_dir, &skipped);
  if (const int sig = stop_signal()) {
    std::fprintf(stderr, "hummingbird plugins: %s\n",
                 stop_message(sig, "while looking for plugins; nothing was listed").c_str());
    return 128 + sig;
  }
  if (found.empty()) {
    std::printf("no controller plugins found; searched:\n");
    for (const auto& d : plugin_search_path(exe_dir)) std::printf("  %s\n", d.c_str());
  }
  for (const auto& p : found)
    std::printf("%-20s %s\n%-20s   %s\n", p.name.c_str(), p.path.c_str(), "", p.description.c_str());
  if (show_skipped) {
    std::printf("skipped (%zu):\n", skipped.size());
    for (const auto& s : skipped) std::printf("  %s: %s\n", s.path.c_str(), s.reason.c_str());
  } else if (!skipped.empty()) {
    std::printf("(%zu other .so files on the search path were skipped: see --skipped)\n", skipped.size());
  }
  return kExitOk;
}

}  // namespace hummingbird
