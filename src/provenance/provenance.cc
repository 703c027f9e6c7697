// Collecting the provenance of this process: the dynamic linker's list of loaded objects
// (dl_iterate_phdr) names the BLAS, LAPACK and Simbody actually in use, each resolved through its
// symbolic links (Debian's alternatives) to the real file; the loaded Simbody reports its own
// version and build; files are hashed with sha256. Then the JSON form, and the comparison that
// `sweep --resume` and the MPI ranks use.
#include "provenance/provenance.h"

#include <dlfcn.h>
#include <limits.h>
#include <link.h>
#include <stdlib.h>

#include <algorithm>

#include "platform/blas_threads.h"

// Declared in simbody/internal/common.h (not included: it pulls in all of SimTKcommon).
extern "C" void SimTK_version_simbody(int* major, int* minor, int* build);
extern "C" void SimTK_about_simbody(const char* key, int maxlen, char* value);

#ifndef HB_VERSION
#define HB_VERSION "unknown"
#endif
#ifndef HB_DESIGNS_LINKAGE
#define HB_DESIGNS_LINKAGE "system LAPACK"
#endif

namespace hummingbird {
namespace {

std::string real_path(const std::string& path) {
  char buf[PATH_MAX];
  return ::realpath(path.c_str(), buf) ? std::string(buf) : path;
}

std::string base_name(const std::string& path) { return path.substr(path.rfind('/') + 1); }

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// The real paths of every loaded shared object (the program itself has an empty name: left out).
std::vector<std::string> loaded_objects() {
  std::vector<std::string> out;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        if (info->dlpi_name && *info->dlpi_name)
          static_cast<std::vector<std::string>*>(data)->push_back(info->dlpi_name);
        return 0;
      },
      &out);
  return out;
}

// The loaded objects whose file name (as loaded, or its real file) starts with one of prefixes,
// as real paths joined by ", ".
std::string loaded_matching(const std::vector<std::string>& objects,
                            std::initializer_list<const char*> prefixes) {
  std::vector<std::string> found;
  for (const std::string& o : objects) {
    const std::string real = real_path(o);
    for (const char* p : prefixes)
      if (starts_with(base_name(o), p) || starts_with(base_name(real), p)) {
        if (std::find(found.begin(), found.end(), real) == found.end()) found.push_back(real);
        break;
      }
  }
  std::string s;
  for (const std::string& f : found) s += (s.empty() ? "" : ", ") + f;
  return s;
}

SimbodyBuild simbody_build(const std::vector<std::string>& objects) {
  SimbodyBuild b;
  int major = 0, minor = 0, build = 0;
  SimTK_version_simbody(&major, &minor, &build);
  b.version = std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
  char debug[64] = {};
  SimTK_about_simbody("debug", sizeof debug - 1, debug);
  b.build = debug;
  b.library = loaded_matching(objects, {"libSimTKsimbody"});
  b.origin = simbody_origin(b.library);
#ifdef NDEBUG
  b.program_ndebug = true;
#endif
  return b;
}

FileStamp stamp(const NamedFile& f) {
  return {f.what, f.path, f.text ? sha256_hex(*f.text) : sha256_file(f.path)};
}

nlohmann::json stamps_json(const std::vector<FileStamp>& files, const char* what_key) {
  nlohmann::json a = nlohmann::json::array();
  for (const FileStamp& f : files) a.push_back({{what_key, f.what}, {"path", f.path}, {"sha256", f.sha256}});
  return a;
}

std::vector<FileStamp> stamps_from(const nlohmann::json& a, const char* what_key) {
  std::vector<FileStamp> out;
  if (!a.is_array()) return out;
  for (const auto& f : a)
    if (f.is_object()) out.push_back({f.value(what_key, ""), f.value("path", ""), f.value("sha256", "")});
  return out;
}

std::string short_hash(const std::string& h) { return h.empty() ? "unreadable" : h.substr(0, 12); }

// The files of one kind that differ, one phrase each ("the sweep file differs: ...").
void compare_files(const std::vector<FileStamp>& a, const std::vector<FileStamp>& b, const char* kind,
                   const std::string& a_label, const std::string& b_label, std::vector<std::string>* out) {
  if (a.size() != b.size()) {
    // Name what only one side has (the --set overrides of a sweep, say).
    const auto only = [](const std::vector<FileStamp>& x, const std::vector<FileStamp>& y) {
      std::string names;
      for (const FileStamp& f : x)
        if (std::none_of(y.begin(), y.end(), [&](const FileStamp& g) { return g.what == f.what; }))
          names += (names.empty() ? "" : ", ") + f.what;
      return names;
    };
    std::string what = std::string("the number of ") + kind + " files differs: " + std::to_string(a.size()) +
                       " " + a_label + ", " + std::to_string(b.size()) + " " + b_label;
    if (const std::string x = only(a, b); !x.empty()) what += " (" + x + " only " + a_label + ")";
    if (const std::string y = only(b, a); !y.empty()) what += " (" + y + " only " + b_label + ")";
    out->push_back(what);
    return;
  }
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].sha256 == b[i].sha256 && !a[i].sha256.empty()) continue;
    const std::string name =
        std::string(kind) == "plugin" ? "the plugin of controller '" + b[i].what + "'" : "the " + b[i].what;
    out->push_back(name + " differs: " + a[i].path + " " + a_label + " (sha256 " + short_hash(a[i].sha256) +
                   "), " + b[i].path + " " + b_label + " (sha256 " + short_hash(b[i].sha256) + ")");
  }
}

void compare_field(const char* name, const std::string& a, const std::string& b, const std::string& a_label,
                   const std::string& b_label, std::vector<std::string>* out) {
  if (a == b) return;
  const auto shown = [](const std::string& s) { return s.empty() ? std::string("none") : s; };
  out->push_back(std::string(name) + " " + shown(a) + " " + a_label + ", " + shown(b) + " " + b_label);
}

// The object a global lookup of symbol finds, as SimTKmath's undefined LAPACK and BLAS references
// are bound: "linked statically" when it is the object this code is linked into (the program).
std::string calls_bound_to(const char* symbol) {
  void* f = ::dlsym(RTLD_DEFAULT, symbol);
  Dl_info where{}, self{};
  if (!f || !::dladdr(f, &where) || !where.dli_fname) return "none";
  if (::dladdr(reinterpret_cast<void*>(&calls_bound_to), &self) && self.dli_fbase == where.dli_fbase)
    return "linked statically";
  return real_path(where.dli_fname);
}

}  // namespace

std::string simbody_origin(const std::string& library) {
  if (library.find("/hummingbird/simbody-") != std::string::npos) return "Release build by scripts/setup.sh";
  // Installed beside the rendering module: only a Release build is ever copied there (src/CMakeLists.txt).
  if (library.find("/hummingbird/libSimTKsimbody") != std::string::npos)
    return "Release build by scripts/setup.sh, installed";
  return starts_with(library, "/usr/") ? "Debian package" : "other";
}

NumericEnvironment numeric_environment() {
  const std::vector<std::string> objects = loaded_objects();
  NumericEnvironment n;
  n.blas = loaded_matching(objects, {"libblas.", "libopenblas", "libblis", "libmkl_rt", "libflexiblas"});
  n.lapack = loaded_matching(objects, {"liblapack.", "libopenblas", "libmkl_rt", "libflexiblas"});
  n.designs = HB_DESIGNS_LINKAGE;
  n.lapack_calls = calls_bound_to("dgetrf_");
  n.blas_calls = calls_bound_to("dgemm_");
  n.blas_threads = blas_threads();
  n.simbody = simbody_build(objects);
  return n;
}

Provenance collect_provenance(const std::vector<NamedFile>& plugins, const std::vector<NamedFile>& inputs) {
  Provenance p;
  p.version = HB_VERSION;
  p.numerics = numeric_environment();
  for (const NamedFile& f : inputs) p.inputs.push_back(stamp(f));
  for (const NamedFile& f : plugins) p.plugins.push_back(stamp(f));
  return p;
}

nlohmann::json to_json(const NumericEnvironment& n) {
  const SimbodyBuild& s = n.simbody;
  return {{"blas", n.blas},
          {"lapack", n.lapack},
          {"designs", n.designs},
          {"lapack_calls", n.lapack_calls},
          {"blas_calls", n.blas_calls},
          {"blas_threads", n.blas_threads},
          {"simbody",
           {{"version", s.version},
            {"library", s.library},
            {"build", s.build},
            {"origin", s.origin},
            {"program_ndebug", s.program_ndebug}}}};
}

nlohmann::json to_json(const Provenance& p) {
  nlohmann::json j = {{"version", p.version}, {"numeric_environment", to_json(p.numerics)}};
  if (!p.inputs.empty()) j["inputs"] = stamps_json(p.inputs, "what");
  j["plugins"] = stamps_json(p.plugins, "controller");
  return j;
}

Provenance provenance_from_json(const nlohmann::json& j) {
  Provenance p;
  if (!j.is_object()) return p;
  p.version = j.value("version", "");
  const nlohmann::json n = j.value("numeric_environment", nlohmann::json::object());
  p.numerics.blas = n.value("blas", "");
  p.numerics.lapack = n.value("lapack", "");
  p.numerics.designs = n.value("designs", "");
  p.numerics.lapack_calls = n.value("lapack_calls", "");
  p.numerics.blas_calls = n.value("blas_calls", "");
  p.numerics.blas_threads = n.value("blas_threads", 0);
  const nlohmann::json s = n.value("simbody", nlohmann::json::object());
  p.numerics.simbody = {s.value("version", ""), s.value("library", ""), s.value("build", ""),
                        s.value("origin", ""), s.value("program_ndebug", false)};
  p.inputs = stamps_from(j.value("inputs", nlohmann::json::array()), "what");
  p.plugins = stamps_from(j.value("plugins", nlohmann::json::array()), "controller");
  return p;
}

ProvenanceDiff compare_provenance(const Provenance& a, const Provenance& b, const std::string& a_label,
                                  const std::string& b_label) {
  ProvenanceDiff d;
  compare_files(a.inputs, b.inputs, "input", a_label, b_label, &d.refused);
  compare_files(a.plugins, b.plugins, "plugin", a_label, b_label, &d.refused);
  compare_field("the program version:", a.version, b.version, a_label, b_label, &d.refused);
  const NumericEnvironment &x = a.numerics, &y = b.numerics;
  compare_field("BLAS", x.blas, y.blas, a_label, b_label, &d.warnings);
  compare_field("LAPACK", x.lapack, y.lapack, a_label, b_label, &d.warnings);
  compare_field("the designs' LAPACK:", x.designs, y.designs, a_label, b_label, &d.warnings);
  compare_field("LAPACK calls bound to", x.lapack_calls, y.lapack_calls, a_label, b_label, &d.warnings);
  compare_field("BLAS calls bound to", x.blas_calls, y.blas_calls, a_label, b_label, &d.warnings);
  compare_field("Simbody", x.simbody.version + " " + x.simbody.build + " " + x.simbody.library,
                y.simbody.version + " " + y.simbody.build + " " + y.simbody.library, a_label, b_label,
                &d.warnings);
  if (x.simbody.program_ndebug != y.simbody.program_ndebug)
    d.warnings.push_back(std::string("the program was compiled ") +
                         (x.simbody.program_ndebug ? "with" : "without") + " NDEBUG " + a_label + ", " +
                         (y.simbody.program_ndebug ? "with" : "without") + " " + b_label);
  return d;
}

}  // namespace hummingbird
