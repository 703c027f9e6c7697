// The references of src/trajectory: the minimum-snap spline (through its points, continuous to the
// 6th derivative, at rest at both ends, and below every admissible perturbation in snap integral),
// the analytic derivatives of every kind against central finite differences (with a test that a wrong
// derivative is caught), the tangent yaw and its hold at rest, the ends and the refusals.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "trajectory/reference.h"
#include "trajectory/septic_spline.h"
#include "trajectory/tangent_yaw.h"

namespace hummingbird {
namespace {

using Kind = ReferenceSpec::Kind;

// Six points at unevenly spaced times from t = 0.5 s (m, frame 0).
ReferenceSpec waypoints_spec() {
  ReferenceSpec s;
  s.kind = Kind::kWaypoints;
  s.times = {0.5, 1.5, 2.0, 4.0, 4.7, 7.0};
  s.points = {{0, 0, -1}, {1, 0, -1.5}, {1, 1, -1}, {-0.5, 2, -2}, {0, 2.5, -1}, {0.3, 0, -0.5}};
  return s;
}

Eigen::MatrixXd values_of(const ReferenceSpec& s) {
  Eigen::MatrixXd x(s.points.size(), 3);
  for (size_t i = 0; i < s.points.size(); ++i) x.row(i) = s.points[i].transpose();
  return x;
}

// If this fails, the minimum-snap path misses a waypoint: it must be at each point at its time.
TEST(MinSnap, PassesThroughEveryPointAtItsTime) {
  const ReferenceSpec s = waypoints_spec();
  const auto ref = make_reference(s);
  const SepticSpline spline(s.times, values_of(s));
  for (size_t k = 0; k < s.times.size(); ++k) {
    EXPECT_LT((ref->at(s.times[k]).o - s.points[k]).norm(), 1e-12) << k;
    if (k > 0) {  // The left limit too: the segment ending at this knot.
      EXPECT_LT((spline.derivative_on(static_cast<int>(k) - 1, 1, 0) - s.points[k]).norm(), 1e-12) << k;
    }
  }
}

// If this fails, the pieces do not join smoothly: derivatives 1..6 must agree on both sides of each
// interior knot (relative to max(1, |value|)), while the 7th, which the optimum leaves free, jumps.
TEST(MinSnap, ContinuousThroughTheSixthDerivativeAtInteriorKnots) {
  const ReferenceSpec s = waypoints_spec();
  const SepticSpline spline(s.times, values_of(s));
  double worst = 0, seventh_jump = 0;
  for (int k = 1; k < spline.segments(); ++k) {
    for (int n = 1; n <= 6; ++n) {
      const auto left = spline.derivative_on(k - 1, 1, n), right = spline.derivative_on(k, 0, n);
      worst =
          std::max(worst, (left - right).cwiseAbs().maxCoeff() / std::max(1.0, left.cwiseAbs().maxCoeff()));
    }
    seventh_jump =
        std::max(seventh_jump,
                 (spline.derivative_on(k - 1, 1, 7) - spline.derivative_on(k, 0, 7)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(seventh_jump, 1.0);  // The comparison can fail: it sees the 7th derivative's jumps.
}

// If this fails, the path does not start or end at rest (velocity, acceleration, jerk zero).
TEST(MinSnap, AtRestAtBothEnds) {
  const ReferenceSpec s = waypoints_spec();
  const SepticSpline spline(s.times, values_of(s));
  for (int n = 1; n <= 3; ++n) {
    EXPECT_LT(spline.derivative_on(0, 0, n).norm(), 1e-12) << n;
    EXPECT_LT(spline.derivative_on(spline.segments() - 1, 1, n).norm(), 1e-11) << n;
  }
  EXPECT_GT(spline.derivative_on(0, 0, 4).norm(), 1e-3);  // Snap is free at the ends: not trivially 0.
}

// The snap integral of the spline plus r_ki tau^5 (1 - tau)^5 on segment k, dimension i: this bump
// vanishes with its first four derivatives at both ends of its segment, so the perturbed path still
// passes every point, is at rest at both ends and is continuous through snap. Exact: the 4th
// tau-derivative is a polynomial of degree 6, squared and integrated term by term.
double perturbed_snap_integral(const SepticSpline& sp, const Eigen::MatrixXd& r) {
  // tau^5 (1 - tau)^5 = sum_m (-1)^m C(5, m) tau^(5 + m).
  const double binom5[6] = {1, 5, 10, 10, 5, 1};
  double sum = 0;
  for (int k = 0; k < sp.segments(); ++k) {
    const double T = sp.times()[k + 1] - sp.times()[k];
    for (int i = 0; i < sp.dims(); ++i) {
      double p[11] = {0};  // Coefficients of tau^0..tau^10.
      for (int j = 0; j <= 7; ++j) p[j] = sp.coefficient(k, j, i);
      for (int m = 0; m <= 5; ++m) p[5 + m] += r(k, i) * (m % 2 ? -1 : 1) * binom5[m];
      double q[7];  // d^4/dtau^4: q_a = (a+4)!/a! p_(a+4).
      for (int a = 0; a <= 6; ++a) q[a] = (a + 1.0) * (a + 2) * (a + 3) * (a + 4) * p[a + 4];
      double s = 0;
      for (int a = 0; a <= 6; ++a)
        for (int b = 0; b <= 6; ++b) s += q[a] * q[b] / (a + b + 1);
      sum += s / std::pow(T, 7);
    }
  }
  return sum;
}

// If this fails, the spline is not the minimum-snap path: some path through the same points, at rest
// at the ends and continuous through snap, has a smaller integral of |snap|^2.
TEST(MinSnap, SnapIntegralBelowEveryAdmissiblePerturbation) {
  const ReferenceSpec s = waypoints_spec();
  const SepticSpline spline(s.times, values_of(s));
  const double J = spline.snap_integral();
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(spline.segments(), 3);
  EXPECT_NEAR(perturbed_snap_integral(spline, zero), J, 1e-12 * J);  // The two computations agree.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  double smallest_gain = INFINITY;
  for (double sigma : {1e-3, 1.0, 100.0})
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::MatrixXd r =
          Eigen::MatrixXd::NullaryExpr(spline.segments(), 3, [&] { return sigma * normal(rng); });
      smallest_gain = std::min(smallest_gain, (perturbed_snap_integral(spline, r) - J) / J);
    }
  EXPECT_GT(smallest_gain, 0);
  std::printf("snap integral %.6g; smallest relative gain of 300 perturbations %.3g\n", J, smallest_gain);
}

// If this fails, the optimality check above could never fail: from a path that is not the optimum
// (the spline plus a bump), a perturbation (the bump taken back) lowers the integral.
TEST(MinSnap, OptimalityCheckCatchesANonOptimalPath) {
  const ReferenceSpec s = waypoints_spec();
  const SepticSpline spline(s.times, values_of(s));
  const Eigen::MatrixXd bump = Eigen::MatrixXd::Constant(spline.segments(), 3, 0.5);
  EXPECT_LT(spline.snap_integral(), perturbed_snap_integral(spline, bump));
  EXPECT_LT(perturbed_snap_integral(spline, 0.5 * bump), perturbed_snap_integral(spline, bump));
}

// The worst relative mismatch (against max(1, |value|)) between each analytic derivative (v, a, jerk,
// snap, yaw_rate, yaw_acceleration) and the central difference of the quantity below it, at t.
double fd_mismatch(const Reference& ref, double t, double h) {
  const FlatOutputs f = ref.at(t), p = ref.at(t + h), m = ref.at(t - h);
  const auto rel = [](double fd, double exact) {
    return std::abs(fd - exact) / std::max(1.0, std::abs(exact));
  };
  double worst = 0;
  const auto vec = [&](const Eigen::Vector3d& hi, const Eigen::Vector3d& lo, const Eigen::Vector3d& d) {
    for (int i = 0; i < 3; ++i) worst = std::max(worst, rel((hi(i) - lo(i)) / (2 * h), d(i)));
  };
  vec(p.o, m.o, f.v);
  vec(p.v, m.v, f.a);
  vec(p.a, m.a, f.jerk);
  vec(p.jerk, m.jerk, f.snap);
  worst = std::max(worst, rel(wrap_angle(p.yaw - m.yaw) / (2 * h), f.yaw_rate));
  worst = std::max(worst, rel((p.yaw_rate - m.yaw_rate) / (2 * h), f.yaw_acceleration));
  return worst;
}

// Worst fd_mismatch over n times spread over [t0, t1].
double worst_fd_mismatch(const Reference& ref, double t0, double t1, double h = 1e-5, int n = 40) {
  double worst = 0;
  for (int i = 0; i < n; ++i) worst = std::max(worst, fd_mismatch(ref, t0 + (t1 - t0) * (i + 0.5) / n, h));
  return worst;
}

ReferenceSpec circle_spec(bool tangent) {
  ReferenceSpec s;
  s.kind = Kind::kCircle;
  s.center = {0.5, -0.2, -1};
  s.radius = 1.5, s.period = 6, s.phase = 0.3, s.yaw = 0.2, s.yaw_tangent = tangent;
  return s;
}

ReferenceSpec lemniscate_spec(bool tangent) {
  ReferenceSpec s;
  s.kind = Kind::kLemniscate;
  s.center = {0, 0, -1};
  s.size = 1.2, s.period = 8, s.yaw_tangent = tangent;
  return s;
}

// A file reference with a yaw column that steps across +-pi (3.0 to -3.0 rad is a 0.28 rad turn).
ReferenceSpec file_spec() {
  ReferenceSpec s = waypoints_spec();
  s.kind = Kind::kFile;
  s.file_yaw = {0, 1.0, 3.0, -3.0, -2.0, 0.5};
  return s;
}

// If this fails, a reference's v, a, jerk, snap, yaw_rate or yaw_acceleration is not the derivative
// of the quantity below it (central differences, h = 1e-5 s: truncation ~4e-8 on the spline, which
// falls as h^2: 4e-4 at h = 1e-3, 4e-6 at 1e-4).
TEST(ReferenceDerivatives, MatchCentralDifferencesForEveryKind) {
  ReferenceSpec tangent_waypoints = waypoints_spec();
  tangent_waypoints.yaw_tangent = true;
  const double worst[] = {worst_fd_mismatch(*make_reference(circle_spec(false)), 0, 13),
                          worst_fd_mismatch(*make_reference(circle_spec(true)), 0, 13),
                          worst_fd_mismatch(*make_reference(lemniscate_spec(false)), 0, 17),
                          worst_fd_mismatch(*make_reference(lemniscate_spec(true)), 0, 17),
                          worst_fd_mismatch(*make_reference(waypoints_spec()), 0.6, 6.9),
                          worst_fd_mismatch(*make_reference(tangent_waypoints), 0.7, 6.8),
                          worst_fd_mismatch(*make_reference(file_spec()), 0.6, 6.9)};
  for (double w : worst) {
    EXPECT_LT(w, 1e-6);
    std::printf("%.2g ", w);
  }
  std::printf("(circle, circle tangent, figure-8, figure-8 tangent, waypoints, waypoints tangent, file)\n");
}

// A reference whose jerk is 1% off: what a wrong derivative looks like to fd_mismatch.
class WrongJerk final : public Reference {
 public:
  explicit WrongJerk(std::shared_ptr<const Reference> r) : r_(std::move(r)) {}
  FlatOutputs at(double t) const override {
    FlatOutputs f = r_->at(t);
    f.jerk *= 1.01;
    return f;
  }

 private:
  std::shared_ptr<const Reference> r_;
};

// If this fails, the finite-difference comparison above could not see a wrong derivative.
TEST(ReferenceDerivatives, FiniteDifferenceCheckCatchesAWrongDerivative) {
  EXPECT_GT(worst_fd_mismatch(WrongJerk(make_reference(circle_spec(false))), 0, 13), 1e-3);
  EXPECT_GT(worst_fd_mismatch(WrongJerk(make_reference(waypoints_spec())), 0.6, 6.9), 1e-3);
}

// If this fails, the circle or figure-8 is not the documented closed form.
TEST(ReferenceKinds, CircleAndFigureEightFormulas) {
  const ReferenceSpec c = circle_spec(false);
  const FlatOutputs f = make_reference(c)->at(2.0);
  const double phi = 2 * M_PI * 2.0 / 6 + 0.3;
  EXPECT_LT((f.o - (c.center + 1.5 * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0))).norm(), 1e-15);
  EXPECT_NEAR(f.yaw, 0.2, 1e-15);
  const ReferenceSpec l = lemniscate_spec(false);
  const FlatOutputs g = make_reference(l)->at(1.0);
  const double psi = 2 * M_PI / 8;
  EXPECT_LT(
      (g.o - (l.center + 1.2 * Eigen::Vector3d(std::sin(psi), std::sin(psi) * std::cos(psi), 0))).norm(),
      1e-15);
  EXPECT_LT((make_reference(l)->at(8.0).o - l.center).norm(), 1e-14);  // Back at the centre each period.
}

// If this fails, the tangent yaw does not face the horizontal velocity: on the circle it is
// phi + pi/2 (wrapped), turning at 2 pi / period with no acceleration.
TEST(TangentYaw, FacesTheVelocityOnTheCircle) {
  const auto ref = make_reference(circle_spec(true));
  for (double t : {0.0, 1.0, 2.9, 5.5, 100.0}) {
    const FlatOutputs f = ref->at(t);
    EXPECT_NEAR(wrap_angle(f.yaw - (2 * M_PI * t / 6 + 0.3 + M_PI / 2)), 0, 1e-12) << t;
    EXPECT_GT(f.yaw, -M_PI);
    EXPECT_LE(f.yaw, M_PI);
    EXPECT_NEAR(f.yaw_rate, 2 * M_PI / 6, 1e-12) << t;
    EXPECT_NEAR(f.yaw_acceleration, 0, 1e-12) << t;
  }
}

// If this fails, the yaw at rest is not the last defined one: a path whose speed (t - 1)^2 dips below
// kRestSpeed around t = 1 (while turning at 2 rad/s) holds the yaw where it came to rest, t = 0.999
// (yaw 1.998), whether the look-up cell starts in motion (4 cells) or at rest (3000 cells); before any
// motion it is 0.
TEST(TangentYaw, HoldsTheLastDefinedYawAtRest) {
  const auto v = [](double t) {
    return Eigen::Vector2d((t - 1) * (t - 1) * Eigen::Vector2d(std::cos(2 * t), std::sin(2 * t)));
  };
  for (int cells : {4, 3000}) {
    const TangentYaw yaw(v, {0, 3}, cells, 0);
    for (double t : {0.9995, 1.0, 1.0009}) {
      EXPECT_NEAR(yaw.rest_yaw(t), 1.998, 1e-9) << cells << " " << t;
    }
    FlatOutputs f;
    f.v = Eigen::Vector3d(1e-7, 0, 0);
    yaw.apply(1.0, &f);
    EXPECT_NEAR(f.yaw, 1.998, 1e-9);
    EXPECT_EQ(f.yaw_rate, 0);
  }
  const TangentYaw from_rest([](double t) { return Eigen::Vector2d(t * t * t * t, t * t * t * t); }, {0, 1},
                             4, 0);
  EXPECT_EQ(from_rest.rest_yaw(0.01), 0);                 // At rest from the start: 0.
  EXPECT_NEAR(from_rest.rest_yaw(0.5), M_PI / 4, 1e-15);  // Moving: the tangent itself.
}

// If this fails, a finite reference does not hold its last point at rest past its end, or t < 0 (or
// before the first time) is not as at the start.
TEST(ReferenceEnds, PastTheEndHoldsTheLastPointAtRest) {
  ReferenceSpec s = waypoints_spec();
  s.yaw_tangent = true;
  const auto ref = make_reference(s);
  const FlatOutputs end = ref->at(7.0), later = ref->at(100.0), before = ref->at(6.99);
  for (const FlatOutputs& f : {end, later}) {
    EXPECT_EQ(f.o, s.points.back());
    EXPECT_EQ(f.v.norm() + f.a.norm() + f.jerk.norm() + f.snap.norm(), 0);
    EXPECT_EQ(f.yaw_rate + f.yaw_acceleration, 0);
  }
  EXPECT_EQ(end.yaw, later.yaw);
  EXPECT_NEAR(end.yaw, before.yaw, 0.01);  // The direction it came to rest in (last leg: o2 falling).
  EXPECT_NEAR(end.yaw, std::atan2(-2.5, 0.3), 0.3);
  const FlatOutputs start = ref->at(0.5), early = ref->at(-3);
  EXPECT_EQ(start.o, early.o);
  EXPECT_EQ(start.yaw, 0);  // At rest before any motion: 0.
  const auto file = make_reference(file_spec());
  EXPECT_NEAR(file->at(50).yaw, 0.5, 1e-12);
  EXPECT_EQ(make_reference(circle_spec(false))->at(-1).o, make_reference(circle_spec(false))->at(0).o);
}

// If this fails, a spec that cannot be built is accepted (or refused with another exception type).
TEST(ReferenceRefusals, UnbuildableSpecsThrowInvalidArgument) {
  std::vector<ReferenceSpec> bad(7, waypoints_spec());
  bad[0].times = {0, 1};              // Two times, six points.
  bad[1].times[3] = bad[1].times[2];  // Not strictly increasing.
  bad[2].points[1](0) = NAN;
  bad[3].times = {-1, 1.5, 2.0, 4.0, 4.7, 7.0};
  bad[4] = circle_spec(false), bad[4].radius = 0;
  bad[5] = lemniscate_spec(false), bad[5].period = -1;
  bad[6] = file_spec(), bad[6].yaw_tangent = true;  // A yaw column and yaw: tangent.
  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_THROW(make_reference(bad[i]), std::invalid_argument) << i;
  }
  ReferenceSpec uneven = waypoints_spec();
  uneven.times = {0, 1e-12, 1e12, 1e12 + 1e-12, 2e12, 3e12};  // Numerically singular.
  EXPECT_THROW(make_reference(uneven), std::invalid_argument);
}

// If this fails, a CSV of 1e5 rows no longer solves fast and accurately (a dense or unfactorised solve).
TEST(MinSnap, HundredThousandPointsSolveFast) {
  ReferenceSpec s;
  s.kind = Kind::kFile;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 100'000; ++i) {
    s.times.push_back(0.01 * i + 0.004 * u(rng) * (i > 0));
    s.points.emplace_back(std::sin(0.01 * i) + 1e-3 * u(rng), std::cos(0.02 * i), -1);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const auto ref = make_reference(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double worst = 0;
  for (size_t k = 0; k < s.times.size(); k += 997)
    worst = std::max(worst, (ref->at(s.times[k]).o - s.points[k]).norm());
  EXPECT_LT(worst, 1e-12);
  EXPECT_LT(seconds, 20);
  std::printf("1e5 points: built in %.3f s, worst miss %.2g m\n", seconds, worst);
}

}  // namespace
}  // namespace hummingbird
