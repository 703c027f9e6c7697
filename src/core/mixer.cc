// Builds W from the rotor list and bounds desired inputs (homework 1b-1d).
#include "core/mixer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hummingbird {

// Below this, W's columns are treated as linearly dependent (for example four rotors of one spin).
constexpr double kSingularRelativeDet = 1e-9;

std::array<Rotor, 4> plus_layout(double l) {
  const Eigen::Vector3d down_thrust(0, 0, -1);
  return {Rotor{{l, 0, 0}, down_thrust, Spin::kCcw}, Rotor{{0, l, 0}, down_thrust, Spin::kCw},
          Rotor{{-l, 0, 0}, down_thrust, Spin::kCcw}, Rotor{{0, -l, 0}, down_thrust, Spin::kCw}};
}

Eigen::Matrix4d build_W(const Vehicle& vehicle) {
  Eigen::Matrix4d W;
  for (int i = 0; i < 4; ++i) {
    const Rotor& r = vehicle.rotors[i];
    const Eigen::Vector3d f_per_s = vehicle.kF * r.axis;  // Thrust per unit s_i, frame 1.
    const double reaction_sign = r.spin == Spin::kCcw ? -1.0 : 1.0;
    // Torque about the CoM: moment of the thrust applied at p_i plus the rotor's reaction torque.
    const Eigen::Vector3d tau_per_s = r.position.cross(f_per_s) + reaction_sign * vehicle.kM * r.axis;
    W.block<3, 1>(0, i) = tau_per_s;
    W(3, i) = -f_per_s.z();  // f_rotors^1 = (0, 0, -u4).
  }
  return W;
}

double relative_det(const Eigen::Matrix4d& W) {
  double scale = 1;
  for (int i = 0; i < 4; ++i) scale *= W.col(i).norm();
  return scale > 0 ? W.determinant() / scale : 0.0;
}

Mixer::Mixer(const Vehicle& vehicle) : W_(build_W(vehicle)), s_max_(vehicle.s_max()) {
  const double rel = relative_det(W_);
  if (!(std::abs(rel) > kSingularRelativeDet)) {
    throw std::invalid_argument(
        "the mixer W built from the rotors is singular (det W = " + std::to_string(W_.determinant()) +
        "): u cannot be used as the input; check the rotors' positions, axes and spins (two "
        "CCW and two CW rotors are needed for yaw)");
  }
  W_inv_ = W_.inverse();
}

BoundedInput Mixer::bound(const Eigen::Vector4d& u_desired) const {
  BoundedInput b;
  b.u_desired = u_desired;
  b.s_desired = W_inv_ * u_desired;
  for (int i = 0; i < 4; ++i) {
    b.s(i) = std::clamp(b.s_desired(i), 0.0, s_max_);
    b.clipped[i] = b.s(i) != b.s_desired(i);
  }
  b.sigma = b.s.cwiseSqrt();
  b.u = W_ * b.s;
  return b;
}

hb_vehicle to_abi(const Vehicle& v) {
  hb_vehicle out{};
  out.mass = v.m;
  out.gravity = v.g;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.inertia[3 * r + c] = v.J(r, c);
  out.kF = v.kF;
  out.kM = v.kM;
  out.sigma_max = v.sigma_max;
  const Eigen::Matrix4d W = build_W(v);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.W[4 * r + c] = W(r, c);
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) {
      out.rotors[i].position[k] = v.rotors[i].position(k);
      out.rotors[i].axis[k] = v.rotors[i].axis(k);
    }
    out.rotors[i].spin = v.rotors[i].spin == Spin::kCcw ? HB_SPIN_CCW : HB_SPIN_CW;
  }
  return out;
}

Vehicle from_abi(const hb_vehicle& in) {
  Vehicle v;
  v.m = in.mass;
  v.g = in.gravity;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v.J(r, c) = in.inertia[3 * r + c];
  v.kF = in.kF;
  v.kM = in.kM;
  v.sigma_max = in.sigma_max;
  for (int i = 0; i < 4; ++i) {
    v.rotors[i].position = Eigen::Vector3d(in.rotors[i].position);
    v.rotors[i].axis = Eigen::Vector3d(in.rotors[i].axis);
    v.rotors[i].spin = in.rotors[i].spin == HB_SPIN_CW ? Spin::kCw : Spin::kCcw;
  }
  return v;
}

}  // namespace hummingbird
