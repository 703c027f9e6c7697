// Differential flatness through a second-order jet: every quantity carries its value and its first
// and second derivatives along t, so that R(t), R'(t) and R''(t) come out of one pass of the same
// formulas that give R, without finite differences.
#include "core/flatness.h"

#include <array>
#include <cmath>

namespace hummingbird {

namespace {

// x(t) with x'(t) and x''(t).
struct Jet {
  double v = 0, d = 0, dd = 0;
};
Jet operator+(Jet a, Jet b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
Jet operator-(Jet a, Jet b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
Jet operator*(Jet a, Jet b) { return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2 * a.d * b.d + a.v * b.dd}; }
Jet operator/(Jet a, Jet b) {
  const double q = a.v / b.v, q1 = (a.d - q * b.d) / b.v;
  return {q, q1, (a.dd - 2 * q1 * b.d - q * b.dd) / b.v};
}
Jet sqrt(Jet a) {
  const double r = std::sqrt(a.v), r1 = a.d / (2 * r);
  return {r, r1, (a.dd - 2 * r1 * r1) / (2 * r)};
}

using Jet3 = std::array<Jet, 3>;
Jet dot(const Jet3& a, const Jet3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Jet3 cross(const Jet3& a, const Jet3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Jet3 normalized(const Jet3& a) {
  const Jet n = sqrt(dot(a, a));
  return {a[0] / n, a[1] / n, a[2] / n};
}

}  // namespace

Eigen::Vector3d vee(const Eigen::Matrix3d& S) { return {S(2, 1), S(0, 2), S(1, 0)}; }

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w(2), w(1), w(2), 0, -w(0), -w(1), w(0), 0;
  return S;
}

FlatAttitude flat_attitude(const FlatOutputs& ref, double g) {
  // t = g e3 - a, t' = -jerk, t'' = -snap: the thrust per unit mass, along b3.
  Jet3 t;
  for (int i = 0; i < 3; ++i) t[i] = {(i == 2 ? g : 0.0) - ref.a(i), -ref.jerk(i), -ref.snap(i)};
  const Jet3 b3 = normalized(t);
  // The heading (cos yaw, sin yaw, 0) with its two derivatives.
  const double c = std::cos(ref.yaw), s = std::sin(ref.yaw), r = ref.yaw_rate, q = ref.yaw_acceleration;
  const Jet3 heading = {Jet{c, -s * r, -c * r * r - s * q}, Jet{s, c * r, -s * r * r + c * q}, Jet{}};
  const Jet3 b2 = normalized(cross(b3, heading));
  const Jet3 b1 = cross(b2, b3);
  FlatAttitude f;
  f.thrust_per_mass = sqrt(dot(t, t)).v;
  Eigen::Matrix3d R, dR, ddR;
  for (int i = 0; i < 3; ++i) {
    const Jet* col[3] = {&b1[i], &b2[i], &b3[i]};
    for (int k = 0; k < 3; ++k) {
      R(i, k) = col[k]->v;
      dR(i, k) = col[k]->d;
      ddR(i, k) = col[k]->dd;
    }
  }
  f.R = R;
  // R' = R w^, so w^ = R^T R'; R'' = R' w^ + R w'^, so w'^ = R^T R'' - w^ w^.
  const Eigen::Matrix3d W = R.transpose() * dR;
  f.w = vee(W);
  f.w_dot = vee(R.transpose() * ddR - W * W);
  return f;
}

}  // namespace hummingbird
