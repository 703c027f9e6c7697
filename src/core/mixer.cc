// Builds W from the rotor list and bounds desired inputs (homework 1b-1d).
#include "core/mixer.h"

#include <algorithm>
#include <cmath>
#include <sstream>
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

namespace {

// Multiplies each column (rows = false) or row (rows = true) of W by a power of two that brings its
// largest entry into [0.5, 1): exact, and it makes the result independent of the units and scales of
// kF, kM and the rotor positions. scale(i) receives the factor used for column or row i (0 when the
// column or row is all zeros).
Eigen::Matrix4d scaled(const Eigen::Matrix4d& W, bool rows, Eigen::Vector4d* scale) {
  Eigen::Matrix4d out = W;
  for (int i = 0; i < 4; ++i) {
    const double m = rows ? W.row(i).cwiseAbs().maxCoeff() : W.col(i).cwiseAbs().maxCoeff();
    if (!(m > 0) || !std::isfinite(m)) {
      (*scale)(i) = 0;
      continue;
    }
    int e;
    std::frexp(m, &e);  // m = f 2^e with f in [0.5, 1).
    (*scale)(i) = std::ldexp(1.0, -e);
    if (rows)
      out.row(i) = W.row(i) * (*scale)(i);
    else
      out.col(i) = W.col(i) * (*scale)(i);
  }
  return out;
}

}  // namespace

double relative_det(const Eigen::Matrix4d& W) {
  if (!W.allFinite()) return 0.0;
  // det W / prod |W_i| equals the determinant of W with each column scaled to unit length; scaling by
  // powers of two first keeps tiny (1e-300) and huge (1e300) columns from underflowing or overflowing.
  Eigen::Vector4d scale;
  Eigen::Matrix4d unit = scaled(W, false, &scale);
  for (int i = 0; i < 4; ++i) {
    if (scale(i) == 0) return 0.0;
    unit.col(i).normalize();
  }
  return unit.determinant();
}

Mixer::Mixer(const Vehicle& vehicle) : W_(build_W(vehicle)), s_max_(vehicle.s_max()) {
  if (!W_.allFinite())
    throw std::invalid_argument(
        "the mixer W has entries that are not finite: kF, kM or a rotor position is too large for "
        "double precision");
  // Rows of W are torques (N m) and a thrust (N): equilibrate them too, so the test does not depend on
  // the units or on kF and kM being of very different sizes. E = R W C with R, C diagonal powers of two.
  Eigen::Vector4d row_scale, col_scale;
  const Eigen::Matrix4d RW = scaled(W_, true, &row_scale);
  const double rel = relative_det(RW);
  if (!(std::abs(rel) > kSingularRelativeDet)) {
    std::ostringstream msg;
    msg << "the mixer W built from the rotors is singular (det W relative to the scale of its rows and "
           "columns = "
        << rel
        << "): u cannot be used as the input; check the rotors' positions, axes and spins (two CCW and "
           "two CW rotors are needed for yaw)";
    throw std::invalid_argument(msg.str());
  }
  const Eigen::Matrix4d E = scaled(RW, false, &col_scale);
  // W^-1 = C E^-1 R.
  W_inv_ = col_scale.asDiagonal() * E.inverse() * row_scale.asDiagonal();
  if (!W_inv_.allFinite())
    throw std::invalid_argument(
        "the mixer's inverse W^-1 has entries that overflow double precision: kF, kM or the rotor "
        "positions are too small");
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
