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

#include "output/folder_entries.h"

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

// Room reserved per manifest entry.
constexpr size_t kManifestBytesPerEntry = 160;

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

// The target as an absolute folder path below the root folder.
fs::path absolute_target(const std::string& shown, const std::string& target) {
  std::error_code ec;
  fs::path t = fs::absolute(fs::path(target), ec).lexically_normal();
  if (!t.has_filename()) t = t.parent_path();
  if (ec || t == t.root_path() || t.filename() == "." || t.filename() == "..")
    throw OutputError(shown + ": expected a folder below the root folder");
  return t;
}

// The parent made when missing; the target a real folder or absent. Returns whether it exists.
bool check_target(const std::string& shown, const fs::path& t, const std::string& parent) {
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent))
    throw OutputError(
        shown + " cannot be created: " + (ec ? ec.message() : "'" + parent + "' exists and is not a folder"));
  const fs::file_status st = fs::symlink_status(t, ec);
  if (fs::is_symlink(st))
    throw OutputError(shown + " is a symbolic link; give the folder it points to (" +
                      fs::read_symlink(t, ec).string() + ") instead");
  if (fs::exists(st) && !fs::is_directory(st))
    throw OutputError(shown + " cannot be created: a file of that name exists (not a folder)");
  return fs::exists(st);
}

// One process at a time in this folder: the lock file .BASE.lock beside it, held with flock and
// holding our pid. It is ours only while it is a plain file holding nothing but a process id:
// anything else of that name is left alone and refused. Returns its descriptor.
int take_lock(const std::string& shown, const std::string& parent, const std::string& base) {
  const std::string lock = parent + "/." + base + ".lock";
  int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  struct stat ls {};
  char held[64] = {0};
  ssize_t n = 0;
  const bool ours = fd >= 0 && ::fstat(fd, &ls) == 0 && S_ISREG(ls.st_mode) && ls.st_nlink == 1 &&
                    ls.st_size < 32 && (n = ::pread(fd, held, sizeof held - 1, 0)) >= 0 &&
                    std::all_of(held, held + n, [](char c) { return (c >= '0' && c <= '9') || c == '\n'; });
  if (!ours) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    if (err == EACCES || err == EROFS || err == ENOSPC)
      throw OutputError(shown + " is not writable: " + std::strerror(err));
    throw OutputError(shown + ": '" + lock + "' beside it is not a Hummingbird lock file" +
                      " (a link, a folder or a file with other text); move it away or choose another --out");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw OutputError(shown + " is in use by another hummingbird process" +
                      (n > 0 ? " (pid " + std::string(held, std::strcspn(held, "\n")) + ")" : std::string()) +
                      "; wait for it to finish or choose another --out");
  }
  const std::string me = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) < 0) {
    // The lock holds all the same; the pid is only for the message above.
  }
  return fd;
}

// The staging folders of killed runs in dir: exactly PREFIX<pid>-XXXXXX, of a process that is gone,
// carrying our marker. Removed, or with keep_stale listed in *stale.
void remove_stale(const fs::path& dir, const std::string& prefix, bool keep_stale,
                  std::vector<std::string>* stale) {
  std::error_code e;
  for (const auto& entry : fs::directory_iterator(dir, e)) {
    const std::string name = entry.path().filename().string();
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
        stale->push_back(entry.path().string());
      else
        fs::remove_all(entry.path(), e);
    }
  }
}

// A fresh staging folder PREFIX-XXXXXX with the mode a new folder would have, marked as ours from its
// first moment. Returns its path.
std::string make_staging(const std::string& shown, const std::string& prefix) {
  std::string tmpl = prefix + "-XXXXXX";
  if (!::mkdtemp(tmpl.data())) throw OutputError(shown + " is not writable: " + std::strerror(errno));
  // mkdtemp makes it 0700; results get the mode a new folder would have (0777 less the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(tmpl.c_str(), 0777 & ~mask);
  const int fd = ::open((tmpl + "/" + kPartialMarker).c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  const std::string me_id = process_identity() + "\n";
  if (fd >= 0 && ::write(fd, me_id.data(), me_id.size()) < 0) {
    // An empty marker still marks the folder as ours; its owner is then judged by the PID alone.
  }
  if (fd < 0) {
    const int err = errno;
    std::error_code ec;
    fs::remove_all(tmpl, ec);
    throw OutputError(shown + " is not writable: " + std::strerror(err));
  }
  ::close(fd);
  return tmpl;
}

}  // namespace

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
                           const std::vector<std::string>& writes, size_t expected_files, bool keep_stale)
    : shown_(target), command_(command) {
  const std::string shown = "output folder '" + target + "'";
  const fs::path t = absolute_target(shown, target);
  target_ = t.string();
  parent_ = t.parent_path().string();
  base_ = t.filename().string();
  check_name_length(shown, parent_, base_);
  const bool target_exists = check_target(shown, t, parent_);
  lock_fd_ = take_lock(shown, parent_, base_);

  // Staging folders of killed runs into this folder (ours: they carry the marker).
  remove_stale(parent_, "." + base_ + ".partial-", keep_stale, &stale_);
  if (target_exists) remove_stale(t, ".hummingbird-partial-", keep_stale, &stale_);
  std::sort(stale_.begin(), stale_.end());

  if (target_exists) classify(shown, force, writes);
  staging_ = make_staging(shown, beside_ ? target_ + "/.hummingbird-partial-" + std::to_string(::getpid())
                                         : parent_ + "/." + base_ + ".partial-" + std::to_string(::getpid()));
  std::error_code ec;
  try {
    manifest_ = std::make_unique<ReservedFile>(staging_, manifest_name(command),
                                               (expected_files + 64) * kManifestBytesPerEntry);
  } catch (const OutputError& e) {
    fs::remove_all(staging_, ec);
    staging_.clear();
    throw OutputError(shown + " is not writable: " + e.what());
  }
}

// What is in the existing target now, and whether all of it is ours: our previous result's entries
// (previous_, previous_stamps_), or with force other files, beside which the results are written.
void OutputFolder::classify(const std::string& shown, bool force, const std::vector<std::string>& writes) {
  const fs::path t(target_);
  const std::vector<Entry> listed = read_manifest(t / manifest_name(command_), command_);
  std::map<std::string, Entry> by_name;
  for (const Entry& e : listed) by_name[e.rel] = e;
  std::vector<std::string> foreign;
  size_t entries = 0;
  bool complete = false;
  for (const Entry& e : walk(t, &complete)) {
    ++entries;
    if (e.rel == manifest_name(command_) && !listed.empty()) continue;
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
        shown + " holds files that an earlier `hummingbird " + command_ +
        "` did not write, or that changed since it wrote them (" + list_some(foreign) +
        "); choose another --out, or pass --force to write beside them (they are left untouched)");
  if (!foreign.empty()) {
    check_names_free(shown, writes, foreign, !listed.empty());
    beside_ = true;
  }
  // Keep the folder's own inode (its owner, mode and place) where swapping it would lose
  // something: an empty folder someone made, the working folder, a mount point.
  struct stat a, b;
  if (entries == 0 || holds_cwd(target_) ||
      (::stat(target_.c_str(), &a) == 0 && ::stat(parent_.c_str(), &b) == 0 && a.st_dev != b.st_dev))
    beside_ = true;
}

// With --force: still never replace a name taken by something we did not write, the manifest's
// included (one that is not a valid manifest of ours is someone else's file).
void OutputFolder::check_names_free(const std::string& shown, const std::vector<std::string>& writes,
                                    const std::vector<std::string>& foreign, bool manifest_ours) const {
  const fs::path t(target_);
  std::error_code ec;
  std::vector<std::string> names = writes;
  names.push_back(manifest_name(command_));
  for (const std::string& w : names) {
    const bool dir = w.back() == '/';
    const std::string name = dir ? w.substr(0, w.size() - 1) : w;
    if (!fs::exists(fs::symlink_status(t / name, ec))) continue;
    bool all_ours = std::find(previous_.begin(), previous_.end(), w) != previous_.end() ||
                    (w == manifest_name(command_) && manifest_ours);
    for (const std::string& f : foreign)
      if (f == w || f == name || (dir && f.rfind(w, 0) == 0)) all_ours = false;
    if (!all_ours)
      throw OutputError(shown + ": '" + name + "' there was not written by `hummingbird " + command_ +
                        "` and would be replaced; choose another --out");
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
