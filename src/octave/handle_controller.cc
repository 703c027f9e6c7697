// The function-handle controller of handle_controller.h. t, x and the ref struct are made once and
// refilled in place for every call (the interpreter copies its arguments), so a call costs one
// mexCallMATLABWithTrap and the handle's own work.
#include "handle_controller.h"

#include <cstring>
#include <sstream>

#include "interrupt.h"

namespace hummingbird::octave {
namespace {

const char* const kRefFields[] = {"o", "v", "a", "jerk", "snap", "yaw", "yaw_rate", "yaw_acceleration"};

std::string handle_text(mxArray* handle) {
  mxArray* in[1] = {handle};
  mxArray* out[1] = {nullptr};
  std::string text = "function handle";
  if (!mexCallMATLABWithTrap(1, out, 1, in, "func2str") && out[0] && is_string(out[0])) {
    text = string_arg(out[0], "func2str");
    mxDestroyArray(out[0]);
  }
  return text;
}

std::string describe(const mxArray* a) {
  std::ostringstream s;
  s << "a " << mxGetM(a) << "x" << mxGetN(a) << " " << mxGetClassName(a);
  return s.str();
}

}  // namespace

HandleController::HandleController(const mxArray* handle, std::atomic<bool>* stop)
    : handle_(const_cast<mxArray*>(handle)), stop_(stop) {
  t_ = mxCreateDoubleScalar(0);
  x_ = mxCreateDoubleMatrix(12, 1, mxREAL);
  ref_ = mxCreateStructMatrix(1, 1, 8, const_cast<const char**>(kRefFields));
  for (int k = 0; k < 8; ++k) {
    mxArray* field = k < 5 ? mxCreateDoubleMatrix(3, 1, mxREAL) : mxCreateDoubleScalar(0);
    mxSetFieldByNumber(ref_, 0, k, field);
    ref_fields_[k] = mxGetPr(field);
  }
  name_ = "octave:" + handle_text(handle_);
}

HandleController::~HandleController() {
  mxDestroyArray(t_);
  mxDestroyArray(x_);
  mxDestroyArray(ref_);
}

void HandleController::set_ref(const FlatOutputs& ref) {
  const Eigen::Vector3d* vectors[] = {&ref.o, &ref.v, &ref.a, &ref.jerk, &ref.snap};
  for (int k = 0; k < 5; ++k) std::memcpy(ref_fields_[k], vectors[k]->data(), 3 * sizeof(double));
  *ref_fields_[5] = ref.yaw;
  *ref_fields_[6] = ref.yaw_rate;
  *ref_fields_[7] = ref.yaw_acceleration;
}

void HandleController::fail(double t, const std::string& what, const std::string& detail) {
  std::ostringstream msg;
  msg.precision(6);
  msg << "the Octave controller " << name_.substr(7) << " " << what << " at t = " << t << " s" << detail;
  throw ControllerError(msg.str());
}

Eigen::Vector4d HandleController::update(double t, const State12& y, const FlatOutputs& ref) {
  *mxGetPr(t_) = t;
  std::memcpy(mxGetPr(x_), y.data(), 12 * sizeof(double));
  set_ref(ref);
  mxArray* in[4] = {handle_, t_, x_, ref_};
  mxArray* out[2] = {nullptr, nullptr};
  mxArray* trapped = nullptr;
  try {
    trapped = mexCallMATLABWithTrap(2, out, 4, in, "__hummingbird_call__");
  } catch (...) {
    // The interpreter unwinding through us (Ctrl-C inside the handle, exit): stop, and let the
    // gateway rethrow it after the flight.
    pending_ = std::current_exception();
    stop_->store(true);
    fail(t, "was interrupted (Ctrl-C)");
  }
  if (interrupt_pending()) stop_->store(true);
  if (trapped) fail(t, "could not be called", " (is __hummingbird_call__.m on the path beside hummingbird_fly.m?)");
  const std::string message = out[1] && is_string(out[1]) ? string_arg(out[1], "message") : "";
  Eigen::Vector4d ubar = Eigen::Vector4d::Zero();
  const bool good = out[0] && mxIsDouble(out[0]) && !mxIsComplex(out[0]) && mxGetNumberOfElements(out[0]) == 4;
  if (good) std::memcpy(ubar.data(), mxGetPr(out[0]), 4 * sizeof(double));
  const std::string got = out[0] ? describe(out[0]) : "nothing";
  for (mxArray* a : out)
    if (a) mxDestroyArray(a);
  if (!message.empty()) fail(t, "raised an error", ":\n" + message);
  if (!good) fail(t, "returned " + got, "; expected the 4 numbers of ubar (u1, u2, u3 in N m, u4 in N)");
  return ubar;
}

}  // namespace hummingbird::octave
