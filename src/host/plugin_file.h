// Checks on a would-be controller plugin file made WITHOUT loading it: what kind of file it is, whether
// it is an ELF shared object this process could load, and whether its dynamic symbol table defines the
// entry point. Reading the ELF with libelf instead of dlopen()ing it means a stray library on the plugin
// path (a sanitizer runtime, libc, anything with constructors) never runs code inside the simulator.
#pragma once

#include <string>

namespace hummingbird {

// Whether the ELF file at `path` DEFINES `symbol` in its dynamic symbol table (.dynsym): present,
// not undefined (a mere reference), not absolute, not local, and a function (or untyped) symbol.
// Read with libelf through a read-only mmap; the file is never loaded. Any other case returns false,
// with the reason in *why when given: missing or unreadable file, a directory or device, not ELF,
// truncated or corrupt, no .dynsym (also a file whose section headers were stripped), the symbol
// absent, undefined or a data object. Never throws for a bad file.
bool exports_symbol(const std::string& path, const char* symbol, std::string* why = nullptr);

// What check_plugin_file found, in the order it checks.
enum class PluginFileStatus {
  kOk,            // A loadable ELF shared object defining the entry point: worth a dlopen().
  kMissing,       // ENOENT / ENOTDIR: the path names nothing.
  kInaccessible,  // stat() failed otherwise: a symlink loop, a directory on the way without search
                  // permission, a name too long.
  kDirectory,     // A directory (possibly named x.so).
  kNotRegular,    // A character or block device, FIFO or socket.
  kUnreadable,    // A regular file open() refuses (permission).
  kNotLoadable,   // Not an ELF shared object this process can load: not ELF, an archive, truncated or
                  // corrupt, another class (32/64-bit), byte order or CPU, an executable or object file.
  kNoEntry,       // An ELF shared object, but its .dynsym does not define the entry symbol.
};

struct PluginFileCheck {
  PluginFileStatus status = PluginFileStatus::kOk;
  // For kMissing, kInaccessible and kUnreadable the strerror() text; for kNotRegular the kind of
  // file ("a character device"); for kNotLoadable and kNoEntry what is wrong, in words.
  std::string detail;
  bool ok() const { return status == PluginFileStatus::kOk; }
};

// Runs the checks above on `path` for entry symbol `symbol` (HB_CONTROLLER_ENTRY_SYMBOL), stopping at
// the first problem. Opens a FIFO without blocking and never reads a device.
PluginFileCheck check_plugin_file(const std::string& path, const char* symbol);
// The same checks for a module whose version is a NUL-terminated char array exported as the data
// symbol `symbol`, then the array's text read from the file (not loaded) into *value. kNoEntry when
// the symbol is missing or not data; kNotLoadable when its bytes are not in the file.
PluginFileCheck read_string_symbol(const std::string& path, const char* symbol, std::string* value);
// Only the stat() part of check_plugin_file (kMissing, kInaccessible, kDirectory, kNotRegular):
// what a lookup by name uses to decide whether a path is a candidate at all.
PluginFileCheck check_plugin_path(const std::string& path);

// The problem as the rest of a sentence that starts with "controller plugin 'PATH'", leading space or
// colon included: " is a directory, not a plugin file", ": no such file (No such file or directory)",
// " cannot be loaded: not an ELF file", " has no entry point 'hummingbird_controller' (...)". Empty
// for kOk.
std::string describe_problem(const PluginFileCheck& check, const char* symbol);

// The same without the leading space or colon, for a list of reasons: "is a directory, not a plugin
// file", "no such file (No such file or directory)". Empty for kOk.
std::string problem_reason(const PluginFileCheck& check, const char* symbol);

}  // namespace hummingbird
