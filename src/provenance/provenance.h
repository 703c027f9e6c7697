// What a result was computed with, so that two results can be told apart by more than their numbers:
// 1 the program's version; 2 the numeric environment: the BLAS and LAPACK shared objects this process
// has loaded (real file paths, from the dynamic linker's list), how the shipped controllers' designs
// reach LAPACK, and the Simbody library (its version and build, as the loaded library reports them);
// 3 the sha256 of every input file and plugin file flown. collect_provenance() returns it as a plain
// struct; summary.json, compare.json and sweep.json record it, and `sweep --resume` and the MPI ranks
// compare it (compare_provenance) before flying.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hummingbird {

// One file the result depends on, by its bytes.
struct FileStamp {
  std::string what;    // "sweep file", "base scene", or a plugin's controller name ("lqr_hover").
  std::string path;    // As it was opened.
  std::string sha256;  // Lower-case hex of its bytes; "" when it could not be read.
};

struct SimbodyBuild {
  std::string version;          // "3.7.0": SimTK_version_simbody() of the loaded library.
  std::string library;          // Real path of the loaded libSimTKsimbody.
  std::string build;            // SimTK_about_simbody("debug"): "debug" (asserts on, Debian's) or "release".
  std::string origin;           // simbody_origin(library).
  bool program_ndebug = false;  // This program was compiled with NDEBUG (to match a Release Simbody).
};

// Which numeric libraries produced the numbers. Equal environments give bit-identical flights.
struct NumericEnvironment {
  std::string blas;     // Real path(s) of the loaded BLAS shared object(s), ", "-joined; "" for none.
  std::string lapack;   // The same for LAPACK.
  std::string designs;  // hb_core's dlqr (the shipped controllers' designs): "linked statically" when
                        // SLICOT, LAPACK and BLAS are linked into it, else "system LAPACK".
  // Where this process's LAPACK and BLAS calls (Simbody's among them) go: the object the dynamic
  // loader binds dgetrf_ and dgemm_ to, "linked statically" when that is the program itself (its
  // reference copies), else that object's real path. This, not `blas`/`lapack`, decides the bits.
  std::string lapack_calls;
  std::string blas_calls;
  // The threads of the threaded BLAS loaded (OpenBLAS's own count), 0 when none: 1 unless the user
  // set OPENBLAS_NUM_THREADS (platform/blas_threads.h).
  int blas_threads = 0;
  SimbodyBuild simbody;
};

struct Provenance {
  std::string version;  // The program's (`hummingbird --version`).
  NumericEnvironment numerics;
  std::vector<FileStamp> inputs;   // E.g. a sweep's sweep file and base scene.
  std::vector<FileStamp> plugins;  // Every plugin file flown, in controller order.
};

// A file named for collect_provenance: what it is and where. text, when given, is hashed instead of
// reading the file (the bytes the program actually read, e.g. a sweep's scene text read once).
struct NamedFile {
  std::string what, path;
  const std::string* text = nullptr;
};

// This process now: call it after the plugins are loaded (a plugin may load a BLAS of its own).
Provenance collect_provenance(const std::vector<NamedFile>& plugins,
                              const std::vector<NamedFile>& inputs = {});
NumericEnvironment numeric_environment();
// Where a libSimTKsimbody (its real path) comes from: "Release build by scripts/setup.sh" (in the
// user's cache, .../hummingbird/simbody-<key>/lib), "Release build by scripts/setup.sh, installed"
// (the copy `cmake --install` puts in <prefix>/lib/hummingbird), "Debian package" (elsewhere under
// /usr/), or "other".
std::string simbody_origin(const std::string& library);

// JSON as the result files hold it, and back (missing keys read as empty).
nlohmann::json to_json(const Provenance& p);
nlohmann::json to_json(const NumericEnvironment& n);
Provenance provenance_from_json(const nlohmann::json& j);

// What differs between two provenances (a run's start and now; rank 0 and another rank), each
// phrase naming the thing and both values, with `a_label`/`b_label` ("when the run started", "now").
// refused: the inputs, the plugin bytes or the program version differ (results would mix);
// warnings: the numeric environment differs (results may differ in the last digits).
struct ProvenanceDiff {
  std::vector<std::string> refused;
  std::vector<std::string> warnings;
};
ProvenanceDiff compare_provenance(const Provenance& a, const Provenance& b, const std::string& a_label,
                                  const std::string& b_label);

// SHA-256 of bytes, and of a file's bytes ("" when it cannot be read), as lower-case hex.
std::string sha256_hex(const std::string& bytes);
std::string sha256_file(const std::string& path);

}  // namespace hummingbird
