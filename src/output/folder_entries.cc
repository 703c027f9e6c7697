// A folder's entries as the output folder sees them (folder_entries.h): walked with lstat(2) and
// never through a symbolic link, compared by size and modification time with what a manifest lists,
// removed only while they are as written, and moved into a target entry by entry.
#include "output/folder_entries.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "flight/stop.h"
#include "output/output_folder.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

// Entries walked when classifying a folder; a folder with more is treated as not ours.
constexpr size_t kMaxEntries = 1'000'000;
// Largest manifest read (18000 frames are about 2 MB).
constexpr std::uintmax_t kMaxManifestBytes = 64u << 20;

}  // namespace

// Every entry under root, relative (its own name, never a link's target). Symbolic links are not
// followed and count as foreign entries (regular_or_dir false): Hummingbird never writes one.
// Throws StopRequested when a stop arrives during a long walk.
std::vector<Entry> walk(const fs::path& root, bool* complete) {
  std::vector<Entry> out;
  *complete = true;
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::none, ec), end;
  if (ec) {
    *complete = false;
    return out;
  }
  for (; it != end; it.increment(ec)) {
    if (ec || out.size() >= kMaxEntries) {
      *complete = false;
      break;
    }
    if (out.size() % 4096 == 4095)
      if (const int sig = stop_signal()) throw StopRequested(sig);
    struct stat st;
    const std::string rel = it->path().lexically_relative(root).generic_string();
    if (::lstat(it->path().c_str(), &st) != 0) {
      out.push_back({rel, false});
    } else if (S_ISDIR(st.st_mode)) {
      out.push_back({rel + "/", true});
    } else {
      out.push_back({rel, S_ISREG(st.st_mode) && st.st_nlink == 1, static_cast<long long>(st.st_size),
                     static_cast<long long>(st.st_mtim.tv_sec), static_cast<long long>(st.st_mtim.tv_nsec)});
    }
  }
  return out;
}

namespace {

// Whether every folder between root and rel's leaf is a real folder (no symbolic link on the way).
bool real_path_under(const fs::path& root, const std::string& rel) {
  fs::path p = root;
  const fs::path r(rel.back() == '/' ? rel.substr(0, rel.size() - 1) : rel);
  for (auto part = r.begin(); part != r.end(); ++part) {
    if (std::next(part) == r.end()) break;  // The leaf itself is checked by the caller.
    p /= *part;
    struct stat st;
    if (::lstat(p.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return false;
  }
  return true;
}

}  // namespace

// The files and folders a manifest lists, or nothing when there is none or it is not ours.
std::vector<Entry> read_manifest(const fs::path& file, const std::string& command) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(file, ec);
  if (ec || !fs::is_regular_file(st) || fs::file_size(file, ec) > kMaxManifestBytes) return {};
  std::ifstream in(file);
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("command", "") != command || !j.contains("files") || !j["files"].is_array()) return {};
    std::vector<Entry> files;
    for (const auto& f : j["files"]) {
      Entry e;
      e.rel = f.at("path").get<std::string>();
      // Only plain relative names: nothing that could reach outside the folder.
      if (e.rel.empty() || e.rel[0] == '/' || e.rel.find("..") != std::string::npos) return {};
      if (e.rel.back() != '/') {
        e.size = f.at("size").get<long long>();
        e.mtime_s = f.at("mtime_s").get<long long>();
        e.mtime_ns = f.at("mtime_ns").get<long long>();
      }
      files.push_back(e);
    }
    return files;
  } catch (const std::exception&) {
    return {};
  }
}

namespace {

// Whether the file at p still has the size and modification time it had when it was checked.
bool unchanged(const struct stat& st, const Stamps& stamps, const std::string& rel) {
  const auto it = stamps.find(rel);
  return it != stamps.end() && it->second[0] == static_cast<long long>(st.st_size) &&
         it->second[1] == static_cast<long long>(st.st_mtim.tv_sec) &&
         it->second[2] == static_cast<long long>(st.st_mtim.tv_nsec) && st.st_nlink == 1;
}

}  // namespace

// Removes exactly the listed entries under root (files first, then folders deepest first, each
// only when empty), never through a symbolic link, and a file only while it is as it was checked
// (stamps; none given: any regular file). Returns the entries that were kept.
std::vector<std::string> remove_listed(const fs::path& root, std::vector<std::string> entries,
                                       const Stamps* stamps) {
  std::sort(entries.begin(), entries.end(), [](const std::string& a, const std::string& b) {
    const bool da = a.back() == '/', db = b.back() == '/';
    if (da != db) return db;  // Files before folders.
    return std::count(a.begin(), a.end(), '/') > std::count(b.begin(), b.end(), '/');
  });
  std::vector<std::string> kept;
  for (const std::string& rel : entries) {
    const bool want_dir = rel.back() == '/';
    const fs::path p = root / (want_dir ? rel.substr(0, rel.size() - 1) : rel);
    struct stat st;
    if (::lstat(p.c_str(), &st) != 0) continue;  // Gone already.
    if (!real_path_under(root, rel) || (want_dir ? !S_ISDIR(st.st_mode) : !S_ISREG(st.st_mode)) ||
        (!want_dir && stamps && stamps->count(rel) && !unchanged(st, *stamps, rel))) {
      kept.push_back(rel);  // Something else has taken its place: not ours any more.
      continue;
    }
    if ((want_dir ? ::rmdir(p.c_str()) : ::unlink(p.c_str())) != 0) kept.push_back(rel);
  }
  return kept;
}

std::string manifest_text(const std::string& command, const std::vector<Entry>& entries) {
  nlohmann::json files = nlohmann::json::array();
  for (const Entry& e : entries) {
    if (e.rel.back() == '/')
      files.push_back({{"path", e.rel}});
    else
      files.push_back({{"path", e.rel}, {"size", e.size}, {"mtime_s", e.mtime_s}, {"mtime_ns", e.mtime_ns}});
  }
  const nlohmann::json j = {
      {"written_by", std::string("hummingbird ") + version()},
      {"command", command},
      {"note", "Files and folders this command wrote; the next `hummingbird " + command +
                   "` into this folder removes exactly these, while they are as written."},
      {"files", files}};
  return j.dump(0, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

// Moves src into dst: a rename when dst is free, entry by entry into a real folder that exists.
// Never replaces or writes through anything that is there already.
void move_into(const fs::path& src, const fs::path& dst, std::vector<std::string>* warnings) {
  struct stat d, s;
  if (::lstat(dst.c_str(), &d) != 0) {
    if (::rename(src.c_str(), dst.c_str()) != 0)
      warnings->push_back("could not move '" + src.string() + "' to '" + dst.string() +
                          "': " + std::strerror(errno));
    return;
  }
  if (S_ISDIR(d.st_mode) && ::lstat(src.c_str(), &s) == 0 && S_ISDIR(s.st_mode)) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(src, ec))
      move_into(e.path(), dst / e.path().filename(), warnings);
    return;
  }
  warnings->push_back("kept '" + dst.string() + "' (not written by Hummingbird); the new one is not there");
}

}  // namespace hummingbird
