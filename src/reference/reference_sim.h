// The hand-derived reference: homework problem 2's twelve ODEs (core/euler_ode.h) integrated with
// Boost.Odeint's adaptive Dormand-Prince 5(4), with the rotors' s held over each control period and
// u = W s from the reference's own mixer. It knows nothing of Simbody, so comparing the two compares
// two independent derivations of the same flight. With Effects on it adds core/effects_ode.h's terms:
// the rotor speeds become four more states (motor lag), drag and the wind (the same WindField
// realization Simbody sees) act on the body.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <stdexcept>

#include "core/effects.h"
#include "core/euler_ode.h"
#include "core/mixer.h"
#include "core/vehicle.h"
#include "core/wind.h"

namespace hummingbird {

// The reference reached the Euler angles' singularity (|cos theta2| below the threshold).
struct SingularityReached : std::runtime_error {
  SingularityReached(double t, double theta2);
  double t, theta2;
};

// advance() was asked to stop (should_stop said so) before reaching t1.
struct ReferenceStopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The reference's state: the twelve of homework problem 2 and, with motor lag, the rotor speeds.
struct RefState {
  State12 x = State12::Zero();
  Eigen::Vector4d sigma = Eigen::Vector4d::Zero();  // Achieved rotor speeds (rad/s); with lag only.
};

class ReferenceModel {
 public:
  // accuracy: odeint's absolute and relative error tolerance per step. errors: deliberate mistakes
  // for the comparator's mutation tests (all off by default).
  ReferenceModel(const Vehicle& vehicle, double accuracy, double singular_cos_theta2,
                 const ModelErrors& errors = {}, const Effects& effects = {});

  // Integrates x from t0 to t1 with s = sigma^2 held. Throws SingularityReached; std::runtime_error
  // when one period needs more than kMaxTriesPerPeriod step attempts; ReferenceStopped when
  // should_stop (asked every kStopCheckEvery attempts) says so.
  State12 advance(const State12& x, const Eigen::Vector4d& s, double t0, double t1,
                  const std::function<bool()>& should_stop = {}) const;
  // The same with the effects: held is the bounded command of the period (its s without motor lag,
  // its sigma as sigma_cmd with it).
  RefState advance(const RefState& x, const BoundedInput& held, double t0, double t1,
                   const std::function<bool()>& should_stop = {}) const;
  static constexpr long kMaxTriesPerPeriod = 1'000'000;
  static constexpr int kStopCheckEvery = 1000;
  // u = W s with the reference's W (built from the rotors; kM's sign flipped by the mutation).
  Eigen::Vector4d input(const Eigen::Vector4d& s) const { return W_ * s; }

 private:
  Vehicle vehicle_;
  Effects effects_;
  WindField wind_;
  Eigen::Matrix4d W_;
  double accuracy_, singular_cos_;
  ModelErrors errors_;
};

// Rotation angle of R_a^T R_b (rad), accurate for tiny angles: atan2 of the skew part's norm and
// (trace - 1) / 2 keeps full relative precision where acos of the trace would lose it below ~1e-8.
double rotation_angle_between(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace hummingbird
