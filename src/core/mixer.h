// The mixer of homework problem 1: u = W s with s = sigma^2, and the bounding algorithm of 1d.
// W is built from each rotor's position, axis and spin direction, never typed in: column i is the
// torque (rows 1-3, frame 1) and thrust along -z1 (row 4) that rotor i makes per unit s_i.
#pragma once

#include <Eigen/Dense>
#include <array>

#include "core/vehicle.h"

namespace hummingbird {

// Column i: [p_i x (kF a_i) + (-/+)kM a_i ; -kF a_i . z1]. Per unit s_i, in frame 1.
Eigen::Matrix4d build_W(const Vehicle& vehicle);

struct BoundedInput {
  Eigen::Vector4d u_desired;      // ubar, what the controller asked for.
  Eigen::Vector4d s_desired;      // sbar = W^-1 ubar.
  Eigen::Vector4d s;              // sbar clipped to [0, sigma_max^2] ((rad/s)^2).
  Eigen::Vector4d sigma;          // sqrt(s) (rad/s).
  Eigen::Vector4d u;              // W s, the input actually achieved.
  std::array<bool, 4> clipped{};  // Whether s_i differs from sbar_i.
};

class Mixer {
 public:
  // Throws std::invalid_argument if W has non-finite entries, if W is singular (the relative_det of W
  // with its rows scaled to a common size is below 1e-9), or if W^-1 overflows.
  explicit Mixer(const Vehicle& vehicle);

  const Eigen::Matrix4d& W() const { return W_; }
  const Eigen::Matrix4d& W_inv() const { return W_inv_; }
  double s_max() const { return s_max_; }

  // Homework 1d: sbar = W^-1 ubar, clip each sbar_i to [0, s_max], sigma = sqrt(s), u = W s.
  BoundedInput bound(const Eigen::Vector4d& u_desired) const;

 private:
  Eigen::Matrix4d W_;
  Eigen::Matrix4d W_inv_;
  double s_max_;
};

// det W relative to the product of W's column norms: 0 for a singular W (or one with a non-finite
// entry), +-1 for orthogonal columns. Scale-free: the same for W and 1e-300 W or 1e300 W.
double relative_det(const Eigen::Matrix4d& W);

}  // namespace hummingbird
