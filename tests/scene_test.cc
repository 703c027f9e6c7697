// Scene files: the shipped scenes load, and every kind of bad input is refused with the file, the
// key, the line and what was expected.
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace hummingbird {
namespace {

// If this fails, the homework scene no longer reads as homework problem 4.
TEST(Scene, HoverSceneIsHomeworkProblem4) {
  const Scene s = load_scene(std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml");
  EXPECT_EQ(s.name, "hover");
  EXPECT_DOUBLE_EQ(s.vehicle.kF, 1e-5);
  EXPECT_DOUBLE_EQ(s.vehicle.kM, 1e-7);
  EXPECT_DOUBLE_EQ(s.vehicle.sigma_max, 1000);
  EXPECT_NEAR(s.x0(kTheta), -M_PI / 4, 1e-14);
  EXPECT_NEAR(s.x0(kTheta + 1), M_PI / 6, 1e-14);
  EXPECT_NEAR(s.x0(kTheta + 2), M_PI / 12, 1e-14);
  EXPECT_EQ(s.simulation.samples(), 1001);
  EXPECT_EQ(s.controller.plugin, "lqr_hover");
}

// If this fails, theta_deg is not converted to radians.
TEST(Scene, ThetaInDegrees) {
  const Scene s = parse_scene("initial_state: {theta_deg: [-45, 30, 15]}", "t.yaml");
  EXPECT_NEAR(s.x0(kTheta + 1), M_PI / 6, 1e-15);
}

struct BadCase {
  const char* yaml;
  const char* key;       // Must appear in the message.
  int line;              // 1-based, 0 when the message has no line.
  const char* expected;  // A phrase of the explanation.
};

class BadScene : public testing::TestWithParam<BadCase> {};

// If this fails, a bad scene is accepted or its message does not name key, line and expectation.
TEST_P(BadScene, IsRefusedWithKeyLineAndExpectation) {
  const BadCase& c = GetParam();
  try {
    parse_scene(c.yaml, "bad.yaml");
    FAIL() << "accepted:\n" << c.yaml;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.yaml", 0), 0u) << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << msg;
    EXPECT_EQ(e.line(), c.line) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScene,
    testing::Values(
        BadCase{"vehicle:\n  mass: [1, 2\n", "", 3, "YAML syntax error"},
        BadCase{"vehicle:\n  mas: 1\n", "vehicle.mas", 2, "did you mean 'mass'"},
        BadCase{"vehicle: {mass: -1}\n", "vehicle.mass", 1, "positive"},
        BadCase{"vehicle:\n  mass: .nan\n", "vehicle.mass", 2, "finite"},
        BadCase{"vehicle:\n  mass: heavy\n", "vehicle.mass", 2, "finite number"},
        BadCase{"vehicle:\n  kF: 0\n", "vehicle.kF", 2, "positive"},
        BadCase{"vehicle:\n  kM: -1e-7\n", "vehicle.kM", 2, "positive"},
        BadCase{"vehicle:\n  sigma_max: 0\n", "vehicle.sigma_max", 2, "positive"},
        BadCase{"vehicle:\n  inertia: [1, 2]\n", "vehicle.inertia", 2, "diagonal"},
        BadCase{"vehicle:\n  inertia: [1, -2, 3]\n", "vehicle.inertia", 2, "positive-definite"},
        BadCase{"vehicle:\n  inertia: [[1, 0, 0], [0, 1, 2], [0, 2, 1]]\n", "vehicle.inertia", 2,
                "positive-definite"},
        BadCase{"vehicle:\n  inertia: [2e-3, 5e-3, 9e-3]\n", "vehicle.inertia", 2, "triangle inequality"},
        BadCase{"vehicle:\n  rotors:\n    - {position: [0.5, 0, 0], axis: [0, 0, -1], spin: ccw}\n",
                "vehicle.rotors", 3, "exactly 4 rotors"},
        BadCase{"vehicle:\n  rotors:\n"
                "    - {position: [0.5, 0, 0], axis: [0, 0, 0], spin: ccw}\n"
                "    - {position: [0, 0.5, 0], axis: [0, 0, -1], spin: cw}\n"
                "    - {position: [-0.5, 0, 0], axis: [0, 0, -1], spin: ccw}\n"
                "    - {position: [0, -0.5, 0], axis: [0, 0, -1], spin: cw}\n",
                "vehicle.rotors[0].axis", 3, "non-zero"},
        BadCase{"vehicle:\n  rotors:\n"
                "    - {position: [0.5, 0, 0], axis: [0, 0, -1], spin: ccw}\n"
                "    - {position: [0, 0.5, 0], axis: [0, 0, -1], spin: ccw}\n"
                "    - {position: [-0.5, 0, 0], axis: [0, 0, -1], spin: ccw}\n"
                "    - {position: [0, -0.5, 0], axis: [0, 0, -1], spin: ccw}\n",
                "vehicle.rotors", 3, "singular"},
        BadCase{"vehicle:\n  rotors:\n"
                "    - {position: [0.5, 0, 0], axis: [0, 0, -1], spin: left}\n"
                "    - {position: [0, 0.5, 0], axis: [0, 0, -1], spin: cw}\n"
                "    - {position: [-0.5, 0, 0], axis: [0, 0, -1], spin: ccw}\n"
                "    - {position: [0, -0.5, 0], axis: [0, 0, -1], spin: cw}\n",
                "vehicle.rotors[0].spin", 3, "one of ccw, cw"},
        BadCase{"vehicle:\n  mass: 50\n", "vehicle", 2, "cannot hover"},
        BadCase{"initial_state:\n  o: [1, 2]\n", "initial_state.o", 2, "list of 3 numbers"},
        BadCase{"initial_state:\n  theta: [0, 1.5707963267948966, 0]\n", "initial_state.theta", 2,
                "singularity"},
        BadCase{"simulation:\n  dt: 0\n", "simulation.dt", 2, "positive"},
        BadCase{"simulation:\n  duration: -5\n", "simulation.duration", 2, "positive"},
        BadCase{"simulation:\n  duration: .inf\n", "simulation.duration", 2, "finite"},
        BadCase{"simulation:\n  duration: 1\n  dt: 0.3\n", "simulation.dt", 3, "whole number"},
        BadCase{"simulation:\n  integrator: euler\n", "simulation.integrator", 2, "expected one of"},
        BadCase{"controller:\n  plugin: [a]\n", "controller.plugin", 2, "non-empty text"},
        BadCase{"controller:\n  config: 3\n", "controller.config", 2, "mapping"},
        BadCase{"output:\n  width: 641\n", "output", 2, "even width"},
        BadCase{"bogus: 1\n", "bogus", 1, "unknown key"},
        BadCase{"controller:\n  config: {k: \"\xae\"}\n", "controller.config", 2, "UTF-8"},
        BadCase{"", "", 0, "empty"}));

// If this fails, an input the fuzzer once crashed the loader with is no longer handled: each file in
// tests/fuzz/regressions must load or be refused with an InputError, nothing else.
TEST(Scene, FuzzRegressions) {
  int n = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(HB_SOURCE_DIR) + "/tests/fuzz/regressions")) {
    ++n;
    try {
      load_scene(e.path().string());
    } catch (const InputError&) {
    }
  }
  EXPECT_GT(n, 0);
}

}  // namespace
}  // namespace hummingbird
