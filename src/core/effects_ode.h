// The realism terms of the reference model, derived by hand in frame 1 with the homework's ZYX angles,
// free of Simbody. They extend homework problem 2's ODE (core/euler_ode.h) by superposition:
//   v' = euler v' + R_1^0 f_aero^1 / m,   w' = euler w' + J^-1 tau_aero^1,   sigma' = (sigma_cmd - sigma) /
//   tau
// with, for the air velocity va^1 = R^T (v - wind(t)) of the CoM and va_i^1 = va^1 + w x p_i of rotor i,
//   rotor drag  f_i^1 = -k_d sigma_i (va_i - (a_i . va_i) a_i) at p_i (torque p_i x f_i^1),
//   body drag   f_b^1 = -|va| diag(c) va at the CoM.
// ModelErrors switches in one deliberate mistake per effect for the comparator's mutation tests.
#pragma once

#include <Eigen/Dense>

#include "core/effects.h"
#include "core/euler_ode.h"
#include "core/vehicle.h"

namespace hummingbird {

struct Wrench {
  Eigen::Vector3d f_in1 = Eigen::Vector3d::Zero();    // Force on the body, frame 1 (N).
  Eigen::Vector3d tau_in1 = Eigen::Vector3d::Zero();  // Torque about the CoM, frame 1 (N m).
};

// The aerodynamic wrench of AeroModel at state (R_1^0, v in 0, w in 1) with rotor speeds sigma (rad/s)
// in air moving at wind_in0 (m/s).
inline Wrench aero_wrench(const Vehicle& p, const AeroModel& aero, const Eigen::Matrix3d& R_1in0,
                          const Eigen::Vector3d& v_in0, const Eigen::Vector3d& w_in1,
                          const Eigen::Vector3d& wind_in0, const Eigen::Vector4d& sigma,
                          const ModelErrors& err = {}) {
  Wrench out;
  // The air velocity of the CoM relative to the air, in frame 1.
  const Eigen::Vector3d air_in0 =
      err.wind_sign ? Eigen::Vector3d(v_in0 + wind_in0) : Eigen::Vector3d(v_in0 - wind_in0);
  const Eigen::Vector3d va_in1 = R_1in0.transpose() * air_in0;
  if (aero.rotor_drag > 0) {
    for (int i = 0; i < 4; ++i) {
      const Rotor& r = p.rotors[i];
      // The hub's own air velocity adds w x p_i; only its part in the rotor's plane makes drag.
      const Eigen::Vector3d va_i =
          err.rotor_drag_no_rotation ? va_in1 : Eigen::Vector3d(va_in1 + w_in1.cross(r.position));
      const Eigen::Vector3d in_plane = va_i - r.axis.dot(va_i) * r.axis;
      const Eigen::Vector3d f_i = -aero.rotor_drag * sigma(i) * in_plane;
      out.f_in1 += f_i;
      out.tau_in1 += r.position.cross(f_i);
    }
  }
  if ((aero.body_drag.array() > 0).any()) {
    const double speed = err.body_drag_linear ? 1.0 : va_in1.norm();
    out.f_in1 += -speed * aero.body_drag.cwiseProduct(va_in1);
  }
  return out;
}

// sigma' of the first-order motor lag.
inline Eigen::Vector4d motor_lag_rate(const MotorModel& motors, const Eigen::Vector4d& sigma_cmd,
                                      const Eigen::Vector4d& sigma, const ModelErrors& err = {}) {
  const double tau = err.lag_tau_doubled ? 2 * motors.time_constant : motors.time_constant;
  return (sigma_cmd - sigma) / tau;
}

}  // namespace hummingbird
