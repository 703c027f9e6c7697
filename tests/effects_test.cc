// The realism effects do what their equations say, each on a flight whose answer is known in closed
// form: the motor lag's step response, drag slowing a coasting vehicle, a constant wind carrying the
// PD-held vehicle along, gusts and sensor noise with their configured statistics; and the comparator
// agrees with every effect on and fails on a deliberate mistake in each.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/commands.h"
#include "reference/comparator.h"
#include "output/writers.h"
#include "core/wind.h"
#include "flight/sensors.h"
#include "model/simbody_model.h"

namespace hummingbird {
namespace {

const std::string kScenes = std::string(HB_SOURCE_DIR) + "/scenes/";

Vehicle homework_vehicle() {
  Vehicle v;
  v.J = Eigen::Vector3d(3.65e-3, 3.68e-3, 7.03e-3).asDiagonal();
  v.rotors = plus_layout(0.5);
  return v;
}

Scene level_scene(const std::string& plugin, const std::string& config = "{}") {
  Scene s;
  s.path = "(test)";
  s.vehicle = homework_vehicle();
  s.controller.plugin = plugin;
  s.controller.config_json = config;
  return s;
}

RunResult fly(const Scene& scene, RunObserver* observer = nullptr) {
  const ControllerPlugin p(resolve_plugin(scene.controller.plugin, HB_BUILD_DIR));
  auto c = p.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt);
  return simulate(scene, *c, observer);
}

// If this fails, the rotors do not follow sigma' = (sigma_cmd - sigma) / tau: after one time constant
// a step in the command must be 1 - 1/e done, and the thrust must come from the achieved speed.
TEST(MotorLag, StepResponseReachesOneMinusOneOverEAfterTau) {
  const double tau = 0.05;
  Scene scene = level_scene("hover_feedforward", "{\"ubar\": [0, 0, 0, 9.81]}");  // 2 m g: a step up.
  scene.effects.motors.time_constant = tau;
  scene.simulation.accuracy = 1e-12;
  const RunResult r = fly(scene);
  ASSERT_TRUE(r.ok()) << r.message;
  const double m = 0.5, g = 9.81, kF = 1e-5;
  const double sigma_hover = std::sqrt(m * g / (4 * kF)), sigma_cmd = std::sqrt(2 * m * g / (4 * kF));
  ASSERT_NEAR(r.trajectory[0].sigma(0), sigma_hover, 1e-9);  // It was hovering before t = 0.
  EXPECT_NEAR(r.trajectory[0].input.sigma(0), sigma_cmd, 1e-9);
  for (long i : {1, 5, 10, 20}) {  // t = 0.01, tau, 2 tau, 4 tau.
    const double t = r.trajectory[i].t;
    const double expected = sigma_cmd + (sigma_hover - sigma_cmd) * std::exp(-t / tau);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(r.trajectory[i].sigma(k), expected, 1e-6) << "t = " << t;
  }
  const double done = (r.trajectory[5].sigma(0) - sigma_hover) / (sigma_cmd - sigma_hover);
  EXPECT_NEAR(done, 1 - std::exp(-1.0), 1e-9);

  // The thrust is the achieved speed's: v3' = g - 4 kF sigma(tau)^2 / m at t = tau, not the command's.
  SimbodyModel model(scene.vehicle, "runge_kutta_merson", 1e-12, scene.effects);
  model.initialize(State12::Zero(), Eigen::Vector4d::Constant(sigma_hover));
  model.hold(Eigen::Vector4d::Constant(sigma_cmd));
  model.advance_to(tau);
  const double sigma_tau = model.sigma()(0);
  EXPECT_NEAR(sigma_tau, sigma_cmd + (sigma_hover - sigma_cmd) * std::exp(-1.0), 1e-6);
  EXPECT_NEAR(model.vdot_in0()(2), g - 4 * kF * sigma_tau * sigma_tau / m, 1e-8);

  // Without the lag the same command is reached at once.
  scene.effects.motors.time_constant = 0;
  const RunResult instant = fly(scene);
  EXPECT_EQ(instant.trajectory[1].sigma(0), instant.trajectory[0].input.sigma(0));
}

// If this fails, the quadratic body drag does not decelerate a coasting vehicle as
// m v' = -c_x v |v| predicts: v(t) = v0 / (1 + c_x v0 t / m) (no gravity, rotors stopped).
TEST(Drag, BodyDragSlowsACoastingVehicleAtThePredictedRate) {
  Scene scene = level_scene("hover_feedforward", "{\"ubar\": [0, 0, 0, 0]}");
  scene.vehicle.g = 0;
  scene.effects.aero.body_drag = Eigen::Vector3d(0.05, 0.07, 0.1);
  scene.x0(kV) = 5;
  scene.x0(kV + 2) = -2;  // Climbing too: c_z acts on the vertical part, |va| couples the two.
  scene.simulation.duration = 2;
  const RunResult r = fly(scene);
  ASSERT_TRUE(r.ok()) << r.message;
  // A 1-D check along x alone first (a second flight without the climb).
  Scene x_only = scene;
  x_only.x0(kV + 2) = 0;
  const RunResult rx = fly(x_only);
  for (long i : {50L, 100L, 200L}) {
    const double t = rx.trajectory[i].t;
    EXPECT_NEAR(rx.trajectory[i].x(kV), 5 / (1 + 0.05 * 5 * t / 0.5), 1e-8) << "t = " << t;
  }
  // With the climb: the decelerations of the two components are c_i v_i |v| / m at every sample.
  const Sample& s = r.trajectory[100];
  const Eigen::Vector3d v = s.x.segment<3>(kV);
  SimbodyModel model(scene.vehicle, "runge_kutta_merson", 1e-12, scene.effects);
  State12 x = s.x;
  model.initialize(x);
  const Eigen::Vector3d vdot = model.vdot_in0();
  EXPECT_NEAR(vdot(0), -0.05 * v(0) * v.norm() / 0.5, 1e-9);
  EXPECT_NEAR(vdot(2), -0.1 * v(2) * v.norm() / 0.5, 1e-9);
  EXPECT_LT(std::abs(v(0)), 5);
}

// If this fails, the rotor drag is not -k_d sigma_i v_in-plane per rotor: a hovering vehicle coasting
// sideways slows as v(t) = v0 exp(-4 k_d sigma_hover t / m) and keeps its attitude (the four drag
// forces' moments cancel in the plus layout).
TEST(Drag, RotorDragSlowsASidewaysCoastExponentially) {
  Scene scene = level_scene("hover_feedforward");
  const double kd = 1.19e-4, m = 0.5, sigma_hover = std::sqrt(m * 9.81 / (4 * 1e-5));
  scene.effects.aero.rotor_drag = kd;
  scene.x0(kV + 1) = 2;
  scene.simulation.duration = 3;
  const RunResult r = fly(scene);
  ASSERT_TRUE(r.ok()) << r.message;
  for (long i : {100L, 300L}) {
    const double t = r.trajectory[i].t;
    EXPECT_NEAR(r.trajectory[i].x(kV + 1), 2 * std::exp(-4 * kd * sigma_hover * t / m), 1e-8) << t;
    EXPECT_LT(r.trajectory[i].x.segment<3>(kTheta).norm(), 1e-9) << t;
  }
}

// If this fails, a constant wind does not carry the PD-held vehicle (no integral action, attitude and
// altitude held) downwind as drag predicts: m v1' = -c (v1 - W)|v1 - W| from rest gives
// o1(t) = W t - (m / c) ln(1 + c W t / m).
TEST(Wind, ConstantWindDriftsThePdHeldVehicleDownwind) {
  Scene scene = level_scene("pd_hover");
  const double W = 3, c = 0.005, m = 0.5;
  scene.effects.aero.body_drag = Eigen::Vector3d(c, c, 0.01);
  scene.effects.wind.velocity = Eigen::Vector3d(W, 0, 0);
  const RunResult r = fly(scene);
  ASSERT_TRUE(r.ok()) << r.message;
  const Sample& end = r.trajectory.back();
  const double t = end.t;
  EXPECT_NEAR(end.x(kO), W * t - (m / c) * std::log(1 + c * W * t / m), 1e-6);  // 3.76 m.
  EXPECT_GT(end.x(kO), 3.5);
  EXPECT_NEAR(end.x(kO + 1), 0, 1e-9);
  EXPECT_NEAR(end.x(kV), W - W / (1 + c * W * t / m), 1e-7);
  // Without the wind it stays put.
  scene.effects.wind.velocity.setZero();
  EXPECT_LT(fly(scene).trajectory.back().x.segment<3>(kO).norm(), 1e-9);
}

// If this fails, the gusts are not a pure function of (seed, t), or their statistics are not the
// configured ones: time-averaged variance std^2 (exact for distinct frequencies), and the ensemble
// correlation at a lag of T near exp(-1) (0.3726 with the spectrum truncated at 50 / T).
TEST(Wind, GustsAreReproducibleWithTheConfiguredStatistics) {
  WindModel w;
  w.velocity = Eigen::Vector3d(3, 0, 0);
  w.gusts.std = Eigen::Vector3d(0.5, 0.3, 0);
  w.gusts.correlation_time = 2;
  w.gusts.seed = 11;
  const WindField a(w), b(w);
  EXPECT_EQ(a.at(1.234), b.at(1.234));
  EXPECT_EQ(a.at(0.5)(2), 0);
  WindModel other = w;
  other.gusts.seed = 12;
  EXPECT_NE(WindField(other).at(1.234), a.at(1.234));
  // Time average over 4000 correlation times.
  double sum = 0, sum2 = 0;
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const double g = a.gust_at(i * 0.02)(0);
    sum += g;
    sum2 += g * g;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.5 * 0.03);
  EXPECT_NEAR(sum / n, 0, 0.05);
  // Ensemble over seeds: E[g(t) g(t + T)] / std^2.
  double corr = 0;
  const int seeds = 20000;
  for (int k = 0; k < seeds; ++k) {
    WindModel ws = w;
    ws.gusts.seed = 1000 + k;
    const WindField f(ws);
    corr += f.gust_at(5)(0) * f.gust_at(7)(0);
  }
  EXPECT_NEAR(corr / seeds / 0.25, 0.3726, 0.03);
}

// The state.csv and measured.csv of one flight, both as numbers.
std::vector<std::vector<double>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// If this fails, measured.csv does not hold the true state k samples late plus noise of the
// configured standard deviation (per group o, theta, v, w; 3 x 5001 draws each, so within 4 %).
TEST(Sensors, MeasuredCsvHasTheConfiguredNoiseAndDelay) {
  Scene scene = level_scene("lqr_hover");
  scene.x0.segment<3>(kO) = Eigen::Vector3d(0.5, -0.5, -0.5);
  scene.simulation.duration = 50;
  scene.sensors.std_o = 0.01;
  scene.sensors.std_theta = 0.002;
  scene.sensors.std_v = 0.05;
  scene.sensors.std_w = 0.1;
  scene.sensors.delay_samples = 3;
  scene.sensors.seed = 5;
  const std::string dir = testing::TempDir() + "/hb_sensors_test";
  std::filesystem::create_directories(dir);
  {
    struct Both : RunObserver {
      CsvWriter state;
      MeasuredCsvWriter measured;
      Both(const std::string& d) : state(d + "/state.csv"), measured(d + "/measured.csv") {}
      void on_sample(const Sample& s) override {
        state.on_sample(s);
        measured.on_sample(s);
      }
    } both(dir);
    ASSERT_TRUE(fly(scene, &both).ok());
  }
  const auto x = read_csv(dir + "/state.csv"), y = read_csv(dir + "/measured.csv");
  ASSERT_EQ(x.size(), 5001u);
  ASSERT_EQ(y.size(), 5001u);
  const double std_of[4] = {0.01, 0.002, 0.05, 0.1};
  for (int group = 0; group < 4; ++group) {
    double sum = 0, sum2 = 0;
    long n = 0;
    for (size_t i = 3; i < y.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const int col = 1 + 3 * group + c;
        const double e = y[i][col] - x[i - 3][col];  // Against the state three samples before.
        sum += e;
        sum2 += e * e;
        ++n;
      }
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_NEAR(sd, std_of[group], 0.04 * std_of[group]) << "group " << group;
    EXPECT_NEAR(mean, 0, 4 * std_of[group] / std::sqrt(double(n))) << "group " << group;
  }
  // Before three periods have passed the controller sees the first state (plus its noise).
  const Sensors sensors(scene.sensors);
  for (int c = 0; c < 12; ++c) EXPECT_NEAR(y[2][1 + c], x[0][1 + c] + sensors.noise(0)(c), 1e-12);
  std::filesystem::remove_all(dir);
}

CompareResult compare(const Scene& scene, const std::string& mode, const ModelErrors& errors = {}) {
  const ControllerPlugin plugin(resolve_plugin(scene.controller.plugin, HB_BUILD_DIR));
  return compare_flight(scene, plugin, mode, 1e-9, errors);
}

// If this fails, Simbody and the hand-derived model disagree with every effect on: the windy scene
// (lag, both drags, wind with gusts, noise, delay) must agree to 1e-9 m and rad in both modes.
TEST(EffectsCompare, WindyAgreesInBothModes) {
  const Scene scene = load_scene(kScenes + "windy.yaml");
  for (const char* mode : {"replay", "closed-loop"}) {
    const CompareResult c = compare(scene, mode);
    EXPECT_TRUE(c.passed()) << mode << ": " << c.message;
    EXPECT_EQ(c.rows.size(), 1001u);
    EXPECT_LT(c.max_error[kPositionError], 1e-9) << mode;
    EXPECT_LT(c.max_error[kAttitudeError], 1e-9) << mode;
  }
}

struct EffectMutation {
  const char* name;
  bool ModelErrors::*flag;
  const char* mode;
};

class MutatedEffect : public testing::TestWithParam<EffectMutation> {};

// If this fails, the comparator would not notice this mistake in the reference's realism terms.
TEST_P(MutatedEffect, FailsOnWindy) {
  const EffectMutation& m = GetParam();
  ModelErrors e;
  e.*m.flag = true;
  Scene scene = load_scene(kScenes + "windy.yaml");
  scene.simulation.duration = 3;  // Enough for every mistake to show; the full 10 s is checked above.
  const CompareResult c = compare(scene, m.mode, e);
  EXPECT_FALSE(c.passed()) << m.name;
  EXPECT_GT(c.max_error[kPositionError], 1e-6) << m.name;
}

INSTANTIATE_TEST_SUITE_P(
    Mutations, MutatedEffect,
    testing::Values(EffectMutation{"lag_tau_doubled", &ModelErrors::lag_tau_doubled, "replay"},
                    EffectMutation{"rotor_drag_no_rotation", &ModelErrors::rotor_drag_no_rotation, "replay"},
                    EffectMutation{"body_drag_linear", &ModelErrors::body_drag_linear, "replay"},
                    EffectMutation{"wind_sign", &ModelErrors::wind_sign, "replay"},
                    EffectMutation{"sensor_noise_reseeded", &ModelErrors::sensor_noise_reseeded,
                                   "closed-loop"}),
    [](const testing::TestParamInfo<EffectMutation>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace hummingbird
