// Paths, not only a point: the flatness attitude against finite differences (and a wrong derivative
// caught), se3_tracking on scenes/circle.yaml (RMS position error over the second half under 1 cm,
// lqr_hover measured beside it), the comparator's closed loop with se3_tracking on a circle and a
// figure-8, the reference reaching the controller and state.csv, and a version-1 plugin still flown.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/euler_ode.h"
#include "core/flatness.h"
#include "flight/target.h"
#include "host/plugin_host.h"
#include "reference/comparator.h"

namespace hummingbird {
namespace {

const std::string kScenes = std::string(HB_SOURCE_DIR) + "/scenes/";

ReferenceSpec circle_spec(double period = 6) {
  ReferenceSpec s;
  s.kind = ReferenceSpec::Kind::kCircle;
  s.given = true;
  s.center = Eigen::Vector3d(0, 0, -1);
  s.radius = 1;
  s.period = period;
  return s;
}

ReferenceSpec lemniscate_spec() {
  ReferenceSpec s;
  s.kind = ReferenceSpec::Kind::kLemniscate;
  s.given = true;
  s.center = Eigen::Vector3d(0, 0, -1);
  s.size = 1;
  s.period = 8;
  return s;
}

// w and w' of the flatness attitude against central differences of R(t) and of w(t).
double flatness_fd_error(const Reference& ref, double t, bool drop_yaw_rate) {
  const double h = 1e-5, g = 9.81;
  auto at = [&](double tt) {
    FlatOutputs f = ref.at(tt);
    if (drop_yaw_rate) f.yaw_rate = 0;
    return flat_attitude(f, g);
  };
  const FlatAttitude f = at(t), plus = at(t + h), minus = at(t - h);
  const Eigen::Vector3d w_fd = vee(f.R.transpose() * (plus.R - minus.R) / (2 * h));
  const Eigen::Vector3d w_dot_fd = (plus.w - minus.w) / (2 * h);
  return std::max((f.w - w_fd).norm(), (f.w_dot - w_dot_fd).norm());
}

// If this fails, se3_tracking's feedforward angular velocity is not the reference attitude's own.
TEST(Flatness, AngularVelocityMatchesFiniteDifferences) {
  ReferenceSpec turning = circle_spec();
  turning.yaw = 0.3;
  const auto circle = make_reference(turning);
  const auto eight = make_reference(lemniscate_spec());
  for (double t : {0.1, 1.3, 2.9, 4.4})
    for (const auto* ref : {circle.get(), eight.get()}) EXPECT_LT(flatness_fd_error(*ref, t, false), 1e-5) << t;
  // At hover the attitude is Rz(yaw), at rest.
  ReferenceSpec hover;
  hover.yaw = 0.7;
  const FlatAttitude h = flat_attitude(make_reference(hover)->at(0), 9.81);
  EXPECT_LT((h.R - R_ZYX(0.7, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_EQ(h.w, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(h.thrust_per_mass, 9.81);
}

// If this fails, the finite-difference check above could not tell a wrong derivative from a right one:
// a tangent-yaw circle with its yaw rate dropped is caught.
TEST(Flatness, WrongDerivativeIsCaught) {
  ReferenceSpec tangent = circle_spec();
  tangent.yaw_tangent = true;
  const auto ref = make_reference(tangent);
  EXPECT_LT(flatness_fd_error(*ref, 1.0, false), 1e-5);
  EXPECT_GT(flatness_fd_error(*ref, 1.0, true), 0.5);
}

struct Tracked {
  RunResult run;
  TrackingReport tracking;
};

Tracked fly(const Scene& scene) {
  const ControllerPlugin plugin(resolve_plugin(scene.controller.plugin, HB_BUILD_DIR));
  auto c = plugin.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt, start_reference(scene));
  TrackingTracker tracking(scene.simulation.duration / 2);
  FlightOptions options;
  options.observer = &tracking;
  Tracked t{simulate(scene, *c, options), {}};
  t.tracking = tracking.report();
  return t;
}

// If this fails, the geometric controller does not follow the circle the issue asks it to: RMS under
// 1 cm over the second half of scenes/circle.yaml. The LQR is flown on the same circle and printed.
TEST(Se3Tracking, FollowsTheCircleWithinOneCentimetre) {
  Scene scene = load_scene(kScenes + "circle.yaml");
  ASSERT_EQ(scene.controller.plugin, "se3_tracking");
  const Tracked se3 = fly(scene);
  ASSERT_TRUE(se3.run.ok()) << se3.run.message;
  EXPECT_LT(se3.tracking.second_half.rms_position_error, 0.01);
  EXPECT_GT(se3.tracking.second_half.rms_position_error, 0);
  EXPECT_LT(se3.tracking.second_half.rms_yaw_error, 0.01);
  scene.controller.plugin = "lqr_hover";
  const Tracked lqr = fly(scene);
  ASSERT_TRUE(lqr.run.ok()) << lqr.run.message;
  std::printf("circle.yaml second half: se3_tracking RMS %.3g m (max %.3g m), lqr_hover RMS %.3g m (max %.3g m)\n",
              se3.tracking.second_half.rms_position_error, se3.tracking.second_half.max_position_error,
              lqr.tracking.second_half.rms_position_error, lqr.tracking.second_half.max_position_error);
  // The hover LQR has no acceleration feedforward: it lags the circle by far more.
  EXPECT_GT(lqr.tracking.second_half.rms_position_error, 3 * se3.tracking.second_half.rms_position_error);
}

// If this fails, Simbody and the hand-derived model disagree while tracking a moving reference, or
// the reference side is not handed the same reference.
TEST(Se3Tracking, ComparatorClosedLoopAgreesOnCircleAndFigureEight) {
  for (const ReferenceSpec& spec : {circle_spec(), lemniscate_spec()}) {
    Scene scene = load_scene(kScenes + "circle.yaml");
    scene.reference = spec;
    scene.x0.segment<3>(kO) = make_reference(spec)->at(0).o;
    const ControllerPlugin plugin(resolve_plugin("se3_tracking", HB_BUILD_DIR));
    const CompareResult c = compare_flight(scene, plugin, "closed-loop", 1e-6, {});
    ASSERT_TRUE(c.passed()) << c.status << " " << c.message << " position " << c.max_error[kPositionError]
                            << " attitude " << c.max_error[kAttitudeError] << " velocity "
                            << c.max_error[kVelocityError] << " w " << c.max_error[kAngularVelocityError];
    EXPECT_LT(c.max_error[kPositionError], 1e-9);
    EXPECT_LT(c.max_error[kAttitudeError], 1e-9);
  }
}

// If this fails, a version-1 plugin (built before the reference was handed over) is no longer flown,
// or the version the host reports is wrong.
TEST(PluginAbi, VersionOneStillFlies) {
  const ControllerPlugin v1(std::string(HB_BUILD_DIR) + "/tests/faulty_plugins/update_error.so");
  EXPECT_EQ(v1.abi_version(), 1u);
  const ControllerPlugin v2(resolve_plugin("se3_tracking", HB_BUILD_DIR));
  EXPECT_EQ(v2.abi_version(), 2u);
  Scene scene = load_scene(kScenes + "circle.yaml");
  auto c = v1.create(scene.vehicle, "{}", scene.simulation.dt, start_reference(scene));
  const RunResult r = simulate(scene, *c);
  EXPECT_EQ(r.outcome, Outcome::kControllerError);  // It hovers until t = 0.5 s, then fails.
  EXPECT_NEAR(r.trajectory.back().t, 0.49, 1e-12);  // The failing sample at 0.5 s is not recorded.
}

}  // namespace
}  // namespace hummingbird
