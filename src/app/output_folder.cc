// The output folder's life: lock, clean our own stale staging folders, classify what is there
// (absent, empty, our previous result, or someone else's files), stage, commit. See output_folder.h.
#include "app/output_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

// The marker every staging folder holds from its first moment: only folders with it are removed
// as stale.
constexpr const char* kPartialMarker = ".hummingbird-partial";
// Entries walked when classifying a folder; a folder with more is treated as not ours.
constexpr size_t kMaxEntries = 1'000'000;
// Largest manifest read (18000 frames are about 0.6 MB).
constexpr std::uintmax_t kMaxManifestBytes = 64u << 20;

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

// Every entry under root, relative. Symbolic links are not followed and count as foreign entries
// (regular_or_dir false): Hummingbird never writes one.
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
    struct stat st;
    std::string rel = fs::relative(it->path(), root, ec).generic_string();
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

// Removes exactly the listed entries under root (files first, then folders deepest first, each
// only when empty). Returns the entries that could not be removed.
std::vector<std::string> remove_listed(const fs::path& root, std::vector<std::string> entries) {
  std::sort(entries.begin(), entries.end(), [](const std::string& a, const std::string& b) {
    const bool da = a.back() == '/', db = b.back() == '/';
    if (da != db) return db;  // Files before folders.
    return std::count(a.begin(), a.end(), '/') > std::count(b.begin(), b.end(), '/');
  });
  std::vector<std::string> kept;
  for (const std::string& rel : entries) {
    std::error_code ec;
    const fs::path p = root / (rel.back() == '/' ? rel.substr(0, rel.size() - 1) : rel);
    const fs::file_status st = fs::symlink_status(p, ec);
    if (ec || !fs::exists(st)) continue;
    const bool want_dir = rel.back() == '/';
    if (want_dir ? !fs::is_directory(st) : !fs::is_regular_file(st)) {
      kept.push_back(rel);  // Something else has taken its place: not ours any more.
      continue;
    }
    if (!fs::remove(p, ec) || ec) kept.push_back(rel);
  }
  return kept;
}

void write_manifest(const fs::path& file, const std::string& command, const std::vector<Entry>& entries) {
  nlohmann::json files = nlohmann::json::array();
  for (const Entry& e : entries) {
    if (e.rel.back() == '/')
      files.push_back({{"path", e.rel}});
    else
      files.push_back({{"path", e.rel}, {"size", e.size}, {"mtime_s", e.mtime_s}, {"mtime_ns", e.mtime_ns}});
  }
  const nlohmann::json j = {{"written_by", std::string("hummingbird ") + HB_VERSION},
                            {"command", command},
                            {"note", "Files and folders this command wrote; the next `hummingbird " +
                                         command + "` into this folder removes exactly these."},
                            {"files", files}};
  const std::string text = j.dump(1) + "\n";
  const std::string tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  bool ok = fd >= 0 && ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const int err = errno;
  if (fd >= 0) ok = ::close(fd) == 0 && ok;
  if (!ok || ::rename(tmp.c_str(), file.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw OutputError("cannot write '" + file.string() + "': " + std::strerror(err ? err : errno));
  }
}

// Moves src into dst: a rename when dst is free, entry by entry into a folder that exists.
void move_into(const fs::path& src, const fs::path& dst, std::vector<std::string>* warnings) {
  std::error_code ec;
  const fs::file_status d = fs::symlink_status(dst, ec);
  if (!fs::exists(d)) {
    fs::rename(src, dst, ec);
    if (ec)
      warnings->push_back("could not move '" + src.string() + "' to '" + dst.string() + "': " + ec.message());
    return;
  }
  if (fs::is_directory(d) && fs::is_directory(fs::symlink_status(src, ec))) {
    for (const auto& e : fs::directory_iterator(src, ec))
      move_into(e.path(), dst / e.path().filename(), warnings);
    return;
  }
  warnings->push_back("kept '" + dst.string() + "' (not written by Hummingbird); the new one is lost");
}

std::string list_some(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size() && i < 5; ++i) out += (i ? ", '" : "'") + names[i] + "'";
  if (names.size() > 5) out += " and " + std::to_string(names.size() - 5) + " more";
  return out;
}

}  // namespace

std::string OutputFolder::manifest_name(const std::string& command) {
  return ".hummingbird-" + command + ".json";
}

OutputFolder::OutputFolder(const std::string& target, const std::string& command, bool force,
                           const std::vector<std::string>& writes)
    : shown_(target), command_(command) {
  const std::string shown = "output folder '" + target + "'";
  std::error_code ec;
  fs::path t = fs::absolute(fs::path(target), ec).lexically_normal();
  if (!t.has_filename()) t = t.parent_path();
  if (ec || t == t.root_path() || t.filename() == "." || t.filename() == "..")
    throw OutputError(shown + ": expected a folder below the root folder");
  target_ = t.string();
  parent_ = t.parent_path().string();
  base_ = t.filename().string();

  fs::create_directories(parent_, ec);
  if (ec || !fs::is_directory(parent_))
    throw OutputError(shown + " cannot be created: " +
                      (ec ? ec.message() : "'" + parent_ + "' exists and is not a folder"));
  const fs::file_status st = fs::symlink_status(t, ec);
  if (fs::is_symlink(st))
    throw OutputError(shown + " is a symbolic link; give the folder it points to (" +
                      fs::read_symlink(t, ec).string() + ") instead");
  if (fs::exists(st) && !fs::is_directory(st))
    throw OutputError(shown + " cannot be created: a file of that name exists (not a folder)");
  target_exists_ = fs::exists(st);

  // One process at a time in this folder.
  const std::string lock = parent_ + "/." + base_ + ".lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw OutputError(shown + " is not writable: " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(lock_fd_, pid, sizeof pid - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw OutputError(shown + " is in use by another hummingbird process" +
                      (n > 0 ? " (pid " + std::string(pid, std::strcspn(pid, "\n")) + ")" : std::string()) +
                      "; wait for it to finish or choose another --out");
  }
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, me.data(), me.size(), 0) < 0) {
    // The lock holds all the same; the pid is only for the message above.
  }

  // Staging folders of killed runs into this folder (ours: they carry the marker).
  auto remove_stale = [&](const fs::path& dir, const std::string& prefix) {
    std::error_code e;
    for (const auto& entry : fs::directory_iterator(dir, e)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(prefix, 0) == 0 && fs::is_directory(entry.symlink_status(e)) &&
          fs::is_regular_file(fs::symlink_status(entry.path() / kPartialMarker, e)))
        fs::remove_all(entry.path(), e);
    }
  };
  remove_stale(parent_, "." + base_ + ".partial-");
  if (target_exists_) remove_stale(t, ".hummingbird-partial-");

  // What is in the folder now, and whether all of it is ours.
  std::vector<std::string> foreign;
  if (target_exists_) {
    const std::vector<Entry> listed = read_manifest(t / manifest_name(command), command);
    std::map<std::string, Entry> by_name;
    for (const Entry& e : listed) by_name[e.rel] = e;
    std::set<std::string> ours;
    bool complete = false;
    for (const Entry& e : walk(t, &complete)) {
      if (e.rel == manifest_name(command) && !listed.empty()) continue;
      const auto it = by_name.find(e.rel);
      const bool mine =
          e.regular_or_dir && it != by_name.end() && (e.rel.back() == '/' || it->second.same_file(e));
      if (mine) {
        ours.insert(e.rel);
        previous_.push_back(e.rel);
      } else {
        foreign.push_back(e.rel);
      }
    }
    if (!complete) foreign.push_back("(entries that could not be listed)");
    if (!foreign.empty() && !force)
      throw OutputError(
          shown + " holds files that an earlier `hummingbird " + command +
          "` did not write, or that changed since it wrote them (" + list_some(foreign) +
          "); choose another --out, or pass --force to write beside them (they are left untouched)");
    if (!foreign.empty()) {
      // With --force: still never replace a name taken by something we did not write, the
      // manifest's included (one that is not a valid manifest of ours is someone else's file).
      if (listed.empty() && fs::exists(fs::symlink_status(t / manifest_name(command), ec)))
        throw OutputError(shown + ": '" + manifest_name(command) +
                          "' there is not a manifest Hummingbird wrote" +
                          " and would be replaced; choose another --out");
      for (const std::string& w : writes) {
        const bool dir = w.back() == '/';
        const std::string name = dir ? w.substr(0, w.size() - 1) : w;
        if (!fs::exists(fs::symlink_status(t / name, ec))) continue;
        bool all_ours = ours.count(w) > 0;
        for (const std::string& f : foreign)
          if (f == w || (dir && f.rfind(w, 0) == 0)) all_ours = false;
        if (!all_ours)
          throw OutputError(shown + ": '" + name + "' there was not written by `hummingbird " + command +
                            "` and would be replaced; choose another --out");
      }
      beside_ = true;
    }
    // A mount point cannot be swapped: move entries in one by one instead.
    struct stat a, b;
    if (::stat(target_.c_str(), &a) == 0 && ::stat(parent_.c_str(), &b) == 0 && a.st_dev != b.st_dev)
      beside_ = true;
  }

  staging_ = beside_ ? target_ + "/.hummingbird-partial-" + std::to_string(::getpid())
                     : parent_ + "/." + base_ + ".partial-" + std::to_string(::getpid());
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec)
    throw OutputError(shown +
                      " is not writable: " + (ec ? ec.message() : "cannot create '" + staging_ + "'"));
  const int fd = ::open((staging_ + "/" + kPartialMarker).c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int err = errno;
    fs::remove_all(staging_, ec);
    throw OutputError(shown + " is not writable: " + std::strerror(err));
  }
  ::close(fd);
}

OutputFolder::~OutputFolder() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

std::vector<std::string> OutputFolder::commit() {
  std::vector<std::string> warnings;
  std::error_code ec;
  fs::remove(fs::path(staging_) / kPartialMarker, ec);
  bool complete = false;
  std::vector<Entry> written = walk(staging_, &complete);
  std::sort(written.begin(), written.end(), [](const Entry& a, const Entry& b) { return a.rel < b.rel; });
  const fs::path t(target_);
  if (!beside_) {
    write_manifest(fs::path(staging_) / manifest_name(command_), command_, written);
    const bool exists_now = fs::exists(fs::symlink_status(t, ec));
    const int rc = exists_now
                       ? ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE)
                       : ::rename(staging_.c_str(), target_.c_str());
    if (rc != 0) {
      const int err = errno;
      fs::remove_all(staging_, ec);
      throw OutputError("cannot put the results in place at '" + target_ + "': " + std::strerror(err));
    }
    committed_ = true;
    if (exists_now) {
      // staging_ now holds the previous results: remove exactly what their manifest lists.
      std::vector<std::string> old = previous_;
      old.push_back(manifest_name(command_));
      const std::vector<std::string> kept = remove_listed(staging_, old);
      if (!fs::remove(staging_, ec) || ec)
        warnings.push_back("the previous results' folder is kept at '" + staging_ +
                           "': it holds files that appeared during the run");
    }
    return warnings;
  }
  // Beside other files: remove our previous results, move the new ones in, then the manifest.
  std::vector<std::string> old = previous_;
  old.push_back(manifest_name(command_));
  remove_listed(t, old);
  for (const auto& e : fs::directory_iterator(staging_, ec))
    move_into(e.path(), t / e.path().filename(), &warnings);
  write_manifest(t / manifest_name(command_), command_, written);
  fs::remove_all(staging_, ec);
  committed_ = true;
  return warnings;
}

}  // namespace hummingbird
