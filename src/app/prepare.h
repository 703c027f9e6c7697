// What `run` and `compare` both do before simulating: load the scene, apply command-line overrides,
// load the controller plugin, let it check its config, and make the output folder ready. Every
// failure is bad input: one message on stderr naming the file, key and line, and exit status 2.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "host/plugin_host.h"
#include "scene/scene.h"

namespace hummingbird {

struct Prepared {
  Scene scene;
  std::unique_ptr<ControllerPlugin> plugin;
  std::unique_ptr<ControllerPlugin::Instance> controller;  // Created from the scene's config.
  std::string out;                                         // The output folder, ready and empty.
};

struct PrepareArgs {
  const char* command;  // "run" or "compare", for messages.
  std::string scene;
  std::string controller;          // Overrides controller.plugin when not empty.
  std::optional<double> duration;  // Overrides simulation.duration.
  std::string out;                 // Default: output/<scene name><out_suffix>.
  std::string out_suffix;
};

// Returns false after printing the message when anything is bad input.
bool prepare(const PrepareArgs& args, const std::string& exe_dir, Prepared* p);

}  // namespace hummingbird
