// `hummingbird run` and `hummingbird plugins`. run: load and check everything that can be bad input
// (scene, plugin, its config, the output folder) before simulating, so exit 2 never leaves a result.
#include "app/commands.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/media.h"
#include "app/outputs.h"
#include "app/prepare.h"
#include "app/runner.h"
#include "app/signals.h"

namespace hummingbird {

bool prepare(const PrepareArgs& args, const std::string& exe_dir, Prepared* p) {
  const std::string who = std::string("hummingbird ") + args.command + ": ";
  try {
    p->scene = load_scene(args.scene);
    Scene& scene = p->scene;
    if (!args.controller.empty()) scene.controller.plugin = args.controller;
    if (args.duration) {
      const double periods = *args.duration / scene.simulation.dt;
      if (!(*args.duration > 0) || !std::isfinite(*args.duration) ||
          std::abs(periods - std::round(periods)) > 1e-9 * std::max(1.0, periods))
        throw InputError("--duration", "", 0, 0,
                         "expected a positive whole number of control periods dt = " +
                             format_double(scene.simulation.dt) + " s");
      scene.simulation.duration = *args.duration;
    }
    p->plugin = std::make_unique<ControllerPlugin>(resolve_plugin(scene.controller.plugin, exe_dir));
    p->controller = p->plugin->create(scene.vehicle, scene.controller.config_json, scene.simulation.dt);
    p->out = args.out.empty() ? "output/" + scene.name + args.out_suffix : args.out;
    prepare_output_dir(p->out);
    return true;
  } catch (const InputError& e) {
    std::cerr << who << e.what() << "\n";
  } catch (const PluginLoadError& e) {
    std::cerr << who << args.scene << ": controller.plugin: " << e.what() << "\n";
  } catch (const OutputError& e) {
    std::cerr << who << e.what() << "\n";
  }
  return false;
}

int cmd_run(const RunArgs& args, const std::string& exe_dir) {
  Prepared prep;
  if (!prepare({"run", args.scene, args.controller, args.duration, args.out, ""}, exe_dir, &prep))
    return kExitBadInput;
  const Scene& scene = prep.scene;
  const std::string& out = prep.out;
  ControllerPlugin::Instance* controller = prep.controller.get();
  const ControllerPlugin* plugin = prep.plugin.get();

  install_interrupt_handlers();
  RunResult result;
  // One observer writes the CSV, the other keeps the state at each frame time for rendering.
  struct Both : RunObserver {
    CsvWriter* csv;
    FrameRecorder* frames;
    void on_sample(const Sample& s) override { csv->on_sample(s); }
    void on_observe(double t, const State12& x, const Eigen::Vector4d& sigma,
                    const std::vector<Primitive>& d) override {
      if (frames) frames->on_observe(t, x, sigma, d);
    }
  };
  FrameRecorder recorder;
  const bool render = args.frames || args.movie;
  try {
    CsvWriter csv(out + "/state.csv");
    Both both;
    both.csv = &csv;
    both.frames = render ? &recorder : nullptr;
    // A controller that hangs: its summary is written from the watchdog, then the process ends.
    const std::string controller_name = plugin->name();
    const HangHandler on_hang = [&](const RunResult& so_far, const std::string& message) {
      nlohmann::json summary = summary_json(scene, controller_name, so_far);
      summary["message"] = "controller '" + controller_name + "': " + message;
      write_json_atomic(out + "/summary.json", summary);
      std::fprintf(stderr, "hummingbird run: controller '%s': %s\n", controller_name.c_str(),
                   message.c_str());
      std::_Exit(kExitRunFailed);
    };
    result = simulate(scene, *controller, &both,
                      render ? FrameRecorder::frame_times(scene.simulation.duration, scene.output.fps)
                             : std::vector<double>{},
                      on_hang);
  } catch (const OutputError& e) {
    result.status = "output_error";
    result.message = e.what();
  }

  // Frames, movie and plots show whatever was flown, also when the run stopped early.
  std::vector<std::string> warnings;
  MediaResult media;
  const bool progress = args.progress && ::isatty(STDERR_FILENO);
  if (render && !recorder.frames().empty() && result.status != "interrupted") {
    try {
      media = render_frames(scene, recorder.frames(), out, {args.frames, args.movie, progress});
      warnings = media.warnings;
    } catch (const std::exception& e) {
      warnings.push_back(std::string("rendering failed: ") + e.what());
    }
  }
  bool plots_written = false;
  if (args.plots && result.status != "interrupted") {
    const auto w = write_plots(scene, out);
    plots_written = w.empty();
    warnings.insert(warnings.end(), w.begin(), w.end());
  }
  nlohmann::json summary = summary_json(scene, plugin->name(), result);
  summary["frames"] = media.frames_written;
  summary["movie"] = media.movie_written;
  summary["warnings"] = warnings;
  summary["render_wall_time_s"] = media.wall_time_s;
  write_json_atomic(out + "/summary.json", summary);
  for (const auto& w : warnings) std::fprintf(stderr, "hummingbird run: warning: %s\n", w.c_str());

  std::printf("%s: %s with %s, %zu samples in %.3f s wall\n", scene.name.c_str(), result.status.c_str(),
              plugin->name().c_str(), result.trajectory.size(), result.wall_time_s);
  if (!result.ok()) std::fprintf(stderr, "hummingbird run: %s\n", result.message.c_str());
  std::printf("outputs: %s/state.csv, %s/summary.json", out.c_str(), out.c_str());
  if (media.frames_written) std::printf(", %s/frames/ (%d frames)", out.c_str(), media.frames_written);
  if (media.movie_written) std::printf(", %s/movie.mp4", out.c_str());
  if (plots_written) std::printf(", %s/plots/", out.c_str());
  std::printf("\n");
  if (result.status == "interrupted") return 128 + result.signal;
  return result.ok() ? kExitOk : kExitRunFailed;
}

int cmd_plugins(const std::string& exe_dir) {
  const auto found = list_plugins(exe_dir);
  if (found.empty()) {
    std::printf("no controller plugins found; searched:\n");
    for (const auto& d : plugin_search_path(exe_dir)) std::printf("  %s\n", d.c_str());
    return kExitOk;
  }
  for (const auto& p : found)
    std::printf("%-20s %s\n%-20s   %s\n", p.name.c_str(), p.path.c_str(), "", p.description.c_str());
  return kExitOk;
}

}  // namespace hummingbird
