// Homework problem 3 and the dlqr of problem 4: Ac, Bc, Ad, Bd and the Riccati solvers.
#include <gtest/gtest.h>

#include "core/dlqr.h"
#include "core/lqr_design.h"

namespace hummingbird {
namespace {

Vehicle hummingbird() {
  Vehicle v;
  v.m = 0.5;
  v.g = 9.81;
  v.J = Eigen::Vector3d(3.65e-3, 3.68e-3, 7.03e-3).asDiagonal();
  v.rotors = plus_layout(0.5);
  return v;
}

// If this fails, the AutoDiff Jacobians disagree with central differences of the nonlinear ODE.
TEST(Linearize, MatchesCentralDifferences) {
  const Vehicle v = hummingbird();
  // Away from hover too, so every term of the Jacobian is exercised.
  State12 x;
  x << 0.1, -0.2, 0.3, 0.4, -0.3, 0.2, 0.5, -0.1, 0.2, 1.0, -2.0, 0.5;
  const Input4 u(0.01, -0.02, 0.003, 5.0);
  const ContinuousModel c = linearize(v, x, u);
  const double h = 1e-6;
  for (int k = 0; k < 16; ++k) {
    State12 xp = x, xm = x;
    Input4 up = u, um = u;
    if (k < 12) {
      xp(k) += h;
      xm(k) -= h;
    } else {
      up(k - 12) += h;
      um(k - 12) -= h;
    }
    const State12 d = (euler_ode<double>(v, xp, up) - euler_ode<double>(v, xm, um)) / (2 * h);
    const State12 exact = k < 12 ? State12(c.Ac.col(k)) : State12(c.Bc.col(k - 12));
    EXPECT_LT((d - exact).cwiseAbs().maxCoeff(), 1e-7) << "column " << k;
  }
}

// If this fails, Ac/Bc at hover are not the hand-derived entries: v1' = -g theta2, v2' = g theta3,
// v3' = -u4/m, w' = tau / J, theta' = (w3, w2, w1).
TEST(Linearize, HoverEntriesByHand) {
  const Vehicle v = hummingbird();
  const HoverPoint h = hover_point(v, Mixer(v));
  const ContinuousModel c = linearize(v, h.x, h.u);
  Matrix12 Ac = Matrix12::Zero();
  for (int i = 0; i < 3; ++i) Ac(kO + i, kV + i) = 1;
  Ac(kTheta + 0, kW + 2) = 1;
  Ac(kTheta + 1, kW + 1) = 1;
  Ac(kTheta + 2, kW + 0) = 1;
  Ac(kV + 0, kTheta + 1) = -v.g;
  Ac(kV + 1, kTheta + 2) = v.g;
  Matrix12x4 Bc = Matrix12x4::Zero();
  Bc(kV + 2, 3) = -1 / v.m;
  for (int i = 0; i < 3; ++i) Bc(kW + i, i) = 1 / v.J(i, i);
  EXPECT_LT((c.Ac - Ac).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.Bc - Bc).cwiseAbs().maxCoeff(), 1e-12);
}

// If this fails, Ad, Bd are not homework 3c's forward Euler, or ZOH is not exp of the block matrix.
TEST(Discretize, ForwardEulerAndZoh) {
  const Vehicle v = hummingbird();
  const HoverPoint h = hover_point(v, Mixer(v));
  const ContinuousModel c = linearize(v, h.x, h.u);
  const DiscreteModel fe = discretize(c, 0.01, Discretization::kForwardEuler);
  EXPECT_LT((fe.Ad - (Matrix12::Identity() + 0.01 * c.Ac)).norm(), 1e-15);
  EXPECT_LT((fe.Bd - 0.01 * c.Bc).norm(), 1e-15);
  const DiscreteModel zoh = discretize(c, 0.01, Discretization::kZeroOrderHold);
  // Ac is nilpotent of order 4 at hover, so the series ends: Ad = I + Ac dt + Ac^2 dt^2/2 + Ac^3 dt^3/6.
  const Matrix12 A = c.Ac * 0.01;
  EXPECT_LT((zoh.Ad - (Matrix12::Identity() + A + A * A / 2 + A * A * A / 6)).norm(), 1e-14);
  EXPECT_NEAR(zoh.Bd(kV + 2, 3), -0.01 / v.m, 1e-15);  // Integrator of a constant.
  EXPECT_NEAR(zoh.Bd(kO + 2, 3), -0.5 * 0.01 * 0.01 / v.m, 1e-15);
}

// If this fails, the scalar DARE p = a^2 p - a^2 b^2 p^2 / (r + b^2 p) + q is solved wrongly.
TEST(Dlqr, ScalarClosedForm) {
  const double a = 1.2, b = 0.5, q = 2, r = 3;
  // b^2 p^2 + (r - a^2 r - q b^2) p - q r = 0, positive root.
  const double B = r - a * a * r - q * b * b;
  const double p = (-B + std::sqrt(B * B + 4 * b * b * q * r)) / (2 * b * b);
  const DlqrResult res = dlqr(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                              Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
  EXPECT_NEAR(res.P(0, 0), p, 1e-10 * p);
  EXPECT_NEAR(res.Kd(0, 0), a * b * p / (r + b * b * p), 1e-10);
}

// If this fails, Kd for the discrete double integrator differs from Octave's
// `pkg load control; dlqr([1 .1; 0 1], [0; .1], eye(2), 1)` = [0.917042 1.682052]
// (recorded in ../shared/toolchain-notes.md, rechecked with Octave 7 control 3.5).
TEST(Dlqr, DoubleIntegratorMatchesOctave) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1, 0.1, 0, 1;
  B << 0, 0.1;
  const DlqrResult res = dlqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  EXPECT_NEAR(res.Kd(0, 0), 0.917042, 5e-7);
  EXPECT_NEAR(res.Kd(0, 1), 1.682052, 5e-7);
  EXPECT_LT(res.spectral_radius, 1);
}

// If this fails, a pair with an uncontrollable unstable mode is accepted.
TEST(Dlqr, RefusesNonStabilizable) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1.5, 0, 0, 0.5;
  B << 0, 1;
  EXPECT_THROW(dlqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1)), LqrError);
}

// If this fails, bad weights are accepted: Qd indefinite, Rd singular, Qd not symmetric, wrong size.
TEST(Dlqr, RefusesBadWeights) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), B = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd Qneg = Q;
  Qneg(1, 1) = -1;
  Eigen::MatrixXd Qasym = Q;
  Qasym(0, 1) = 0.5;
  EXPECT_THROW(dlqr(A, B, Qneg, R), LqrError);
  EXPECT_THROW(dlqr(A, B, Q, Eigen::MatrixXd::Zero(2, 2)), LqrError);
  EXPECT_THROW(dlqr(A, B, Qasym, R), LqrError);
  EXPECT_THROW(dlqr(A, B, Eigen::MatrixXd::Identity(3, 3), R), LqrError);
}

// If this fails, the hover design's Riccati solution is inaccurate or the two solvers disagree.
TEST(Dlqr, HoverResidualAndAgreement) {
  const HoverLqr h = design_hover_lqr(hummingbird(), 0.01, default_lqr_settings());
  EXPECT_LT(h.lqr.residual, 1e-10);
  EXPECT_LT(h.lqr.residual_doubling, 1e-10);
  EXPECT_LT(h.lqr.relative_difference, 1e-9);
  EXPECT_LT(h.lqr.spectral_radius, 1.0);
  EXPECT_GT(h.lqr.spectral_radius, 0.9);  // A slow mode at dt = 0.01 s: not a degenerate gain.
}

}  // namespace
}  // namespace hummingbird
