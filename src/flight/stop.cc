// The handler writes two lock-free atomics; nothing else happens in signal context.
#include "flight/stop.h"

#include <signal.h>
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
extern "C" void on_signal(int sig, siginfo_t* info, void*) {
  const pid_t from = info ? info->si_pid : 0;
  if (from == 0 || from != g_forwarder.load(std::memory_order_relaxed))
    g_sender.store(from, std::memory_order_relaxed);
  g_signal.store(sig, std::memory_order_relaxed);
}

// Catches sig unless it was inherited ignored (our own handler from an earlier call is replaced).
void catch_unless_ignored(int sig) {
  struct sigaction old {};
  if (sigaction(sig, nullptr, &old) == 0 && !(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN) return;
  struct sigaction sa {};
  sa.sa_sigaction = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_SIGINFO;  // No SA_RESTART: a blocking call in the main thread returns EINTR.
  sigaction(sig, &sa, nullptr);
}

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

void install_stop_handlers() {
  g_signal = 0;
  g_sender = 0;
  catch_unless_ignored(SIGINT);
  catch_unless_ignored(SIGTERM);
  catch_unless_ignored(SIGHUP);  // The terminal closed: stop as for SIGTERM, keeping the results.
  ::signal(SIGPIPE, SIG_IGN);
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
