// The hover LQR of homework problem 4 on the homework's scene: Kd is Octave's dlqr's, and the
// closed loop from the problem-4 initial state settles with the bounding algorithm active.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/lqr_design.h"
#include "flight/flight.h"

namespace hummingbird {
namespace {

const std::string kHover = std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml";

Eigen::Matrix<double, 4, 12> octave_Kd() {
  std::ifstream in(std::string(HB_SOURCE_DIR) + "/tests/data/hover_Kd_octave.txt");
  std::string line;
  std::vector<double> v;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    double x;
    while (ss >> x) v.push_back(x);
  }
  EXPECT_EQ(v.size(), 48u);
  return Eigen::Map<const Eigen::Matrix<double, 4, 12, Eigen::RowMajor>>(v.data());
}

// If this fails, our Kd is not MATLAB/Octave's dlqr(Ad, Bd, Qd, Rd) for the homework scene.
TEST(HoverLqr, KdMatchesOctaveDlqr) {
  const Scene s = load_scene(kHover);
  const HoverLqr h = design_hover_lqr(s.vehicle, s.simulation.dt, default_lqr_settings());
  const Eigen::Matrix<double, 4, 12> K = octave_Kd();
  EXPECT_LT((h.lqr.Kd - K).norm() / K.norm(), 1e-9);
}

// If this fails, the default lqr_hover does not bring the Hummingbird from the problem-4 initial
// state to within 1 cm and 0.01 rad of hover by t = 5 s (and keep it there), or never needs the
// bounding algorithm, or leaves [0, sigma_max].
TEST(HoverLqr, SettlesFromProblem4InitialState) {
  const Scene s = load_scene(kHover);
  ASSERT_EQ(s.controller.plugin, "lqr_hover");
  const ControllerPlugin p(resolve_plugin("lqr_hover", HB_BUILD_DIR));
  auto c = p.create(s.vehicle, s.controller.config_json, s.simulation.dt);
  const RunResult r = simulate(s, *c);
  ASSERT_EQ(r.outcome, Outcome::kCompleted);
  bool clipped_at_start = false;
  for (bool b : r.trajectory.front().input.clipped) clipped_at_start |= b;
  EXPECT_TRUE(clipped_at_start);
  double saturation = 0;
  for (double f : r.saturation_fraction) saturation += f;
  EXPECT_GT(saturation, 0);
  for (const Sample& x : r.trajectory) {
    EXPECT_GE(x.input.sigma.minCoeff(), 0);
    EXPECT_LE(x.input.sigma.maxCoeff(), s.vehicle.sigma_max);
    if (x.t < 5 - 1e-9) continue;
    ASSERT_LT(x.x.segment<3>(kO).norm(), 0.01) << "t = " << x.t;
    ASSERT_LT(x.x.segment<3>(kTheta).cwiseAbs().maxCoeff(), 0.01) << "t = " << x.t;
  }
}

// If this fails, a bad LQR setting reaches dlqr instead of a clear refusal naming the key.
TEST(HoverLqr, RefusesBadSettings) {
  auto refuses = [](const char* json, const char* phrase) {
    try {
      const LqrSettings st = lqr_settings_from_config(nlohmann::json::parse(json));
      Vehicle v;
      v.J = Eigen::Vector3d(3.65e-3, 3.68e-3, 7.03e-3).asDiagonal();
      v.rotors = plus_layout(0.5);
      design_hover_lqr(v, 0.01, st);
      ADD_FAILURE() << json << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
    }
  };
  refuses(R"({"Q": [1, 2]})", "'Q' must be a list of 12");
  refuses(R"({"R": [1, 1, 1, 0]})", "Rd must be positive definite");
  refuses(R"({"R": [1, 1, 1, -1]})", "Rd must be positive definite");
  refuses(R"({"Q": [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, -1]})", "Qd must be positive semidefinite");
  refuses(R"({"discretization": "tustin"})", "'discretization' must be");
  refuses(R"({"gain": 3})", "unknown config key 'gain'");
  // Q = 0 and tiny R make a well-posed problem; an asymmetric full Q is refused.
  std::string asym = R"({"Q": [)";
  for (int r = 0; r < 12; ++r) {
    asym += "[";
    for (int c = 0; c < 12; ++c)
      asym += std::string(c ? "," : "") + (r == c ? "1" : (r == 0 && c == 1 ? "0.5" : "0"));
    asym += r < 11 ? "]," : "]";
  }
  asym += "]}";
  refuses(asym.c_str(), "Qd must be symmetric");
}

// If this fails, the exact (zoh) discretization does not also give a stabilizing LQR.
TEST(HoverLqr, ZohDesignAlsoSettles) {
  Scene s = load_scene(kHover);
  s.controller.config_json = R"({"discretization": "zoh"})";
  const ControllerPlugin p(resolve_plugin("lqr_hover", HB_BUILD_DIR));
  auto c = p.create(s.vehicle, s.controller.config_json, s.simulation.dt);
  const RunResult r = simulate(s, *c);
  ASSERT_EQ(r.outcome, Outcome::kCompleted);
  EXPECT_LT(r.trajectory.back().x.segment<3>(kO).norm(), 1e-3);
}

}  // namespace
}  // namespace hummingbird
