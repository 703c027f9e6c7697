// The sweep module: grid order, counter-based random values, setting scene keys (theta_deg on a
// radian base), the plant error leaving the nominal vehicle alone, and the success criterion; the
// target (flight/target.h), the verdicts and the ground.
#include "sweep/sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/euler_ode.h"
#include "flight/flight.h"
#include "flight/target.h"
#include "host/plugin_host.h"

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
    Sample s{0.0, State12::Zero(), Eigen::Matrix3d::Identity(), {}, Eigen::Vector4d::Zero(), State12::Zero(), {}};
    s.input.u_desired = s.input.s_desired = s.input.s = s.input.u = Eigen::Vector4d::Zero();
    s.t = i * 0.1;
    s.x = State12::Zero();
    s.x(kO) = i < 50 ? 1.0 : 0.001;  // Inside 1 cm from t = 5 on.
    s.x(kTheta + 1) = i < 30 ? 0.5 : 0.0;
    s.input.sigma = Eigen::Vector4d::Constant(i == 10 ? 900 : 500);
    r.trajectory.push_back(s);
  }
  SuccessCriterion c{0.01, 0.01, 8.0};
  FlightMetrics m = flight_metrics(r, c, 9.81);
  EXPECT_TRUE(m.success);
  EXPECT_DOUBLE_EQ(m.settle_time, 5.0);
  EXPECT_DOUBLE_EQ(m.final_position_error, 0.001);
  EXPECT_DOUBLE_EQ(m.max_tilt, 0.5);
  EXPECT_EQ(m.peak_sigma, 900);
  c.by = 4.0;  // Still outside at t = 4.9.
  EXPECT_FALSE(flight_metrics(r, c, 9.81).success);
  RunResult moved = r;  // The reference at each sample is the target: here 1 mm along o1.
  for (Sample& s : moved.trajectory) s.ref.o = Eigen::Vector3d(0.001, 0, 0);
  EXPECT_EQ(flight_metrics(moved, {0.01, 0.01, 8}, 9.81).final_position_error, 0);
  r.outcome = Outcome::kDiverged;  // A flight that did not complete never succeeds.
  m = flight_metrics(r, {0.01, 0.01, 8}, 9.81);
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

// ---------------------------------------------------------------------------------------------------
// One spelling, one meaning.

// The sweep file's InputError for `text` (base scene sweep_base.yaml), or "" when it is accepted.
std::string refusal(const std::string& text, InputError* out = nullptr) {
  write_file("sweep_base.yaml", "name: base\ninitial_state: {theta_deg: [1, 2, 3]}\n");
  try {
    load_sweep(write_file("canon.yaml", "scene: sweep_base.yaml\n" + text));
  } catch (const InputError& e) {
    if (out) *out = e;
    return e.what();
  }
  return "";
}
bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// If this fails, two spellings of one scene value could be two axes, and results.csv would show
// values that were never flown (the later axis wins).
TEST(SweepKeys, TwoSpellingsOfOneValueAreOneAxis) {
  const char* pairs[][2] = {{"initial_state.theta_deg[0]", "initial_state.theta[0]"},
                            {"initial_state.theta[2]", "initial_state.theta_deg[02]"},
                            {"initial_state.o[0]", "initial_state.o[00]"},
                            {"initial_state.w[001]", "initial_state.w[1]"},
                            {"vehicle.mass", "vehicle.mass"},
                            {"plant.vehicle.mass", "plant.vehicle.mass_scale"},
                            {"plant.vehicle.kF_scale", "plant.vehicle.kF"},
                            {"plant.vehicle.kM", "plant.vehicle.kM_scale"},
                            {"controller.config.o_des[1]", "controller.config.o_des[0001]"}};
  for (const auto& p : pairs) {
    InputError e("", "", 0, 0, "");
    const std::string why = refusal(std::string("vary:\n  - key: ") + p[0] +
                                        "\n    grid: {from: 1, to: 1.1, count: 2}\n  - key: " + p[1] +
                                        "\n    grid: {from: 1, to: 1.1, count: 2}\n",
                                    &e);
    EXPECT_TRUE(has(why, "sets the same scene value as '" + std::string(p[0]) + "' (vary[0], line 3)"))
        << p[0] << " / " << p[1] << ": " << why;
    EXPECT_TRUE(has(why, "'" + std::string(p[1]) + "'")) << why;
    EXPECT_EQ(e.line(), 5) << why;
    EXPECT_EQ(e.key(), "vary[1].key") << why;
  }
  EXPECT_EQ(canonical_key("initial_state.theta_deg[02]"), "initial_state.theta[2]");
  EXPECT_EQ(canonical_key("initial_state.o[000]"), "initial_state.o[0]");
  EXPECT_EQ(canonical_key("plant.vehicle.kF_scale"), "plant.vehicle.kF");
  EXPECT_EQ(canonical_key("vehicle.kF"), "vehicle.kF");  // The nominal value is another value.
  // One axis inside another's value: refused too.
  EXPECT_TRUE(has(refusal("vary:\n  - key: controller.config.a\n    grid: {from: 1, to: 2, count: 2}\n"
                          "  - key: controller.config.a.b\n    grid: {from: 1, to: 2, count: 2}\n"),
                  "set parts of one scene value"));
  // Distinct values stay distinct: the nominal and the plant mass, two theta elements.
  EXPECT_EQ(refusal("vary:\n  - key: vehicle.mass\n    grid: {from: 0.5, to: 0.6, count: 2}\n"
                    "  - key: plant.vehicle.mass\n    grid: {from: 0.5, to: 0.6, count: 2}\n"),
            "");
}

// If this fails, an axis in degrees beside one in radians (or a degree base under a radian axis)
// flies a value an ulp away from the one results.csv shows.
TEST(SweepKeys, MixedThetaUnitsFlyExactlyTheValuesShown) {
  write_file("theta_base.yaml", "name: base\ninitial_state: {theta_deg: [1, 2, 3]}\n");
  const Sweep s =
      load_sweep(write_file("theta_mix.yaml",
                            "scene: theta_base.yaml\nvary:\n"
                            "  - {key: \"initial_state.theta[0]\", grid: {from: 0.1, to: 0.3, count: 3}}\n"
                            "  - {key: \"initial_state.theta_deg[2]\", grid: {from: 7, to: 9, count: 3}}\n"));
  for (long i = 0; i < s.flights(); ++i) {
    const FlightScenes f = make_flight(s, i);
    EXPECT_EQ(f.nominal.x0(kTheta), f.values[0]) << i;
    EXPECT_EQ(f.nominal.x0(kTheta + 1), 2 * (M_PI / 180))
        << i;  // The base's degrees, as the scene reads them.
    EXPECT_EQ(f.nominal.x0(kTheta + 2), f.values[1] * (M_PI / 180)) << i;
  }
}

// If this fails, grid values are not the decimals the grid means (0.019999999999999997 for 0.02),
// so filtering results.csv on 0.02 finds nothing; or a wide grid overflows to inf.
TEST(SweepGrid, ValuesAreTheShortestDecimalsTheGridMeans) {
  struct Case {
    double from, to;
    long count, k;
    const char* want;
  };
  for (const Case& c :
       {Case{0, 0.12, 7, 1, "0.02"}, Case{0, 0.12, 7, 3, "0.06"}, Case{0.3, 0.8, 11, 1, "0.35"},
        Case{0.3, 0.8, 11, 7, "0.65"}, Case{0.7, 1.3, 13, 1, "0.75"}, Case{0.7, 1.3, 13, 11, "1.25"},
        Case{0, 1, 11, 3, "0.3"}, Case{0, 1, 11, 7, "0.7"}, Case{-0.3, 0.3, 7, 1, "-0.2"},
        Case{1e-5, 2e-5, 11, 3, "1.3e-05"}, Case{-80, 80, 33, 1, "-75"}, Case{-1e308, 1e308, 3, 1, "0"},
        Case{-1e308, 1e308, 5, 1, "-5e307"}, Case{-1.7976931348623157e308, 1.7976931348623157e308, 3, 1, "0"},
        Case{0, 1, 3, 1, "0.5"}, Case{0.1, 0.1, 4, 2, "0.1"}})
    EXPECT_EQ(grid_value(c.from, c.to, c.count, c.k), std::strtod(c.want, nullptr))
        << c.from << " " << c.to << " " << c.count << " " << c.k << ": "
        << shortest(grid_value(c.from, c.to, c.count, c.k));
  const double big = 1.7976931348623157e308, v = grid_value(-big, big, 5, 3);
  EXPECT_LE(std::abs(v - big / 2), 2 * (big / 2 - std::nextafter(big / 2, 0.0))) << shortest(v);
  // The ends are the file's numbers exactly, and every value of a full-range grid is finite.
  EXPECT_EQ(grid_value(0.1, 0.7, 3, 0), 0.1);
  EXPECT_EQ(grid_value(0.1, 0.7, 3, 2), 0.7);
  for (long k = 0; k < 1001; ++k)
    EXPECT_TRUE(std::isfinite(grid_value(-1.7976931348623157e308, 1.7976931348623157e308, 1001, k)));
  // Within an ulp of the exact value, never further.
  for (long k = 0; k < 97; ++k) {
    const double exact = 0.001 + k * (0.5 - 0.001) / 96, v = grid_value(0.001, 0.5, 97, k);
    EXPECT_LE(std::abs(v - exact), 2 * (std::nextafter(exact, 1.0) - exact)) << k;
  }
  // A random axis as wide as a double is finite too.
  SweepAxis u;
  u.kind = SweepAxis::Kind::kUniform;
  u.a = -1e308;
  u.b = 1e308;
  for (int i = 0; i < 100; ++i) EXPECT_TRUE(std::isfinite(random_value(u, 3, i, 0))) << i;
}

// If this fails, a grid or number the sweep cannot mean is accepted: count 1 ignoring its `to`, a seed
// rounded to another, a number a double cannot hold read as inf, 0 or the largest double.
TEST(SweepNumbers, RefusedNamingTheKey) {
  const std::string axis = "vary:\n  - key: controller.config.k\n";
  struct Case {
    std::string text, key, why;
  };
  for (const Case& c : {
           Case{axis + "    grid: {from: 1, to: 2, count: 1}\n", "vary[0].grid.to",
                "count 1 flies from alone"},
           Case{axis + "    grid: {from: 0.5, to: 0.50001, count: 1}\n", "vary[0].grid.to",
                "differs from from"},
           Case{axis + "    grid: {from: 1e309, to: 2, count: 2}\n", "vary[0].grid.from",
                "outside what a double can hold"},
           Case{axis + "    grid: {from: 1, to: -2e400, count: 2}\n", "vary[0].grid.to",
                "outside what a double can hold"},
           Case{axis + "    grid: {from: 1e-400, to: 2, count: 2}\n", "vary[0].grid.from",
                "too small for a double"},
           Case{axis + "    grid: {from: 0, to: 1, count: 2.5}\n", "vary[0].grid.count",
                "whole number from 1 to 100000"},
           Case{axis + "    grid: {from: 0, to: 1, count: 100001}\n", "vary[0].grid.count",
                "whole number from 1 to 100000"},
           Case{axis + "    uniform: [-1e309, 1]\nseed: 1\nsamples: 2\n", "vary[0].uniform[0]",
                "outside what a double"},
           Case{axis + "    normal: {mean: 0, std: 1e308}\nseed: 1\nsamples: 2\n", "vary[0].normal.std",
                "beyond what a double"},
           Case{axis + "    uniform: [0, 1]\nseed: 9007199254740993\nsamples: 2\n", "seed",
                "from 0 to 9007199254740992"},
           Case{axis + "    uniform: [0, 1]\nseed: 9007199254740992.5\nsamples: 2\n", "seed", "whole number"},
           Case{axis + "    uniform: [0, 1]\nseed: 18446744073709551617\nsamples: 2\n", "seed",
                "whole number"},
           Case{axis + "    uniform: [0, 1]\nseed: -1\nsamples: 2\n", "seed", "whole number"},
           Case{axis + "    uniform: [0, 1]\nseed: 0x10\nsamples: 2\n", "seed", "whole number"},
           Case{axis + "    uniform: [0, 1]\nseed: 1\nsamples: 1000001\n", "samples", "from 1 to 1000000"},
       }) {
    InputError e("", "", 0, 0, "");
    const std::string why = refusal(c.text, &e);
    EXPECT_EQ(e.key(), c.key) << c.text << why;
    EXPECT_TRUE(has(why, c.why)) << c.text << why;
    EXPECT_GT(e.line(), 0) << why;
  }
  // The largest seed and whole numbers written as decimals are read exactly.
  write_file("sweep_base.yaml", "name: base\n");
  const auto seed_of = [&](const std::string& text) {
    return load_sweep(write_file("seed.yaml", "scene: sweep_base.yaml\n" + axis +
                                                  "    uniform: [0, 1]\nseed: " + text + "\nsamples: 2\n"))
        .seed;
  };
  EXPECT_EQ(seed_of("9007199254740992"), 9007199254740992ULL);
  EXPECT_EQ(seed_of("9007199254740991"), 9007199254740991ULL);
  EXPECT_EQ(seed_of("1e3"), 1000u);
  EXPECT_EQ(seed_of("25.0"), 25u);
  EXPECT_EQ(seed_of("+7"), 7u);
  // count 1 with to = from is one point.
  EXPECT_EQ(refusal(axis + "    grid: {from: 0.5, to: 0.5, count: 1}\n"), "");
}

// If this fails, sweep.json records a plant block value that an axis overrode, so it says the plant
// flew what it did not.
TEST(SweepKeys, AxesOverridingThePlantBlockAreNamed) {
  const Sweep s = grid_sweep(
      "  - key: plant.vehicle.mass\n    grid: {from: 0.4, to: 0.6, count: 2}\n"
      "  - key: plant.vehicle.inertia[0]\n    grid: {from: 0.004, to: 0.005, count: 2}\n"
      "plant:\n  vehicle: {mass_scale: 2, kF: 2.0e-5, inertia: [0.0036, 0.0037, 0.007]}\n");
  EXPECT_EQ(s.axes_overriding("mass_scale"), std::vector<std::string>{"plant.vehicle.mass"});
  EXPECT_EQ(s.axes_overriding("inertia"), std::vector<std::string>{"plant.vehicle.inertia[0]"});
  EXPECT_TRUE(s.axes_overriding("kF").empty());
  // What is flown is the axis's value (the block's mass_scale 2 is not applied on top).
  const FlightScenes f = make_flight(s, 0);
  EXPECT_EQ(f.plant.vehicle.m, f.values[2]);
  EXPECT_EQ(f.plant.vehicle.J(0, 0), f.values[3]);
}

// If this fails, a section that does nothing without another (wind without aero drag, a gust or
// sensor seed without noise) is accepted silently.
TEST(SceneWarnings, SectionsWithoutEffectNameBoth) {
  struct Case {
    const char* yaml;
    const char* want;  // "" = no warning.
  };
  for (const Case& c :
       {Case{"wind: {velocity: [2, 0, 0]}\n", "t.yaml:2: wind: has no effect without aero:"},
        Case{"wind: {gusts: {std: [1, 0, 0]}}\n", "wind: has no effect without aero:"},
        Case{"aero: {rotor_drag: 0}\nwind: {velocity: [0, 1, 0]}\n",
             "t.yaml:3: wind: has no effect: aero: gives no drag"},
        Case{"aero: {body_drag: [0.01, 0, 0]}\nwind: {velocity: [2, 0, 0]}\n", ""},
        Case{"aero: {rotor_drag: 0.001}\nwind: {gusts: {seed: 4}}\n",
             "wind.gusts.seed: has no effect without wind.gusts.std"},
        Case{"sensors: {seed: 3}\n", "sensors.seed: has no effect without sensors.noise_std"},
        Case{"sensors: {seed: 3, noise_std: {o: 0.01}}\n", ""}, Case{"wind: {velocity: [0, 0, 0]}\n", ""}}) {
    const Scene s = parse_scene(std::string("name: x\n") + c.yaml, "t.yaml");
    if (std::string(c.want).empty()) {
      EXPECT_TRUE(s.warnings.empty()) << c.yaml << s.warnings[0];
    } else {
      ASSERT_EQ(s.warnings.size(), 1u) << c.yaml;
      EXPECT_TRUE(has(s.warnings[0], c.want)) << s.warnings[0];
    }
  }
  // A sweep axis of wind on a base without aero: one warning naming the axis and aero.
  write_file("calm_base.yaml", "name: base\nwind: {velocity: [0, 0, 0]}\n");
  const Sweep s = load_sweep(write_file(
      "calm.yaml",
      "scene: calm_base.yaml\nvary:\n  - {key: \"wind.velocity[0]\", grid: {from: 0, to: 4, count: 3}}\n"));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(has(s.warnings[0], "calm.yaml:3: vary[0].key: wind.velocity[0] has no effect without aero:"))
      << s.warnings[0];
}

// If this fails, a sweep's relative scene is not found beside the installed scenes when it is not
// beside the sweep file (as `run` finds scenes/hover.yaml from any folder).
TEST(SweepKeys, SceneFallsBackToTheInstalledCopy) {
  const std::string root = ::testing::TempDir() + "installed_share";
  std::filesystem::create_directories(root + "/scenes");
  std::ofstream(root + "/scenes/fallback.yaml") << "name: fallback\n";
  const std::string sweep = write_file(
      "elsewhere.yaml",
      "scene: scenes/fallback.yaml\nvary:\n  - {key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: 2}}\n");
  EXPECT_THROW(load_sweep(sweep), InputError);  // Without the fallback: not found.
  const Sweep s = load_sweep(sweep, root);
  EXPECT_EQ(s.scene_path, root + "/scenes/fallback.yaml");
  EXPECT_EQ(s.base.name, "fallback");
  EXPECT_FALSE(s.scene_installed.empty());
}

// A trajectory of samples dt apart whose state at sample i is x(i).
template <class F>
RunResult synthetic(int samples, double dt, F x) {
  RunResult r;
  for (int i = 0; i < samples; ++i) {
    Sample s{i * dt, x(i), Eigen::Matrix3d::Identity(), {}, Eigen::Vector4d::Zero(), State12::Zero(), {}};
    s.input.u_desired = s.input.s_desired = s.input.s = s.input.u = s.input.sigma = Eigen::Vector4d::Zero();
    r.trajectory.push_back(s);
  }
  return r;
}

// If this fails, run, sweeps and frames could disagree about where a flight should end: the target
// is the scene's reference (hover at the origin with yaw 0 without one), and a scene's deprecated
// controller.config.o_des / yaw is read into it.
TEST(Target, FromTheScenesReference) {
  Scene scene = parse_scene("name: t\n", "t.yaml");
  Target t = flight_target(scene);
  EXPECT_EQ(t.o, Eigen::Vector3d::Zero());
  EXPECT_EQ(t.yaw, 0);
  scene.reference.center = Eigen::Vector3d(1, -2, -3);
  scene.reference.yaw = 0.5;
  t = flight_target(scene);
  EXPECT_EQ(t.o, Eigen::Vector3d(1, -2, -3));
  EXPECT_EQ(t.yaw, 0.5);
  scene = parse_scene("name: t\ncontroller: {plugin: lqr_hover, config: {o_des: [1, -2, -3], yaw: 0.5}}\n",
                      "t.yaml");
  t = flight_target(scene);
  EXPECT_EQ(t.o, Eigen::Vector3d(1, -2, -3));
  EXPECT_EQ(t.yaw, 0.5);
}

// If this fails, a vehicle exactly on a moving reference would be judged off target: where the
// reference accelerates, the target attitude is the tilted one that flies it (b3 along g e3 - a).
TEST(Target, AcceleratingReferenceTiltsTheTarget) {
  FlatOutputs turn;
  turn.a = Eigen::Vector3d(-9.81, 0, 0);  // 1 g towards -x: tilted 45 degrees, pitched up.
  const Target t = target_at(turn, 9.81);
  State12 x = State12::Zero();
  EXPECT_NEAR(attitude_error(x, t), M_PI / 4, 1e-12);  // Level is 45 degrees off.
  x(kTheta + 1) = M_PI / 4;                           // Pitched by 45 degrees about y.
  EXPECT_NEAR(attitude_error(x, t), 0, 1e-12);
  EXPECT_NEAR(attitude_error(x, target_at(FlatOutputs{}, 9.81)), M_PI / 4, 1e-12);
}

TEST(Target, AttitudeErrorIsTheRotationAngle) {
  const auto at_yaw = [](double yaw) {
    FlatOutputs level;
    level.yaw = yaw;
    return target_at(level, 9.81);
  };
  Target t = at_yaw(0);
  State12 x = State12::Zero();
  x(kTheta) = 2 * M_PI - 0.001;
  EXPECT_NEAR(attitude_error(x, t), 0.001, 1e-12);
  t = at_yaw(0.3);
  x(kTheta) = 0.3;
  EXPECT_NEAR(attitude_error(x, t), 0, 1e-15);
  x(kTheta + 2) = 0.2;  // Rolled 0.2 rad about x at the target's yaw.
  EXPECT_NEAR(attitude_error(x, t), 0.2, 1e-14);
  t = at_yaw(0);
  x << 0, 0, 0, M_PI, 0, M_PI, 0, 0, 0, 0, 0, 0;  // yaw pi and roll pi: a pitch of pi, upside down.
  EXPECT_NEAR(attitude_error(x, t), M_PI, 1e-12);
  // Against an independent formula: acos((trace(R_des^T R) - 1) / 2), away from 0 and pi.
  for (const Eigen::Vector3d& th : {Eigen::Vector3d(0.4, -0.3, 1.1), Eigen::Vector3d(-2.5, 0.7, 0.2)}) {
    x.segment<3>(kTheta) = th;
    t = at_yaw(-0.8);
    const Eigen::Matrix3d Rrel = R_ZYX(t.yaw, 0.0, 0.0).transpose() * R_ZYX(th(0), th(1), th(2));
    EXPECT_NEAR(attitude_error(x, t), std::acos((Rrel.trace() - 1) / 2), 1e-12);
  }
  x(kTheta + 1) = std::nan("");
  EXPECT_TRUE(std::isnan(attitude_error(x, t)));
  EXPECT_FALSE(within(x, t, {1e9, 1e9}));
}

// If this fails, settling is measured against something else than the target: a flight that fell
// 430 m and lies still at its last sample would "settle" there (the old settle_time_1cm).
TEST(Target, ACrashNeverSettles) {
  const RunResult fell = synthetic(1001, 0.01, [](int i) {
    State12 x = State12::Zero();
    x(kO + 2) = 0.5 * 9.81 * (i * 0.01) * (i * 0.01);
    x(kW) = -180;
    return x;
  });
  Scene scene = parse_scene("name: t\n", "t.yaml");
  TargetReport r = target_report(scene, fell);
  EXPECT_FALSE(r.reached);
  EXPECT_FALSE(r.settle_time);
  EXPECT_NEAR(*r.final_position_error, 490.5, 1e-9);
  // Arriving at t = 4 and staying: settles at 4, reached.
  const RunResult arrived = synthetic(1001, 0.01, [](int i) {
    State12 x = State12::Zero();
    x(kO) = i < 400 ? 1.0 : 0.009;
    x(kTheta + 2) = i < 300 ? 0.5 : 0.0099;
    return x;
  });
  r = target_report(scene, arrived);
  EXPECT_TRUE(r.reached);
  EXPECT_DOUBLE_EQ(*r.settle_time, 4.0);
  EXPECT_NEAR(*r.final_attitude_error, 0.0099, 1e-15);
  // The same samples from a flight that stopped early: it has no end to stay at.
  RunResult stopped = arrived;
  stopped.outcome = Outcome::kControllerError;
  EXPECT_FALSE(target_report(scene, stopped).reached);
  // Outside at the very last sample only: never settled.
  RunResult left = arrived;
  left.trajectory.back().x(kO + 1) = 0.02;
  EXPECT_FALSE(target_report(scene, left).settle_time);
  // The target moved by the reference: the same flight is now far from it.
  RunResult moved = arrived;
  for (Sample& s : moved.trajectory) s.ref.o = Eigen::Vector3d(0, 0, -1);
  r = target_report(scene, moved);
  EXPECT_FALSE(r.reached);
  EXPECT_NEAR(*r.final_position_error, std::hypot(0.009, 1.0), 1e-12);
  EXPECT_FALSE(target_report(scene, RunResult{}).final_position_error);
}

// If this fails, a flight that ended a long way off is drawn and counted like a near miss, or a
// crash, divergence or error is counted as something else.
TEST(Verdict, EachStatusAndDistance) {
  const SuccessCriterion c{0.01, 0.02, 5};
  FlightMetrics m;
  m.success = true;
  EXPECT_STREQ(flight_verdict("completed", m, c), "success");
  m.success = false;
  m.final_position_error = 0.1;  // Exactly 10x: still near.
  m.final_angle_error = 0.2;
  EXPECT_STREQ(flight_verdict("completed", m, c), "near_miss");
  m.final_position_error = 0.1000001;
  EXPECT_STREQ(flight_verdict("completed", m, c), "far");
  m.final_position_error = 0.05;
  m.final_angle_error = 0.21;
  EXPECT_STREQ(flight_verdict("completed", m, c), "far");
  m.final_angle_error = std::nan("");
  EXPECT_STREQ(flight_verdict("completed", m, c), "far");
  m.final_position_error = 130;  // A tumble 130 m away.
  m.final_angle_error = 0;
  EXPECT_STREQ(flight_verdict("completed", m, c), "far");
  m.success = true;  // The status decides first.
  EXPECT_STREQ(flight_verdict("crashed", m, c), "crashed");
  EXPECT_STREQ(flight_verdict("diverged", m, c), "diverged");
  for (const char* s : {"controller_error", "rejected", "output_error"})
    EXPECT_STREQ(flight_verdict(s, m, c), "error");
  EXPECT_EQ(kVerdicts.size(), 6u);
}

// If this fails, results.csv's final_angle_error is not the rotation angle summary.json reports, or
// the criterion judges the Euler angles (a yaw of 2 pi - 0.005 would never succeed).
TEST(Verdict, CriterionOnTheRotationAngle) {
  const RunResult r = synthetic(101, 0.1, [](int i) {
    State12 x = State12::Zero();
    x(kTheta) = 2 * M_PI - 0.005;
    return x;
  });
  const FlightMetrics m = flight_metrics(r, {0.01, 0.01, 5}, 9.81);
  EXPECT_TRUE(m.success);
  EXPECT_NEAR(m.final_angle_error, 0.005, 1e-12);
  EXPECT_DOUBLE_EQ(m.settle_time, 0);
}

// If this fails, the ground check misses a rotor that touches it while the hub is above, names the
// wrong point, reports the wrong speed, or fires with the ground off or exactly at the ground.
TEST(Ground, HubOrRotorCentreBelowIt) {
  Scene scene = parse_scene("name: g\nground: {height: 0.5}\n", "g.yaml");
  ASSERT_TRUE(scene.ground.on);
  State12 x = State12::Zero();
  x(kO + 2) = 0.5;  // On the ground: not below it.
  EXPECT_EQ(ground_crash(scene, 1, x, Eigen::Matrix3d::Identity()), "");
  x(kO + 2) = 0.52;
  x(kV + 2) = 3;
  x(kV) = 4;
  EXPECT_EQ(
      ground_crash(scene, 1.25, x, Eigen::Matrix3d::Identity()),
      "crashed at t = 1.25 s: the hub centre is 0.02 m below the ground (ground.height = 0.5 m, z down), "
      "impact speed 5 m/s");
  // Pitched nose down so that rotor 1 (on +x of frame 1) dips below while the hub stays above:
  // Ry(theta2) takes +x of frame 1 to (cos theta2, 0, -sin theta2), so theta2 < 0 points it down (+z).
  x = State12::Zero();
  x(kO + 2) = 0.45;
  const double pitch = -0.5;
  x(kW + 1) = -2;  // Pitching on: rotor 1 moves at |w2| arm.
  const Eigen::Matrix3d R = R_ZYX(0.0, pitch, 0.0);
  const double arm = scene.vehicle.rotors[0].position.x();
  ASSERT_GT(arm, 0);
  const std::string m = ground_crash(scene, 2, x, R);
  EXPECT_NE(m.find("the centre of rotor 1 is"), std::string::npos) << m;
  char speed[64];
  std::snprintf(speed, sizeof speed, "impact speed %g m/s", 2 * arm);
  EXPECT_NE(m.find(speed), std::string::npos) << m;
  std::snprintf(speed, sizeof speed, "is %g m below", 0.45 + arm * std::sin(-pitch) - 0.5);
  EXPECT_NE(m.find(speed), std::string::npos) << m;
  scene.ground.on = false;
  EXPECT_EQ(ground_crash(scene, 2, x, R), "");
}

// If this fails, a flight through the ground goes on (or stops without saying when and how fast):
// zero thrust from o3 = 0 onto the ground at 1 m must end at the first sample past t = sqrt(2 / g).
TEST(Ground, AFallEndsAsCrashed) {
  const Scene scene = parse_scene(
      "name: fall\nground: {height: 1}\ncontroller: {plugin: hover_feedforward, config: {ubar: [0, 0, 0, "
      "0]}}\n"
      "simulation: {duration: 2, dt: 0.01}\n",
      "fall.yaml");
  const ControllerPlugin plugin(resolve_plugin("hover_feedforward", HB_BUILD_DIR));
  auto c = plugin.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt);
  const RunResult r = simulate(scene, *c);
  ASSERT_EQ(r.outcome, Outcome::kCrashed) << r.message;
  EXPECT_STREQ(to_string(r.outcome), "crashed");
  const double g = scene.vehicle.g, t_hit = std::sqrt(2 / g);
  const double t_end = std::ceil(t_hit / 0.01) * 0.01;
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_NEAR(r.trajectory.back().t, t_end - 0.01, 1e-9);  // The last sample above the ground.
  char want[64];
  std::snprintf(want, sizeof want, "crashed at t = %g s", t_end);
  EXPECT_NE(r.message.find(want), std::string::npos) << r.message;
  const size_t at = r.message.find("impact speed ");
  ASSERT_NE(at, std::string::npos) << r.message;
  EXPECT_NEAR(std::strtod(r.message.c_str() + at + 13, nullptr), g * t_end, 1e-4) << r.message;
}

}  // namespace
}  // namespace hummingbird
