// The controller's time limit and a stop request, enforced on a call that does not return: one
// thread of the process watches every armed ControllerWatchdog, so a flight's watchdog costs a lock
// to make and to end, and no thread start or join (a sweep flight has two: create() and update()).
#pragma once

#include <functional>
#include <memory>
#include <string>

namespace hummingbird {

// How long a controller call may go on after a stop request before the watchdog ends the run.
constexpr double kStopGrace = 0.5;

// Watches one controller call at a time: arm(t) before update(), disarm() after. When a call
// outlives time_limit, or a stop request arrives while armed and the call does not return within
// kStopGrace, on_stuck runs on the watching thread with the message and whether it was a stop (then
// signal is the signal number); that watchdog is not watched again, and its destructor waits for
// on_stuck to return (by contract it ends the process, or its thread never returns). Arming costs
// two atomic stores.
class ControllerWatchdog {
 public:
  using Handler = std::function<void(const std::string& message, int signal)>;
  // call names the guarded function in messages ("update()", "create()").
  ControllerWatchdog(double time_limit_s, Handler on_stuck, const char* call = "update()");
  ~ControllerWatchdog();
  ControllerWatchdog(const ControllerWatchdog&) = delete;
  ControllerWatchdog& operator=(const ControllerWatchdog&) = delete;
  void arm(double t);
  void disarm();

  // The watching thread starts with the first watchdog and ends with the last one, unless a
  // KeepWatching lives: then it stays between watchdogs (a sweep's pool holds one for its flights).
  // A child forked while it runs starts its own when it needs one; watchdogs made before the fork are
  // not watched in the child.
  class KeepWatching {
   public:
    KeepWatching();
    ~KeepWatching();
    KeepWatching(const KeepWatching&) = delete;
    KeepWatching& operator=(const KeepWatching&) = delete;

   private:
    unsigned long fork_generation_;
  };

  // Whether the watching thread runs now (for tests).
  static bool watching();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hummingbird
