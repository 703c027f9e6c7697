// Odeint's controlled Dormand-Prince stepper, stepped by hand so that the singularity check runs
// after every accepted step and a near-singular S(theta) can never stall the integration.
#include "reference/reference_sim.h"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <string>

#include "core/effects_ode.h"
#include "core/mixer.h"

namespace hummingbird {
namespace odeint = boost::numeric::odeint;
using OdeState = std::array<double, 16>;  // x (12), then sigma (4) with motor lag.

// Rejected steps allowed in one control period before the reference gives up.
constexpr int kMaxRejectedSteps = 100000;

SingularityReached::SingularityReached(double t_, double theta2_)
    : std::runtime_error("the Euler-angle reference reached |cos theta2| near 0 (theta2 = " +
                         std::to_string(theta2_) + " rad) at t = " + std::to_string(t_) + " s"),
      t(t_),
      theta2(theta2_) {}

ReferenceModel::ReferenceModel(const Vehicle& vehicle, double accuracy, double singular_cos_theta2,
                               const ModelErrors& errors, const Effects& effects)
    : vehicle_(vehicle),
      effects_(effects),
      wind_(effects.wind),
      accuracy_(accuracy),
      singular_cos_(singular_cos_theta2),
      errors_(errors) {
  Vehicle for_mixer = vehicle;
  if (errors.flip_kM) for_mixer.kM = -vehicle.kM;
  W_ = build_W(for_mixer);
}

State12 ReferenceModel::advance(const State12& x0, const Eigen::Vector4d& s, double t0, double t1,
                                const std::function<bool()>& should_stop) const {
  BoundedInput held;
  held.s = s;
  held.sigma = s.cwiseSqrt();
  return advance(RefState{x0, held.sigma}, held, t0, t1, should_stop).x;
}

RefState ReferenceModel::advance(const RefState& x0, const BoundedInput& held, double t0, double t1,
                                 const std::function<bool()>& should_stop) const {
  const bool lag = effects_.motors.on(), aero = effects_.aero.on();
  const Input4 u_held = W_ * held.s;
  auto rhs = [&](const OdeState& x, OdeState& dxdt, double t) {
    const Eigen::Map<const State12> x12(x.data());
    const Eigen::Map<const Eigen::Vector4d> sigma(x.data() + 12);
    // Without lag the rotors turn at the held command; with it sigma is a state and s = sigma^2.
    const Input4 u = lag ? Input4(W_ * sigma.cwiseAbs2()) : u_held;
    State12 xdot = euler_ode<double>(vehicle_, x12, u, errors_);
    if (aero) {
      const Eigen::Matrix3d R = R_ZYX(x12(kTheta), x12(kTheta + 1), x12(kTheta + 2));
      const Eigen::Vector4d sigma_now = lag ? Eigen::Vector4d(sigma) : held.sigma;
      const Wrench a = aero_wrench(vehicle_, effects_.aero, R, x12.segment<3>(kV), x12.segment<3>(kW),
                                   wind_.at(t), sigma_now, errors_);
      // Superposition on the homework's Newton and Euler equations.
      xdot.segment<3>(kV) += R * a.f_in1 / vehicle_.m;
      xdot.segment<3>(kW) += vehicle_.J.inverse() * a.tau_in1;
    }
    Eigen::Map<State12>(dxdt.data()) = xdot;
    Eigen::Map<Eigen::Vector4d>(dxdt.data() + 12) =
        lag ? motor_lag_rate(effects_.motors, held.sigma, sigma, errors_) : Eigen::Vector4d::Zero();
  };
  auto stepper = odeint::make_controlled<odeint::runge_kutta_dopri5<OdeState>>(accuracy_, accuracy_);
  OdeState x;
  Eigen::Map<State12>(x.data()) = x0.x;
  Eigen::Map<Eigen::Vector4d>(x.data() + 12) = lag ? x0.sigma : held.sigma;
  double t = t0, h = (t1 - t0) / 4;
  int rejected = 0;
  long tries = 0;
  while (t1 - t > 1e-15 * std::max(1.0, std::abs(t1))) {
    if (++tries % kStopCheckEvery == 0 && should_stop && should_stop())
      throw ReferenceStopped("the reference was stopped at t = " + std::to_string(t) + " s");
    if (tries > kMaxTriesPerPeriod)
      throw std::runtime_error("the reference integrator needed more than " +
                               std::to_string(kMaxTriesPerPeriod) +
                               " steps for one control period at t = " + std::to_string(t) + " s");
    h = std::min(h, t1 - t);
    if (stepper.try_step(rhs, x, t, h) == odeint::fail) {
      if (++rejected > kMaxRejectedSteps)
        throw std::runtime_error(
            "the reference integrator could not meet its tolerance at t = " + std::to_string(t) + " s");
      continue;
    }
    if (std::abs(std::cos(x[kTheta + 1])) < singular_cos_) throw SingularityReached(t, x[kTheta + 1]);
  }
  return RefState{Eigen::Map<const State12>(x.data()), Eigen::Map<const Eigen::Vector4d>(x.data() + 12)};
}

double rotation_angle_between(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const Eigen::Matrix3d E = R_a.transpose() * R_b;
  const Eigen::Vector3d skew(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
  return std::atan2(0.5 * skew.norm(), 0.5 * (E.trace() - 1));
}

}  // namespace hummingbird
