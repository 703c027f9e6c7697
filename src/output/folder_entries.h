// The pieces the output folder (output_folder.cc) is built from, internal to the output module: a
// folder's entries walked without following links, the manifest a command leaves (read back, and its
// text), removing exactly the entries a manifest lists while they are as written, moving results into
// a folder entry by entry, and the marker that says a staging or scratch folder is ours.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace hummingbird {

// The marker every staging folder holds from its first moment: only folders with it are removed
// as stale.
constexpr const char* kPartialMarker = ".hummingbird-partial";

// One entry of a folder. A file is identified by its size and modification time as well as its
// name, so a file replaced or edited since we wrote it (or named in a forged manifest) is not ours.
struct Entry {
  std::string rel;  // Relative to the root; folders end in '/'.
  bool regular_or_dir = true;
  long long size = 0, mtime_s = 0, mtime_ns = 0;  // Regular files only.
  bool same_file(const Entry& o) const {
    return rel == o.rel && size == o.size && mtime_s == o.mtime_s && mtime_ns == o.mtime_ns;
  }
};

using Stamps = std::map<std::string, std::array<long long, 3>>;

// Every entry under root, relative (its own name, never a link's target). Symbolic links are not
// followed and count as foreign entries (regular_or_dir false): Hummingbird never writes one.
// Throws StopRequested when a stop arrives during a long walk.
std::vector<Entry> walk(const std::filesystem::path& root, bool* complete);
// The files and folders a manifest lists, or nothing when there is none or it is not ours.
std::vector<Entry> read_manifest(const std::filesystem::path& file, const std::string& command);
// Removes exactly the listed entries under root (files first, then folders deepest first, each
// only when empty), never through a symbolic link, and a file only while it is as it was checked
// (stamps; none given: any regular file). Returns the entries that were kept.
std::vector<std::string> remove_listed(const std::filesystem::path& root, std::vector<std::string> entries,
                                       const Stamps* stamps = nullptr);
// The manifest of a command that wrote these entries.
std::string manifest_text(const std::string& command, const std::vector<Entry>& entries);
// Moves src into dst: a rename when dst is free, entry by entry into a real folder that exists.
// Never replaces or writes through anything that is there already.
void move_into(const std::filesystem::path& src, const std::filesystem::path& dst,
               std::vector<std::string>* warnings);
// The first line of a marker file (an identity), or "" when it is not one.
std::string read_marker(const std::filesystem::path& marker);

}  // namespace hummingbird
