// The output folder's life: lock, clean our own stale staging folders, classify what is there
// (absent, empty, our previous result, or someone else's files), stage, commit. See output_folder.h.
// Every path below the target is checked component by component with lstat(2): nothing is removed,
// written or moved through a symbolic link.
#include "output/output_folder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "flight/stop.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

// The staging folder beside the target, .<name>.partial-<pid>-XXXXXX, is the longest name made from
// the folder's: its characters beyond the name (a pid has at most 7 digits, pid_max <= 2^22).
constexpr size_t kStagingExtra = std::char_traits<char>::length(".") +
                                 std::char_traits<char>::length(".partial-") + 7 +
                                 std::char_traits<char>::length("-XXXXXX");

// A name too long for the file system, said as such (and not as a lock file that cannot be made).
void check_name_length(const std::string& shown, const std::string& parent, const std::string& base) {
  long name_max = ::pathconf(parent.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = NAME_MAX;
  const size_t most = static_cast<size_t>(name_max) - kStagingExtra;
  if (base.size() > most)
    throw OutputError(shown + ": the folder name is " + std::to_string(base.size()) +
                      " bytes, too long: the file system allows " + std::to_string(name_max) +
                      " per name, and the staging folder beside it (.<name>.partial-<pid>-XXXXXX) adds " +
                      std::to_string(kStagingExtra) + ", so at most " + std::to_string(most));
}

}  // namespace

namespace {

// The marker every staging folder holds from its first moment: only folders with it are removed
// as stale.
constexpr const char* kPartialMarker = ".hummingbird-partial";
// Entries walked when classifying a folder; a folder with more is treated as not ours.
constexpr size_t kMaxEntries = 1'000'000;
// Largest manifest read (18000 frames are about 2 MB).
constexpr std::uintmax_t kMaxManifestBytes = 64u << 20;
// Room reserved per manifest entry.
constexpr size_t kManifestBytesPerEntry = 160;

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

using Stamps = std::map<std::string, std::array<long long, 3>>;

// Whether the file at p still has the size and modification time it had when it was checked.
bool unchanged(const struct stat& st, const Stamps& stamps, const std::string& rel) {
  const auto it = stamps.find(rel);
  return it != stamps.end() && it->second[0] == static_cast<long long>(st.st_size) &&
         it->second[1] == static_cast<long long>(st.st_mtim.tv_sec) &&
         it->second[2] == static_cast<long long>(st.st_mtim.tv_nsec) && st.st_nlink == 1;
}

// Removes exactly the listed entries under root (files first, then folders deepest first, each
// only when empty), never through a symbolic link, and a file only while it is as it was checked
// (stamps; none given: any regular file). Returns the entries that were kept.
std::vector<std::string> remove_listed(const fs::path& root, std::vector<std::string> entries,
                                       const Stamps* stamps = nullptr) {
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

std::string list_some(const std::vector<std::string>& names) {
  std::string out;
  for (size_t i = 0; i < names.size() && i < 5; ++i) out += (i ? ", '" : "'") + names[i] + "'";
  if (names.size() > 5) out += " and " + std::to_string(names.size() - 5) + " more";
  return out;
}

bool same_inode(const std::string& a, const std::string& b) {
  struct stat x, y;
  return ::stat(a.c_str(), &x) == 0 && ::stat(b.c_str(), &y) == 0 && x.st_dev == y.st_dev &&
         x.st_ino == y.st_ino;
}

// Whether dir is the working folder or one of its ancestors (swapping it would leave the shell that
// started us in a deleted folder).
bool holds_cwd(const std::string& dir) {
  std::error_code ec;
  for (fs::path p = fs::current_path(ec); !ec && !p.empty(); p = p.parent_path()) {
    if (same_inode(p.string(), dir)) return true;
    if (p == p.root_path()) break;
  }
  return false;
}

std::string read_marker(const fs::path& marker) {
  std::ifstream in(marker);
  std::string line;
  std::getline(in, line);
  return line.size() < 200 ? line : "";
}

// Field 22 of /proc/PID/stat (the start time), or "" when there is no such process.
std::string start_time(long pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  std::getline(in, stat);
  const size_t close = stat.rfind(')');  // The command name (field 2) may hold spaces.
  if (close == std::string::npos) return "";
  std::istringstream rest(stat.substr(close + 1));
  std::string field;
  for (int k = 3; k <= 22 && rest >> field; ++k)
    if (k == 22) return field;
  return "";
}

std::string boot_id() {
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id;
  std::getline(in, id);
  return id.empty() ? "-" : id;
}

}  // namespace

std::string process_identity() {
  const long pid = ::getpid();
  const std::string start = start_time(pid);
  return std::to_string(pid) + " " + (start.empty() ? "-" : start) + " " + boot_id();
}

bool identity_alive(const std::string& identity, long fallback_pid) {
  std::istringstream in(identity);
  long pid = 0;
  std::string start, boot;
  if (!(in >> pid >> start >> boot) || pid <= 0) {
    if (fallback_pid <= 0) return false;
    return !(::kill(static_cast<pid_t>(fallback_pid), 0) != 0 && errno == ESRCH);
  }
  if (boot != boot_id()) return false;  // Written before the machine restarted.
  const std::string now = start_time(pid);
  if (now.empty()) return false;        // No such process.
  return start == "-" || now == start;  // The same PID, started at another time: another process.
}

void mark_scratch(const std::string& dir) {
  std::ofstream out(dir + "/" + kPartialMarker);
  out << process_identity() << "\n";
}

void remove_dead_scratch(const std::string& dir, const std::string& prefix) {
  std::error_code e;
  for (const auto& entry : fs::directory_iterator(dir, e)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !fs::is_directory(entry.symlink_status(e))) continue;
    const fs::path marker = entry.path() / kPartialMarker;
    if (fs::is_regular_file(fs::symlink_status(marker, e)) && !identity_alive(read_marker(marker)))
      fs::remove_all(entry.path(), e);
  }
}

std::string OutputFolder::manifest_name(const std::string& command) {
  return ".hummingbird-" + command + ".json";
}

std::string OutputFolder::display(std::string message) const {
  if (staging_.empty()) return message;
  for (size_t at = message.find(staging_); at != std::string::npos;
       at = message.find(staging_, at + shown_.size()))
    message.replace(at, staging_.size(), shown_);
  return message;
}

OutputFolder::OutputFolder(const std::string& target, const std::string& command, bool force,
                           const std::vector<std::string>& writes, size_t expected_files,
                           bool keep_stale)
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
  check_name_length(shown, parent_, base_);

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
  const bool target_exists = fs::exists(st);

  // One process at a time in this folder. The lock file is ours only while it is a plain file
  // holding nothing but a process id: anything else of that name is left alone and refused.
  const std::string lock = parent_ + "/." + base_ + ".lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  struct stat ls {};
  char held[64] = {0};
  ssize_t n = 0;
  const bool ours = lock_fd_ >= 0 && ::fstat(lock_fd_, &ls) == 0 && S_ISREG(ls.st_mode) && ls.st_nlink == 1 &&
                    ls.st_size < 32 && (n = ::pread(lock_fd_, held, sizeof held - 1, 0)) >= 0 &&
                    std::all_of(held, held + n, [](char c) { return (c >= '0' && c <= '9') || c == '\n'; });
  if (!ours) {
    const int err = errno;
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
    if (err == EACCES || err == EROFS || err == ENOSPC)
      throw OutputError(shown + " is not writable: " + std::strerror(err));
    throw OutputError(shown + ": '" + lock + "' beside it is not a Hummingbird lock file" +
                      " (a link, a folder or a file with other text); move it away or choose another --out");
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw OutputError(shown + " is in use by another hummingbird process" +
                      (n > 0 ? " (pid " + std::string(held, std::strcspn(held, "\n")) + ")" : std::string()) +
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
      // Exactly PREFIX<pid>-XXXXXX, of a process that is gone, carrying our marker.
      if (name.rfind(prefix, 0) != 0) continue;
      const std::string rest = name.substr(prefix.size());
      const size_t dash = rest.find('-');
      if (dash == 0 || dash == std::string::npos || rest.size() != dash + 7 ||
          !std::all_of(rest.begin(), rest.begin() + dash, [](char c) { return c >= '0' && c <= '9'; }) ||
          dash > 9)
        continue;
      const long pid = std::stol(rest.substr(0, dash));
      if (pid <= 0 || !fs::is_directory(entry.symlink_status(e))) continue;
      const fs::path marker = entry.path() / kPartialMarker;
      if (fs::is_regular_file(fs::symlink_status(marker, e)) && !identity_alive(read_marker(marker), pid)) {
        if (keep_stale)
          stale_.push_back(entry.path().string());
        else
          fs::remove_all(entry.path(), e);
      }
    }
  };
  remove_stale(parent_, "." + base_ + ".partial-");
  if (target_exists) remove_stale(t, ".hummingbird-partial-");
  std::sort(stale_.begin(), stale_.end());

  // What is in the folder now, and whether all of it is ours.
  std::vector<std::string> foreign;
  size_t entries = 0;
  if (target_exists) {
    const std::vector<Entry> listed = read_manifest(t / manifest_name(command), command);
    std::map<std::string, Entry> by_name;
    for (const Entry& e : listed) by_name[e.rel] = e;
    bool complete = false;
    for (const Entry& e : walk(t, &complete)) {
      ++entries;
      if (e.rel == manifest_name(command) && !listed.empty()) continue;
      const auto it = by_name.find(e.rel);
      const bool mine =
          e.regular_or_dir && it != by_name.end() && (e.rel.back() == '/' || it->second.same_file(e));
      if (mine) {
        previous_.push_back(e.rel);
        if (e.rel.back() != '/') previous_stamps_[e.rel] = {e.size, e.mtime_s, e.mtime_ns};
      } else
        foreign.push_back(e.rel);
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
      std::vector<std::string> names = writes;
      names.push_back(manifest_name(command));
      for (const std::string& w : names) {
        const bool dir = w.back() == '/';
        const std::string name = dir ? w.substr(0, w.size() - 1) : w;
        if (!fs::exists(fs::symlink_status(t / name, ec))) continue;
        bool all_ours = std::find(previous_.begin(), previous_.end(), w) != previous_.end() ||
                        (w == manifest_name(command) && !listed.empty());
        for (const std::string& f : foreign)
          if (f == w || f == name || (dir && f.rfind(w, 0) == 0)) all_ours = false;
        if (!all_ours)
          throw OutputError(shown + ": '" + name + "' there was not written by `hummingbird " + command +
                            "` and would be replaced; choose another --out");
      }
      beside_ = true;
    }
    // Keep the folder's own inode (its owner, mode and place) where swapping it would lose
    // something: an empty folder someone made, the working folder, a mount point.
    struct stat a, b;
    if (entries == 0 || holds_cwd(target_) ||
        (::stat(target_.c_str(), &a) == 0 && ::stat(parent_.c_str(), &b) == 0 && a.st_dev != b.st_dev))
      beside_ = true;
  }

  std::string tmpl = beside_ ? target_ + "/.hummingbird-partial-" + std::to_string(::getpid()) + "-XXXXXX"
                             : parent_ + "/." + base_ + ".partial-" + std::to_string(::getpid()) + "-XXXXXX";
  if (!::mkdtemp(tmpl.data())) throw OutputError(shown + " is not writable: " + std::strerror(errno));
  staging_ = tmpl;
  // mkdtemp makes it 0700; results get the mode a new folder would have (0777 less the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(staging_.c_str(), 0777 & ~mask);
  const int fd =
      ::open((staging_ + "/" + kPartialMarker).c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  const std::string me_id = process_identity() + "\n";
  if (fd >= 0 && ::write(fd, me_id.data(), me_id.size()) < 0) {
    // An empty marker still marks the folder as ours; its owner is then judged by the PID alone.
  }
  if (fd < 0) {
    const int err = errno;
    fs::remove_all(staging_, ec);
    staging_.clear();
    throw OutputError(shown + " is not writable: " + std::strerror(err));
  }
  ::close(fd);
  try {
    manifest_ = std::make_unique<ReservedFile>(staging_, manifest_name(command),
                                               (expected_files + 64) * kManifestBytesPerEntry);
  } catch (const OutputError& e) {
    fs::remove_all(staging_, ec);
    staging_.clear();
    throw OutputError(shown + " is not writable: " + e.what());
  }
}

void OutputFolder::drop_stale() {
  std::error_code ec;
  for (const std::string& d : stale_) fs::remove_all(d, ec);
  stale_.clear();
}

OutputFolder::~OutputFolder() {
  manifest_.reset();
  if (!committed_ && !staging_.empty() && !keep_staging_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

std::vector<std::string> OutputFolder::commit() {
  std::error_code ec;
  // Anything that appeared in the target during the run is someone else's: keep it where it is and
  // move our results in beside it instead of swapping the folder away.
  if (!beside_ && fs::exists(fs::symlink_status(target_, ec))) {
    bool complete = false;
    for (const Entry& e : walk(target_, &complete))
      if (e.rel != manifest_name(command_) &&
          (std::find(previous_.begin(), previous_.end(), e.rel) == previous_.end() ||
           (e.rel.back() != '/' && !previous_stamps_.count(e.rel)) ||
           (e.rel.back() != '/' &&
            previous_stamps_.at(e.rel) != std::array<long long, 3>{e.size, e.mtime_s, e.mtime_ns})))
        beside_ = true;  // New, or one of ours changed since it was checked: the user's now.
    if (!complete) beside_ = true;
  }
  if (beside_) return commit_beside();

  note_removed(write_manifest());
  const bool exists_now = fs::exists(fs::symlink_status(target_, ec));
  if (exists_now) {
    // The new folder takes the old one's mode and owner.
    struct stat st;
    if (::stat(target_.c_str(), &st) == 0) {
      ::chmod(staging_.c_str(), st.st_mode & 07777);
      if (::chown(staging_.c_str(), st.st_uid, st.st_gid) != 0) {
        // Not permitted (not root): the folder is then the caller's, as a new one would be.
      }
    }
  }
  const int rc = exists_now
                     ? ::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE)
                     : ::rename(staging_.c_str(), target_.c_str());
  if (rc != 0)
    throw OutputError("cannot put the results in place at '" + shown_ + "': " + std::strerror(errno));
  committed_ = true;
  std::vector<std::string> warnings;
  if (exists_now) {
    // staging_ now holds the previous results: remove exactly what their manifest lists.
    std::vector<std::string> old = previous_;
    old.push_back(manifest_name(command_));
    remove_listed(staging_, old, &previous_stamps_);
    if (::rmdir(staging_.c_str()) != 0)
      warnings.push_back("the previous results' folder is kept at '" + staging_ +
                         "': it holds files that appeared during the run");
  }
  return warnings;
}

void OutputFolder::note_removed(const std::vector<std::string>& written) {
  const auto top = [](const std::string& rel) {
    const size_t slash = rel.find('/');
    return slash == std::string::npos || slash == rel.size() - 1;
  };
  removed_.clear();
  for (const std::string& rel : previous_)
    if (top(rel) && std::find(written.begin(), written.end(), rel) == written.end()) removed_.push_back(rel);
}

std::vector<std::string> OutputFolder::write_manifest() {
  std::error_code ec;
  fs::remove(fs::path(staging_) / kPartialMarker, ec);
  bool complete = false;
  std::vector<Entry> written = walk(staging_, &complete);
  written.erase(std::remove_if(written.begin(), written.end(),
                               [&](const Entry& e) { return e.rel.find(".reserved") != std::string::npos; }),
                written.end());
  std::sort(written.begin(), written.end(), [](const Entry& a, const Entry& b) { return a.rel < b.rel; });
  manifest_->write(manifest_text(command_, written));
  std::vector<std::string> names;
  for (const Entry& e : written) names.push_back(e.rel);
  return names;
}

std::vector<std::string> OutputFolder::commit_beside() {
  std::vector<std::string> warnings;
  std::error_code ec;
  const fs::path t(target_), s(staging_);
  // The manifest first, in the staging folder: if it cannot be written nothing has moved yet.
  const std::vector<std::string> written = write_manifest();
  note_removed(written);
  std::vector<std::string> old = previous_;
  old.push_back(manifest_name(command_));
  const std::vector<std::string> kept = remove_listed(t, old, &previous_stamps_);
  for (const std::string& rel : kept)
    warnings.push_back("kept '" + (t / rel).string() + "': it changed during the run, so it is yours now");
  for (const std::string& rel : written)
    if (rel.find('/') == std::string::npos || (rel.back() == '/' && rel.find('/') == rel.size() - 1)) {
      const std::string name = rel.back() == '/' ? rel.substr(0, rel.size() - 1) : rel;  // Top level only.
      move_into(s / name, t / name, &warnings);
    }
  // rename() replaces the name itself (never follows a link), and the checks at open() made sure
  // nothing of ours is replaced but our own manifest.
  if (::rename((s / manifest_name(command_)).c_str(), (t / manifest_name(command_)).c_str()) != 0)
    warnings.push_back("cannot put the manifest in place: " + std::string(std::strerror(errno)));
  fs::remove_all(s, ec);
  committed_ = true;
  return warnings;
}

}  // namespace hummingbird
