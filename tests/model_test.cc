// The Simbody model against closed forms: free fall, exact hover, the first-instant response to a
// yaw torque and the rotors' reaction-torque signs. Also the full loop through the plugin host.
#include <gtest/gtest.h>

#include "core/mixer.h"
#include "core/vehicle_look.h"
#include "flight/flight.h"
#include "host/plugin_host.h"
#include "model/simbody_model.h"

namespace hummingbird {
namespace {

Vehicle hummingbird() {
  Vehicle v;
  v.J = Eigen::Vector3d(3.65e-3, 3.68e-3, 7.03e-3).asDiagonal();
  v.rotors = plus_layout(0.5);
  return v;
}

// If this fails, gravity is not +z in frame 0 or the integration of a free body is wrong.
TEST(SimbodyModel, FreeFallMatchesClosedForm) {
  SimbodyModel m(hummingbird(), "runge_kutta_merson", 1e-10);
  State12 x0 = State12::Zero();
  x0.segment<3>(kV) = Eigen::Vector3d(1, -2, 0.5);
  m.initialize(x0);
  m.advance_to(2.0);
  const State12 x = m.state();
  const Eigen::Vector3d o = Eigen::Vector3d(1, -2, 0.5) * 2 + Eigen::Vector3d(0, 0, 0.5 * 9.81 * 4);
  EXPECT_LT((x.segment<3>(kO) - o).norm(), 1e-9);
  EXPECT_NEAR(x(kV + 2), 0.5 + 9.81 * 2, 1e-9);
}

// If this fails, the state conversion (ZYX angles, w in frame 1) does not round-trip.
TEST(SimbodyModel, StateRoundTrips) {
  SimbodyModel m(hummingbird(), "runge_kutta_merson", 1e-9);
  State12 x0;
  x0 << 0.5, -0.5, -0.5, -M_PI / 4, M_PI / 6, M_PI / 12, 0.1, 0.2, 0.3, 1, -2, 3;
  m.initialize(x0);
  EXPECT_LT((m.state() - x0).norm(), 1e-14);
}

// If this fails, rotors do not produce exactly m g at the hover sigma, or the thrust makes a moment.
TEST(SimbodyModel, ExactHoverStaysPut) {
  const Vehicle v = hummingbird();
  const Mixer mixer(v);
  SimbodyModel m(v, "runge_kutta_merson", 1e-9);
  m.initialize(State12::Zero());
  m.hold(mixer.bound(Eigen::Vector4d(0, 0, 0, v.m * v.g)).sigma);
  for (int i = 1; i <= 1000; ++i) m.advance_to(i * 0.01);
  EXPECT_LT(m.state().norm(), 1e-9);
}

// If this fails, a pure yaw command does not give w3' = u3 / J3 (homework 2, tau = J w' + w^ J w).
TEST(SimbodyModel, YawTorqueFirstInstant) {
  const Vehicle v = hummingbird();
  const Mixer mixer(v);
  SimbodyModel m(v, "runge_kutta_merson", 1e-9);
  m.initialize(State12::Zero());
  const BoundedInput b = mixer.bound(Eigen::Vector4d(0, 0, 0.01, v.m * v.g));
  m.hold(b.sigma);
  EXPECT_NEAR(m.wdot_in1()(2), 0.01 / v.J(2, 2), 1e-9);
  EXPECT_NEAR(m.wdot_in1()(0), 0, 1e-12);
  EXPECT_NEAR(m.wdot_in1()(1), 0, 1e-12);
  EXPECT_NEAR(m.vdot_in0()(2), 0, 1e-9);
}

// If this fails, the Simbody rotor's reaction torque has the wrong sign: a CCW rotor alone with
// a = -z1 must spin the body about +z1 (torque -kM s a), a CW rotor about -z1.
TEST(SimbodyModel, ReactionTorqueSignPerSpin) {
  Vehicle v = hummingbird();
  for (Spin spin : {Spin::kCcw, Spin::kCw}) {
    for (auto& r : v.rotors) r = Rotor{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -1), spin};
    SimbodyModel m(v, "runge_kutta_merson", 1e-9);
    m.initialize(State12::Zero());
    m.hold(Eigen::Vector4d(300, 0, 0, 0));
    const double expected = (spin == Spin::kCcw ? 1 : -1) * v.kM * 300 * 300 / v.J(2, 2);
    EXPECT_NEAR(m.wdot_in1()(2), expected, 1e-12);
    // And the thrust: kF s along -z1, nothing else.
    EXPECT_NEAR(m.vdot_in0()(2), v.g - v.kF * 300 * 300 / v.m, 1e-12);
  }
}

// If this fails, an off-centre rotor's thrust does not make the moment p x f (applied at p_i).
TEST(SimbodyModel, ThrustMomentFromPosition) {
  const Vehicle v = hummingbird();
  SimbodyModel m(v, "runge_kutta_merson", 1e-9);
  m.initialize(State12::Zero());
  m.hold(Eigen::Vector4d(0, 400, 0, 0));  // Rotor 2 at +y: (0, l, 0) x (0, 0, -kF s) = (-l kF s, 0, 0).
  const double s = 400.0 * 400.0;
  EXPECT_NEAR(m.wdot_in1()(0), -0.5 * v.kF * s / v.J(0, 0), 1e-10);
  EXPECT_NEAR(m.wdot_in1()(2), -v.kM * s / v.J(2, 2), 1e-10);
}

// If this fails, what the renderer draws is not where the model is: the hub must sit at o, the arms
// reach the rotors, each rotor's disc sits at R p_i + o in its spin's colour, from pale at rest to the
// full colour at sigma_max, and its number is drawn just outside it.
TEST(SimbodyModel, DecorationsFollowTheBody) {
  const Vehicle v = hummingbird();
  SimbodyModel m(v, "runge_kutta_merson", 1e-9);
  State12 x0 = State12::Zero();
  x0.segment<3>(kO) = Eigen::Vector3d(1, 2, -3);
  x0.segment<3>(kTheta) = Eigen::Vector3d(0.3, -0.2, 0.1);
  m.initialize(x0);
  m.hold(Eigen::Vector4d(1000, 0, 500, 0));
  const std::vector<Primitive> d = m.decorations();
  int boxes = 0, discs = 0, frames = 0, arms = 0, labels = 0;
  const Eigen::Matrix3d R = m.R_1in0();
  for (const Primitive& p : d) {
    if (p.kind == Primitive::Kind::kBox) {
      ++boxes;
      EXPECT_LT((p.X_0D.translation() - x0.segment<3>(kO)).norm(), 1e-12);
    } else if (p.kind == Primitive::Kind::kFrame) {
      ++frames;
    } else if (p.kind == Primitive::Kind::kCylinder && p.size(0) < 0.05) {
      ++arms;
    } else if (p.kind == Primitive::Kind::kCylinder) {
      // Which rotor: the nearest rotor position.
      int best = 0;
      for (int i = 0; i < 4; ++i)
        if ((p.X_0D.translation() - (R * v.rotors[i].position + x0.segment<3>(kO))).norm() <
            (p.X_0D.translation() - (R * v.rotors[best].position + x0.segment<3>(kO))).norm())
          best = i;
      EXPECT_LT((p.X_0D.translation() - (R * v.rotors[best].position + x0.segment<3>(kO))).norm(), 0.02);
      // The spin colour, shaded by sigma / sigma_max = 1, 0, 0.5, 0: full at sigma_max, pale at 0.
      const double level[4] = {1.0, 0.0, 0.5, 0.0};
      const Eigen::Vector3d expected =
          look::spin_shade(v.rotors[best].spin == Spin::kCcw ? look::kCcw : look::kCw, level[best]);
      EXPECT_LT((p.color - expected).norm(), 1e-12) << "rotor " << best + 1;
      ++discs;
    } else if (p.kind == Primitive::Kind::kText) {
      // Rotor i's number, just outside its disc along its arm.
      const int i = std::stoi(p.text) - 1;
      ASSERT_TRUE(i >= 0 && i < 4) << p.text;
      const Eigen::Vector3d rotor = R * v.rotors[i].position + x0.segment<3>(kO);
      const double beyond = (p.X_0D.translation() - rotor).norm();
      EXPECT_GT(beyond, look::kRotorDiscRadius);
      EXPECT_LT(beyond, look::kRotorDiscRadius + 0.1);
      ++labels;
    }
  }
  EXPECT_EQ(boxes, 1);
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(arms, 4);
  EXPECT_EQ(discs, 4);
  EXPECT_EQ(labels, 4);
}

Scene level_scene(const std::string& plugin) {
  Scene s;
  s.path = "(test)";
  s.vehicle = hummingbird();
  s.controller.plugin = plugin;
  return s;
}

// If this fails, hover_feedforward through the host does not hold an exact hover to 1e-9 over 10 s.
TEST(Runner, FeedforwardHoverStaysPut) {
  const Scene scene = level_scene("hover_feedforward");
  const ControllerPlugin p(resolve_plugin(scene.controller.plugin, HB_BUILD_DIR));
  auto c = p.create(scene.vehicle, "{}", scene.simulation.dt);
  const RunResult r = simulate(scene, *c);
  ASSERT_EQ(r.outcome, Outcome::kCompleted);
  ASSERT_EQ(r.trajectory.size(), 1001u);
  for (const Sample& s : r.trajectory) ASSERT_LT(s.x.norm(), 1e-9) << "t = " << s.t;
}

// If this fails, a non-finite state or one beyond a limit is not named with its time and value.
TEST(Runner, DivergenceNamesQuantityAndValue) {
  const DivergenceLimits limits;
  State12 x = State12::Zero();
  EXPECT_EQ(divergence(x, 1.0, limits), "");
  x(kV + 1) = 150;
  EXPECT_EQ(divergence(x, 2.5, limits),
            "diverged at t = 2.5 s: |v| = 150 m/s exceeds limits.speed = 100 m/s");
  x(kV + 1) = 0;
  x(kW) = std::nan("");
  EXPECT_EQ(divergence(x, 3, limits), "diverged at t = 3 s: the state is not finite");
  x(kW) = 0;
  x(kO) = -2000;
  EXPECT_NE(divergence(x, 0, limits).find("|o| = 2000 m exceeds limits.position = 1000 m"),
            std::string::npos);
}

// If this fails, the host accepts a plugin of another ABI version or struct size, or says nothing
// useful about it.
TEST(PluginHost, RefusesAbiMismatch) {
  for (const char* name : {"abi_mismatch", "wrong_size"}) {
    try {
      ControllerPlugin p(std::string(HB_BUILD_DIR) + "/tests/faulty_plugins/" + name + ".so");
      FAIL() << name << " was accepted";
    } catch (const PluginLoadError& e) {
      EXPECT_NE(std::string(e.what()).find("rebuild it against this SDK"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

// If this fails, a file that is not a plugin, or has no entry point, is not reported clearly.
TEST(PluginHost, RefusesNonPlugins) {
  const std::string dir = std::string(HB_SOURCE_DIR) + "/tests/faulty_plugins/";
  EXPECT_THROW(ControllerPlugin(dir + "not_a_plugin.so"), PluginLoadError);
  try {
    ControllerPlugin p(std::string(HB_BUILD_DIR) + "/tests/faulty_plugins/no_entry.so");
    FAIL();
  } catch (const PluginLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("no entry point 'hummingbird_controller'"), std::string::npos);
  }
  EXPECT_THROW(resolve_plugin("no_such_plugin", HB_BUILD_DIR), PluginLoadError);
}

// If this fails, a controller's runtime failure is not turned into a named error with its time.
TEST(PluginHost, RuntimeFaultsStopTheRun) {
  const std::string dir = std::string(HB_BUILD_DIR) + "/tests/faulty_plugins/";
  struct Case {
    const char* plugin;
    const char* message;
    double t;
  };
  for (const Case& k :
       {Case{"update_error", "sensor timeout", 0.5}, Case{"nan_output", "non-finite ubar3", 0.25},
        Case{"throws", "matrix not invertible", 0.3}}) {
    const Scene scene = level_scene(k.plugin);
    const ControllerPlugin p(dir + k.plugin + ".so");
    auto c = p.create(scene.vehicle, "{}", scene.simulation.dt);
    const RunResult r = simulate(scene, *c);
    EXPECT_EQ(r.outcome, Outcome::kControllerError) << k.plugin;
    EXPECT_NE(r.message.find(k.message), std::string::npos) << r.message;
    // Every sample before the failure was kept.
    EXPECT_EQ(r.trajectory.size(), static_cast<size_t>(std::lround(k.t / 0.01))) << k.plugin;
  }
}

// If this fails, create()'s own message does not reach the user.
TEST(PluginHost, CreateFailureShowsPluginMessage) {
  const ControllerPlugin p(std::string(HB_BUILD_DIR) + "/tests/faulty_plugins/create_fails.so");
  try {
    p.create(hummingbird(), "{}", 0.01);
    FAIL();
  } catch (const PluginLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("gain 'k' must be positive, got -3"), std::string::npos);
  }
}

}  // namespace
}  // namespace hummingbird
