// The handler writes one lock-free atomic; nothing else happens in signal context.
#include "flight/stop.h"

#include <atomic>
#include <csignal>

namespace hummingbird {
namespace {
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal flag must be lock-free");
extern "C" void on_signal(int sig) { g_signal.store(sig, std::memory_order_relaxed); }
}  // namespace

void install_stop_handlers() {
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // No SA_RESTART: a blocking call in the main thread returns EINTR.
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);  // The terminal closed: stop as for SIGTERM, keeping the results.
  std::signal(SIGPIPE, SIG_IGN);
}

int stop_signal() { return g_signal.load(std::memory_order_relaxed); }

void request_stop(int signal) { g_signal.store(signal, std::memory_order_relaxed); }

}  // namespace hummingbird
