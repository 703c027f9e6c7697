// What a flown sweep flight measured (results.csv's columns): its errors from the target, tilt,
// peak rotor speed, saturation and settle time, the success criterion's judgement, and the verdict
// (success, near_miss, far, crashed, diverged, error) that the results and maps list.
#include <algorithm>
#include <cmath>

#include "sweep/sweep.h"

namespace hummingbird {

FlightMetrics flight_metrics(const RunResult& r, const SuccessCriterion& c, double g) {
  FlightMetrics m;
  const auto& traj = r.trajectory;
  m.integrator_steps = r.integrator_steps;
  for (double f : r.saturation_fraction) m.saturation_fraction = std::max(m.saturation_fraction, f);
  if (traj.empty()) return m;
  const Tolerance tol{c.position, c.angle};
  const double window = c.on_tracking() ? c.from : c.by;
  double sum2 = 0;
  long in_window = 0;
  long last_out = -1;
  for (size_t i = 0; i < traj.size(); ++i) {
    const Sample& s = traj[i];
    const double ct = std::cos(s.x(kTheta + 1)) * std::cos(s.x(kTheta + 2));
    m.max_tilt = std::max(m.max_tilt, std::acos(std::clamp(ct, -1.0, 1.0)));
    m.peak_sigma = std::max(m.peak_sigma, s.input.sigma.maxCoeff());
    if (!within(s.x, target_at(s.ref, g), tol)) last_out = static_cast<long>(i);
    if (s.t >= window - 1e-12) {
      const double e = (s.x.segment<3>(kO) - s.ref.o).norm();
      sum2 += e * e;
      ++in_window;
    }
  }
  m.tracking_rms = in_window ? std::sqrt(sum2 / in_window) : std::nan("");
  const Target target = target_at(traj.back().ref, g);
  m.final_position_error = position_error(traj.back().x, target);
  m.final_angle_error = attitude_error(traj.back().x, target);
  if (r.ok() && last_out + 1 < static_cast<long>(traj.size())) m.settle_time = traj[last_out + 1].t;
  // A flight that ends before `by` (`from`) has no window to judge: not a success.
  if (c.on_tracking())
    m.success = r.ok() && traj.back().t >= c.from - 1e-12 && m.tracking_rms <= c.tracking_rms;
  else
    m.success =
        r.ok() && !traj.empty() && traj.back().t >= c.by - 1e-12 && (last_out < 0 || traj[last_out].t < c.by);
  return m;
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
