// What `run` and `compare` do before they fly (app/prepare.h): the scene with --set applied (by the
// library, scene/scene_overrides.h), the command line's other overrides, the plugin and its create()
// held to its time limit, the output folder.
#include "app/prepare.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/commands.h"
#include "flight/flight.h"
#include "flight/stop.h"
#include "host/plugin_fault.h"
#include "render/media.h"  // kMaxFrames
#include "scene/scene_overrides.h"

namespace hummingbird {
namespace fs = std::filesystem;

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
  auto instance = plugin.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt,
                                start_reference(scene));
  watchdog.disarm();
  return instance;
}

namespace {

// The scene with --set and the command line's other overrides applied, its warnings printed.
// *scene_plugin is the scene's own controller.plugin; *plugin_key where a plugin problem is blamed:
// the option that named the plugin, or the scene's key.
Scene load_prepared_scene(const PrepareArgs& args, const std::string& who, std::string* scene_plugin,
                          std::string* plugin_key) {
  Scene scene = load_scene(args.scene, parse_overrides(args.set));
  for (const auto& w : scene.warnings) std::cerr << who << "warning: " << w << "\n";
  *scene_plugin = scene.controller.plugin;
  const bool set_plugin = overlapping(scene.overrides, "controller.plugin") != nullptr;
  *plugin_key = !args.controller.empty() ? "--controller: "
                : set_plugin             ? std::string(kSetOption) + ": controller.plugin: "
                                         : scene.path + ": controller.plugin: ";
  if (!args.controller.empty()) scene.controller.plugin = args.controller;
  if (args.duration) apply_duration(&scene, *args.duration);
  if (args.frames) check_frame_count(scene, args.duration.has_value());
  return scene;
}

// create() refuses only its config: the message blames controller.config, at its line (or the
// --set of it, whose lines would be those of the edited text).
void report_config_refused(const Scene& scene, const std::string& who, const PluginLoadError& e) {
  if (const SceneOverride* o = overlapping(scene.overrides, "controller.config")) {
    std::cerr << who << kSetOption << ": " << o->key << ": " << e.what() << "\n";
    return;
  }
  std::cerr << who << scene.path;
  if (scene.controller.config_line > 0) std::cerr << ":" << scene.controller.config_line;
  std::cerr << ": controller.config: " << e.what() << "\n";
}

// The output folder, opened: args.out, else output/<scene name>, with -<controller> when the command
// line chose another controller than the scene's (so it never replaces the scene's), and the suffix.
std::unique_ptr<OutputFolder> open_output_folder(const PrepareArgs& args, const Scene& scene,
                                                 const std::string& scene_plugin,
                                                 const ControllerPlugin& plugin) {
  std::string out = args.out;
  if (out.empty()) {
    out = "output/" + scene.name;
    if (!args.controller.empty() && args.controller != scene_plugin) out += "-" + folder_safe(plugin.name());
    out += args.out_suffix;
  }
  size_t files = 64;
  if (args.frames) files += static_cast<size_t>(std::floor(scene.simulation.duration * scene.output.fps)) + 1;
  return std::make_unique<OutputFolder>(out, args.command, args.force, args.writes, files);
}

}  // namespace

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
  std::string plugin_key;
  try {
    std::string scene_plugin;
    p->scene = load_prepared_scene(args, who, &scene_plugin, &plugin_key);
    stage = "while loading the controller plugin";
    p->plugin = std::make_unique<ControllerPlugin>(resolve_plugin(p->scene.controller.plugin, exe_dir));
    stage = "inside the controller's create()";
    try {
      p->controller = guarded_create(*p->plugin, p->scene, args.command);
    } catch (const PluginLoadError& e) {
      if (const int code = stopped()) return code;
      report_config_refused(p->scene, who, e);
      return kExitBadInput;
    }
    if (const int code = stopped()) return code;
    stage = "while examining the output folder";
    p->folder = open_output_folder(args, p->scene, scene_plugin, *p->plugin);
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

}  // namespace hummingbird
