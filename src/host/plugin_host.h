// The controller host: finds controller plugins by name or path, loads them with dlopen, checks the
// ABI version and struct size, and drives create / reset / update / destroy. Everything the plugin
// says goes back to the user: dlerror() text, and create's and update's own messages.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/euler_ode.h"
#include "core/vehicle.h"
#include "hummingbird/controller.h"

namespace hummingbird {

// A plugin cannot be found, loaded, is of another ABI, or rejected its config: bad input (exit 2).
struct PluginLoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The controller failed during a run (error code, non-finite output, exception): exit 1.
struct ControllerError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PluginInfo {
  std::string name;  // As the plugin reports it.
  std::string path;  // Where it was found.
  std::string description;
};

// Directories searched for a plugin given by name, in order: $HUMMINGBIRD_PLUGIN_PATH (':'-separated),
// <exe_dir>/plugins, <exe_dir>, <exe_dir>/../lib/hummingbird/plugins, the install prefix's.
std::vector<std::string> plugin_search_path(const std::string& exe_dir);
// A name ("pd_hover") is looked up as <dir>/<name>.so along the search path; anything with a '/' or
// ending in .so is taken as a path. Throws PluginLoadError naming every place it looked.
std::string resolve_plugin(const std::string& name_or_path, const std::string& exe_dir);
// Every loadable plugin along the search path (the first of each name wins, as for lookups).
std::vector<PluginInfo> list_plugins(const std::string& exe_dir);

class ControllerPlugin {
 public:
  // Loads and checks; throws PluginLoadError.
  explicit ControllerPlugin(const std::string& path);
  ~ControllerPlugin();
  ControllerPlugin(const ControllerPlugin&) = delete;
  ControllerPlugin& operator=(const ControllerPlugin&) = delete;

  const std::string& name() const { return name_; }
  const std::string& path() const { return path_; }
  const std::string& description() const { return description_; }

  // A controller instance; several may live at once (the comparator's closed-loop mode runs two).
  class Instance {
   public:
    ~Instance();
    Instance(const Instance&) = delete;
    Instance& operator=(const Instance&) = delete;
    void reset();  // Throws ControllerError.
    // One sample: ubar for state x at t. Throws ControllerError on an error code or a non-finite ubar.
    Eigen::Vector4d update(double t, const State12& x);

   private:
    friend class ControllerPlugin;
    Instance(const ControllerPlugin& plugin, void* self) : plugin_(plugin), self_(self) {}
    const ControllerPlugin& plugin_;
    void* self_;
  };
  // Throws PluginLoadError with the plugin's own message when it rejects its config.
  std::unique_ptr<Instance> create(const Vehicle& vehicle, const std::string& config_json, double dt) const;

 private:
  std::string path_, name_, description_;
  void* handle_ = nullptr;
  const hb_controller_api* api_ = nullptr;
};

}  // namespace hummingbird
