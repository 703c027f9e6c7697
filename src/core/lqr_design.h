// The hover LQR of homework problem 4, shared by the lqr_hover plugin and `hummingbird analyze`:
// settings (Qd, Rd, target, discretization) read from a controller config, and the design chain
// hover point -> Ac, Bc -> Ad, Bd -> dlqr -> Kd.
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "core/dlqr.h"
#include "core/linearize.h"
#include "core/mixer.h"

namespace hummingbird {

struct LqrSettings {
  Eigen::MatrixXd Qd;                               // 12x12, state weight.
  Eigen::MatrixXd Rd;                               // 4x4, input weight.
  Eigen::Vector3d o_des = Eigen::Vector3d::Zero();  // Hover position in frame 0 (m): the reference's at t = 0.
  double yaw = 0;                                   // Hover theta1 (rad): the reference's at t = 0.
  Discretization discretization = Discretization::kForwardEuler;
};

// Bryson's rule, Q_ii = 1 / (largest acceptable x_i)^2, R_jj = 1 / (largest acceptable u_j)^2,
// with the acceptable excursions below (see docs/controllers.md, "The hover LQR").
LqrSettings default_lqr_settings();
// Keys: Q, R (diagonal list or full matrix), discretization ("forward_euler" | "zoh"). The hover
// point (o_des, yaw) is the caller's: the scene's reference at t = 0. Throws std::invalid_argument
// naming the key.
LqrSettings lqr_settings_from_config(const nlohmann::json& config);

struct HoverLqr {
  HoverPoint hover;
  ContinuousModel continuous;
  DiscreteModel discrete;
  DlqrResult lqr;
};
// Throws LqrError (bad weights, no stabilizing solution) or std::invalid_argument (cannot hover).
HoverLqr design_hover_lqr(const Vehicle& vehicle, double dt, const LqrSettings& settings);

// The state error x - x_des with theta1's difference wrapped to (-pi, pi].
State12 hover_error(const State12& x, const State12& x_des);

}  // namespace hummingbird
