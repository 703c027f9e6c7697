// Homework problem 1: W from the rotor list, its determinant, the bounding algorithm (1d).
#include "core/mixer.h"

#include <gtest/gtest.h>

#include <limits>
#include <utility>
#include <vector>

namespace hummingbird {
namespace {

Vehicle homework_vehicle() {
  Vehicle v;
  v.kF = 1e-5;
  v.kM = 1e-7;
  v.sigma_max = 1000;
  v.rotors = plus_layout(0.5);
  return v;
}

// If this fails, W is not the matrix of homework 1b for the documented plus layout.
TEST(Mixer, PlusLayoutMatchesHandDerivedW) {
  const Vehicle v = homework_vehicle();
  const double a = 0.5 * v.kF, b = v.kM, c = v.kF;
  Eigen::Matrix4d expected;
  expected << 0, -a, 0, a,  //
      a, 0, -a, 0,          //
      b, -b, b, -b,         //
      c, c, c, c;
  EXPECT_LT((build_W(v) - expected).norm(), 1e-20);
}

// If this fails, 1c's claim det W = 8 l^2 kF^3 kM != 0 does not hold for what we build.
TEST(Mixer, DeterminantMatchesClosedForm) {
  const Vehicle v = homework_vehicle();
  EXPECT_NEAR(build_W(v).determinant(), 8 * 0.25 * std::pow(v.kF, 3) * v.kM, 1e-30);
}

// If this fails, the bounding of homework 1d's first ubar is wrong (nothing should clip).
TEST(Mixer, BoundingFirstHomeworkInput) {
  const Mixer m(homework_vehicle());
  const BoundedInput b = m.bound(Eigen::Vector4d(0, 0, 0, 5));
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(b.s(i), 125000, 1e-6);
    EXPECT_NEAR(b.sigma(i), std::sqrt(125000.0), 1e-9);
    EXPECT_FALSE(b.clipped[i]);
  }
  EXPECT_LT((b.u - Eigen::Vector4d(0, 0, 0, 5)).norm(), 1e-12);
}

// If this fails, the bounding of 1d's second ubar is wrong: sbar2 = -5e4 must clip to 0 and the
// achieved u then differs from ubar in u1, u3 and u4.
TEST(Mixer, BoundingSecondHomeworkInput) {
  const Mixer m(homework_vehicle());
  const BoundedInput b = m.bound(Eigen::Vector4d(0.50, -0.50, 0.05, 5));
  EXPECT_LT((b.s_desired - Eigen::Vector4d(2e5, -5e4, 3e5, 5e4)).norm(), 1e-6);
  EXPECT_LT((b.s - Eigen::Vector4d(2e5, 0, 3e5, 5e4)).norm(), 1e-6);
  EXPECT_TRUE(b.clipped[1]);
  EXPECT_LT((b.u - Eigen::Vector4d(0.25, -0.5, 0.045, 5.5)).norm(), 1e-12);
}

// If this fails, s above sigma_max^2 is not clipped to it.
TEST(Mixer, ClipsAboveSigmaMax) {
  const Mixer m(homework_vehicle());
  const BoundedInput b = m.bound(Eigen::Vector4d(0, 0, 0, 100));  // sbar = 2.5e6 > 1e6.
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(b.s(i), 1e6);
  EXPECT_NEAR(b.u(3), 40, 1e-12);
}

// If this fails, the reaction torque signs are swapped: a CCW rotor with a = -z1 makes
// -kM s a = +kM s z1, a CW rotor -kM s z1 (homework 1).
TEST(Mixer, ReactionTorqueSigns) {
  const Vehicle v = homework_vehicle();
  const Eigen::Matrix4d W = build_W(v);
  EXPECT_DOUBLE_EQ(W(2, 0), v.kM);   // Rotor 1, CCW.
  EXPECT_DOUBLE_EQ(W(2, 1), -v.kM);  // Rotor 2, CW.
}

// If this fails, a vehicle that cannot make yaw torque (all rotors one way) would be accepted.
TEST(Mixer, RefusesSingularW) {
  Vehicle v = homework_vehicle();
  for (auto& r : v.rotors) r.spin = Spin::kCcw;
  EXPECT_THROW(Mixer{v}, std::invalid_argument);
}

// If this fails, the singularity test depends on the vehicle's scale: relative_det must be the same
// for W, 1e-300 W and 1e300 W (no underflow of the column norms' product to 0, no overflow).
TEST(Mixer, RelativeDetIsScaleFree) {
  const Eigen::Matrix4d W = build_W(homework_vehicle());
  const double rel = relative_det(W);
  EXPECT_GT(std::abs(rel), 1e-3);
  for (double scale : {1e-300, 1e-200, 1e200, 1e300}) {
    EXPECT_NEAR(relative_det(W * scale), rel, 1e-12) << scale;
  }
  EXPECT_EQ(relative_det(Eigen::Matrix4d::Zero()), 0.0);
  Eigen::Matrix4d inf = W;
  inf(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(relative_det(inf), 0.0);
}

// If this fails, a vehicle of extreme but representable scale (kF and kM far from the Hummingbird's,
// or of very different sizes) is refused as singular or gets a wrong or non-finite W^-1.
TEST(Mixer, InvertsBadlyScaledW) {
  for (const auto& [kF, kM] : std::vector<std::pair<double, double>>{
           {1e-5, 1e-7}, {1e-150, 1e-152}, {1e150, 1e148}, {1e-40, 1e-7}, {1e-5, 1e-60}, {1e60, 1e-60}}) {
    Vehicle v = homework_vehicle();
    v.kF = kF;
    v.kM = kM;
    const Mixer m(v);
    ASSERT_TRUE(m.W_inv().allFinite()) << kF << " " << kM;
    // W^-1 W = I, with W's column scales divided out so every entry is O(1).
    const Eigen::Matrix4d I = m.W_inv() * m.W();
    EXPECT_LT((I - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12) << kF << " " << kM;
  }
}

// If this fails, a W that overflows double precision is reported as singular (or accepted) instead of
// naming the overflow.
TEST(Mixer, RefusesNonFiniteW) {
  Vehicle v = homework_vehicle();
  v.kF = 1e308;
  v.rotors = plus_layout(4);  // kF l = 4e308 overflows.
  try {
    Mixer m(v);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hummingbird
