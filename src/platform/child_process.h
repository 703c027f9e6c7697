// A helper program (ffmpeg, gnuplot) run without a shell: argv is passed as is, so no path or name
// is ever parsed by a shell or taken for an option. Its stdin is a pipe we write to, its stdout and
// stderr are captured (the last kMaxOutput bytes, for warnings). Every wait polls stop_signal(): a
// stop request ends the child (SIGTERM, then SIGKILL) and returns kStopped within about 0.1 s.
// A child that stops reading is a kFailed result, never a SIGPIPE (flight/stop.h ignores it).
// The child leads a process group of its own, and this process is a child subreaper (Linux), so
// whatever the child starts stays in reach: ending the child ends its whole group, and every process
// of it is waited for, also when the child itself exited first.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace hummingbird {

class ChildProcess {
 public:
  // kSilent: wait_for's limit passed without the marker (the child may still be working).
  enum class Result { kOk, kFailed, kStopped, kSilent };
  static constexpr size_t kMaxOutput = 4096;

  // Starts argv[0], looked up on PATH, in the folder cwd. Throws std::runtime_error when it cannot.
  ChildProcess(const std::vector<std::string>& argv, const std::string& cwd);
  // Ends the child's process group if any of it still runs, and waits for all of it: no process
  // the child started outlives its ChildProcess.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Writes all of data to the child's stdin. kFailed when it stopped reading or exited.
  Result write(const void* data, size_t size);
  // Waits until the child prints `marker` (which is then dropped from output()): kOk; kFailed when
  // it exited or closed its output first (a process it left running may hold the output open);
  // kStopped on a stop request, which ends it; kSilent once limit_ms have passed (-1: no limit).
  Result wait_for(const std::string& marker, int limit_ms = -1);
  // Closes stdin and waits for the child to exit; kOk only when it exited with status 0.
  Result finish();
  // What the child printed (its last kMaxOutput bytes), trimmed, and how it ended ("exit status 1",
  // "killed by signal 9"), for messages.
  std::string output() const;
  std::string how_it_ended() const;

 private:
  bool drain(int timeout_ms);  // Reads what the child printed; false once it closed its output.
  bool reap_group();           // Waits for what of the group has ended; true while some of it is left.
  bool exited();               // Whether the child itself has exited (its status then kept).
  void end();
  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
  int status_ = 0;
  bool exited_ = false;
  std::string output_;
};

// Whether an executable of this name is on PATH.
bool on_path(const std::string& program);

}  // namespace hummingbird
