// The minimum-snap septic spline (see septic_spline.h): the sparse system of its 8M conditions,
// assembled row by row in time order (a banded matrix), one SparseLU factorisation for every
// dimension plus one step of iterative refinement, and the evaluation of its derivatives.
#include "trajectory/septic_spline.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hummingbird {
namespace {

// j! / (j - n)!: the factor d^n/dtau^n brings down from tau^j (0 for j < n).
double falling(int j, int n) {
  double f = 1;
  for (int i = 0; i < n; ++i) f *= j - i;
  return f;
}

double binomial(int j, int n) { return falling(j, n) / falling(n, n); }

// A solve whose worst residual exceeds this (relative to the largest value) is refused.
constexpr double kMaxRelativeResidual = 1e-9;

using Triplets = std::vector<Eigen::Triplet<double>>;

// Row `row`: the n-th tau-derivative of segment k at tau = 1, over n! (sum_j C(j, n) c_kj), times `scale`.
void add_derivative_at_end(Triplets* t, int row, int k, int n, double scale) {
  for (int j = n; j <= 7; ++j) t->emplace_back(row, 8 * k + j, scale * binomial(j, n));
}

}  // namespace

SepticSpline::SepticSpline(std::vector<double> times, const Eigen::MatrixXd& values)
    : times_(std::move(times)) {
  const int M = segments();
  if (M < 1 || values.rows() != M + 1 || values.cols() < 1 || values.cols() > kMaxDims)
    throw std::invalid_argument("expected at least 2 times, one row of at most " + std::to_string(kMaxDims) +
                                " values per time");
  for (int k = 0; k < M; ++k)
    if (!(times_[k + 1] > times_[k]) || !std::isfinite(times_[k + 1] - times_[k]))
      throw std::invalid_argument("expected strictly increasing finite times");
  if (!values.allFinite()) throw std::invalid_argument("expected finite values");
  const int n_unknowns = 8 * M;
  Triplets t;
  t.reserve(static_cast<size_t>(M) * 40);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n_unknowns, values.cols());
  int row = 0;
  // At rest at the start: velocity, acceleration and jerk of segment 0 at tau = 0 (c_01..c_03) are 0.
  for (int n = 1; n <= 3; ++n) t.emplace_back(row++, n, 1.0);
  for (int k = 0; k < M; ++k) {
    // Through the points: p_k(0) = x_k, p_k(1) = x_{k+1}.
    t.emplace_back(row, 8 * k, 1.0);
    b.row(row++) = values.row(k);
    add_derivative_at_end(&t, row, k, 0, 1.0);
    b.row(row++) = values.row(k + 1);
    if (k == M - 1) break;
    // Derivatives 1..6 continuous at t_{k+1}: p_k^(n)(1) / T_k^n = p_{k+1}^(n)(0) / T_{k+1}^n; times
    // T_k^n / n! and divided by rho^n = (T_k / T_{k+1})^n when rho > 1, so no entry exceeds C(7, n).
    const double rho = (times_[k + 1] - times_[k]) / (times_[k + 2] - times_[k + 1]);
    for (int n = 1; n <= 6; ++n) {
      const double rn = std::pow(rho, n);
      const double scale = rho > 1 ? 1 / rn : 1;
      add_derivative_at_end(&t, row, k, n, scale);
      t.emplace_back(row++, 8 * (k + 1) + n, -rn * scale);
    }
  }
  // At rest at the end: derivatives 1..3 of the last segment at tau = 1 are 0.
  for (int n = 1; n <= 3; ++n) add_derivative_at_end(&t, row++, M - 1, n, 1.0);
  Eigen::SparseMatrix<double> A(n_unknowns, n_unknowns);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success)
    throw std::invalid_argument("the minimum-snap system is singular (times too unevenly spaced)");
  c_ = lu.solve(b);
  c_ += lu.solve(b - A * c_);  // One step of iterative refinement.
  const double scale = std::max(1.0, values.cwiseAbs().maxCoeff());
  const double residual = c_.allFinite() ? (A * c_ - b).cwiseAbs().maxCoeff() : INFINITY;
  if (!(residual <= kMaxRelativeResidual * scale))
    throw std::invalid_argument("the minimum-snap solve is inaccurate (residual " + std::to_string(residual) +
                                "): the times are too unevenly spaced");
}

int SepticSpline::segment_of(double t) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const int k = static_cast<int>(it - times_.begin()) - 1;
  return std::clamp(k, 0, segments() - 1);
}

SepticSpline::Values SepticSpline::derivative_on(int k, double tau, int n) const {
  const double T = times_[k + 1] - times_[k];
  Values out(dims());
  for (int i = 0; i < dims(); ++i) {
    double acc = 0;  // Horner on sum_{j >= n} j!/(j-n)! c_kj tau^(j-n).
    for (int j = 7; j >= n; --j) acc = acc * tau + falling(j, n) * c_(8 * k + j, i);
    out(i) = acc / std::pow(T, n);
  }
  return out;
}

SepticSpline::Values SepticSpline::derivative(double t, int n) const {
  const int k = segment_of(t);
  const double tau = (t - times_[k]) / (times_[k + 1] - times_[k]);
  return derivative_on(k, std::clamp(tau, 0.0, 1.0), n);
}

double SepticSpline::snap_integral() const {
  double sum = 0;
  for (int k = 0; k < segments(); ++k) {
    const double T = times_[k + 1] - times_[k];
    for (int i = 0; i < dims(); ++i) {
      // d^4/dtau^4 p_k = sum_a q_a tau^a (a = 0..3); its square integrates to sum q_a q_b / (a + b + 1).
      double q[4], s = 0;
      for (int a = 0; a < 4; ++a) q[a] = falling(a + 4, 4) * c_(8 * k + a + 4, i);
      for (int a = 0; a < 4; ++a)
        for (int b2 = 0; b2 < 4; ++b2) s += q[a] * q[b2] / (a + b2 + 1);
      sum += s / std::pow(T, 7);  // dt = T dtau and d/dt = (1/T) d/dtau, four times, squared.
    }
  }
  return sum;
}

}  // namespace hummingbird
