// The optional realism effects of a flight, as data: first-order motor lag, rotor and body drag,
// wind (constant plus gusts) and sensor noise with delay. Every effect is off by default, so a
// scene without these sections flies the homework's ideal model bit for bit.
// Plain structs in SI units and the homework's frames; the equations they enter are written out in
// core/effects_ode.h (the reference) and model/simbody_model.cc (Simbody), and in docs/realism.md.
#pragma once

#include <Eigen/Dense>
#include <cstdint>

namespace hummingbird {

// sigma_i' = (sigma_i,cmd - sigma_i) / tau: the rotor speeds are continuous states.
struct MotorModel {
  double time_constant = 0;  // tau (s); 0: every rotor reaches its command at once (the homework).
  bool on() const { return time_constant > 0; }
};

// Rotor drag f_i^1 = -k_d sigma_i (va_i - (a_i . va_i) a_i) at p_i, with va_i^1 = R^T (v - wind) + w x p_i
// the air velocity of rotor i's hub in frame 1; body drag f^1 = -|va| diag(c) va at the CoM with
// va^1 = R^T (v - wind).
struct AeroModel {
  double rotor_drag = 0;                                // k_d (N s/m per rad/s, i.e. kg/rad).
  Eigen::Vector3d body_drag = Eigen::Vector3d::Zero();  // (c_x, c_y, c_z) in frame 1 (N/(m/s)^2).
  bool on() const { return rotor_drag > 0 || (body_drag.array() > 0).any(); }
};

// Gusts: per axis of frame 0, a zero-mean stationary random signal of standard deviation std with
// (nearly) exponential autocorrelation exp(-|dt| / T); see WindField.
struct GustModel {
  Eigen::Vector3d std = Eigen::Vector3d::Zero();  // Standard deviation per axis of frame 0 (m/s).
  double correlation_time = 1;                    // T (s).
  uint64_t seed = 0;                              // Picks the realization.
  bool on() const { return (std.array() > 0).any(); }
};

// The air's velocity in frame 0: velocity + gusts(t).
struct WindModel {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // Constant wind in frame 0 (m/s).
  GustModel gusts;
  bool on() const { return (velocity.array() != 0).any() || gusts.on(); }
};

// What the plant flies beyond the homework's model (the controller is designed without it).
struct Effects {
  MotorModel motors;
  AeroModel aero;
  WindModel wind;
  bool any() const { return motors.on() || aero.on() || wind.on(); }
};

// What the controller is handed: y_i = x_j + n_j with j = max(i - delay_samples, 0) and n_j seeded
// Gaussian noise of the standard deviations below (a pure function of seed, j and the component).
struct SensorModel {
  double std_o = 0, std_theta = 0, std_v = 0, std_w = 0;  // m, rad, m/s, rad/s.
  int delay_samples = 0;                                  // k control periods late.
  uint64_t seed = 0;
  bool on() const { return std_o > 0 || std_theta > 0 || std_v > 0 || std_w > 0 || delay_samples > 0; }
};

}  // namespace hummingbird
