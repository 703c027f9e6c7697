// The attitude a quadrotor must have to fly a reference exactly: differential flatness (Mellinger and
// Kumar, ICRA 2011) in the homework's frames (frame 0 z down, gravity +z, thrust along -z1). From the
// reference's acceleration, jerk and snap and its yaw with two derivatives it gives the thrust per
// unit mass, the attitude R_1^0 = [b1 b2 b3], and the angular velocity w and its derivative in frame
// 1. The se3_tracking controller takes its feedforward w_d, w_d' from here.
#pragma once

#include <Eigen/Dense>

#include "trajectory/reference.h"

namespace hummingbird {

struct FlatAttitude {
  double thrust_per_mass = 0;                      // f / m = |g e3 - a| (m/s^2).
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // R_1^0: b3 along g e3 - a, b1 towards the yaw.
  Eigen::Vector3d w = Eigen::Vector3d::Zero();      // Angular velocity in frame 1 (rad/s).
  Eigen::Vector3d w_dot = Eigen::Vector3d::Zero();  // Its derivative (rad/s^2).
};

// The attitude of the reference ref at its time, for gravity g. b3 = (g e3 - a) / |g e3 - a|; b2 is
// along b3 x (cos yaw, sin yaw, 0) and b1 = b2 x b3, so that at hover R = Rz(yaw). w and w_dot are
// the exact derivatives of R (R^T R' = w^, and its derivative), taken by differentiating the formula
// twice along t (a second-order jet of a, jerk, snap and yaw). Undefined (NaN) where g e3 - a is zero
// (free fall) or b3 is horizontal along the yaw direction.
FlatAttitude flat_attitude(const FlatOutputs& ref, double g);

// The vector of a skew matrix, (S32, S13, S21), and the skew matrix of a vector (w^ v = w x v).
Eigen::Vector3d vee(const Eigen::Matrix3d& S);
Eigen::Matrix3d hat(const Eigen::Vector3d& w);

}  // namespace hummingbird
