// The target and the distances to it. The attitude error is measured on rotations, not on Euler
// angle differences, so yaw 2 pi - 0.001 is 0.001 rad from yaw 0, and a vehicle upside down is pi
// away whatever its angles say.
#include "flight/target.h"

#include <algorithm>
#include <cmath>

#include "core/euler_ode.h"
#include "core/flatness.h"

namespace hummingbird {

Target target_at(const FlatOutputs& ref, double g) {
  Target t{ref.o, ref.yaw, R_ZYX(ref.yaw, 0.0, 0.0)};
  // Where the reference accelerates the vehicle must tilt to follow it.
  if (!ref.a.isZero(0)) t.R = flat_attitude(ref, g).R;
  return t;
}

Target flight_target(const Scene& scene) { return target_at(start_reference(scene), scene.vehicle.g); }

double position_error(const State12& x, const Target& target) { return (x.segment<3>(kO) - target.o).norm(); }

double attitude_error(const State12& x, const Target& target) {
  if (!x.segment<3>(kTheta).allFinite()) return std::nan("");
  const Eigen::Matrix3d R = R_ZYX(x(kTheta), x(kTheta + 1), x(kTheta + 2));
  // Through the quaternion: 2 atan2(|q_vec|, |q_w|), accurate near 0 and near pi.
  return Eigen::AngleAxisd(target.R.transpose() * R).angle();
}

bool within(const State12& x, const Target& target, const Tolerance& tol) {
  // NaN compares false: a non-finite state counts as outside.
  return position_error(x, target) <= tol.position && attitude_error(x, target) <= tol.angle;
}

std::optional<double> settle_time(const std::vector<Sample>& trajectory, const Tolerance& tol, double g) {
  std::optional<double> t;
  for (auto it = trajectory.rbegin(); it != trajectory.rend() && within(it->x, target_at(it->ref, g), tol); ++it)
    t = it->t;
  return t;
}

TargetReport target_report(const Scene& scene, const RunResult& flown) {
  TargetReport r;
  r.target = flight_target(scene);
  if (flown.trajectory.empty()) return r;
  const double g = scene.vehicle.g;
  r.target = target_at(flown.trajectory.back().ref, g);
  const State12& last = flown.trajectory.back().x;
  r.final_position_error = position_error(last, r.target);
  r.final_attitude_error = attitude_error(last, r.target);
  // A flight that stopped early has no end to stay at: it has not reached the target.
  if (flown.ok()) r.settle_time = settle_time(flown.trajectory, kReachedTolerance, g);
  r.reached = r.settle_time.has_value();
  return r;
}

void TargetTracker::on_sample(const Sample& s) {
  any_ = true;
  last_ = s.x;
  target_ = target_at(s.ref, g_);
  if (!within(s.x, target_, kReachedTolerance))
    since_.reset();
  else if (!since_)
    since_ = s.t;
}

TargetReport TargetTracker::report(const RunResult& flown) const {
  TargetReport r;
  r.target = target_;
  if (!any_) return r;
  r.final_position_error = position_error(last_, r.target);
  r.final_attitude_error = attitude_error(last_, r.target);
  // A flight that stopped early has no end to stay at: it has not reached the target.
  if (flown.ok()) r.settle_time = since_;
  r.reached = r.settle_time.has_value();
  return r;
}

double yaw_error(const State12& x, const FlatOutputs& ref) {
  return std::remainder(x(kTheta) - ref.yaw, 2 * M_PI);
}

void TrackingTracker::on_sample(const Sample& s) {
  const double e = (s.x.segment<3>(kO) - s.ref.o).norm(), y = yaw_error(s.x, s.ref);
  for (Sums* sums : {&whole_, &second_}) {
    if (sums == &second_ && s.t < half_time_ - 1e-12) continue;
    sums->position2 += e * e;
    // NaN (a non-finite state) stays NaN in the sums and makes the maximum NaN too.
    sums->max_position = std::isnan(e) ? e : std::max(sums->max_position, e);
    sums->yaw2 += y * y;
    ++sums->n;
  }
}

TrackingReport TrackingTracker::report() const {
  const auto errors = [](const Sums& s) {
    TrackingErrors e;
    e.samples = s.n;
    if (s.n == 0) return e;
    e.rms_position_error = std::sqrt(s.position2 / s.n);
    e.max_position_error = s.max_position;
    e.rms_yaw_error = std::sqrt(s.yaw2 / s.n);
    return e;
  };
  return {errors(whole_), errors(second_)};
}

void SamplesTracker::on_sample(const Sample& s) {
  target_.on_sample(s);
  tracking_.on_sample(s);
  ++samples_;
  t_last_ = s.t;
  x_last_ = s.x;
  peak_sigma_ = std::max(peak_sigma_, s.input.sigma.maxCoeff());
}

SamplesReport SamplesTracker::report(const RunResult& flown) const {
  SamplesReport r;
  r.samples = samples_;
  r.t_last = t_last_;
  r.x_last = x_last_;
  r.peak_sigma = peak_sigma_;
  r.target = target_.report(flown);
  r.tracking = tracking_.report();
  return r;
}

SamplesReport samples_report(const Scene& scene, const RunResult& r) {
  SamplesTracker tracker(scene);
  for (const Sample& s : r.trajectory) tracker.on_sample(s);
  return tracker.report(r);
}

}  // namespace hummingbird
