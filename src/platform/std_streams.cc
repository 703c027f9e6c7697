#include "platform/std_streams.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

namespace hummingbird {

void open_closed_std_descriptors() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) >= 0 || errno != EBADF) continue;
    // The lower descriptors are open, so this takes the lowest free number: fd itself.
    const int got = ::open("/dev/null", O_RDWR);
    if (got != fd) {
      if (got < 0 || ::dup2(got, fd) != fd) std::_Exit(1);
      ::close(got);
    }
  }
}

namespace {
// errno as a failed write(2) to stdout leaves it, or 0 when it is not one of those.
int write_error(int err) {
  for (int e : {ENOSPC, EDQUOT, EFBIG, EPIPE, EIO, EBADF, ENXIO, ECONNRESET})
    if (err == e) return err;
  return 0;
}
}  // namespace

int checked_stdout(int code, const char* who) {
  // stdio drops the bytes of a failed write and keeps only its error flag, so the reason is errno as
  // the last failed write left it: an earlier one's (nothing later in an ending command sets a
  // write's errno), or that of the flushes here.
  int err = write_error(errno);
  const auto flush = [&err](const auto& f) {
    errno = 0;
    f();
    if (const int e = write_error(errno)) err = e;
  };
  flush([] { std::cout.flush(); });  // Synchronised with stdio: flushes stdout too.
  flush([] { std::fflush(stdout); });
  if (!std::ferror(stdout) && std::cout.good()) return code;
  std::fprintf(stderr, "%s: cannot write to standard output: %s\n", who,
               err ? std::strerror(err) : "a write failed");
  return code == 0 ? 1 : code;
}

}  // namespace hummingbird
