// The Hummingbird in Simbody: ground is frame 0 (z down, gravity +z), the vehicle one Body::Rigid on
// a MobilizedBody::Free, and one Force::Custom element per rotor that applies kF sigma_i^2 a_i at p_i
// and the reaction torque -/+ kM sigma_i^2 a_i. The spin rates sigma are held in a discrete state
// variable that the rotor forces read; hold() changes them only between integrator steps.
// Effects (all optional): with motor lag the achieved rotor speeds are four continuous states
// (Measure::Integrate of (sigma_cmd - sigma) / tau) and the held value is the command; each rotor's
// element also applies its rotor drag at p_i; one more element applies the body drag; both see the
// air's velocity from the WindField at the state's time.
// This header carries no Simbody types (pimpl), so only simbody_model.cc pays for Simbody's headers.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/effects.h"
#include "core/euler_ode.h"
#include "core/primitive.h"
#include "core/vehicle.h"

namespace hummingbird {

struct SimbodyParts;

class SimbodyModel {
 public:
  // integrator: one of kIntegrators' names; accuracy: its relative accuracy.
  // effects: motor lag, drag and wind (off by default). Throws std::invalid_argument on an unknown
  // integrator.
  SimbodyModel(const Vehicle& vehicle, const std::string& integrator, double accuracy,
               const Effects& effects = {});
  ~SimbodyModel();
  SimbodyModel(const SimbodyModel&) = delete;
  SimbodyModel& operator=(const SimbodyModel&) = delete;

  // Puts the vehicle at x0 (o, theta ZYX, v in 0, w in 1) at t = 0 with every rotor stopped; with
  // motor lag the rotors start turning at sigma0 (rad/s).
  void initialize(const State12& x0, const Eigen::Vector4d& sigma0 = Eigen::Vector4d::Zero());
  // Holds the rotors' spin rates sigma (rad/s) from now until the next hold(); with motor lag this is
  // the command sigma_cmd the rotors approach.
  void hold(const Eigen::Vector4d& sigma);
  // The rotors' spin rates now (rad/s): the achieved ones with motor lag, else the held ones.
  Eigen::Vector4d sigma() const;
  bool motor_lag() const;
  // Integrates with the held sigma to time t (s), landing exactly on t. Simbody is stepped in chunks
  // of at most kStepsPerCall steps so that should_stop (when given) is asked between them; returns
  // false, somewhere short of t, when it said stop. Throws std::runtime_error when Simbody gives up or
  // one period needs more than kMaxStepsPerPeriod steps (an accuracy or a state no step can meet).
  bool advance_to(double t, const std::function<bool()>& should_stop = {});
  static constexpr int kStepsPerCall = 200;
  static constexpr long kMaxStepsPerPeriod = 200000;

  double time() const;
  // The state in the homework's coordinates: o (0), theta = ZYX angles of Simbody's rotation,
  // v (0), w_{0,1} in frame 1.
  State12 state() const;
  // R_1^0 as Simbody holds it (from its quaternion), for orientation errors free of Euler angles.
  Eigen::Matrix3d R_1in0() const;
  // Accelerations at the current state: v' in frame 0 and w' in frame 1.
  Eigen::Vector3d vdot_in0() const;
  Eigen::Vector3d wdot_in1() const;
  // Everything the model carries to be drawn (the vehicle's body decorations and each rotor's disc,
  // shaded by sigma_i / sigma_max), placed in frame 0 at the current state.
  std::vector<Primitive> decorations() const;
  // The state and decorations at time t within the current period (t >= time()), from a copy of the
  // run's state integrated with the held input. The run itself is not advanced or changed, so a run's
  // samples are the same whether or not anything peeks into it.
  struct Snapshot {
    State12 x;
    std::vector<Primitive> decorations;
  };
  // should_stop and the step budget work as for advance_to(); a stopped peek returns the state reached.
  Snapshot peek(double t, const std::function<bool()>& should_stop = {}) const;
  // How many integrator steps have been taken since initialize().
  long steps_taken() const;

 private:
  friend SimbodyParts simbody_parts(SimbodyModel& model);  // model/simbody_parts.h
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hummingbird
