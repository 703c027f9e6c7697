// The stop request: two lock-free atomics that a signal handler (platform/signals.h), a caller of the
// library or a rank told by rank 0 may set; everything else reads them.
#include "flight/stop.h"

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>

namespace hummingbird {
namespace {
std::atomic<int> g_signal{0};
std::atomic<pid_t> g_sender{0};     // The pid that sent g_signal (0 for request_stop()).
std::atomic<pid_t> g_forwarder{0};  // A supervising parent: its signals keep the sender as it was.
static_assert(std::atomic<int>::is_always_lock_free, "the signal flag must be lock-free");
static_assert(std::atomic<pid_t>::is_always_lock_free, "the sender must be lock-free");
// A rank of an Open MPI launch, signalled by mpirun or its orted (they signal each rank's group).
bool sent_by_mpirun() {
  const pid_t sender = g_sender.load(std::memory_order_relaxed);
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") || sender <= 1) return false;
  std::ifstream comm("/proc/" + std::to_string(sender) + "/comm");
  std::string name;
  if (!std::getline(comm, name)) return sender == ::getppid() && !g_forwarder.load();
  for (const char* launcher : {"mpirun", "mpiexec", "orterun", "orted", "prterun", "prted"})
    if (name == launcher) return true;
  return false;
}
}  // namespace

void record_stop(int sig, int sender) {
  if (sender == 0 || sender != g_forwarder.load(std::memory_order_relaxed))
    g_sender.store(sender, std::memory_order_relaxed);
  g_signal.store(sig, std::memory_order_relaxed);
}

void clear_stop() {
  g_signal = 0;
  g_sender = 0;
}

int stop_signal() { return g_signal.load(std::memory_order_relaxed); }

void request_stop(int signal) {
  g_sender.store(0, std::memory_order_relaxed);
  g_signal.store(signal, std::memory_order_relaxed);
}

void stops_forwarded_by(int parent_pid) { g_forwarder.store(parent_pid, std::memory_order_relaxed); }

std::string signal_description(int signal) {
  const char* name = signal == SIGINT    ? "SIGINT"
                     : signal == SIGTERM ? "SIGTERM"
                     : signal == SIGHUP  ? "SIGHUP"
                                         : nullptr;
  std::string s = "signal " + std::to_string(signal);
  if (signal == SIGTERM && signal == stop_signal() && sent_by_mpirun())
    return s +
           " (SIGTERM from mpirun: it sends SIGTERM to every rank for SIGINT or Ctrl-C, SIGTERM and SIGHUP "
           "alike)";
  if (name) s += std::string(" (") + name + ")";
  return s;
}

}  // namespace hummingbird
