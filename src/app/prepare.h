// What `run` and `compare` both do before simulating: load the scene, apply command-line overrides,
// load the controller plugin, let it check its config, and open the output folder (locked, checked
// to hold nothing but this command's earlier results, with a fresh staging folder to write into).
// Every failure is bad input: one message on stderr naming the file, key and line, and exit status 2,
// and the output folder is left as it was.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "output/output_folder.h"
#include "host/home.h"
#include "host/plugin_host.h"
#include "scene/scene.h"

namespace hummingbird {

struct Prepared {
  Scene scene;
  std::unique_ptr<ControllerPlugin> plugin;
  std::unique_ptr<ControllerPlugin::Instance> controller;  // Created from the scene's config.
  std::unique_ptr<OutputFolder> folder;                    // Write into folder->staging().
};

struct PrepareArgs {
  const char* command;  // "run" or "compare": messages and the output folder's manifest.
  std::string scene;
  std::string controller;          // Overrides controller.plugin when not empty.
  std::optional<double> duration;  // Overrides simulation.duration.
  std::string out;                 // Default: output/<scene name>[-<controller>]<out_suffix>.
  std::string out_suffix;
  bool force = false;               // Write beside files this command did not write.
  bool frames = false;              // Frames will be rendered: the frame count is capped.
  std::vector<std::string> writes;  // Top-level names the command writes (see OutputFolder).
  std::vector<std::string> set;     // --set KEY=VALUE overrides, applied to the scene file's text.
};

// Returns 0 when everything is ready, else the exit status after printing the message: 2 for bad
// input, 128 + N when signal N asked to stop during preparation (nothing is written then).
int prepare(const PrepareArgs& args, const std::string& exe_dir, Prepared* p);

// plugin.create() for the scene's vehicle, config and dt, held to controller.time_limit and ended
// by a stop request (both end the process: a create() that does not return cannot be abandoned).
std::unique_ptr<ControllerPlugin::Instance> guarded_create(const ControllerPlugin& plugin, const Scene& scene,
                                                           const char* command);

// A scene path as given, or, when it is relative and does not exist, the installed copy
// (<exe_dir>/../share/hummingbird/<path>, so `scenes/hover.yaml` works from any folder).
std::string find_scene(const std::string& path, const std::string& exe_dir);
// The same for any installed file (noun names it in the note, e.g. "sweep file").
std::string find_installed(const std::string& path, const std::string& exe_dir, const std::string& noun);

// The default output folder's name part for a controller given on the command line: its name with
// anything but letters, digits, '_', '-' and '.' replaced by '_'.
std::string folder_safe(const std::string& name);

}  // namespace hummingbird
