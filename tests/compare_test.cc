// The comparator can pass and can fail: both modes pass on the shipped scenes, each deliberate error
// in the hand-derived model is caught on the tumble scene, a 1e-15 tolerance fails, gimbal lock is
// reported as such, and compare.json's maxima are the errors recomputed from compare.csv.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "reference/comparator.h"

namespace hummingbird {
namespace {

const std::string kScenes = std::string(HB_SOURCE_DIR) + "/scenes/";

CompareResult compare(const std::string& scene_file, const std::string& mode, double tol,
                      const ModelErrors& errors = {}) {
  const Scene scene = load_scene(kScenes + scene_file);
  const ControllerPlugin plugin(resolve_plugin(scene.controller.plugin, HB_BUILD_DIR));
  return compare_flight(scene, plugin, mode, tol, errors);
}

// If this fails, Simbody and the hand-derived ODEs disagree on a scene where they must agree.
TEST(Comparator, ShippedScenesPassBothModes) {
  for (const char* scene : {"hover.yaml", "tumble.yaml"})
    for (const char* mode : {"replay", "closed-loop"}) {
      const CompareResult c = compare(scene, mode, 1e-6);
      EXPECT_TRUE(c.passed()) << scene << " " << mode << " " << c.message;
      EXPECT_EQ(c.rows.size(), 1001u);
      // docs/comparator.md's figure: agreement to 1e-9 m and rad, in replay too.
      EXPECT_LT(c.max_error[kPositionError], 1e-9) << scene << " " << mode;
      EXPECT_LT(c.max_error[kAttitudeError], 1e-9) << scene << " " << mode;
    }
}

struct Mutation {
  const char* name;
  ModelErrors errors;
  Measure catches;  // The measure that must exceed the tolerance.
};

class MutatedReference : public testing::TestWithParam<Mutation> {};

// If this fails, the comparator would not notice this mistake in the hand-derived equations.
TEST_P(MutatedReference, FailsOnTumble) {
  const Mutation& m = GetParam();
  const CompareResult c = compare("tumble.yaml", "replay", 1e-6, m.errors);
  EXPECT_FALSE(c.passed()) << m.name;
  EXPECT_GT(c.max_error[m.catches], 1e-6) << m.name << ": " << kMeasureNames[m.catches];
}

ModelErrors only(bool ModelErrors::*flag) {
  ModelErrors e;
  e.*flag = true;
  return e;
}

INSTANTIATE_TEST_SUITE_P(
    Mutations, MutatedReference,
    testing::Values(Mutation{"drop_gyroscopic", only(&ModelErrors::drop_gyroscopic), kAngularVelocityError},
                    Mutation{"flip_kM", only(&ModelErrors::flip_kM), kAngularVelocityError},
                    Mutation{"transpose_S", only(&ModelErrors::transpose_S), kAttitudeError},
                    Mutation{"R_in_xyz", only(&ModelErrors::R_in_xyz), kVelocityError}),
    [](const testing::TestParamInfo<Mutation>& i) { return std::string(i.param.name); });

// If this fails, the comparator is too lenient to ever fail: two integrators never agree to 1e-15.
TEST(Comparator, ImpossibleToleranceFails) {
  const CompareResult c = compare("hover.yaml", "replay", 1e-15);
  EXPECT_FALSE(c.passed());
  EXPECT_EQ(c.status, "completed");
}

// If this fails, a flight through theta2 = pi/2 is not reported as singular (or gives NaN).
TEST(Comparator, GimbalLockIsReportedSingular) {
  const CompareResult c = compare("gimbal.yaml", "replay", 1e-6);
  EXPECT_EQ(c.status, "singular");
  EXPECT_FALSE(c.passed());
  EXPECT_NE(c.message.find("theta2"), std::string::npos);
  for (double e : c.max_error) EXPECT_TRUE(std::isfinite(e));
  EXPECT_LT(c.rows.back().t, 0.5);  // w2 = 4 rad/s reaches pi/2 near t = 0.39 s.
}

// If this fails, the attitude measure cannot resolve tiny angles (acos of the trace would give 0).
TEST(Comparator, AttitudeErrorResolvesTinyAngles) {
  const Eigen::Matrix3d R = R_ZYX(0.3, -0.2, 0.1);
  const Eigen::Matrix3d R2 =
      R * Eigen::AngleAxisd(1e-11, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(rotation_angle_between(R, R2), 1e-11, 1e-15);
  EXPECT_NEAR(rotation_angle_between(R, R), 0, 1e-16);
}

std::vector<std::vector<double>> read_csv(const std::string& path, std::vector<std::string>* header) {
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::stringstream hs(line);
  while (std::getline(hs, cell, ',')) header->push_back(cell);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    rows.emplace_back();
    while (std::getline(ls, cell, ',')) rows.back().push_back(std::stod(cell));
  }
  return rows;
}

// If this fails, compare.json reports maxima other than the errors in its own compare.csv.
TEST(CompareCommand, JsonMaximaMatchCsv) {
  const std::string out =
      std::filesystem::temp_directory_path() / ("hb_compare_test_" + std::to_string(::getpid()));
  CompareArgs args;
  args.scene = kScenes + "tumble.yaml";
  args.out = out;
  args.plots = false;
  ASSERT_EQ(cmd_compare(args, HB_BUILD_DIR), kExitOk);
  nlohmann::json j;
  std::ifstream(out + "/compare.json") >> j;
  EXPECT_EQ(j["mode"], "replay");
  EXPECT_EQ(j["status"], "completed");
  EXPECT_TRUE(j["passed"].get<bool>());
  std::vector<std::string> header;
  const auto rows = read_csv(out + "/compare.csv", &header);
  ASSERT_EQ(header.size(), 1u + 24 + 4);
  ASSERT_EQ(rows.size(), 1001u);
  std::array<double, kMeasures> max{};
  for (const auto& r : rows) {
    const State12 x_sim = Eigen::Map<const State12>(&r[1]);
    const State12 x_ref = Eigen::Map<const State12>(&r[13]);
    const auto e = errors_between(x_sim, R_ZYX(x_sim(3), x_sim(4), x_sim(5)), x_ref);
    for (int k = 0; k < kMeasures; ++k) {
      EXPECT_NEAR(e[k], r[25 + k], 1e-14) << "t = " << r[0];
      max[k] = std::max(max[k], r[25 + k]);
    }
  }
  for (int k = 0; k < kMeasures; ++k)
    EXPECT_EQ(j[std::string("max_") + kMeasureNames[k] + "_error"].get<double>(), max[k]);
}

}  // namespace
}  // namespace hummingbird
