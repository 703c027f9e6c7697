// The minimum-snap interpolant of points at given times: piecewise 7th-order polynomials, at rest at
// both ends (first three derivatives zero), continuous through the 6th derivative at interior knots.
// 1 Each segment k is p_k(tau) = sum_j c_kj tau^j with tau = (t - t_k) / T_k in [0, 1], T_k = t_{k+1} - t_k.
// 2 The 8M conditions of M segments (2 values each, 3 + 3 at the ends, 6 per interior knot) form one
//   sparse square system; it is the Euler-Lagrange optimum of the snap integral, so solving it IS the
//   minimum-snap problem. One sparse LU (Eigen::SparseLU) serves every dimension (o1, o2, o3, a yaw).
// 3 Evaluation finds the segment by binary search and runs Horner on the derivative's coefficients.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace hummingbird {

class SepticSpline {
 public:
  // Up to this many dimensions are splined at once (o1, o2, o3 and a yaw column).
  static constexpr int kMaxDims = 4;
  // A column of kMaxDims or fewer numbers, without heap allocation.
  using Values = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDims, 1>;

  // times: N >= 2 strictly increasing (s); values: N x d (1 <= d <= kMaxDims), row i at times[i].
  // Throws std::invalid_argument when the input is malformed or the solve is not accurate (times so
  // unevenly spaced that the system is numerically singular).
  SepticSpline(std::vector<double> times, const Eigen::MatrixXd& values);

  int segments() const { return static_cast<int>(times_.size()) - 1; }
  int dims() const { return static_cast<int>(c_.cols()); }
  const std::vector<double>& times() const { return times_; }
  // The n-th time derivative (n = 0..7) at t, t clamped to [t_0, t_N]; on a knot t_k the segment
  // starting there is used (the last knot: the last segment at tau = 1).
  Values derivative(double t, int n) const;
  // The n-th time derivative on segment k (0 <= k < segments()) at tau in [0, 1]: one-sided limits
  // at the knots.
  Values derivative_on(int k, double tau, int n) const;
  // The segment of t (clamped as in derivative()).
  int segment_of(double t) const;
  // sum over dimensions of the integral of (d^4 p / dt^4)^2 over [t_0, t_N], exact (polynomial algebra).
  double snap_integral() const;
  // Coefficient c_kj of dimension i (tau units: the j-th tau-derivative at 0 over j!).
  double coefficient(int k, int j, int i) const { return c_(8 * k + j, i); }

 private:
  std::vector<double> times_;
  Eigen::MatrixXd c_;  // 8M x d: row 8k + j holds c_kj.
};

}  // namespace hummingbird
