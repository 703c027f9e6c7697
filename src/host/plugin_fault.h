// When a controller plugin ends the process from inside one of its calls: exit() or quick_exit(),
// abort(), or a fatal signal (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGSYS, SIGTRAP).
// 1 The host marks every plugin call on its thread (PluginCall: which controller, which call, t).
// 2 Signal handlers (on an alternate stack, so a stack overflow is caught too) and exit hooks
//   (atexit, at_quick_exit) look at the ending thread's mark: no mark, the process ends as it would.
// 3 With a mark, the process says which controller ended it, in which call, at which t; writes each
//   PluginFaultScope's prepared bytes with write(2) (async-signal-safe: a sweep's journal row); then
//   hands the fault to the innermost scope's last_words (not async-signal-safe, best effort: e.g.
//   summary.json), which must end the process. The exit status is never 0 (kPluginFaultExit).
// A plugin that calls _exit(), or raises SIGKILL or SIGSTOP, cannot be caught in the process.
#pragma once

#include <functional>
#include <string>

namespace hummingbird {

// The exit status of a process a plugin ended (the run failed; never 0).
constexpr int kPluginFaultExit = 1;

struct PluginFault {
  int signal = 0;          // The fatal signal; 0 for exit() or quick_exit().
  int exit_status = 0;     // What the plugin passed to exit() or quick_exit().
  const char* controller;  // Its name, as it reports it.
  const char* call;        // "create()", "reset()", "update()", "destroy()".
  double t = 0;            // The flight time of the call (s); 0 outside update().
  // "ended the process in update() at t = 0.5 s (signal 11, SIGSEGV)": what happened, for messages.
  std::string what() const;
};

// Whether a message is a PluginFault's what() (it starts so).
bool ended_the_process(const std::string& message);

// Installs the handlers and hooks; idempotent. Call before any plugin is loaded.
void install_plugin_fault_handlers();

// Marks one plugin call on this thread (the host's Instance and create() do this).
class PluginCall {
 public:
  PluginCall(const char* controller, const char* call, double t = 0);
  ~PluginCall();
  PluginCall(const PluginCall&) = delete;
  PluginCall& operator=(const PluginCall&) = delete;

 private:
  const char* prev_controller_;
  const char* prev_call_;
  double prev_t_;
};

// What this thread does if a plugin ends the process while the scope lives (scopes nest).
class PluginFaultScope {
 public:
  using LastWords = std::function<void(const PluginFault&)>;
  // fd >= 0: `bytes` are written to it with write(2) first. last_words (may be empty): must end the
  // process; if it returns, or faults itself, the process exits with kPluginFaultExit.
  PluginFaultScope(int fd, std::string bytes, LastWords last_words, std::string context = "");
  ~PluginFaultScope();
  PluginFaultScope(const PluginFaultScope&) = delete;
  PluginFaultScope& operator=(const PluginFaultScope&) = delete;

 private:
  friend struct FaultAccess;
  PluginFaultScope* prev_;
  int fd_;
  std::string bytes_, context_;
  LastWords last_words_;
};

}  // namespace hummingbird
