// The plugin host's file checks: the ELF symbol reader on good, broken and foreign files, `plugins`
// listing a directory full of traps without loading any of them, the message for each kind of bad
// path, and a config rejection told apart from a load failure.
#include <elf.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/vehicle.h"
#include "host/plugin_file.h"
#include "host/plugin_host.h"

namespace hummingbird {
namespace {

namespace fs = std::filesystem;

const std::string kBuild = HB_BUILD_DIR;
const std::string kSource = HB_SOURCE_DIR;
const std::string kPlugins = kBuild + "/plugins/";
const std::string kFaulty = kBuild + "/tests/faulty_plugins/";
const char* const kEntry = HB_CONTROLLER_ENTRY_SYMBOL;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_all(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "hb_host_test.XXXXXX").string();
    path_ = ::mkdtemp(tmpl.data()) ? tmpl : "";
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// The first ASan runtime found on this machine (gcc's or clang's), "" when there is none.
std::string find_asan_runtime() {
  for (const char* p : {"/usr/lib/x86_64-linux-gnu/libasan.so.8", "/usr/lib/x86_64-linux-gnu/libasan.so.6",
                        "/usr/lib/x86_64-linux-gnu/libasan.so.5",
                        "/usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.asan-x86_64.so"})
    if (fs::is_regular_file(p)) return p;
  return "";
}

const char* const kLibc = "/lib/x86_64-linux-gnu/libc.so.6";
const char* const kClang32 = "/usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.asan-i386.so";

// If this fails, the ELF reader does not see the entry point of the plugins the project ships.
TEST(ExportsSymbol, ShippedPluginsDefineTheEntryPoint) {
  for (const char* name : {"lqr_hover", "pd_hover", "hover_feedforward"}) {
    std::string why = "unchanged";
    EXPECT_TRUE(exports_symbol(kPlugins + name + ".so", kEntry, &why)) << name << ": " << why;
    EXPECT_EQ(why, "") << name;
    EXPECT_TRUE(check_plugin_file(kPlugins + name + ".so", kEntry).ok()) << name;
  }
  // The faulty plugins that do export it (their faults show only once loaded) pass the file check too.
  for (const char* name : {"abi_mismatch", "wrong_size", "create_fails", "update_error"})
    EXPECT_TRUE(exports_symbol(kFaulty + name + ".so", kEntry)) << name;
}

// If this fails, a file that is not a controller plugin is taken for one, or reading it crashes.
TEST(ExportsSymbol, FalseForEverythingElse) {
  TempDir tmp;
  const std::string lqr = read_all(kPlugins + "lqr_hover.so");
  ASSERT_GT(lqr.size(), 4000u);
  write_all(tmp / "trunc100.so", lqr.substr(0, 100));
  write_all(tmp / "trunc4000.so", lqr.substr(0, 4000));
  write_all(tmp / "text.so", "just some text\n");
  write_all(tmp / "empty.so", "");
  write_all(tmp / "elfmagic.so",
            "\x7f"
            "ELF");
  fs::create_directory(tmp / "dir.so");
  struct Case {
    std::string path, why;  // why: a part of the reason given.
  };
  const std::vector<Case> cases = {
      {kSource + "/tests/faulty_plugins/not_a_plugin.so", "not an ELF file"},
      {kFaulty + "no_entry.so", "does not define it"},
      {tmp / "trunc100.so", "truncated"},
      {tmp / "trunc4000.so", "truncated"},
      {"/dev/null", "is a character device, not a regular file"},
      {tmp / "dir.so", "is a directory"},
      {tmp / "text.so", "not an ELF file"},
      {tmp / "empty.so", "an empty file"},
      {tmp / "elfmagic.so", "truncated"},
      {tmp / "missing.so", "no such file"},
      {kLibc, "does not define it"},
  };
  for (const Case& k : cases) {
    std::string why;
    EXPECT_FALSE(exports_symbol(k.path, kEntry, &why)) << k.path;
    EXPECT_NE(why, "") << k.path;
    EXPECT_TRUE(contains(why, k.why)) << k.path << ": " << why;
  }
  // libc does define its own functions, so a false above is not a reader that finds nothing.
  EXPECT_TRUE(exports_symbol(kLibc, "malloc"));
  EXPECT_FALSE(exports_symbol(kFaulty + "no_entry.so", "malloc"));  // Not defined there.
  EXPECT_TRUE(exports_symbol(kFaulty + "no_entry.so", "some_other_function"));
}

// An entry of the wanted name that does not count says why: a reference only, or data where code is
// wanted (the messages a user reads for a .so that names hummingbird_controller without defining it).
TEST(ExportsSymbol, SaysWhyAnEntryOfTheNameDoesNotCount) {
  std::string why;
  // libstdc++ calls malloc, which libc defines.
  EXPECT_FALSE(exports_symbol("/lib/x86_64-linux-gnu/libstdc++.so.6", "malloc", &why));
  EXPECT_TRUE(contains(why, "has no entry point 'malloc': it only refers to 'malloc' (undefined there)"))
      << why;
  why.clear();
  EXPECT_FALSE(exports_symbol(kLibc, "stdout", &why));  // FILE* stdout: an object in libc.
  EXPECT_TRUE(contains(why, "has no entry point 'stdout': its 'stdout' is a data symbol, not a function"))
      << why;
  why.clear();
  EXPECT_TRUE(exports_symbol(kLibc, "fputs", &why));
  EXPECT_EQ(why, "");
}

// If this fails, some truncation of a real plugin makes the ELF reader crash or claim the symbol is
// there (a prefix too short to hold the .dynsym must not pass, whatever libelf makes of it).
TEST(ExportsSymbol, EveryTruncationIsHandled) {
  TempDir tmp;
  const std::string lqr = read_all(kPlugins + "lqr_hover.so");
  const std::string path = tmp / "t.so";
  int accepted = 0;
  // Densely through the headers, then about 150 cuts spread over the rest (bounded under ASan too).
  const size_t far_step = std::max<size_t>(997, lqr.size() / 150);
  for (size_t n = 0; n < lqr.size(); n += (n < 8192 ? 61 : far_step)) {
    write_all(path, lqr.substr(0, n));
    // A file cut before its section headers (at the end) has none for libelf to walk.
    if (exports_symbol(path, kEntry)) ++accepted;
    const PluginFileCheck c = check_plugin_file(path, kEntry);
    EXPECT_FALSE(c.ok()) << n << " bytes";
    EXPECT_NE(describe_problem(c, kEntry), "") << n << " bytes";
  }
  EXPECT_EQ(accepted, 0);
  // Garbage after a valid ELF header: flipped bytes across the whole file.
  for (size_t at = 64; at < lqr.size(); at += std::max<size_t>(509, lqr.size() / 150)) {
    std::string bad = lqr;
    for (size_t i = at; i < std::min(bad.size(), at + 64); ++i) bad[i] = static_cast<char>(bad[i] ^ 0x5a);
    write_all(path, bad);
    exports_symbol(path, kEntry);  // Any answer; it must only return.
    check_plugin_file(path, kEntry);
  }
}

// If this fails, a file whose loadable segment reaches past its end (its section headers intact, so
// libelf reads it) passes the pre-load check, and dlopen() maps it: SIGBUS on first touch.
TEST(CheckPluginFile, RefusesASegmentPastTheEnd) {
  TempDir tmp;
  std::string lqr = read_all(kPlugins + "lqr_hover.so");
  ASSERT_GT(lqr.size(), sizeof(Elf64_Ehdr));
  Elf64_Ehdr eh;
  std::memcpy(&eh, lqr.data(), sizeof eh);
  int loads = 0;
  for (int i = 0; i < eh.e_phnum; ++i) {
    Elf64_Phdr ph;
    const size_t at = eh.e_phoff + static_cast<size_t>(i) * eh.e_phentsize;
    std::memcpy(&ph, lqr.data() + at, sizeof ph);
    if (ph.p_type != PT_LOAD) continue;
    ++loads;
    std::string bad = lqr;
    Elf64_Phdr grown = ph;
    grown.p_filesz = lqr.size() - ph.p_offset + 4096;  // One page past the end.
    grown.p_memsz = std::max(grown.p_memsz, grown.p_filesz);
    std::memcpy(bad.data() + at, &grown, sizeof grown);
    write_all(tmp / "seg.so", bad);
    const PluginFileCheck c = check_plugin_file(tmp / "seg.so", kEntry);
    EXPECT_EQ(c.status, PluginFileStatus::kNotLoadable) << "segment " << i;
    EXPECT_TRUE(contains(c.detail, "truncated: loadable segment " + std::to_string(i))) << c.detail;
  }
  EXPECT_GE(loads, 2);
  EXPECT_TRUE(check_plugin_file(kPlugins + "lqr_hover.so", kEntry).ok());  // The check can pass.
}

// If this fails, the rendering module's version cannot be read from its file before it is loaded
// (the loader would have to run its code to learn it), or a file without one is taken for one.
TEST(ReadStringSymbol, ReadsTheModuleVersionFromTheFile) {
  std::string v;
  ASSERT_TRUE(read_string_symbol(kBuild + "/hummingbird_render.so", "hb_render_module_abi", &v).ok());
  EXPECT_EQ(v.rfind("hummingbird 0.", 0), 0u) << v;
  ASSERT_TRUE(read_string_symbol(kFaulty + "wrong_render_version.so", "hb_render_module_abi", &v).ok());
  EXPECT_EQ(v, "hummingbird 0.0.1-other");
  // A function is not a version string; a plugin has none.
  EXPECT_EQ(read_string_symbol(kPlugins + "lqr_hover.so", kEntry, &v).status, PluginFileStatus::kNoEntry);
  EXPECT_EQ(read_string_symbol(kPlugins + "lqr_hover.so", "hb_render_module_abi", &v).status,
            PluginFileStatus::kNoEntry);
  EXPECT_EQ(read_string_symbol("/dev/null", "hb_render_module_abi", &v).status,
            PluginFileStatus::kNotRegular);
}

// If this fails, a file of another ELF class passes the pre-load check (and dlopen would say why
// in far less clear words), or an archive, object file or executable is taken for a shared object.
TEST(CheckPluginFile, NamesWhatIsNotLoadable) {
  if (fs::is_regular_file(kClang32)) {
    const PluginFileCheck c = check_plugin_file(kClang32, "__asan_init");
    EXPECT_EQ(c.status, PluginFileStatus::kNotLoadable);
    EXPECT_TRUE(contains(c.detail, "32-bit ELF object")) << c.detail;
    EXPECT_TRUE(exports_symbol(kClang32, "__asan_init"));  // The symbol reader itself reads both classes.
  }
  const PluginFileCheck exe = check_plugin_file("/bin/true", kEntry);
  // Debian builds /bin/true as PIE, an ET_DYN: then it fails for want of the entry point instead.
  EXPECT_TRUE(exe.status == PluginFileStatus::kNotLoadable || exe.status == PluginFileStatus::kNoEntry)
      << exe.detail;
  EXPECT_EQ(check_plugin_file(kLibc, kEntry).status, PluginFileStatus::kNoEntry);
}

// If this fails, `hummingbird plugins` aborts or loses a real plugin when the path also holds broken
// files, foreign libraries (an ASan runtime aborts when dlopen()ed late) and things that are not files.
TEST(ListPlugins, SkipsEveryBadFileWithoutLoadingIt) {
  TempDir tmp;
  fs::copy_file(kPlugins + "pd_hover.so", tmp / "pd_hover.so");
  const std::string lqr = read_all(kPlugins + "lqr_hover.so");
  write_all(tmp / "trunc100.so", lqr.substr(0, 100));
  write_all(tmp / "trunc4000.so", lqr.substr(0, 4000));
  write_all(tmp / "text.so", "not a library\n");
  fs::copy_file(kSource + "/tests/faulty_plugins/not_a_plugin.so", tmp / "not_a_plugin.so");
  fs::copy_file(kFaulty + "no_entry.so", tmp / "no_entry.so");
  fs::copy_file(kFaulty + "abi_mismatch.so", tmp / "abi_mismatch.so");  // Exports it; refused on load.
  fs::copy_file(kLibc, tmp / "libc.so");
  if (fs::is_regular_file(kClang32)) fs::copy_file(kClang32, tmp / "asan32.so");
  const std::string asan = find_asan_runtime();
  if (!asan.empty()) fs::copy_file(asan, tmp / "zzz.so");
  fs::create_directory(tmp / "dir.so");
  fs::create_symlink("loop_b.so", tmp / "loop_a.so");
  fs::create_symlink("loop_a.so", tmp / "loop_b.so");
  fs::create_symlink("nowhere.so", tmp / "dangling.so");
  ASSERT_EQ(::mkfifo((tmp / "fifo.so").c_str(), 0600), 0);  // Opening it blocking would hang.
  write_all(tmp / "locked.so", lqr);
  ::chmod((tmp / "locked.so").c_str(), 0);
  // A sub-directory later on the path with a second pd_hover: hidden by the first.
  fs::create_directory(tmp / "later");
  fs::copy_file(kPlugins + "pd_hover.so", tmp / "later/pd_hover.so");

  const std::string search = tmp.path() + ":" + tmp.path() + ":" + (tmp / "later");
  ::setenv("HUMMINGBIRD_PLUGIN_PATH", search.c_str(), 1);
  std::vector<SkippedPlugin> skipped;
  // An exe_dir with no plugins of its own, so only the temp dirs count.
  const std::vector<PluginInfo> found = list_plugins(tmp / "no_exe_here", &skipped);
  ::unsetenv("HUMMINGBIRD_PLUGIN_PATH");

  // As root the mode-000 copy of lqr_hover is readable all the same, and listed.
  const bool root = ::geteuid() == 0;
  ASSERT_EQ(found.size(), root ? 2u : 1u);
  EXPECT_EQ(found.back().name, "pd_hover");
  EXPECT_EQ(found.back().path, tmp / "pd_hover.so");
  if (root) {
    EXPECT_EQ(found[0].name, "lqr_hover");
    EXPECT_EQ(found[0].path, tmp / "locked.so");
  }
  auto reason = [&](const std::string& file) -> std::string {
    for (const auto& s : skipped)
      if (s.path == tmp / file) return s.reason;
    return "(not listed as skipped)";
  };
  EXPECT_TRUE(contains(reason("trunc100.so"), "cannot be loaded: truncated")) << reason("trunc100.so");
  EXPECT_TRUE(contains(reason("trunc4000.so"), "cannot be loaded: truncated")) << reason("trunc4000.so");
  EXPECT_TRUE(contains(reason("text.so"), "not an ELF file")) << reason("text.so");
  EXPECT_TRUE(contains(reason("no_entry.so"), "has no entry point 'hummingbird_controller'"));
  EXPECT_TRUE(contains(reason("abi_mismatch.so"), "ABI version")) << reason("abi_mismatch.so");
  EXPECT_TRUE(contains(reason("libc.so"), "has no entry point")) << reason("libc.so");
  if (!asan.empty()) {
    EXPECT_TRUE(contains(reason("zzz.so"), "has no entry point")) << reason("zzz.so");
  }
  if (fs::is_regular_file(kClang32)) {
    EXPECT_TRUE(contains(reason("asan32.so"), "32-bit")) << reason("asan32.so");
  }
  EXPECT_TRUE(contains(reason("dir.so"), "is a directory")) << reason("dir.so");
  EXPECT_TRUE(contains(reason("loop_a.so"), "cannot be accessed")) << reason("loop_a.so");
  EXPECT_TRUE(contains(reason("dangling.so"), "no such file")) << reason("dangling.so");
  EXPECT_TRUE(contains(reason("fifo.so"), "is a FIFO")) << reason("fifo.so");
  if (!root) {
    EXPECT_TRUE(contains(reason("locked.so"), "cannot be read")) << reason("locked.so");
  }
  EXPECT_TRUE(contains(reason("later/pd_hover.so"), "hidden by " + (tmp / "pd_hover.so")))
      << reason("later/pd_hover.so");
  // The directory named twice on the path is listed once: nothing is reported hidden by itself.
  for (const auto& s : skipped) EXPECT_FALSE(contains(s.reason, "hidden by " + s.path)) << s.path;
}

// A copy of pd_hover.so whose DT_NEEDED libstdc++.so.6 is renamed to a library that does not exist:
// its .dynsym still defines the entry point, but dlopen() fails. "" when the name is not in the file.
std::string write_unloadable_copy(const std::string& path) {
  std::string bytes = read_all(kPlugins + "pd_hover.so");
  const std::string needed("libstdc++.so.6\0", 15), missing("libhbmissing.6\0", 15);
  const size_t at = bytes.find(needed);
  if (at == std::string::npos) return "";
  bytes.replace(at, needed.size(), missing);
  write_all(path, bytes);
  return path;
}

// If this fails, a file that passes the ELF check but cannot be dlopen()ed ends the listing or is
// reported without the loader's reason.
TEST(ListPlugins, SkipsAPluginWhoseDlopenFails) {
  TempDir tmp;
  const std::string bad = write_unloadable_copy(tmp / "broken.so");
  if (bad.empty()) GTEST_SKIP() << "pd_hover.so does not name libstdc++.so.6; nothing to break";
  fs::copy_file(kPlugins + "pd_hover.so", tmp / "pd_hover.so");
  ASSERT_TRUE(exports_symbol(bad, kEntry));
  try {
    ControllerPlugin p(bad);
    FAIL() << "loaded a plugin with a missing dependency";
  } catch (const PluginLoadError& e) {
    EXPECT_TRUE(contains(e.what(), "controller plugin '" + bad + "' cannot be loaded: ")) << e.what();
    EXPECT_TRUE(contains(e.what(), "libhbmissing.6")) << e.what();
  }
  ::setenv("HUMMINGBIRD_PLUGIN_PATH", tmp.path().c_str(), 1);
  std::vector<SkippedPlugin> skipped;
  const std::vector<PluginInfo> found = list_plugins(tmp / "no_exe_here", &skipped);
  ::unsetenv("HUMMINGBIRD_PLUGIN_PATH");
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].path, tmp / "pd_hover.so");
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].path, bad);
  EXPECT_TRUE(contains(skipped[0].reason, "cannot be loaded: ")) << skipped[0].reason;
  EXPECT_TRUE(contains(skipped[0].reason, "libhbmissing.6")) << skipped[0].reason;
}

// If this fails, a bad --controller path is reported with the wrong cause ("no such file" for a
// directory or a device, a loader error for a text file).
TEST(PluginMessages, EachBadPathSaysWhatItIs) {
  TempDir tmp;
  fs::create_directory(tmp / "adir");
  auto resolve_error = [](const std::string& p) -> std::string {
    try {
      resolve_plugin(p, HB_BUILD_DIR);
    } catch (const PluginLoadError& e) {
      return e.what();
    }
    return "(resolved)";
  };
  auto load_error = [](const std::string& p) -> std::string {
    try {
      ControllerPlugin plugin(p);
    } catch (const PluginLoadError& e) {
      return e.what();
    }
    return "(loaded)";
  };
  const std::string missing = tmp / "nowhere/my.so";
  EXPECT_EQ(resolve_error(missing),
            "controller plugin '" + missing + "': no such file (No such file or directory)");
  EXPECT_EQ(resolve_error(tmp / "adir"),
            "controller plugin '" + (tmp / "adir") + "' is a directory, not a plugin file");
  EXPECT_EQ(load_error(tmp / "adir"),
            "controller plugin '" + (tmp / "adir") + "' is a directory, not a plugin file");
  EXPECT_EQ(resolve_error("/dev/zero"),
            "controller plugin '/dev/zero' is a character device, not a regular file");
  EXPECT_EQ(load_error("/dev/zero"),
            "controller plugin '/dev/zero' is a character device, not a regular file");
  EXPECT_TRUE(contains(resolve_error("/etc/hostname/x.so"), "no such file (Not a directory)"))
      << resolve_error("/etc/hostname/x.so");
  // A text file: the ELF reader says so before any dlopen().
  const std::string text = kSource + "/tests/faulty_plugins/not_a_plugin.so";
  EXPECT_EQ(resolve_error(text), "(resolved)");
  EXPECT_EQ(load_error(text), "controller plugin '" + text + "' cannot be loaded: not an ELF file");
  // No entry point: found by reading, not by loading (its constructors would have run).
  EXPECT_TRUE(
      contains(load_error(kFaulty + "no_entry.so"),
               "has no entry point 'hummingbird_controller': its dynamic symbol table does not define it"))
      << load_error(kFaulty + "no_entry.so");
  // libc defines no entry point either and is never dlopen()ed a second time to find out.
  EXPECT_TRUE(contains(load_error(kLibc), "has no entry point")) << load_error(kLibc);
  // The ABI check still runs once the file passes.
  EXPECT_TRUE(contains(load_error(kFaulty + "abi_mismatch.so"),
                       "built for controller ABI version 3, this simulator speaks versions 1 and 2"));
}

// If this fails, a plugin that cannot be read is reported as missing or as not a plugin.
TEST(PluginMessages, UnreadableFileSaysPermission) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: every file is readable, no permission error to see";
  TempDir tmp;
  fs::copy_file(kPlugins + "pd_hover.so", tmp / "locked.so");
  ASSERT_EQ(::chmod((tmp / "locked.so").c_str(), 0), 0);
  try {
    ControllerPlugin p(tmp / "locked.so");
    FAIL() << "loaded an unreadable file";
  } catch (const PluginLoadError& e) {
    EXPECT_EQ(std::string(e.what()),
              "controller plugin '" + (tmp / "locked.so") + "' cannot be read: Permission denied");
  }
}

// If this fails, resolving a plugin by name stops at a directory of that name, or hides why the
// candidates it found were passed over.
TEST(PluginMessages, LookupByNameNotesCandidatesPassedOver) {
  TempDir tmp;
  fs::create_directories(tmp / "a/my_pd.so");
  fs::create_directory(tmp / "b");
  ASSERT_EQ(::mkfifo((tmp / "b/my_pd.so").c_str(), 0600), 0);
  const std::string search = (tmp / "a") + ":" + (tmp / "b");
  ::setenv("HUMMINGBIRD_PLUGIN_PATH", search.c_str(), 1);
  std::string message;
  try {
    resolve_plugin("my_pd", tmp / "noexe");
  } catch (const PluginLoadError& e) {
    message = e.what();
  }
  EXPECT_TRUE(contains(message, "controller plugin 'my_pd' not found; looked for:")) << message;
  EXPECT_TRUE(contains(message, (tmp / "a/my_pd.so") + " (exists but is a directory, not a plugin file)"))
      << message;
  EXPECT_TRUE(contains(message, (tmp / "b/my_pd.so") + " (exists but is a FIFO, not a regular file)"))
      << message;
  EXPECT_TRUE(contains(message, (tmp / "noexe/plugins/my_pd.so") + "\n")) << message;  // Missing: no note.
  // A real file later on the path is found past the directory.
  fs::create_directory(tmp / "c");
  fs::copy_file(kPlugins + "pd_hover.so", tmp / "c/my_pd.so");
  const std::string search2 = search + ":" + (tmp / "c");
  ::setenv("HUMMINGBIRD_PLUGIN_PATH", search2.c_str(), 1);
  EXPECT_EQ(resolve_plugin("my_pd", tmp / "noexe"), tmp / "c/my_pd.so");
  ::unsetenv("HUMMINGBIRD_PLUGIN_PATH");
}

// If this fails, a path without '/' is loaded from the library path instead of the file checked.
TEST(PluginMessages, RelativeNameLoadsTheFileChecked) {
  TempDir tmp;
  fs::copy_file(kPlugins + "pd_hover.so", tmp / "rel_pd.so");
  const fs::path cwd = fs::current_path();
  fs::current_path(tmp.path());
  EXPECT_EQ(ControllerPlugin(resolve_plugin("rel_pd.so", "/nonexistent")).name(), "pd_hover");
  fs::current_path(cwd);
}

// If this fails, the app cannot tell a config that create() refused from a plugin that did not load,
// and blames controller.plugin for a bad controller.config.
TEST(ConfigRejected, IsItsOwnKindOfLoadError) {
  const ControllerPlugin p(kFaulty + "create_fails.so");
  Vehicle v;
  try {
    p.create(v, "{}", 0.01);
    FAIL() << "create() succeeded";
  } catch (const ConfigRejected& e) {
    EXPECT_EQ(std::string(e.what()),
              "controller 'create_fails' (" + kFaulty +
                  "create_fails.so) rejected its config: gain 'k' must be positive, got -3");
    EXPECT_EQ(e.name, "create_fails");
    EXPECT_EQ(e.path, kFaulty + "create_fails.so");
    EXPECT_EQ(e.reason, "gain 'k' must be positive, got -3");
  }
  // Still a PluginLoadError for catch sites that do not tell them apart.
  EXPECT_THROW(p.create(v, "{}", 0.01), PluginLoadError);
  // A load failure is not a config rejection.
  try {
    ControllerPlugin bad(kFaulty + "no_entry.so");
    FAIL();
  } catch (const ConfigRejected&) {
    FAIL() << "a load failure was reported as a config rejection";
  } catch (const PluginLoadError&) {
  }
}

}  // namespace
}  // namespace hummingbird
