// The target and the distances to it. The attitude error is measured on rotations, not on Euler
// angle differences, so yaw 2 pi - 0.001 is 0.001 rad from yaw 0, and a vehicle upside down is pi
// away whatever its angles say.
#include "flight/target.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/euler_ode.h"

namespace hummingbird {

Target flight_target(const Scene& scene) {
  Target t;
  const nlohmann::json c = nlohmann::json::parse(scene.controller.config_json, nullptr, false);
  if (!c.is_object()) return t;
  const auto number = [](const nlohmann::json& j, double* out) {
    if (j.is_number()) *out = j.get<double>();
  };
  if (c.contains("o_des") && c["o_des"].is_array() && c["o_des"].size() == 3) {
    for (int i = 0; i < 3; ++i) number(c["o_des"][i], &t.o(i));
  } else if (c.contains("z_des")) {
    number(c["z_des"], &t.o(2));
  }
  if (c.contains("yaw")) number(c["yaw"], &t.yaw);
  return t;
}

double position_error(const State12& x, const Target& target) { return (x.segment<3>(kO) - target.o).norm(); }

double attitude_error(const State12& x, const Target& target) {
  if (!x.segment<3>(kTheta).allFinite()) return std::nan("");
  const Eigen::Matrix3d R = R_ZYX(x(kTheta), x(kTheta + 1), x(kTheta + 2));
  const Eigen::Matrix3d R_des = R_ZYX(target.yaw, 0.0, 0.0);
  // Through the quaternion: 2 atan2(|q_vec|, |q_w|), accurate near 0 and near pi.
  return Eigen::AngleAxisd(R_des.transpose() * R).angle();
}

bool within(const State12& x, const Target& target, const Tolerance& tol) {
  // NaN compares false: a non-finite state counts as outside.
  return position_error(x, target) <= tol.position && attitude_error(x, target) <= tol.angle;
}

std::optional<double> settle_time(const std::vector<Sample>& trajectory, const Target& target,
                                  const Tolerance& tol) {
  std::optional<double> t;
  for (auto it = trajectory.rbegin(); it != trajectory.rend() && within(it->x, target, tol); ++it) t = it->t;
  return t;
}

TargetReport target_report(const Scene& scene, const RunResult& flown) {
  TargetReport r;
  r.target = flight_target(scene);
  if (flown.trajectory.empty()) return r;
  const State12& last = flown.trajectory.back().x;
  r.final_position_error = position_error(last, r.target);
  r.final_attitude_error = attitude_error(last, r.target);
  // A flight that stopped early has no end to stay at: it has not reached the target.
  if (flown.ok()) r.settle_time = settle_time(flown.trajectory, r.target, kReachedTolerance);
  r.reached = r.settle_time.has_value();
  return r;
}

void TargetTracker::on_sample(const Sample& s) {
  any_ = true;
  last_ = s.x;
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

}  // namespace hummingbird
