// An Octave (or MATLAB) function handle @(t, x, ref) ubar as the library's Controller. It is called on
// the flight's thread, which is the interpreter's own (hummingbird_fly flies on the calling thread and
// no watchdog runs), through __hummingbird_call__.m, which catches an error in the handle and gives
// its message; mexCallMATLABWithTrap guards the call itself. An error ends the flight as
// controller_error with Octave's message; Ctrl-C seen during or after a call stops the flight.
#pragma once

#include <atomic>
#include <exception>
#include <string>

#include "hummingbird/api.h"
#include "mx.h"

namespace hummingbird::octave {

class HandleController : public Controller {
 public:
  // handle: a function_handle argument of the MEX call (alive for the whole call). stop: the flight's
  // stop flag, set on Ctrl-C.
  HandleController(const mxArray* handle, std::atomic<bool>* stop);
  ~HandleController() override;
  HandleController(const HandleController&) = delete;
  HandleController& operator=(const HandleController&) = delete;
  Eigen::Vector4d update(double t, const State12& y, const FlatOutputs& ref) override;
  // "octave:" and the handle's text (func2str), as summary.json names the controller.
  const std::string& name() const { return name_; }
  // An exception the interpreter threw through the call (an interrupt, an exit): the gateway rethrows
  // it once the flight has ended and been cleaned up.
  std::exception_ptr pending() const { return pending_; }

 private:
  // Throws ControllerError: "the Octave controller NAME <what> at t = T s<detail>".
  [[noreturn]] void fail(double t, const std::string& what, const std::string& detail = "");
  void set_ref(const FlatOutputs& ref);
  mxArray* handle_;
  mxArray *t_, *x_, *ref_;
  double* ref_fields_[8];
  std::atomic<bool>* stop_;
  std::string name_;
  std::exception_ptr pending_;
};

}  // namespace hummingbird::octave
