// The loader of the OSMesa module (hummingbird_render.so): where it is looked for (the build's own
// folder for a library of the build tree, the install's own lib/hummingbird for an installed one,
// both from the folder of the file holding the library: host/home.h),
// and the checks made on the file before dlopen() runs any of its code, as for controller plugins
// (host/plugin_file.h): a regular file, an ELF shared object for this CPU whose loadable segments lie
// in the file, and the version string read from the file. Only then is it loaded.
#include <dlfcn.h>
#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>

#include "host/home.h"
#include "host/plugin_file.h"
#include "render/renderer.h"

namespace hummingbird {
namespace {

using CreateFn = Renderer* (*)(int, int, char*, unsigned long);
CreateFn g_create = nullptr;
std::atomic<bool> g_loaded{false};

constexpr const char* kModuleName = "hummingbird_render.so";
constexpr const char* kVersionSymbol = "hb_render_module_abi";
constexpr const char* kWantedVersion = "hummingbird " HB_VERSION;

std::string canonical(const std::string& p) {
  char buf[PATH_MAX];
  return ::realpath(p.c_str(), buf) ? std::string(buf) : p;
}

// Whether `dir` is `root` or a folder under it (both canonical).
bool within(const std::string& dir, const std::string& root) {
  return dir == root ||
         (dir.size() > root.size() && dir.compare(0, root.size(), root) == 0 && dir[root.size()] == '/');
}

// Why the file at `path` is not this program's module, or "" when it may be loaded.
std::string refusal(const std::string& path) {
  std::string version;
  const PluginFileCheck c = read_string_symbol(path, kVersionSymbol, &version);
  if (c.status == PluginFileStatus::kMissing) return "no such file";
  if (c.status == PluginFileStatus::kNoEntry)
    return "not a Hummingbird rendering module: it has no version string '" + std::string(kVersionSymbol) +
           "' (" + c.detail + ")";
  if (!c.ok()) return problem_reason(c, kVersionSymbol);
  if (version != kWantedVersion)
    return "the rendering module of '" + version.substr(0, 80) + "', this program is '" + kWantedVersion +
           "'";
  return "";
}

// dlopen()s the first module that passes the checks. Throws naming every place tried and why.
CreateFn open_module() {
  std::string tried;
  bool any_there = false;
  for (const std::string& path : render_module_paths(library_dir())) {
    std::string why = refusal(path);
    if (why.empty()) {
      void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        const char* err = ::dlerror();
        why = std::string("cannot be loaded: ") + (err ? err : "unknown dlopen error");
      } else if (const auto create = reinterpret_cast<CreateFn>(::dlsym(handle, "hb_render_module_create"))) {
        return create;  // Kept loaded for the life of the process.
      } else {
        why = "not a Hummingbird rendering module: it has no function 'hb_render_module_create'";
        ::dlclose(handle);
      }
    }
    any_there = any_there || why != "no such file";
    tried += "\n  " + path + ": " + why;
  }
  throw std::runtime_error(std::string("the rendering module ") + kModuleName +
                           (any_there ? " was refused" : " was not found") + "; looked for:" + tried);
}

}  // namespace

std::vector<std::string> render_module_paths(const std::string& program_dir) {
  const std::string dir = canonical(program_dir), build = canonical(HB_BUILD_RENDER_DIR);
  if (within(dir, build)) return {build + "/" + kModuleName};
  std::vector<std::string> paths{canonical(dir + "/../" HB_INSTALL_LIBDIR "/hummingbird") + "/" +
                                 kModuleName};
  if (const std::string lib = installed_lib_dir(dir); !lib.empty()) {
    const std::string there = canonical(lib) + "/" + kModuleName;
    if (there != paths.front()) paths.push_back(there);
  }
  const std::string configured = canonical(HB_INSTALL_RENDER_DIR) + "/" + kModuleName;
  if (std::find(paths.begin(), paths.end(), configured) == paths.end()) paths.push_back(configured);
  return paths;
}

std::unique_ptr<Renderer> load_renderer(int width, int height) {
  static std::mutex mutex;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (!g_create) g_create = open_module();
    g_loaded = true;
  }
  char error[512] = "";
  std::unique_ptr<Renderer> r(g_create(width, height, error, sizeof error));
  if (!r) throw std::runtime_error(error);
  return r;
}

bool renderer_loaded() { return g_loaded; }

}  // namespace hummingbird
