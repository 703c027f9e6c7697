#include "host/home.h"

#include <dlfcn.h>
#include <limits.h>
#include <link.h>
#include <stdlib.h>
#include <unistd.h>

#include <filesystem>

namespace hummingbird {
namespace {

std::string canonical(const std::string& path) {
  char buf[PATH_MAX];
  return ::realpath(path.c_str(), buf) ? std::string(buf) : path;
}

std::string folder_of(const std::string& file) {
  const std::string path = canonical(file);
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

std::string executable() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string(".");
}

}  // namespace

std::string library_dir() {
  Dl_info info{};
  link_map* map = nullptr;
  // The link map names the shared object; the main program's has an empty name.
  if (::dladdr1(reinterpret_cast<void*>(&library_dir), &info, reinterpret_cast<void**>(&map),
                RTLD_DL_LINKMAP) != 0 &&
      map && map->l_name && map->l_name[0] != '\0')
    return folder_of(map->l_name);
  return folder_of(executable());
}

std::string installed_data_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path beside = (fs::path(dir) / ".." / "share" / "hummingbird").lexically_normal();
  std::error_code ec;
  if (fs::is_directory(beside, ec)) return beside.string();
  // A library installed away from bin/ (a Python module in <prefix>/lib/python3/dist-packages): the
  // data of the prefix it sits in, else of the prefix it was built for, as the plugin search path
  // falls back to those prefixes' plugins.
  if (const std::string prefix = installed_prefix(dir); !prefix.empty()) {
    const fs::path data = fs::path(prefix) / HB_INSTALL_DATADIR / "hummingbird";
    if (fs::is_directory(data, ec)) return data.string();
  }
  if (!fs::is_directory(HB_INSTALL_DATA_DIR, ec)) return beside.string();
  return HB_INSTALL_DATA_DIR;
}

std::string installed_prefix(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::path p = fs::path(canonical(dir)); p.has_relative_path(); p = p.parent_path())
    if (fs::is_directory(p / HB_INSTALL_LIBDIR / "hummingbird" / "plugins", ec)) return p.string();
  return "";
}

std::string installed_lib_dir(const std::string& dir) {
  const std::string prefix = installed_prefix(dir);
  return prefix.empty() ? "" : prefix + "/" HB_INSTALL_LIBDIR "/hummingbird";
}

std::string shipped_root() {
  const std::string dir = library_dir(), build = canonical(HB_BUILD_DIR);
  const bool in_build = dir == build || (dir.size() > build.size() && dir.compare(0, build.size(), build) == 0 &&
                                         dir[build.size()] == '/');
  return in_build ? build : dir;
}

}  // namespace hummingbird
