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
#include "trajectory/reference.h"

namespace hummingbird {

// A plugin cannot be found, read or loaded, is not a controller plugin, or is of another ABI: bad input
// (exit 2) that the caller blames on controller.plugin (or --controller).
struct PluginLoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The plugin loaded fine but its create() refused the scene's controller.config: also bad input
// (exit 2), and a PluginLoadError so older catch sites still work, but the caller blames
// controller.config, not controller.plugin. Catch it before PluginLoadError.
// what() is "controller 'NAME' (PATH) rejected its config: REASON".
struct ConfigRejected : PluginLoadError {
  ConfigRejected(const std::string& plugin_name, const std::string& plugin_path, const std::string& why);
  std::string name;    // As the plugin reports it.
  std::string path;    // The plugin file.
  std::string reason;  // create()'s own message (or a note that it gave none).
};
// The controller failed during a run (error code, non-finite output, exception): exit 1.
struct ControllerError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A controller as a flight drives it: reset() once before the first sample, then update() at every
// sample with what the sensors hand it and the scene's reference at that time. A plugin's instance is
// one; a caller of the library (api/hummingbird/api.h) may fly any object of its own, in process.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void reset() {}
  // ubar, the desired input (u1, u2, u3 in N m, u4 in N), for the state y and the reference ref at t.
  // Throws ControllerError (or any std::exception, reported as a controller error) when it cannot give
  // one.
  virtual Eigen::Vector4d update(double t, const State12& y, const FlatOutputs& ref) = 0;
};

// The reference as the plugin ABI hands it over.
hb_reference to_abi(const FlatOutputs& ref);

struct PluginInfo {
  std::string name;  // As the plugin reports it.
  std::string path;  // Where it was found.
  std::string description;
  uint32_t abi_version = HB_CONTROLLER_ABI_VERSION;  // 1 (sees no reference) or 2.
};

// Directories searched for a plugin given by name, in order: $HUMMINGBIRD_PLUGIN_PATH (':'-separated),
// <exe_dir>/plugins, <exe_dir>, <exe_dir>/../lib/hummingbird/plugins, the install prefix's; exe_dir is
// the library's home (host/home.h: library_dir() for the command line, shipped_root() for the API).
std::vector<std::string> plugin_search_path(const std::string& exe_dir);
// A name ("pd_hover") is looked up as <dir>/<name>.so along the search path: the first regular file of
// that name wins; a directory, device or FIFO of that name is passed over. Anything with a '/' or ending
// in .so is taken as a path. Throws PluginLoadError naming every place it looked (and what it passed
// over and why), or for a path, why it is not a file: missing, a directory, not a regular file.
// When no <name>.so is there, the first plugin list_plugins lists under that name (the name the
// plugin itself reports) is chosen, so every name `hummingbird plugins` shows can be given.
std::string resolve_plugin(const std::string& name_or_path, const std::string& exe_dir);

// A .so file on the search path that list_plugins did not list, and why.
struct SkippedPlugin {
  std::string path;
  std::string reason;  // E.g. "has no entry point 'hummingbird_controller': ...", "is a directory, ...".
};
// Every loadable plugin along the search path, the same file per name that resolve_plugin would pick
// (the first regular <name>.so). Files are checked with the ELF reader (plugin_file.h) WITHOUT loading;
// only those that define the entry point are dlopen()ed to read their name and description. A file that
// fails any check (or whose dlopen or ABI check fails) is left out and, when `skipped` is given,
// appended there with the reason; so is a later file hidden by an earlier one of the same name.
// Never throws for a bad file.
std::vector<PluginInfo> list_plugins(const std::string& exe_dir,
                                     std::vector<SkippedPlugin>* skipped = nullptr);

class ControllerPlugin {
 public:
  // Checks the file without loading it (check_plugin_file: a readable regular ELF shared object for
  // this CPU that defines the entry point), then loads and checks the ABI; throws PluginLoadError.
  // A foreign library's constructors therefore never run here.
  explicit ControllerPlugin(const std::string& path);
  ~ControllerPlugin();
  ControllerPlugin(const ControllerPlugin&) = delete;
  ControllerPlugin& operator=(const ControllerPlugin&) = delete;

  const std::string& name() const { return name_; }
  const std::string& path() const { return path_; }
  const std::string& description() const { return description_; }
  // The ABI the plugin was built for: HB_CONTROLLER_ABI_VERSION_1 (flown without the reference) or
  // HB_CONTROLLER_ABI_VERSION.
  uint32_t abi_version() const { return abi_version_; }

  // A controller instance; several may live at once (the comparator's closed-loop mode runs two).
  class Instance : public Controller {
   public:
    ~Instance() override;
    Instance(const Instance&) = delete;
    Instance& operator=(const Instance&) = delete;
    void reset() override;  // Throws ControllerError.
    // One sample: ubar for state x and reference ref at t (a version-1 plugin is not handed ref).
    // Throws ControllerError on an error code or a non-finite ubar.
    Eigen::Vector4d update(double t, const State12& x, const FlatOutputs& ref) override;

   private:
    friend class ControllerPlugin;
    Instance(const ControllerPlugin& plugin, void* self) : plugin_(plugin), self_(self) {}
    const ControllerPlugin& plugin_;
    void* self_;
  };
  // Throws ConfigRejected (a PluginLoadError) with the plugin's own message when it rejects its config.
  // reference0: the reference at t = 0 (hover at the origin with yaw 0 when not given).
  std::unique_ptr<Instance> create(const Vehicle& vehicle, const std::string& config_json, double dt,
                                   const FlatOutputs& reference0 = FlatOutputs{}) const;

 private:
  // The descriptor's problem, or "" when it is one this host flies.
  std::string check_descriptor(const void* descriptor);
  std::string path_, name_, description_;
  void* handle_ = nullptr;
  uint32_t abi_version_ = 0;
  const hb_controller_api* api_ = nullptr;        // Version 2.
  const hb_controller_api_v1* api_v1_ = nullptr;  // Version 1.
};

}  // namespace hummingbird
