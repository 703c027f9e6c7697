// The hand-derived equations of motion of homework problem 2, in ZYX Euler angles, free of Simbody.
// 1 R_1^0(theta) is the seed's matrix (3); S(theta) the seed's matrix in (2).
// 2 f(x, u) stacks the twelve ODEs: o' = v, theta' = S w, v' = (R (0,0,-u4) + (0,0,m g)) / m,
//   w' = J^-1 (tau - w^ J w). Templated on the scalar so Eigen's AutoDiff differentiates it exactly.
// 3 ModelErrors switches in one deliberate mistake each, so the comparator can be shown to fail.
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "core/vehicle.h"

namespace hummingbird {

template <class T>
using Vec12 = Eigen::Matrix<T, 12, 1>;
using State12 = Vec12<double>;
using Input4 = Eigen::Vector4d;

// Offsets of o, theta, v, w in the 12-state (the homework's order).
constexpr int kO = 0, kTheta = 3, kV = 6, kW = 9;

// One deliberate error each, for the comparator's mutation tests. All off in the real model.
struct ModelErrors {
  bool drop_gyroscopic = false;  // Leave out w^ J w.
  bool flip_kM = false;          // Reaction torque with the wrong sign (applied in the mixer).
  bool transpose_S = false;      // Use S(theta)^T in place of S(theta).
  bool R_in_xyz = false;         // Build R_1^0 as Rx Ry Rz instead of Rz Ry Rx.
  // Mistakes in the realism terms (core/effects_ode.h, flight/sensors.h).
  bool lag_tau_doubled = false;         // sigma' = (sigma_cmd - sigma) / (2 tau).
  bool rotor_drag_no_rotation = false;  // Rotor drag from the CoM's air velocity, without w x p_i.
  bool body_drag_linear = false;        // Body drag -diag(c) va, without the |va| factor.
  bool wind_sign = false;               // Air velocity v + wind instead of v - wind.
  bool sensor_noise_reseeded = false;   // The reference's sensors draw their noise with seed + 1.
};

// R_1^0 for ZYX angles (theta1 about z, theta2 about y, theta3 about x): the seed's matrix (3).
template <class T>
Eigen::Matrix<T, 3, 3> R_ZYX(const T& t1, const T& t2, const T& t3) {
  using std::cos;
  using std::sin;
  const T c1 = cos(t1), s1 = sin(t1), c2 = cos(t2), s2 = sin(t2), c3 = cos(t3), s3 = sin(t3);
  Eigen::Matrix<T, 3, 3> R;
  R << c1 * c2, c1 * s2 * s3 - s1 * c3, c1 * s2 * c3 + s1 * s3,  //
      s1 * c2, s1 * s2 * s3 + c1 * c3, s1 * s2 * c3 - c1 * s3,   //
      -s2, c2 * s3, c2 * c3;
  return R;
}

// The mistaken variant: Rx(t1) Ry(t2) Rz(t3), the angles applied in XYZ order.
template <class T>
Eigen::Matrix<T, 3, 3> R_XYZ_mistake(const T& t1, const T& t2, const T& t3) {
  using std::cos;
  using std::sin;
  Eigen::Matrix<T, 3, 3> Rx, Ry, Rz;
  Rx << T(1), T(0), T(0), T(0), cos(t1), -sin(t1), T(0), sin(t1), cos(t1);
  Ry << cos(t2), T(0), sin(t2), T(0), T(1), T(0), -sin(t2), T(0), cos(t2);
  Rz << cos(t3), -sin(t3), T(0), sin(t3), cos(t3), T(0), T(0), T(0), T(1);
  return Rx * Ry * Rz;
}

// theta' = S(theta) w, the seed's equation (2). Singular where cos(theta2) = 0.
template <class T>
Eigen::Matrix<T, 3, 3> S_ZYX(const T& t2, const T& t3) {
  using std::cos;
  using std::sin;
  const T c2 = cos(t2), s2 = sin(t2), c3 = cos(t3), s3 = sin(t3);
  Eigen::Matrix<T, 3, 3> S;
  S << T(0), s3, c3,            //
      T(0), c2 * c3, -c2 * s3,  //
      c2, s2 * s3, s2 * c3;
  return S / c2;
}

// x' = f(x, u). u is the achieved input (after bounding).
template <class T>
Vec12<T> euler_ode(const Vehicle& p, const Vec12<T>& x, const Eigen::Matrix<T, 4, 1>& u,
                   const ModelErrors& err = {}) {
  const Eigen::Matrix<T, 3, 1> v = x.template segment<3>(kV);
  const Eigen::Matrix<T, 3, 1> w = x.template segment<3>(kW);
  const T& t1 = x(kTheta);
  const T& t2 = x(kTheta + 1);
  const T& t3 = x(kTheta + 2);

  const Eigen::Matrix<T, 3, 3> R = err.R_in_xyz ? R_XYZ_mistake<T>(t1, t2, t3) : R_ZYX<T>(t1, t2, t3);
  Eigen::Matrix<T, 3, 3> S = S_ZYX<T>(t2, t3);
  if (err.transpose_S) S.transposeInPlace();

  // Newton: f^0 = R_1^0 (0, 0, -u4) + (0, 0, m g) = m v'.
  Eigen::Matrix<T, 3, 1> thrust_in1(T(0), T(0), -u(3));
  Eigen::Matrix<T, 3, 1> weight_in0(T(0), T(0), T(p.m * p.g));
  const Eigen::Matrix<T, 3, 1> vdot = (R * thrust_in1 + weight_in0) / T(p.m);

  // Rearrange Euler's equation tau = J w' + w^ J w and solve for w'.
  const Eigen::Matrix<T, 3, 3> J = p.J.template cast<T>();
  const Eigen::Matrix<T, 3, 3> J_inv = p.J.inverse().template cast<T>();
  const Eigen::Matrix<T, 3, 1> tau_in1 = u.template head<3>();
  Eigen::Matrix<T, 3, 1> gyro = w.cross(J * w);
  if (err.drop_gyroscopic) gyro.setZero();
  const Eigen::Matrix<T, 3, 1> wdot = J_inv * (tau_in1 - gyro);

  Vec12<T> xdot;
  xdot.template segment<3>(kO) = v;
  xdot.template segment<3>(kTheta) = S * w;
  xdot.template segment<3>(kV) = vdot;
  xdot.template segment<3>(kW) = wdot;
  return xdot;
}

}  // namespace hummingbird
