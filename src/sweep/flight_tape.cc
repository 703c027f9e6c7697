// The tape: fixed-size binary rows of doubles (the bits themselves, so state.csv's shortest
// round-trip text is the same as from the samples), appended with one write(2) per 64 KiB.
#include "sweep/flight_tape.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "output/writers.h"

namespace hummingbird {
namespace {

constexpr size_t kBufferDoubles = 8192;  // 64 KiB.

// A file in dir that has no name: O_TMPFILE, else a named one unlinked at once. -1 with errno.
int hidden_file(const std::string& dir) {
#ifdef O_TMPFILE
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) return fd;
#endif
  std::string name = dir + "/.tape-XXXXXX";
  const int named = ::mkostemp(name.data(), O_CLOEXEC);
  if (named >= 0) ::unlink(name.c_str());
  return named;
}

}  // namespace

FlightTape::FlightTape(const std::string& dir, const Scene& plant)
    : samples_(plant), reference_(plant.reference.moving()), row_(reference_ ? 32 : 25), dir_(dir) {
  fd_ = hidden_file(dir);
  if (fd_ < 0)
    fail(std::string("cannot make a file in '") + dir +
         "' to keep the flight's samples: " + std::strerror(errno));
  buffer_.reserve(kBufferDoubles);
}

FlightTape::~FlightTape() {
  if (fd_ >= 0) ::close(fd_);
}

void FlightTape::fail(const std::string& what) {
  if (error_.empty()) error_ = what;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  buffer_.clear();
}

void FlightTape::on_sample(const Sample& s) {
  samples_.on_sample(s);
  if (fd_ < 0) return;
  if (buffer_.size() + row_ > kBufferDoubles) flush();
  if (fd_ < 0) return;
  buffer_.push_back(s.t);
  buffer_.insert(buffer_.end(), s.x.data(), s.x.data() + 12);
  buffer_.insert(buffer_.end(), s.input.u.data(), s.input.u.data() + 4);
  buffer_.insert(buffer_.end(), s.input.sigma.data(), s.input.sigma.data() + 4);
  buffer_.insert(buffer_.end(), s.input.u_desired.data(), s.input.u_desired.data() + 4);
  if (reference_) {
    buffer_.insert(buffer_.end(), s.ref.o.data(), s.ref.o.data() + 3);
    buffer_.insert(buffer_.end(), s.ref.v.data(), s.ref.v.data() + 3);
    buffer_.push_back(s.ref.yaw);
  }
}

void FlightTape::flush() {
  const char* data = reinterpret_cast<const char*>(buffer_.data());
  size_t left = buffer_.size() * sizeof(double);
  while (left > 0) {
    const ssize_t n = ::write(fd_, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      fail("cannot keep the flight's samples in '" + dir_ + "': " + std::strerror(n < 0 ? errno : ENOSPC));
      return;
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  buffer_.clear();
}

void FlightTape::write_csv(const std::string& path) {
  if (fd_ >= 0) flush();
  if (!error_.empty()) throw OutputError(error_);
  CsvWriter csv(path, false, reference_);
  std::vector<double> rows(kBufferDoubles / row_ * row_);
  Sample s{};
  const size_t row_bytes = row_ * sizeof(double);
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd_, rows.data(), rows.size() * sizeof(double), at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 || static_cast<size_t>(n) % row_bytes != 0)
      throw OutputError("cannot read back the flight's samples in '" + dir_ +
                        "': " + (n < 0 ? std::strerror(errno) : "the file ends inside a row"));
    if (n == 0) return;
    at += n;
    for (const double* r = rows.data(); r < rows.data() + n / sizeof(double); r += row_) {
      s.t = r[0];
      s.x = Eigen::Map<const State12>(r + 1);
      s.input.u = Eigen::Map<const Eigen::Vector4d>(r + 13);
      s.input.sigma = Eigen::Map<const Eigen::Vector4d>(r + 17);
      s.input.u_desired = Eigen::Map<const Eigen::Vector4d>(r + 21);
      if (reference_) {
        s.ref.o = Eigen::Map<const Eigen::Vector3d>(r + 25);
        s.ref.v = Eigen::Map<const Eigen::Vector3d>(r + 28);
        s.ref.yaw = r[31];
      }
      csv.on_sample(s);
    }
  }
}

}  // namespace hummingbird
