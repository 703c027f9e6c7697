// The fatal-signal handlers and exit hooks of plugin_fault.h. Everything up to the last words is
// async-signal-safe: thread-local marks, one atomic, write(2), alarm(2) and _exit(2). Only the
// thread that holds the mark of the call that ended the process speaks; a second thread faulting
// meanwhile (often a consequence of the first) waits for the process to end.
#include "host/plugin_fault.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace hummingbird {
namespace {

constexpr int kFatalSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGSYS, SIGTRAP};
// Seconds the last words may take (they may deadlock on a lock the plugin held when it faulted).
constexpr unsigned kLastWordsSeconds = 30;
constexpr size_t kAltStackBytes = 64 * 1024;

struct Mark {
  const char* controller = nullptr;
  const char* call = nullptr;
  double t = 0;
};
thread_local Mark g_mark;  // Trivially destructible: still readable inside exit().
thread_local PluginFaultScope* g_scope = nullptr;
thread_local bool g_ending_here = false;
std::atomic<bool> g_ending{false};
std::atomic<bool> g_installed{false};
std::atomic<bool> g_hooked_again{false};
PluginFault g_fault;  // The fault being reported, for the alarm handler.
const char* g_context = "";

// A signal stack per thread that calls a plugin, so a stack overflow inside it is caught too.
struct AltStack {
  char* memory = nullptr;
  ~AltStack() {
    if (!memory) return;
    stack_t off{};
    off.ss_flags = SS_DISABLE;
    ::sigaltstack(&off, nullptr);
    std::free(memory);
  }
  void ensure() {
    if (memory) return;
    memory = static_cast<char*>(std::malloc(kAltStackBytes));
    if (!memory) return;
    stack_t st{};
    st.ss_sp = memory;
    st.ss_size = kAltStackBytes;
    if (::sigaltstack(&st, nullptr) != 0) {
      std::free(memory);
      memory = nullptr;
    }
  }
};
thread_local AltStack g_alt_stack;

const char* signal_name(int sig) {
  switch (sig) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGABRT:
      return "SIGABRT";
    case SIGSYS:
      return "SIGSYS";
    case SIGTRAP:
      return "SIGTRAP";
    case SIGALRM:
      return "SIGALRM";
  }
  return "signal";
}

// Async-signal-safe text building into a fixed buffer.
struct Text {
  char buf[1024];
  size_t n = 0;
  void put(const char* s) {
    while (s && *s && n + 1 < sizeof buf) buf[n++] = *s++;
  }
  void put_long(long v) {
    char d[24];
    int k = 0;
    const bool neg = v < 0;
    unsigned long u = neg ? 0UL - static_cast<unsigned long>(v) : static_cast<unsigned long>(v);
    do d[k++] = static_cast<char>('0' + u % 10);
    while ((u /= 10) && k < 23);
    if (neg) put("-");
    while (k > 0 && n + 1 < sizeof buf) buf[n++] = d[--k];
  }
  // Up to six decimals, trailing zeros dropped: 0.5, 1.23, 10.
  void put_time(double t) {
    if (!(t >= 0 && t < 1e12)) return put("?");
    long whole = static_cast<long>(t);
    long micro = static_cast<long>((t - static_cast<double>(whole)) * 1e6 + 0.5);
    if (micro >= 1000000) ++whole, micro -= 1000000;
    put_long(whole);
    if (!micro) return;
    char d[8] = "000000";
    for (int k = 5; k >= 0; --k, micro /= 10) d[k] = static_cast<char>('0' + micro % 10);
    for (int k = 5; k > 0 && d[k] == '0'; --k) d[k] = 0;
    put(".");
    put(d);
  }
};

void write_all(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t w = ::write(fd, data, size);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    data += w;
    size -= static_cast<size_t>(w);
  }
}

// "hummingbird: controller 'X' ended the process in update() at t = 0.5 s (signal 11, SIGSEGV), flight 5".
void say(const PluginFault& f, const char* context) {
  Text m;
  m.put("hummingbird: controller '");
  m.put(f.controller);
  m.put("' ended the process in ");
  m.put(f.call);
  if (std::strcmp(f.call, "update()") == 0) {
    m.put(" at t = ");
    m.put_time(f.t);
    m.put(" s");
  }
  if (f.signal) {
    m.put(" (signal ");
    m.put_long(f.signal);
    m.put(", ");
    m.put(signal_name(f.signal));
    m.put(")");
  } else {
    m.put(" (it called exit with status ");
    m.put_long(f.exit_status);
    m.put(")");
  }
  if (context && *context) {
    m.put(", ");
    m.put(context);
  }
  m.put("\n");
  write_all(STDERR_FILENO, m.buf, m.n);
}

extern "C" void on_last_words_alarm(int) {
  say(g_fault, g_context);
  ::_exit(kPluginFaultExit);
}

}  // namespace

// The scope's members, for the handler below (a friend of PluginFaultScope).
struct FaultAccess {
  static void end(const PluginFault& f) {
    if (g_ending_here) {  // The last words themselves faulted: say it plainly and go.
      say(f, g_context);
      ::_exit(kPluginFaultExit);
    }
    bool expected = false;
    if (!g_ending.compare_exchange_strong(expected, true))
      for (;;) ::pause();  // Another thread is ending the process.
    g_ending_here = true;
    g_fault = f;
    const PluginFaultScope* speaker = nullptr;
    for (const PluginFaultScope* s = g_scope; s; s = s->prev_) {
      if (s->fd_ >= 0) write_all(s->fd_, s->bytes_.data(), s->bytes_.size());
      if (!speaker && s->last_words_) speaker = s;
      if (!*g_context && !s->context_.empty()) g_context = s->context_.c_str();
    }
    if (!speaker) {
      say(f, g_context);
      ::_exit(kPluginFaultExit);
    }
    struct sigaction sa {};
    sa.sa_handler = on_last_words_alarm;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGALRM, &sa, nullptr);
    ::alarm(kLastWordsSeconds);
    speaker->last_words_(f);
    ::_exit(kPluginFaultExit);
  }
};

namespace {

PluginFault fault_here(int sig, int status) {
  PluginFault f;
  f.signal = sig;
  f.exit_status = status;
  f.controller = g_mark.controller;
  f.call = g_mark.call;
  f.t = g_mark.t;
  return f;
}

struct sigaction g_previous[NSIG];  // The handlers before ours (a sanitizer's, or the default).

extern "C" void on_fatal_signal(int sig, siginfo_t* info, void*) {
  if (!g_mark.call) {
    // Not inside a plugin: the process ends as it would have. A fault the kernel raised happens
    // again on return, now with the previous handler (a sanitizer's report keeps its address).
    ::sigaction(sig, &g_previous[sig], nullptr);
    if (!info || info->si_code <= 0) ::raise(sig);
    return;
  }
  FaultAccess::end(fault_here(sig, 0));
}

extern "C" void on_exit_hook(int status, void*) {
  if (g_mark.call) FaultAccess::end(fault_here(0, status));
}

extern "C" void on_quick_exit_hook() {
  if (g_mark.call) FaultAccess::end(fault_here(0, 0));
}

void hook_exit() {
  ::on_exit(on_exit_hook, nullptr);
  std::at_quick_exit(on_quick_exit_hook);
}

}  // namespace

std::string PluginFault::what() const {
  std::ostringstream m;
  m.precision(6);
  m << "ended the process in " << call;
  if (std::strcmp(call, "update()") == 0) m << " at t = " << t << " s";
  if (signal)
    m << " (signal " << signal << ", " << signal_name(signal) << ")";
  else
    m << " (it called exit with status " << exit_status << ")";
  return m.str();
}

bool ended_the_process(const std::string& message) { return message.rfind("ended the process in ", 0) == 0; }

void install_plugin_fault_handlers() {
  if (g_installed.exchange(true)) return;
  g_alt_stack.ensure();
  struct sigaction sa {};
  sa.sa_sigaction = on_fatal_signal;
  sigemptyset(&sa.sa_mask);
  // NODEFER: a fault in the last words reaches end() again.
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_NODEFER;
  for (int sig : kFatalSignals) ::sigaction(sig, &sa, &g_previous[sig]);
  hook_exit();
}

PluginCall::PluginCall(const char* controller, const char* call, double t)
    : prev_controller_(g_mark.controller), prev_call_(g_mark.call), prev_t_(g_mark.t) {
  g_alt_stack.ensure();
  g_mark.controller = controller;
  g_mark.t = t;
  std::atomic_signal_fence(std::memory_order_seq_cst);
  g_mark.call = call;
  std::atomic_signal_fence(std::memory_order_seq_cst);
}

PluginCall::~PluginCall() {
  std::atomic_signal_fence(std::memory_order_seq_cst);
  g_mark.call = prev_call_;
  g_mark.controller = prev_controller_;
  g_mark.t = prev_t_;
  std::atomic_signal_fence(std::memory_order_seq_cst);
}

PluginFaultScope::PluginFaultScope(int fd, std::string bytes, LastWords last_words, std::string context)
    : prev_(g_scope),
      fd_(fd),
      bytes_(std::move(bytes)),
      context_(std::move(context)),
      last_words_(std::move(last_words)) {
  g_alt_stack.ensure();
  std::atomic_signal_fence(std::memory_order_seq_cst);
  g_scope = this;
  std::atomic_signal_fence(std::memory_order_seq_cst);
}

PluginFaultScope::~PluginFaultScope() {
  std::atomic_signal_fence(std::memory_order_seq_cst);
  g_scope = prev_;
  std::atomic_signal_fence(std::memory_order_seq_cst);
  // Hooked again after the first flight: exit() runs hooks latest first, so ours then runs before
  // the destructors of statics that the first flight made (another thread may still use them).
  if (g_installed && !g_hooked_again.exchange(true)) hook_exit();
}

}  // namespace hummingbird
