// The scene's reference: section: each kind parses into its spec, every bad value is refused naming
// the key and line (a CSV's errors name the CSV file, its line and column), file: is relative to the
// scene file, and the deprecated controller.config spellings of the target move into the reference
// with a warning.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "scene/scene.h"

namespace hummingbird {
namespace {

using Kind = ReferenceSpec::Kind;

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("hb_reference_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write(const std::filesystem::path& path, const std::string& text) { std::ofstream(path) << text; }

// If this fails, a scene without reference: no longer means hover at the origin with yaw 0.
TEST(SceneReference, AbsentIsHoverAtTheOrigin) {
  const Scene s = parse_scene("name: a\n", "t.yaml");
  EXPECT_FALSE(s.reference.given);
  EXPECT_EQ(s.reference.kind, Kind::kHover);
  EXPECT_EQ(s.reference.center, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.reference.yaw, 0);
  EXPECT_FALSE(s.reference.yaw_tangent);
}

// If this fails, a kind's keys do not reach its spec (or a default changed).
TEST(SceneReference, EachKindParses) {
  const Scene h = parse_scene("reference: {hover: {o: [1, 2, -3]}, yaw: 0.5}\n", "t.yaml");
  EXPECT_TRUE(h.reference.given);
  EXPECT_EQ(h.reference.kind, Kind::kHover);
  EXPECT_EQ(h.reference.center, Eigen::Vector3d(1, 2, -3));
  EXPECT_EQ(h.reference.yaw, 0.5);
  const Scene c = parse_scene(
      "reference:\n  circle: {center: [0, 0, -1], radius: 1.5, period: 6, phase: 0.25}\n  yaw: tangent\n",
      "t.yaml");
  EXPECT_EQ(c.reference.kind, Kind::kCircle);
  EXPECT_EQ(c.reference.center, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(c.reference.radius, 1.5);
  EXPECT_EQ(c.reference.period, 6);
  EXPECT_EQ(c.reference.phase, 0.25);
  EXPECT_TRUE(c.reference.yaw_tangent);
  EXPECT_EQ(
      parse_scene("reference: {circle: {center: [0, 0, 0], radius: 1, period: 2}}", "t.yaml").reference.phase,
      0);
  const Scene l =
      parse_scene("reference: {lemniscate: {center: [1, 0, -1], size: 2, period: 8}}\n", "t.yaml");
  EXPECT_EQ(l.reference.kind, Kind::kLemniscate);
  EXPECT_EQ(l.reference.size, 2);
  EXPECT_EQ(l.reference.period, 8);
  EXPECT_TRUE(l.reference.moving());
  const Scene w = parse_scene(
      "reference:\n  waypoints: {points: [[0,0,-1], [1,0,-1.5], [1,1,-1]], times: [0, 2, 4]}\n", "t.yaml");
  EXPECT_EQ(w.reference.kind, Kind::kWaypoints);
  EXPECT_EQ(w.reference.times, (std::vector<double>{0, 2, 4}));
  ASSERT_EQ(w.reference.points.size(), 3u);
  EXPECT_EQ(w.reference.points[1], Eigen::Vector3d(1, 0, -1.5));
  EXPECT_EQ(w.reference.end_time(), 4);
  EXPECT_TRUE(std::isinf(l.reference.end_time()));
}

// If this fails, file: is not read relative to the scene file, or its rows (and yaw column) do not
// reach the spec.
TEST(SceneReference, FileIsRelativeToTheSceneAndCarriesItsYawColumn) {
  const auto dir = temp_dir("file");
  std::filesystem::create_directories(dir / "paths");
  write(dir / "paths" / "ref.csv",
        "# a comment\nt,o1,o2,o3,yaw\n0, 0, 0, -1, 0\n1.5,1,0,-1,3.0\r\n\n3,1,1,-1,-3.0\n");
  write(dir / "scene.yaml", "reference: {file: paths/ref.csv}\n");
  const Scene s = load_scene((dir / "scene.yaml").string());
  EXPECT_EQ(s.reference.kind, Kind::kFile);
  EXPECT_EQ(s.reference.file, (dir / "paths" / "ref.csv").string());
  EXPECT_EQ(s.reference.times, (std::vector<double>{0, 1.5, 3}));
  EXPECT_EQ(s.reference.points[2], Eigen::Vector3d(1, 1, -1));
  EXPECT_EQ(s.reference.file_yaw, (std::vector<double>{0, 3.0, -3.0}));
  write(dir / "scene2.yaml", "reference: {file: paths/ref.csv, yaw: 0}\n");  // Column and key: refused.
  try {
    load_scene((dir / "scene2.yaml").string());
    ADD_FAILURE() << "accepted a yaw column and yaw:";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "reference.yaw") << e.what();
    EXPECT_TRUE(has(e.what(), "has a yaw column")) << e.what();
  }
  std::filesystem::remove_all(dir);
}

struct BadCase {
  const char* yaml;
  const char* key;
  int line;
  const char* expected;
};

class BadSceneReference : public testing::TestWithParam<BadCase> {};

// If this fails, a bad reference: is accepted or its message does not name key, line and expectation.
TEST_P(BadSceneReference, IsRefusedWithKeyLineAndExpectation) {
  const BadCase& c = GetParam();
  try {
    parse_scene(c.yaml, "bad.yaml");
    FAIL() << "accepted:\n" << c.yaml;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.file(), "bad.yaml") << msg;
    EXPECT_EQ(e.key(), c.key) << msg;
    EXPECT_TRUE(has(msg, c.expected)) << msg;
    EXPECT_EQ(e.line(), c.line) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadSceneReference,
    testing::Values(
        BadCase{"reference: 3\n", "reference", 1, "mapping"},
        BadCase{"reference: {}\n", "reference", 1, "expected one of hover, circle"},
        BadCase{"reference:\n  yaw: 1\n", "reference", 2, "expected one of hover"},
        BadCase{"reference:\n  hover: {o: [0, 0, 0]}\n  circle: {center: [0, 0, 0], radius: 1, period: 1}\n",
                "reference.circle", 3, "not both hover and circle"},
        BadCase{"reference:\n  circel: {}\n", "reference.circel", 2, "did you mean 'circle'"},
        BadCase{"reference:\n  hover: {o: [0, 0, 0]}\n  yaw_rate: 1\n", "reference.yaw_rate", 3,
                "unknown key"},
        BadCase{"reference:\n  hover: {}\n", "reference.hover.o", 2, "missing"},
        BadCase{"reference:\n  hover: {o: [1, 2]}\n", "reference.hover.o", 2, "list of 3 numbers"},
        BadCase{"reference:\n  hover: {o: [1, .nan, 2]}\n", "reference.hover.o[1]", 2, "finite number"},
        BadCase{"reference:\n  hover: {o: [1, 2, 1e7]}\n", "reference.hover.o[2]", 2,
                "a position (m, frame 0)"},
        BadCase{"reference:\n  circle: {center: [0, 0, 0], period: 1}\n", "reference.circle.radius", 2,
                "missing"},
        BadCase{"reference:\n  circle:\n    center: [0, 0, 0]\n    radius: 0\n    period: 1\n",
                "reference.circle.radius", 4, "positive"},
        BadCase{"reference:\n  circle: {center: [0, 0, 0], radius: 2e6, period: 1}\n",
                "reference.circle.radius", 2, "at most 1000000"},
        BadCase{"reference:\n  circle: {center: [0, 0, 0], radius: 1, period: 0}\n",
                "reference.circle.period", 2, "a period (s) from 0.01"},
        BadCase{"reference:\n  circle: {center: [0, 0, 0], radius: 1, period: .inf}\n",
                "reference.circle.period", 2, "finite number"},
        BadCase{"reference:\n  circle: {center: [0, 0, 0], radius: 1, period: 1, phase: 1e4}\n",
                "reference.circle.phase", 2, "a phase (rad)"},
        BadCase{"reference:\n  circle: {center: [0, 0, 0], radius: 1, period: 1, size: 1}\n",
                "reference.circle.size", 2, "unknown key"},
        BadCase{"reference:\n  lemniscate: {center: [0, 0, 0], size: -1, period: 8}\n",
                "reference.lemniscate.size", 2, "positive"},
        BadCase{"reference:\n  lemniscate: {center: [0, 0, 0], size: 1}\n", "reference.lemniscate.period", 2,
                "missing"},
        BadCase{"reference:\n  waypoints: {points: [[0, 0, 0]], times: [0]}\n", "reference.waypoints.points",
                2, "list of 2 to 100000 points"},
        BadCase{"reference:\n  waypoints: {points: [[0, 0, 0], [1, 0, 0]]}\n", "reference.waypoints.times", 2,
                "missing"},
        BadCase{
            "reference:\n  waypoints:\n    points: [[0, 0, 0], [1, 0, 0], [1, 1, 0]]\n    times: [0, 1]\n",
            "reference.waypoints.times", 4, "a list of 3 times"},
        BadCase{
            "reference:\n  waypoints:\n    points: [[0, 0, 0], [1, 0, 0], [1, 1, 0]]\n    times: [0, 2, 2]\n",
            "reference.waypoints.times[2]", 4, "strictly increasing, got 2 after 2"},
        BadCase{"reference:\n  waypoints: {points: [[0, 0, 0], [1, 0, 0]], times: [-1, 1]}\n",
                "reference.waypoints.times[0]", 2, "a time (s) from 0"},
        BadCase{
            "reference:\n  waypoints:\n    points:\n      - [0, 0, 0]\n      - [1, 0]\n    times: [0, 1]\n",
            "reference.waypoints.points[1]", 5, "list of 3 numbers"},
        // Gaps of 1e-9 s beside 1e6 s: the minimum-snap system is numerically singular.
        BadCase{"reference:\n  waypoints:\n    points: [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 0, 0]]\n"
                "    times: [0, 1e-9, 999999, 999999.000000001]\n",
                "reference.waypoints", 3, "unevenly spaced"},
        BadCase{"reference:\n  hover: {o: [0, 0, 0]}\n  yaw: north\n", "reference.yaw", 3,
                "or the word tangent"},
        BadCase{"reference:\n  hover: {o: [0, 0, 0]}\n  yaw: [1]\n", "reference.yaw", 3,
                "or the word tangent"},
        BadCase{"reference:\n  hover: {o: [0, 0, 0]}\n  yaw: 1e4\n", "reference.yaw", 3, "a yaw (rad)"},
        BadCase{"reference:\n  file: [a]\n", "reference.file", 2, "non-empty text"},
        // Deprecated keys with a reference: section too, or not a target.
        BadCase{"controller:\n  plugin: lqr_hover\n  config: {o_des: [0, 0, -1]}\nreference: {hover: {o: [0, "
                "0, 0]}}\n",
                "controller.config.o_des", 3, "a reference: section (line 4) is given too"},
        BadCase{
            "controller:\n  plugin: pd_hover\n  config:\n    z_des: -1\nreference: {hover: {o: [0, 0, 0]}}\n",
            "controller.config.z_des", 4, "give the target in reference: only"},
        BadCase{"controller:\n  config: {o_des: [0, 0]}\n", "controller.config.o_des", 2,
                "list of 3 numbers"},
        BadCase{"controller:\n  config: {yaw: tangent}\n", "controller.config.yaw", 2, "finite number"}));

// The InputError a scene file gives when loaded; fails the test if it loads.
InputError load_error(const std::filesystem::path& scene) {
  try {
    load_scene(scene.string());
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded " << scene;
  return InputError("", "", 0, 0, "");
}

// If this fails, a bad reference CSV is accepted, or its error does not name the CSV file (not the
// scene), the CSV's line and the column.
TEST(SceneReferenceCsv, ErrorsNameTheCsvFileLineAndColumn) {
  const auto dir = temp_dir("csv");
  const std::string csv = (dir / "ref.csv").string();
  write(dir / "scene.yaml", "reference:\n  file: ref.csv\n");
  struct Case {
    std::string text, column, expected;
    int line;
  };
  const std::vector<Case> cases = {
      {"time,x,y,z\n0,0,0,0\n", "", "expected the header t,o1,o2,o3", 1},
      {"t,o1,o2,o3\n0,0,0,0\n1,0,zero,0\n", "o2", "expected a finite number (a position (m)), got 'zero'", 3},
      {"# c\nt,o1,o2,o3\n0,0,0,0\n1,0,0,nan\n", "o3", "finite number", 4},
      {"t,o1,o2,o3\n0,0,0,0\n1,0,0,2e6\n", "o3", "a position (m) from -1000000 to 1000000", 3},
      {"t,o1,o2,o3\n0,0,0,0\n0,1,0,0\n", "t", "strictly increasing, got t = 0 after t = 0", 3},
      {"t,o1,o2,o3\n-1,0,0,0\n1,1,0,0\n", "t", "a time (s) from 0", 2},
      {"t,o1,o2,o3\n0,0,0,0\n1,1,0\n", "", "expected 4 comma-separated numbers", 3},
      {"t,o1,o2,o3,yaw\n0,0,0,0,0\n1,1,0,0,1e9\n", "yaw", "a yaw (rad)", 3},
      {"t,o1,o2,o3\n0,0,0,0\n", "", "at least 2 rows", 2},
      {"t,o1,o2,o3\n0,0,0,0\n1,1e400,0,0\n", "o1", "outside what a double can hold", 3},
      {"", "", "the file has none", 0}};
  for (const Case& c : cases) {
    write(csv, c.text);
    const InputError e = load_error(dir / "scene.yaml");
    EXPECT_EQ(e.file(), csv) << e.what();
    EXPECT_EQ(e.key(), c.column) << e.what();
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_TRUE(has(e.what(), c.expected)) << e.what();
  }
  write(csv, "t,o1,o2,o3\n0,0,0,0\n1,0,  x,0\n");
  EXPECT_EQ(load_error(dir / "scene.yaml").column(), 7);  // Where the field's text starts.
  std::filesystem::remove(csv);
  EXPECT_TRUE(has(load_error(dir / "scene.yaml").what(), csv + ": cannot open the reference file"));
  std::filesystem::create_directories(csv);
  EXPECT_TRUE(has(load_error(dir / "scene.yaml").what(), "is a directory, expected a reference file (CSV)"));
  std::filesystem::remove_all(dir);
}

// If this fails, a reference CSV beyond its cap is read (or one at 1e5 rows is refused).
TEST(SceneReferenceCsv, SizeAndRowCaps) {
  const auto dir = temp_dir("caps");
  write(dir / "scene.yaml", "reference: {file: ref.csv}\n");
  std::string rows = "t,o1,o2,o3\n";
  for (long i = 0; i <= kMaxReferencePoints; ++i) rows += std::to_string(i) + ",0,0,0\n";
  write(dir / "ref.csv", rows);
  EXPECT_TRUE(has(load_error(dir / "scene.yaml").what(), "more than 100000 rows")) << rows.size();
  write(dir / "ref.csv", "t,o1,o2,o3\n#" + std::string(kMaxReferenceFileBytes, 'x') + "\n");
  EXPECT_TRUE(has(load_error(dir / "scene.yaml").what(), "larger than 16777216 bytes (16 MiB)"));
  std::filesystem::remove_all(dir);
}

// If this fails, the deprecated spellings of the target (lqr_hover's o_des and yaw, pd_hover's z_des)
// no longer become the reference with a warning naming the new key, or stay in the plugin's config.
TEST(SceneReference, DeprecatedControllerKeysMoveIntoTheReference) {
  const Scene s = parse_scene(
      "controller:\n  plugin: lqr_hover\n  config:\n    o_des: [1, 2, -3]\n    yaw: 0.5\n    Q: "
      "[1,1,1,1,1,1,1,1,1,1,1,1]\n",
      "d.yaml");
  EXPECT_TRUE(s.reference.given);
  EXPECT_EQ(s.reference.kind, Kind::kHover);
  EXPECT_EQ(s.reference.center, Eigen::Vector3d(1, 2, -3));
  EXPECT_EQ(s.reference.yaw, 0.5);
  EXPECT_FALSE(has(s.controller.config_json, "o_des"));
  EXPECT_FALSE(has(s.controller.config_json, "yaw"));
  EXPECT_TRUE(has(s.controller.config_json, "\"Q\":[1,1,1"));
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(
      s.warnings[0],
      "d.yaml:4: controller.config.o_des: is deprecated: use reference: {hover: {o: [1, 2, -3]}, yaw: 0.5} "
      "(the scene's reference is the target; the controller is handed it)");
  EXPECT_TRUE(has(s.warnings[1], "d.yaml:5: controller.config.yaw: is deprecated: use reference:"));

  const Scene pd = parse_scene("controller: {plugin: pd_hover, config: {z_des: -1.5, kp_z: 4}}\n", "d.yaml");
  EXPECT_EQ(pd.reference.center, Eigen::Vector3d(0, 0, -1.5));
  EXPECT_EQ(pd.controller.config_json, "{\"kp_z\":4}");
  ASSERT_EQ(pd.warnings.size(), 1u);
  EXPECT_TRUE(has(pd.warnings[0],
                  "controller.config.z_des: is deprecated: use reference: {hover: {o: [0, 0, -1.5]}}"));

  const Scene path =
      parse_scene("controller: {plugin: build/plugins/lqr_hover.so, config: {o_des: [0, 0, -1]}}", "d.yaml");
  EXPECT_EQ(path.reference.center, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(path.controller.config_json, "{}");
  // Another plugin's keys of the same name are its own: untouched, no warning.
  const Scene other =
      parse_scene("controller: {plugin: my_ctrl, config: {o_des: [0, 0, -1], z_des: 3}}", "d.yaml");
  EXPECT_FALSE(other.reference.given);
  EXPECT_TRUE(has(other.controller.config_json, "o_des"));
  EXPECT_TRUE(other.warnings.empty());
  const Scene pd_o = parse_scene("controller: {plugin: pd_hover, config: {o_des: [0, 0, -1]}}", "d.yaml");
  EXPECT_FALSE(pd_o.reference.given);  // Not pd_hover's key: its plugin refuses it.
}

}  // namespace
}  // namespace hummingbird
