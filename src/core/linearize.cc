// Linearization by forward-mode automatic differentiation of the hand-derived ODE.
#include "core/linearize.h"

#include <unsupported/Eigen/AutoDiff>
#include <unsupported/Eigen/MatrixFunctions>

namespace hummingbird {

HoverPoint hover_point(const Vehicle& vehicle, const Mixer& mixer, const Eigen::Vector3d& o_des, double yaw) {
  HoverPoint h;
  h.x.setZero();
  h.x.segment<3>(kO) = o_des;
  h.x(kTheta) = yaw;
  h.u = Input4(0, 0, 0, vehicle.m * vehicle.g);
  h.bounded = mixer.bound(h.u);
  h.feasible = true;
  for (bool c : h.bounded.clipped) h.feasible = h.feasible && !c;
  return h;
}

ContinuousModel linearize(const Vehicle& vehicle, const State12& x, const Input4& u) {
  using Derivatives = Eigen::Matrix<double, 16, 1>;
  using AD = Eigen::AutoDiffScalar<Derivatives>;
  Vec12<AD> xa;
  Eigen::Matrix<AD, 4, 1> ua;
  for (int i = 0; i < 12; ++i) xa(i) = AD(x(i), 16, i);
  for (int j = 0; j < 4; ++j) ua(j) = AD(u(j), 16, 12 + j);
  const Vec12<AD> f = euler_ode<AD>(vehicle, xa, ua);
  ContinuousModel c;
  for (int r = 0; r < 12; ++r) {
    const Derivatives& d = f(r).derivatives();
    // A row whose value is a constant carries an empty derivative vector.
    for (int k = 0; k < 16; ++k) {
      const double dk = d.size() == 16 ? d(k) : 0.0;
      if (k < 12)
        c.Ac(r, k) = dk;
      else
        c.Bc(r, k - 12) = dk;
    }
  }
  return c;
}

std::string to_string(Discretization d) {
  return d == Discretization::kForwardEuler ? "forward_euler" : "zoh";
}

DiscreteModel discretize(const ContinuousModel& c, double dt, Discretization how) {
  DiscreteModel d;
  if (how == Discretization::kForwardEuler) {
    d.Ad = Matrix12::Identity() + c.Ac * dt;
    d.Bd = c.Bc * dt;
    return d;
  }
  Eigen::Matrix<double, 16, 16> M = Eigen::Matrix<double, 16, 16>::Zero();
  M.topLeftCorner<12, 12>() = c.Ac * dt;
  M.topRightCorner<12, 4>() = c.Bc * dt;
  const Eigen::Matrix<double, 16, 16> E = M.exp();
  d.Ad = E.topLeftCorner<12, 12>();
  d.Bd = E.topRightCorner<12, 4>();
  return d;
}

}  // namespace hummingbird
