// The handler writes two lock-free atomics (flight/stop.h); nothing else happens in signal context.
#include "platform/signals.h"

#include <signal.h>

#include "flight/stop.h"

namespace hummingbird {
namespace {

extern "C" void on_signal(int sig, siginfo_t* info, void*) { record_stop(sig, info ? info->si_pid : 0); }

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

}  // namespace

void install_stop_handlers() {
  clear_stop();
  catch_unless_ignored(SIGINT);
  catch_unless_ignored(SIGTERM);
  catch_unless_ignored(SIGHUP);  // The terminal closed: stop as for SIGTERM, keeping the results.
  ::signal(SIGPIPE, SIG_IGN);
}

}  // namespace hummingbird
