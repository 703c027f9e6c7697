// dlopen-based plugin loading with ABI checks, and the search path for plugins given by name. Files are
// checked with the ELF reader (plugin_file.h) before any dlopen().
#include "host/plugin_host.h"

#include <dirent.h>
#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "host/home.h"
#include "host/plugin_fault.h"
#include "host/plugin_file.h"

namespace hummingbird {
namespace {

constexpr size_t kMessageSize = 1024;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string message_or(const char* buf, const char* fallback) {
  return buf[0] ? std::string(buf, strnlen(buf, kMessageSize)) : std::string(fallback);
}

std::string plugin_message(const std::string& path, const PluginFileCheck& c) {
  return "controller plugin '" + path + "'" + describe_problem(c, HB_CONTROLLER_ENTRY_SYMBOL);
}

// The directory's canonical name, to visit each directory once even when the search path names it
// twice (HUMMINGBIRD_PLUGIN_PATH=build/plugins) or through a symlink; the name itself if it has none.
std::string canonical_dir(const std::string& d) {
  char buf[PATH_MAX];
  return ::realpath(d.c_str(), buf) ? std::string(buf) : d;
}

}  // namespace

hb_reference to_abi(const FlatOutputs& ref) {
  hb_reference r{};
  for (int i = 0; i < 3; ++i) {
    r.o[i] = ref.o(i);
    r.v[i] = ref.v(i);
    r.a[i] = ref.a(i);
    r.jerk[i] = ref.jerk(i);
    r.snap[i] = ref.snap(i);
  }
  r.yaw = ref.yaw;
  r.yaw_rate = ref.yaw_rate;
  r.yaw_acceleration = ref.yaw_acceleration;
  return r;
}

ConfigRejected::ConfigRejected(const std::string& plugin_name, const std::string& plugin_path,
                               const std::string& why)
    : PluginLoadError("controller '" + plugin_name + "' (" + plugin_path + ") rejected its config: " + why),
      name(plugin_name),
      path(plugin_path),
      reason(why) {}

std::vector<std::string> plugin_search_path(const std::string& exe_dir) {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("HUMMINGBIRD_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string d;
    while (std::getline(ss, d, ':'))
      if (!d.empty()) dirs.push_back(d);
  }
  dirs.push_back(exe_dir + "/plugins");
  dirs.push_back(exe_dir);
  dirs.push_back(exe_dir + "/../lib/hummingbird/plugins");
  std::error_code ec;
  // A library installed away from bin/ to a prefix chosen at install time (host/home.h).
  const std::string lib = installed_lib_dir(exe_dir);
  if (!lib.empty() &&
      !std::filesystem::equivalent(lib + "/plugins", exe_dir + "/../lib/hummingbird/plugins", ec))
    dirs.push_back(lib + "/plugins");
  dirs.push_back(HB_INSTALL_PLUGIN_DIR);
  return dirs;
}

std::string resolve_plugin(const std::string& name_or_path, const std::string& exe_dir) {
  if (name_or_path.find('/') != std::string::npos || ends_with(name_or_path, ".so")) {
    const PluginFileCheck c = check_plugin_path(name_or_path);
    if (!c.ok()) throw PluginLoadError(plugin_message(name_or_path, c));
    return name_or_path;
  }
  std::string looked;
  for (const auto& d : plugin_search_path(exe_dir)) {
    const std::string candidate = d + "/" + name_or_path + ".so";
    const PluginFileCheck c = check_plugin_path(candidate);
    if (c.ok()) return candidate;
    looked += "\n  " + candidate;
    // Say why a candidate that is there was passed over; a missing one needs no note.
    if (c.status != PluginFileStatus::kMissing) looked += " (exists but" + describe_problem(c, "") + ")";
  }
  // The name a plugin reports, as `hummingbird plugins` lists it (lqri_hover in my_controller.so).
  for (const PluginInfo& p : list_plugins(exe_dir))
    if (p.name == name_or_path) return p.path;
  throw PluginLoadError("controller plugin '" + name_or_path + "' not found; looked for:" + looked +
                        "\nand for a plugin that reports this name in every .so file of those folders" +
                        "\n(run `hummingbird plugins` to list the plugins found, or give a path)");
}

namespace {

// Notes a file or folder the listing passed over, and why, when the caller asked (skipped not null).
void skip(std::vector<SkippedPlugin>* skipped, const std::string& path, const std::string& reason) {
  if (skipped) skipped->push_back({path, reason});
}

// The .so files of folder d, sorted; false when it cannot be listed (a folder of the search path that
// is not there is normal, the install prefix's say, and not noted).
bool so_files(const std::string& d, std::vector<SkippedPlugin>* skipped, std::vector<std::string>* files) {
  DIR* dir = ::opendir(d.c_str());
  if (!dir) {
    if (errno != ENOENT && errno != ENOTDIR)
      skip(skipped, d, std::string("cannot be listed: ") + std::strerror(errno));
    return false;
  }
  while (dirent* e = ::readdir(dir)) {
    const std::string f = e->d_name;
    if (f.size() > 3 && ends_with(f, ".so")) files->push_back(f);
  }
  ::closedir(dir);
  std::sort(files->begin(), files->end());
  return true;
}

// The plugin at path, listed in *out when resolve_plugin would pick it for its name (stem) and it
// loads; else skipped, saying why. taken: name -> the file picked for it so far.
void list_one(const std::string& path, const std::string& stem, std::map<std::string, std::string>& taken,
              std::vector<PluginInfo>* out, std::vector<SkippedPlugin>* skipped) {
  // As resolve_plugin: only a regular file is a candidate for its name, and the first one wins.
  const PluginFileCheck where = check_plugin_path(path);
  if (!where.ok()) return skip(skipped, path, problem_reason(where, HB_CONTROLLER_ENTRY_SYMBOL));
  const auto first = taken.find(stem);
  if (first != taken.end())
    return skip(skipped, path, "hidden by " + first->second + ", found first for the name '" + stem + "'");
  taken[stem] = path;
  const PluginFileCheck c = check_plugin_file(path, HB_CONTROLLER_ENTRY_SYMBOL);
  if (!c.ok()) return skip(skipped, path, problem_reason(c, HB_CONTROLLER_ENTRY_SYMBOL));
  try {
    const ControllerPlugin p(path);
    out->push_back({p.name(), p.path(), p.description(), p.abi_version()});
  } catch (const PluginLoadError& e) {
    // Exports the entry point but cannot be loaded or is of another ABI: not usable by `run`.
    const std::string what = e.what(), lead = "controller plugin '" + path + "' ";
    skip(skipped, path, what.compare(0, lead.size(), lead) == 0 ? what.substr(lead.size()) : what);
  }
}

}  // namespace

std::vector<PluginInfo> list_plugins(const std::string& exe_dir, std::vector<SkippedPlugin>* skipped) {
  std::vector<PluginInfo> out;
  std::map<std::string, std::string> taken;  // Name -> the file resolve_plugin would pick for it.
  std::set<std::string> visited;
  for (const auto& d : plugin_search_path(exe_dir)) {
    std::vector<std::string> files;
    if (!visited.insert(canonical_dir(d)).second || !so_files(d, skipped, &files)) continue;
    for (const auto& f : files) list_one(d + "/" + f, f.substr(0, f.size() - 3), taken, &out, skipped);
  }
  return out;
}

ControllerPlugin::ControllerPlugin(const std::string& path) : path_(path) {
  // Read, not loaded, first: a file that is not a controller plugin never gets its constructors run.
  const PluginFileCheck c = check_plugin_file(path, HB_CONTROLLER_ENTRY_SYMBOL);
  if (!c.ok()) throw PluginLoadError(plugin_message(path, c));
  // dlopen() searches the library path for a name without '/': load exactly the file just checked.
  const std::string load_as = path.find('/') == std::string::npos ? "./" + path : path;
  install_plugin_fault_handlers();  // Its constructors and every call below are watched from here on.
  {
    const PluginCall mark(path_.c_str(), "loading (its constructors)");
    handle_ = ::dlopen(load_as.c_str(), RTLD_NOW | RTLD_LOCAL);
  }
  if (!handle_) {
    const char* err = ::dlerror();
    throw PluginLoadError("controller plugin '" + path +
                          "' cannot be loaded: " + (err ? err : "unknown dlopen error"));
  }
  ::dlerror();
  void* sym = ::dlsym(handle_, HB_CONTROLLER_ENTRY_SYMBOL);
  if (!sym) {
    ::dlclose(handle_);
    throw PluginLoadError("controller plugin '" + path + "' has no entry point '" +
                          HB_CONTROLLER_ENTRY_SYMBOL +
                          "' (is it a Hummingbird controller? see README, \"Writing a controller\")");
  }
  const auto entry = reinterpret_cast<hb_controller_entry_fn>(sym);
  const void* descriptor;
  {
    const PluginCall mark(path_.c_str(), "its entry point");
    descriptor = entry();
  }
  const std::string problem = check_descriptor(descriptor);
  if (!problem.empty()) {
    ::dlclose(handle_);
    throw PluginLoadError("controller plugin '" + path + "' refused: " + problem);
  }
}

std::string ControllerPlugin::check_descriptor(const void* descriptor) {
  if (!descriptor) return "its entry point returned NULL";
  // abi_version and struct_size lead both versions' descriptors.
  const auto* head = static_cast<const hb_controller_api_v1*>(descriptor);
  const uint32_t version = head->abi_version;
  if (version != HB_CONTROLLER_ABI_VERSION && version != HB_CONTROLLER_ABI_VERSION_1)
    return "it was built for controller ABI version " + std::to_string(version) +
           ", this simulator speaks versions " + std::to_string(HB_CONTROLLER_ABI_VERSION_1) + " and " +
           std::to_string(HB_CONTROLLER_ABI_VERSION) + "; rebuild it against this SDK";
  const size_t expected = version == HB_CONTROLLER_ABI_VERSION_1 ? sizeof(hb_controller_api_v1)
                                                                  : sizeof(hb_controller_api);
  if (head->struct_size != expected)
    return "its version-" + std::to_string(version) + " hb_controller_api is " +
           std::to_string(head->struct_size) + " bytes, expected " + std::to_string(expected) +
           "; rebuild it against this SDK";
  const char* name;
  const char* description;
  bool complete;
  if (version == HB_CONTROLLER_ABI_VERSION_1) {
    api_v1_ = head;
    name = api_v1_->name, description = api_v1_->description;
    complete = api_v1_->create && api_v1_->update && api_v1_->destroy;
  } else {
    api_ = static_cast<const hb_controller_api*>(descriptor);
    name = api_->name, description = api_->description;
    complete = api_->create && api_->update && api_->destroy;
  }
  if (!complete || !name) return "its descriptor lacks a name or the create, update or destroy function";
  abi_version_ = version;
  name_ = name;
  description_ = description ? description : "";
  return "";
}

ControllerPlugin::~ControllerPlugin() {
  if (handle_) ::dlclose(handle_);
}

std::unique_ptr<ControllerPlugin::Instance> ControllerPlugin::create(const Vehicle& vehicle,
                                                                     const std::string& config_json, double dt,
                                                                     const FlatOutputs& reference0) const {
  const hb_vehicle abi = to_abi(vehicle);
  const hb_reference ref0 = to_abi(reference0);
  char err[kMessageSize] = {0};
  void* self = nullptr;
  {
    const PluginCall mark(name_.c_str(), "create()");
    self = api_ ? api_->create(&abi, config_json.c_str(), dt, &ref0, err, sizeof err)
                : api_v1_->create(&abi, config_json.c_str(), dt, err, sizeof err);
  }
  if (!self) throw ConfigRejected(name_, path_, message_or(err, "create() returned NULL without a message"));
  return std::unique_ptr<Instance>(new Instance(*this, self));
}

ControllerPlugin::Instance::~Instance() {
  const PluginCall mark(plugin_.name_.c_str(), "destroy()");
  if (plugin_.api_) {
    plugin_.api_->destroy(self_);
  } else {
    plugin_.api_v1_->destroy(self_);
  }
}

void ControllerPlugin::Instance::reset() {
  const auto reset = plugin_.api_ ? plugin_.api_->reset : plugin_.api_v1_->reset;
  if (!reset) return;
  char err[kMessageSize] = {0};
  const PluginCall mark(plugin_.name_.c_str(), "reset()");
  if (reset(self_, err, sizeof err) != HB_OK)
    throw ControllerError("controller '" + plugin_.name_ +
                          "' reset() failed: " + message_or(err, "no message"));
}

Eigen::Vector4d ControllerPlugin::Instance::update(double t, const State12& x, const FlatOutputs& ref) {
  char err[kMessageSize] = {0};
  double ubar[HB_INPUT_SIZE] = {0, 0, 0, 0};
  int status;
  {
    const PluginCall mark(plugin_.name_.c_str(), "update()", t);
    if (plugin_.api_) {
      const hb_reference r = to_abi(ref);
      status = plugin_.api_->update(self_, t, x.data(), &r, ubar, err, sizeof err);
    } else {
      status = plugin_.api_v1_->update(self_, t, x.data(), ubar, err, sizeof err);
    }
  }
  std::ostringstream at;
  if (status != HB_OK) {
    at.precision(6);
    at << "controller '" << plugin_.name_ << "' update() failed at t = " << t
       << " s: " << message_or(err, "no message");
    throw ControllerError(at.str());
  }
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(ubar[i])) {
      at << "controller '" << plugin_.name_ << "' returned a non-finite ubar" << i + 1 << " = " << ubar[i]
         << " at t = " << t << " s";
      throw ControllerError(at.str());
    }
  }
  return Eigen::Vector4d(ubar[0], ubar[1], ubar[2], ubar[3]);
}

}  // namespace hummingbird
