// Homework problem 3: hover with zero yaw, the linearization Ac, Bc and the discretization Ad, Bd.
// Ac, Bc are exact: Eigen's forward-mode AutoDiff differentiates euler_ode() at the hover point.
// Ad, Bd: forward Euler (I + Ac dt, Bc dt) as the seed defines it, or exact zero-order hold.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "core/euler_ode.h"
#include "core/mixer.h"

namespace hummingbird {

using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Matrix12x4 = Eigen::Matrix<double, 12, 4>;

struct HoverPoint {
  State12 x;              // o = o_des, theta = (yaw, 0, 0), v = w = 0.
  Input4 u;               // (0, 0, 0, m g).
  BoundedInput bounded;   // u through the mixer: s, sigma, and whether any s_i is clipped.
  bool feasible = false;  // Every s_i of W^-1 u inside [0, sigma_max^2].
};

HoverPoint hover_point(const Vehicle& vehicle, const Mixer& mixer,
                       const Eigen::Vector3d& o_des = Eigen::Vector3d::Zero(), double yaw = 0);

struct ContinuousModel {
  Matrix12 Ac;
  Matrix12x4 Bc;
};
// Jacobians of euler_ode() at (x, u).
ContinuousModel linearize(const Vehicle& vehicle, const State12& x, const Input4& u);

enum class Discretization { kForwardEuler, kZeroOrderHold };
std::string to_string(Discretization d);

struct DiscreteModel {
  Matrix12 Ad;
  Matrix12x4 Bd;
};
// kForwardEuler: Ad = I + Ac dt, Bd = Bc dt (homework 3c).
// kZeroOrderHold: exp([[Ac, Bc], [0, 0]] dt) = [[Ad, Bd], [0, I]].
DiscreteModel discretize(const ContinuousModel& c, double dt, Discretization how);

}  // namespace hummingbird
