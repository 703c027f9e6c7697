// The output folder of a run or a comparison, kept trustworthy:
// - it deletes only what it can prove it wrote: each finished command leaves a manifest
//   (.hummingbird-run.json, .hummingbird-compare.json) listing every file and folder it wrote, each
//   file with its size and modification time, and a later command of the same kind removes exactly
//   those that are still as written (an edited, replaced or hard-linked file is not ours any more).
//   Nothing is ever removed or written through a symbolic link;
// - a folder that holds anything else is refused (bad input, exit 2) unless force is given; with
//   force the results are written beside the other files, which are never touched, and a name the
//   command writes that is already taken by a file it did not write is still refused;
// - results are written to a fresh staging folder and put in place at commit(): the folder is the
//   previous complete result or the new one, never a mix (atomic with renameat2(RENAME_EXCHANGE));
//   an empty folder, the working folder or a mount point keeps its inode: results are moved into it;
// - one process at a time: a lock file beside the folder (.NAME.lock, flock) refuses a second.
// A process killed before commit() leaves its staging folder (.NAME.partial-PID-XXXXXX beside the
// target, marked as ours by a .hummingbird-partial file holding the process's identity: PID, start
// time, boot id); the next command into the folder removes it once that process is gone.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "output/writers.h"

namespace hummingbird {

// A stop request (SIGINT, SIGTERM) arrived while the folder was being examined.
struct StopRequested : std::runtime_error {
  explicit StopRequested(int signal) : std::runtime_error("stop requested"), signal(signal) {}
  int signal;
};

class OutputFolder {
 public:
  // command names the manifest ("run", "compare"). writes: the top-level names the command may
  // write; a trailing '/' marks a folder it owns whole (e.g. "frames/"). expected_files: about how
  // many files it will write (the manifest's space is reserved for them). Throws OutputError,
  // StopRequested.
  // keep_stale: the staging folders of killed runs into this folder are kept (listed by stale())
  // for the caller to salvage, and removed by drop_stale(), instead of being removed at once.
  OutputFolder(const std::string& target, const std::string& command, bool force,
               const std::vector<std::string>& writes, size_t expected_files = 64, bool keep_stale = false);
  ~OutputFolder();  // Without commit(): removes the staging folder (everything in it is ours).
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& target() const { return target_; }  // Absolute.
  const std::string& shown() const { return shown_; }    // As the user or the default gave it.
  // Where to write now: the staging folder.
  const std::string& staging() const { return staging_; }
  // A message about a staged file, naming it where it will be after commit().
  std::string display(std::string message) const;

  // Puts the staged results in place and records them in the manifest; the previous results of
  // this command are removed. Returns warnings (for example a file that appeared during the run
  // and so was kept). Throws OutputError when the results cannot be put in place.
  std::vector<std::string> commit();
  bool committed() const { return committed_; }
  // After commit(): the previous result's top-level files and folders ("movie.mp4", "frames/") that
  // the new one does not have and so are gone, for the command to say so.
  const std::vector<std::string>& removed() const { return removed_; }
  // The staging folders of killed runs (ours: they carry the marker), oldest name first.
  const std::vector<std::string>& stale() const { return stale_; }
  void drop_stale();

  // Leaves the staging folder (and the stale ones) where they are when this object goes without
  // commit(): a failure at the end of a sweep keeps its journal there for --resume.
  void keep_staging() { keep_staging_ = true; }

  // The manifest's file name for a command.
  static std::string manifest_name(const std::string& command);

 private:
  // The constructor's steps for a target that exists: what is there, and whether it is all ours.
  void classify(const std::string& shown, bool force, const std::vector<std::string>& writes);
  void check_names_free(const std::string& shown, const std::vector<std::string>& writes,
                        const std::vector<std::string>& foreign, bool manifest_ours) const;
  std::vector<std::string> commit_beside();
  // Lists what the staging folder holds into the (reserved) manifest there; returns the entries.
  std::vector<std::string> write_manifest();
  std::string shown_, target_, parent_, base_, command_, staging_;
  bool beside_ = false;  // Move entries into the target one by one (force, empty, cwd, mount point).
  std::vector<std::string> previous_;  // Entries the previous manifest lists and that are still as written.
  // Size and modification time (s, ns) of each previous file when it was checked: a file changed
  // since (during the run) is the user's and is kept.
  std::map<std::string, std::array<long long, 3>> previous_stamps_;
  std::unique_ptr<ReservedFile> manifest_;
  int lock_fd_ = -1;
  bool committed_ = false;
  std::vector<std::string> removed_;
  void note_removed(const std::vector<std::string>& written);
  bool keep_staging_ = false;
  std::vector<std::string> stale_;
};

// Who owns a scratch or staging folder, more than a PID (which the system reuses): "PID START BOOT",
// the process's start time (clock ticks since boot, /proc/PID/stat field 22) and the boot id.
std::string process_identity();
// Whether the process an identity names still runs (an unreadable or empty identity: judged by the
// PID in `fallback_pid` alone, when > 0).
bool identity_alive(const std::string& identity, long fallback_pid = 0);
// A scratch folder marked as ours (it holds .hummingbird-partial with our identity).
void mark_scratch(const std::string& dir);
// Removes every PREFIX* folder in dir that carries the marker of a process that is gone.
void remove_dead_scratch(const std::string& dir, const std::string& prefix);

}  // namespace hummingbird
