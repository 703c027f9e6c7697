// fork(2), a close-on-exec pipe the child writes its word on, and waitpid(2).
#include "platform/supervise.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "flight/stop.h"

namespace hummingbird {

std::string ChildEnd::how() const {
  if (signal) return "signal " + std::to_string(signal) + ", " + strsignal(signal);
  return "exit status " + std::to_string(code) + " before it finished";
}

void DoneNote::send() {
  if (fd < 0) return;
  const ssize_t n = ::write(fd, "d", 1);
  (void)n;
  ::close(fd);
  fd = -1;
}

void DoneNote::fault(const std::string& message) {
  if (fd < 0) return;
  const std::string said = "f" + message;
  const ssize_t n = ::write(fd, said.data(), said.size());
  (void)n;
}

namespace {

ChildEnd watch(pid_t child, int fd) {
  ChildEnd end;
  std::string said;
  int forwarded = 0;
  for (;;) {
    // A stop request to this process goes on to the child (which may not have had it: kill PID).
    if (stop_signal() && !forwarded) ::kill(child, forwarded = stop_signal());
    struct pollfd p {fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready == 0 || (ready < 0 && errno == EINTR)) continue;
    char buf[4096];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      said.append(buf, static_cast<size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  end.done = !said.empty() && said[0] == 'd';
  if (!said.empty()) end.said = said.substr(1);
  end.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  end.code = end.signal ? 128 + end.signal : WEXITSTATUS(status);
  return end;
}

}  // namespace

bool fork_watched(DoneNote* note, ChildEnd* end) {
  int p[2];
  std::fflush(stdout);
  std::fflush(stderr);
  if (::pipe2(p, O_CLOEXEC) != 0) return true;
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(p[0]);
    ::close(p[1]);
    return true;
  }
  if (child == 0) {
    ::close(p[0]);
    // Killed with its parent (a SIGKILL to the command kills the work too, so the folder's lock goes).
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(128 + SIGKILL);  // The parent died before the line above.
    stops_forwarded_by(parent);  // Its kill() only passes a stop on: messages name the first sender.
    note->fd = p[1];
    return true;
  }
  ::close(p[1]);
  *end = watch(child, p[0]);
  ::close(p[0]);
  return false;
}

}  // namespace hummingbird
