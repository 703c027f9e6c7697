// Hover LQR design: Bryson defaults, config parsing through the SDK's ConfigReader, and the chain.
#include "core/lqr_design.h"

#include <cmath>

#include "hummingbird/controller_plugin.hpp"

namespace hummingbird {

// Bryson's rule: the excursion of each quantity we would accept at the limit of good behaviour.
constexpr double kAcceptablePosition = 0.3;      // m, o1..o3.
constexpr double kAcceptableAngle = 0.3;         // rad, theta1..theta3.
constexpr double kAcceptableSpeed = 1.0;         // m/s, v1..v3.
constexpr double kAcceptableRate = 3.0;          // rad/s, w1..w3.
constexpr double kAcceptableTorque = 0.1;        // N m, u1..u3.
constexpr double kAcceptableThrustChange = 2.0;  // N, u4 about m g.

LqrSettings default_lqr_settings() {
  LqrSettings s;
  Eigen::VectorXd q(12), r(4);
  for (int i = 0; i < 3; ++i) {
    q(kO + i) = 1 / std::pow(kAcceptablePosition, 2);
    q(kTheta + i) = 1 / std::pow(kAcceptableAngle, 2);
    q(kV + i) = 1 / std::pow(kAcceptableSpeed, 2);
    q(kW + i) = 1 / std::pow(kAcceptableRate, 2);
    r(i) = 1 / std::pow(kAcceptableTorque, 2);
  }
  r(3) = 1 / std::pow(kAcceptableThrustChange, 2);
  s.Qd = q.asDiagonal();
  s.Rd = r.asDiagonal();
  return s;
}

LqrSettings lqr_settings_from_config(const nlohmann::json& config) {
  // o_des and yaw were the target before the scene's reference: section was; a scene that still
  // gives them has them moved there (scene/reference_reader.cc), so here they are a caller's mistake.
  for (const char* moved : {"o_des", "yaw"})
    if (config.is_object() && config.contains(moved))
      throw std::invalid_argument(std::string("config key '") + moved +
                                  "' is no longer a controller setting: the target is the scene's "
                                  "reference: section (reference: {hover: {o: [o1, o2, o3]}, yaw: rad})");
  const sdk::ConfigReader cfg(config, {"Q", "R", "discretization"});
  LqrSettings s = default_lqr_settings();
  std::vector<double> qd(12), rd(4);
  for (int i = 0; i < 12; ++i) qd[i] = s.Qd(i, i);
  for (int i = 0; i < 4; ++i) rd[i] = s.Rd(i, i);
  const auto Q = cfg.matrix("Q", 12, qd);
  const auto R = cfg.matrix("R", 4, rd);
  s.Qd = Eigen::Map<const Eigen::Matrix<double, 12, 12, Eigen::RowMajor>>(Q.data());
  s.Rd = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(R.data());
  if (cfg.has("discretization")) {
    const auto& d = config.at("discretization");
    if (d == "zoh")
      s.discretization = Discretization::kZeroOrderHold;
    else if (d != "forward_euler")
      throw std::invalid_argument("config key 'discretization' must be \"forward_euler\" or \"zoh\"");
  }
  return s;
}

HoverLqr design_hover_lqr(const Vehicle& vehicle, double dt, const LqrSettings& settings) {
  const Mixer mixer(vehicle);
  HoverLqr h;
  h.hover = hover_point(vehicle, mixer, settings.o_des, settings.yaw);
  if (!h.hover.feasible)
    throw std::invalid_argument("the hover input needs rotor speeds outside [0, sigma_max]");
  h.continuous = linearize(vehicle, h.hover.x, h.hover.u);
  h.discrete = discretize(h.continuous, dt, settings.discretization);
  h.lqr = dlqr(h.discrete.Ad, h.discrete.Bd, settings.Qd, settings.Rd);
  return h;
}

State12 hover_error(const State12& x, const State12& x_des) {
  State12 e = x - x_des;
  e(kTheta) = std::remainder(e(kTheta), 2 * M_PI);
  return e;
}

}  // namespace hummingbird
