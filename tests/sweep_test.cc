// The sweep module: grid order, counter-based random values, setting scene keys (theta_deg on a
// radian base), the plant error leaving the nominal vehicle alone, and the success criterion.
#include "sweep/sweep.h"

#include "flight/flight.h"
#include "host/plugin_host.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

namespace hummingbird {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

Sweep grid_sweep(const std::string& extra = "") {
  write_file("sweep_base.yaml",
             "name: base\ninitial_state: {theta: [0.1, 0.2, 0.3]}\nsimulation: {duration: 1, dt: 0.01}\n");
  return load_sweep(
      write_file("grid_sweep.yaml",
                 "scene: sweep_base.yaml\nvary:\n"
                 "  - key: vehicle.mass\n    grid: {from: 0.4, to: 0.6, count: 2}\n"
                 "  - key: initial_state.theta_deg[1]\n    grid: {from: -10, to: 10, count: 3}\n" +
                     extra));
}

TEST(Sweep, GridOrderLastAxisFastest) {
  const Sweep s = grid_sweep();
  ASSERT_EQ(s.points(), 6);
  ASSERT_EQ(s.flights(), 6);
  const std::vector<std::vector<double>> want = {{0.4, -10}, {0.4, 0}, {0.4, 10},
                                                 {0.6, -10}, {0.6, 0}, {0.6, 10}};
  for (long p = 0; p < 6; ++p) EXPECT_EQ(s.values(p), want[p]) << p;
  EXPECT_EQ(grid_value(-80, 80, 33, 32), 80);
  EXPECT_EQ(grid_value(-80, 80, 33, 1), -75);
}

TEST(Sweep, RandomValuesArePureFunctionsOfSeedPointAxis) {
  SweepAxis u;
  u.kind = SweepAxis::Kind::kUniform;
  u.a = -2;
  u.b = 3;
  SweepAxis n;
  n.kind = SweepAxis::Kind::kNormal;
  n.a = 0.5;
  n.b = 0.05;
  std::vector<double> forward(1000), backward(1000), threaded(1000);
  for (int i = 0; i < 1000; ++i) forward[i] = random_value(u, 7, i, 0);
  for (int i = 999; i >= 0; --i) backward[i] = random_value(u, 7, i, 0);
  std::thread t1([&] {
    for (int i = 0; i < 1000; i += 2) threaded[i] = random_value(u, 7, i, 0);
  });
  std::thread t2([&] {
    for (int i = 1; i < 1000; i += 2) threaded[i] = random_value(u, 7, i, 0);
  });
  t1.join();
  t2.join();
  EXPECT_EQ(forward, backward);
  EXPECT_EQ(forward, threaded);
  double mean = 0, nmean = 0, nvar = 0;
  for (int i = 0; i < 1000; ++i) {
    EXPECT_GE(forward[i], -2);
    EXPECT_LE(forward[i], 3);
    mean += forward[i] / 1000;
    const double x = random_value(n, 7, i, 1);
    nmean += x / 1000;
    nvar += (x - 0.5) * (x - 0.5) / 1000;
  }
  EXPECT_NEAR(mean, 0.5, 0.15);
  EXPECT_NEAR(nmean, 0.5, 0.01);
  EXPECT_NEAR(std::sqrt(nvar), 0.05, 0.01);
  // Other seeds and other axes give other numbers.
  EXPECT_NE(random_value(u, 7, 3, 0), random_value(u, 8, 3, 0));
  EXPECT_NE(random_value(u, 7, 3, 0), random_value(u, 7, 3, 1));
}

TEST(Sweep, ThetaDegOnARadianBaseKeepsTheOtherTwo) {
  YAML::Node doc = YAML::Load("initial_state: {theta: [0.1, 0.2, 0.3]}\n");
  set_scene_key(doc, "initial_state.theta_deg[1]", "45");
  const Scene s = parse_scene(YAML::Dump(doc), "t.yaml");
  EXPECT_NEAR(s.x0(kTheta), 0.1, 1e-15);
  EXPECT_NEAR(s.x0(kTheta + 1), M_PI / 4, 1e-15);
  EXPECT_NEAR(s.x0(kTheta + 2), 0.3, 1e-15);
  // A missing list starts as zeros; a missing key is added (the scene schema then judges it).
  YAML::Node empty = YAML::Load("name: x\n");
  set_scene_key(empty, "initial_state.theta_deg[1]", "10");
  set_scene_key(empty, "initial_state.o[2]", "-1");
  set_scene_key(empty, "controller.config.z_des", "-1");
  EXPECT_EQ(parse_scene(YAML::Dump(empty), "t.yaml").x0(kO + 2), -1);
  EXPECT_THROW(set_scene_key(empty, "initial_state.o", "1"), std::invalid_argument);     // A list.
  EXPECT_THROW(set_scene_key(empty, "initial_state.o[3]", "1"), std::invalid_argument);  // No element.
  EXPECT_THROW(set_scene_key(empty, "vehicle..mass", "1"), std::invalid_argument);
}

TEST(Sweep, PlantErrorLeavesTheNominalVehicleAlone) {
  const Sweep s = grid_sweep("plant:\n  vehicle: {mass_scale: 1.5, kF: 2.0e-5}\n");
  const FlightScenes f = make_flight(s, 4);  // mass 0.6, theta2 0 deg.
  EXPECT_EQ(f.nominal.vehicle.m, 0.6);
  EXPECT_EQ(f.nominal.vehicle.kF, 1e-5);
  EXPECT_NEAR(f.plant.vehicle.m, 0.9, 1e-15);
  EXPECT_EQ(f.plant.vehicle.kF, 2e-5);
  EXPECT_EQ(f.nominal.x0, f.plant.x0);
  EXPECT_NEAR(f.nominal.x0(kTheta), 0.1, 1e-15);
  EXPECT_EQ(f.nominal.x0(kTheta + 1), 0);
}

// If this fails, model error is not a real mismatch: the onboard mixer must turn ubar into s with
// the NOMINAL W (what the controller knows), and the plant's kF make the thrust. With kF 20 % high,
// the feed-forward hover thrust m g becomes 1.2 m g and the vehicle climbs at 0.2 g.
TEST(Sweep, OnboardMixerIsNominalSoAPlantKfErrorIsFelt) {
  write_file("mixer_base.yaml",
             "name: base\ninitial_state: {theta: [0, 0, 0]}\ncontroller: {plugin: hover_feedforward}\n"
             "simulation: {duration: 1, dt: 0.01}\n");
  const Sweep s = load_sweep(write_file(
      "mixer_sweep.yaml",
      "scene: mixer_base.yaml\nvary:\n  - key: vehicle.mass\n    grid: {from: 0.5, to: 0.5, count: 1}\n"
      "plant:\n  vehicle: {kF_scale: 1.2}\n"));
  const FlightScenes f = make_flight(s, 0);
  const ControllerPlugin plugin(resolve_plugin("hover_feedforward", HB_BUILD_DIR));
  const double mg = f.nominal.vehicle.m * f.nominal.vehicle.g;
  auto c = plugin.create(f.nominal.vehicle, f.nominal.controller.config_json, f.nominal.simulation.dt);
  const RunResult r = simulate(f.plant, *c, nullptr, {}, nullptr, &f.nominal.vehicle);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.trajectory[0].input.u_desired(3), mg, 1e-12);
  EXPECT_NEAR(r.trajectory[0].input.u(3), 1.2 * mg, 1e-9 * mg);
  // o3 (z down) after 1 s at a net 0.2 g upward: -0.1 g t^2.
  EXPECT_NEAR(r.trajectory.back().x(kO + 2), -0.1 * f.nominal.vehicle.g, 1e-6);
  // The mixer of the plant itself (no onboard vehicle) would have hidden the error.
  auto c2 = plugin.create(f.nominal.vehicle, f.nominal.controller.config_json, f.nominal.simulation.dt);
  const RunResult hidden = simulate(f.plant, *c2, nullptr, {}, nullptr);
  EXPECT_NEAR(hidden.trajectory[0].input.u(3), mg, 1e-9 * mg);
  EXPECT_NEAR(hidden.trajectory.back().x(kO + 2), 0, 1e-9);
}

TEST(Sweep, SuccessCriterionOnSyntheticTrajectories) {
  RunResult r;
  for (int i = 0; i <= 100; ++i) {
    Sample s{0.0, State12::Zero(), Eigen::Matrix3d::Identity(), {}};
    s.input.u_desired = s.input.s_desired = s.input.s = s.input.u = Eigen::Vector4d::Zero();
    s.t = i * 0.1;
    s.x = State12::Zero();
    s.x(kO) = i < 50 ? 1.0 : 0.001;  // Inside 1 cm from t = 5 on.
    s.x(kTheta + 1) = i < 30 ? 0.5 : 0.0;
    s.input.sigma = Eigen::Vector4d::Constant(i == 10 ? 900 : 500);
    r.trajectory.push_back(s);
  }
  SuccessCriterion c{0.01, 0.01, 8.0};
  FlightMetrics m = flight_metrics(r, Target{}, c);
  EXPECT_TRUE(m.success);
  EXPECT_DOUBLE_EQ(m.settle_time, 5.0);
  EXPECT_DOUBLE_EQ(m.final_position_error, 0.001);
  EXPECT_DOUBLE_EQ(m.max_tilt, 0.5);
  EXPECT_EQ(m.peak_sigma, 900);
  c.by = 4.0;  // Still outside at t = 4.9.
  EXPECT_FALSE(flight_metrics(r, Target{}, c).success);
  Target moved;
  moved.o = Eigen::Vector3d(0.001, 0, 0);
  EXPECT_EQ(flight_metrics(r, moved, {0.01, 0.01, 8}).final_position_error, 0);
  r.outcome = Outcome::kDiverged;  // A flight that did not complete never succeeds.
  m = flight_metrics(r, Target{}, {0.01, 0.01, 8});
  EXPECT_FALSE(m.success);
  EXPECT_LT(m.settle_time, 0);
}

TEST(Sweep, RefusesAKeyTheSceneSchemaRejectsAtTheSweepLine) {
  write_file("sweep_base.yaml", "name: base\n");
  try {
    load_sweep(write_file(
        "bad_key.yaml",
        "scene: sweep_base.yaml\nvary:\n  - key: vehicle.maas\n    grid: {from: 1, to: 2, count: 2}\n"));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "vary[0].key");
    EXPECT_NE(std::string(e.what()).find("did you mean 'mass'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hummingbird
