// What a flown sweep flight measured (results.csv's columns): its errors from the target, tilt,
// peak rotor speed, saturation and settle time, the success criterion's judgement, and the verdict
// (success, near_miss, far, crashed, diverged, error) that the results and maps list.
#include <algorithm>
#include <cmath>

#include "sweep/sweep.h"

namespace hummingbird {

MetricsTracker::MetricsTracker(const SuccessCriterion& c, double g)
    : c_(c), g_(g), window_(c.on_tracking() ? c.from : c.by) {}

void MetricsTracker::on_sample(const Sample& s) {
  const double ct = std::cos(s.x(kTheta + 1)) * std::cos(s.x(kTheta + 2));
  max_tilt_ = std::max(max_tilt_, std::acos(std::clamp(ct, -1.0, 1.0)));
  peak_sigma_ = std::max(peak_sigma_, s.input.sigma.maxCoeff());
  target_last_ = target_at(s.ref, g_);
  if (!within(s.x, target_last_, Tolerance{c_.position, c_.angle})) {
    last_out_ = s.t;
    settle_ = -1;
  } else if (settle_ < 0) {
    settle_ = s.t;
  }
  if (s.t >= window_ - 1e-12) {
    const double e = (s.x.segment<3>(kO) - s.ref.o).norm();
    sum2_ += e * e;
    ++in_window_;
  }
  ++samples_;
  t_last_ = s.t;
  x_last_ = s.x;
}

FlightMetrics MetricsTracker::metrics(const RunResult& r) const {
  FlightMetrics m;
  m.integrator_steps = r.integrator_steps;
  for (double f : r.saturation_fraction) m.saturation_fraction = std::max(m.saturation_fraction, f);
  if (samples_ == 0) return m;
  m.max_tilt = max_tilt_;
  m.peak_sigma = peak_sigma_;
  m.tracking_rms = in_window_ ? std::sqrt(sum2_ / in_window_) : std::nan("");
  m.final_position_error = position_error(x_last_, target_last_);
  m.final_angle_error = attitude_error(x_last_, target_last_);
  if (r.ok() && settle_ >= 0) m.settle_time = settle_;
  // A flight that ends before `by` (`from`) has no window to judge: not a success.
  if (c_.on_tracking())
    m.success = r.ok() && t_last_ >= c_.from - 1e-12 && m.tracking_rms <= c_.tracking_rms;
  else
    m.success = r.ok() && t_last_ >= c_.by - 1e-12 && (last_out_ < 0 || last_out_ < c_.by);
  return m;
}

FlightMetrics flight_metrics(const RunResult& r, const SuccessCriterion& c, double g) {
  MetricsTracker tracker(c, g);
  for (const Sample& s : r.trajectory) tracker.on_sample(s);
  return tracker.metrics(r);
}

const std::vector<std::string> kVerdicts = {"success", "near_miss", "far", "crashed", "diverged", "error"};

const char* flight_verdict(const std::string& status, const FlightMetrics& m, const SuccessCriterion& c) {
  if (status == "completed") {
    if (m.success) return "success";
    // NaN compares false: a non-finite end is far.
    const bool near = c.on_tracking() ? m.tracking_rms <= kFarFactor * c.tracking_rms
                                      : m.final_position_error <= kFarFactor * c.position &&
                                            m.final_angle_error <= kFarFactor * c.angle;
    return near ? "near_miss" : "far";
  }
  if (status == "crashed") return "crashed";
  if (status == "diverged") return "diverged";
  return "error";
}

}  // namespace hummingbird
