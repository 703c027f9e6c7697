// The wind's velocity in frame 0 at any time t: the constant wind plus gusts that are a pure function
// of (seed, t), so Simbody's force elements and the reference evaluate the identical realization at
// whatever times their integrators choose.
// Gusts per axis are a sum of kGustModes cosines with seeded frequencies and phases (the randomized
// spectral method): g(t) = sigma sqrt(2/N) sum_k cos(omega_k t + phi_k), phi_k uniform in [0, 2 pi),
// omega_k drawn from the spectrum of a first-order (Ornstein-Uhlenbeck / Dryden-like) process,
// p(omega) ~ 1 / (1 + omega^2 T^2), truncated at kGustMaxOmegaT / T so the signal stays smooth.
// Its variance is sigma^2 exactly and its autocorrelation, averaged over seeds, exp(-|dt|/T) up to
// the truncated tail (1.3 % of the spectrum).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <limits>

#include "core/effects.h"

namespace hummingbird {

constexpr int kGustModes = 64;         // Cosines per axis.
constexpr double kGustMaxOmegaT = 50;  // Highest frequency, in units of 1 / T (rad/s).

class WindField {
 public:
  explicit WindField(const WindModel& wind);
  // The air's velocity in frame 0 at time t (m/s). The last time and value are kept, so the five
  // force elements of one realization pay for one evaluation: a WindField is not to be shared
  // between threads (each model and each reference has its own).
  Eigen::Vector3d at(double t) const;
  // The gusts alone at time t (m/s).
  Eigen::Vector3d gust_at(double t) const;
  bool on() const { return on_; }

 private:
  Eigen::Vector3d velocity_;
  bool on_ = false, gusts_ = false;
  std::array<std::array<double, kGustModes>, 3> omega_{}, phase_{};
  Eigen::Vector3d amplitude_ = Eigen::Vector3d::Zero();  // sigma sqrt(2 / N) per axis.
  mutable double last_t_ = std::numeric_limits<double>::quiet_NaN();
  mutable Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
};

}  // namespace hummingbird
