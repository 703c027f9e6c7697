// posix_spawnp with pipes; non-blocking writes and reads multiplexed with poll(2), so neither a
// slow child nor a stop request can block the program.
#include "platform/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "flight/stop.h"

extern char** environ;

namespace hummingbird {
namespace {
constexpr int kPollMs = 50;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& cwd) {
  int in[2], out[2];
  if (::pipe2(in, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(out, O_CLOEXEC) != 0) {
    ::close(in[0]);
    ::close(in[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_adddup2(&fa, out[1], 2);
  posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  // Orphans of the child's own children become ours (not init's), so end() can wait for them.
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // We ignore SIGPIPE; SIGTERM is how end() stops the child. A stop signal we catch is reset by exec,
  // and one we inherited as ignored (nohup) stays ignored in the child too.
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGPIPE);
  sigaddset(&def, SIGTERM);
  posix_spawnattr_setsigdefault(&attr, &def);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setpgroup(&attr, 0);  // A group of its own, led by the child.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int rc = ::posix_spawnp(&pid_, args[0], &fa, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  ::close(in[0]);
  ::close(out[1]);
  in_ = in[1];
  out_ = out[0];
  if (rc != 0) {
    pid_ = -1;
    ::close(in_);
    ::close(out_);
    in_ = out_ = -1;
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  ::fcntl(in_, F_SETFL, O_NONBLOCK);
  ::fcntl(out_, F_SETFL, O_NONBLOCK);
}

ChildProcess::~ChildProcess() {
  if (in_ >= 0) ::close(in_);
  end();
  if (out_ >= 0) ::close(out_);
}

bool ChildProcess::drain(int timeout_ms) {
  if (out_ < 0) return false;
  pollfd p{out_, POLLIN, 0};
  if (::poll(&p, 1, timeout_ms) <= 0) return true;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(out_, buf, sizeof buf);
    if (n > 0) {
      output_.append(buf, static_cast<size_t>(n));
      if (output_.size() > kMaxOutput) output_.erase(0, output_.size() - kMaxOutput);
      continue;
    }
    if (n == 0) {
      ::close(out_);
      out_ = -1;
      return false;
    }
    return true;  // EAGAIN (nothing more now) or EINTR.
  }
}

ChildProcess::Result ChildProcess::write(const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    if (stop_signal()) return Result::kStopped;
    if (in_ < 0) return Result::kFailed;
    const ssize_t n = ::write(in_, p, size);
    if (n > 0) {
      p += n;
      size -= static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      // The pipe is full: wait until the child reads, or prints, or a stop arrives.
      pollfd fds[2] = {{in_, POLLOUT, 0}, {out_, POLLIN, 0}};
      ::poll(fds, out_ >= 0 ? 2 : 1, kPollMs);
      drain(0);
      continue;
    }
    // EPIPE: the child closed its stdin or exited.
    ::close(in_);
    in_ = -1;
    return Result::kFailed;
  }
  drain(0);
  return Result::kOk;
}

bool ChildProcess::exited() {
  if (exited_) return true;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    exited_ = true;
    status_ = status;
  } else if (r < 0 && errno != EINTR) {
    exited_ = true;
    status_ = -1;
  }
  return exited_;
}

ChildProcess::Result ChildProcess::wait_for(const std::string& marker, int limit_ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(limit_ms);
  for (;;) {
    // Each marker found is dropped, so one still in output() is the one waited for.
    const size_t at = output_.find(marker);
    if (at != std::string::npos) {
      output_.erase(at, marker.size() + (output_.compare(at + marker.size(), 1, "\n") == 0 ? 1 : 0));
      return Result::kOk;
    }
    if (stop_signal()) {
      end();
      return Result::kStopped;
    }
    if (out_ < 0) return Result::kFailed;
    if (exited()) {
      drain(0);  // What it printed last: the marker may be in it.
      if (output_.find(marker) != std::string::npos) continue;
      return Result::kFailed;
    }
    if (limit_ms >= 0 && std::chrono::steady_clock::now() >= until) return Result::kSilent;
    drain(kPollMs);
  }
}

ChildProcess::Result ChildProcess::finish() {
  if (in_ >= 0) {
    ::close(in_);
    in_ = -1;
  }
  while (!exited()) {
    if (stop_signal()) {
      end();
      return Result::kStopped;
    }
    drain(kPollMs);
  }
  drain(0);  // What it printed before it exited (a process it left running may hold the pipe open).
  const Result result = WIFEXITED(status_) && WEXITSTATUS(status_) == 0 ? Result::kOk : Result::kFailed;
  end();  // Whatever the child left running in its group.
  return result;
}

bool ChildProcess::reap_group() {
  int status = 0;
  while (!exited_) {
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == 0) return true;
    if (r < 0 && errno == EINTR) continue;
    exited_ = true;
    status_ = r == pid_ ? status : -1;
  }
  // Any unreaped member (running or a zombie) keeps the group's id from being reused, so signalling
  // -pid_ while this returns true never reaches an unrelated group.
  for (;;) {
    const pid_t r = ::waitpid(-pid_, &status, WNOHANG);
    if (r > 0) continue;
    if (r == 0) return true;
    if (errno == EINTR) continue;
    return false;  // ECHILD: nothing of the group is left.
  }
}

void ChildProcess::end() {
  if (pid_ < 0 || !reap_group()) return;
  const auto signal_all = [this](int sig) {
    ::kill(-pid_, sig);
    if (!exited_) ::kill(pid_, sig);  // Also if the child moved to a group of its own.
  };
  signal_all(SIGTERM);
  signal_all(SIGCONT);  // A stopped process takes its SIGTERM too.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  bool killed = false;
  while (reap_group()) {
    if (!killed && std::chrono::steady_clock::now() > deadline) {
      signal_all(SIGKILL);
      killed = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string ChildProcess::output() const {
  size_t b = 0, e = output_.size();
  while (b < e && std::isspace(static_cast<unsigned char>(output_[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(output_[e - 1]))) --e;
  return output_.substr(b, e - b);
}

std::string ChildProcess::how_it_ended() const {
  if (!exited_) return "still running";
  if (WIFEXITED(status_)) return "exit status " + std::to_string(WEXITSTATUS(status_));
  if (WIFSIGNALED(status_)) return "killed by signal " + std::to_string(WTERMSIG(status_));
  return "ended";
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  return false;
}

}  // namespace hummingbird
