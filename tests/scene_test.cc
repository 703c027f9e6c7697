// Scene files: the shipped scenes load, and every kind of bad input is refused with the file, the
// key, the line and what was expected.
#include "scene/scene.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "core/mixer.h"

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

// If this fails, output.antialias is not read (on unless the scene says false).
// If this fails, the ground is on without being asked for, or its height is not the one given.
TEST(Scene, GroundOffByDefault) {
  EXPECT_FALSE(parse_scene("name: a", "t.yaml").ground.on);
  const Scene s = parse_scene("initial_state: {theta_deg: [0, -30, 0]}\nground: {height: 0.3}", "t.yaml");
  EXPECT_TRUE(s.ground.on);
  EXPECT_EQ(s.ground.height, 0.3);  // Rotor 1 is 0.05 m above it.
  EXPECT_TRUE(load_scene(std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml").ground.on == false);
}

TEST(Scene, AntialiasKey) {
  EXPECT_TRUE(parse_scene("name: a", "t.yaml").output.antialias);
  EXPECT_FALSE(parse_scene("output: {antialias: false}", "t.yaml").output.antialias);
}

// If this fails, theta_deg is not converted to radians.
// If this fails, the shipped windy scene does not carry RotorPy's values into the effects, or the
// homework's scene has an effect switched on.
TEST(Scene, WindySceneCarriesEveryEffectAndHoverNone) {
  const Scene w = load_scene(std::string(HB_SOURCE_DIR) + "/scenes/windy.yaml");
  EXPECT_EQ(w.effects.motors.time_constant, 0.005);
  EXPECT_EQ(w.effects.aero.rotor_drag, 1.19e-4);
  EXPECT_EQ(w.effects.aero.body_drag, Eigen::Vector3d(0.5e-2, 0.5e-2, 1e-2));
  EXPECT_EQ(w.effects.wind.velocity, Eigen::Vector3d(3, 0, 0));
  EXPECT_TRUE(w.effects.wind.gusts.on());
  EXPECT_EQ(w.effects.wind.gusts.seed, 1u);
  EXPECT_EQ(w.sensors.delay_samples, 1);
  EXPECT_EQ(w.sensors.std_o, 0.001);
  EXPECT_EQ(w.sensors.seed, 7u);
  const Scene h = load_scene(std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml");
  EXPECT_FALSE(h.effects.any());
  EXPECT_FALSE(h.sensors.on());
  // A time constant of 0 is the homework's instant rotors.
  EXPECT_FALSE(parse_scene("motors: {time_constant: 0}\n", "t.yaml").effects.motors.on());
}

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
        // The realism sections (motors, aero, wind, sensors).
        BadCase{"motors:\n  time_constant: -0.01\n", "motors.time_constant", 2, "expected a number >= 0"},
        BadCase{"motors:\n  time_constant: 1e-6\n", "motors.time_constant", 2, "from 0.0001 to 10 s"},
        BadCase{"motors:\n  time_constant: 11\n", "motors.time_constant", 2, "from 0.0001 to 10 s"},
        BadCase{"motors:\n  tau: 0.01\n", "motors.tau", 2, "unknown key"},
        BadCase{"aero:\n  rotor_drag: -1e-4\n", "aero.rotor_drag", 2, "rotor drag coefficient"},
        BadCase{"aero:\n  body_drag: [0.005, 0.005]\n", "aero.body_drag", 2, "list of 3 numbers"},
        BadCase{"aero:\n  body_drag: [0.005, .nan, 0.01]\n", "aero.body_drag[1]", 2, "finite number"},
        BadCase{"wind:\n  velocity: [3, 0]\n", "wind.velocity", 2, "list of 3 numbers"},
        BadCase{"wind:\n  velocity: [300, 0, 0]\n", "wind.velocity[0]", 2, "wind speed (m/s)"},
        BadCase{"wind:\n  gusts: {std: [1, 1, -1]}\n", "wind.gusts.std[2]", 2, "standard deviation"},
        BadCase{"wind:\n  gusts:\n    std: [.nan, 1, 1]\n", "wind.gusts.std[0]", 3, "finite number"},
        BadCase{"wind:\n  gusts:\n    correlation_time: 0\n", "wind.gusts.correlation_time", 3,
                "correlation time"},
        BadCase{"wind:\n  gusts:\n    seed: 1.5\n", "wind.gusts.seed", 3, "whole number"},
        BadCase{"wind:\n  gusts:\n    seed: -1\n", "wind.gusts.seed", 3, "whole number"},
        BadCase{"sensors:\n  noise_std: {o: .nan}\n", "sensors.noise_std.o", 2, "finite number"},
        BadCase{"sensors:\n  noise_std:\n    theta: -0.1\n", "sensors.noise_std.theta", 3,
                "standard deviation (rad)"},
        BadCase{"sensors:\n  noise_std: {x: 1}\n", "sensors.noise_std.x", 2, "unknown key"},
        BadCase{"sensors:\n  delay_samples: 1.5\n", "sensors.delay_samples", 2, "whole number"},
        BadCase{"sensors:\n  delay_samples: 1001\n", "sensors.delay_samples", 2, "from 0 to 1000"},
        BadCase{"sensors:\n  seed: seven\n", "sensors.seed", 2, "whole number"},
        // Numbers beyond a double or a seed: refused naming the key, never rounded to another number.
        BadCase{"sensors:\n  seed: 9007199254740993\n", "sensors.seed", 2, "from 0 to 9007199254740992"},
        BadCase{"wind:\n  gusts:\n    seed: 9007199254740992.5\n", "wind.gusts.seed", 3, "whole number"},
        BadCase{"wind:\n  gusts:\n    seed: 1e20\n", "wind.gusts.seed", 3, "whole number"},
        BadCase{"sensors:\n  delay_samples: 0x10\n", "sensors.delay_samples", 2, "whole number"},
        BadCase{"vehicle:\n  mass: 1e-400\n", "vehicle.mass", 2, "too small for a double"},
        BadCase{"vehicle:\n  mass: 1e309\n", "vehicle.mass", 2, "outside what a double can hold"},
        BadCase{"initial_state:\n  o: [0, -1.5e999, 0]\n", "initial_state.o[1]", 2, "outside what a double"},
        BadCase{"simulation:\n  duration: 0.0000e-999999999999\n", "simulation.duration", 2, "positive"},
        BadCase{"output:\n  width: 640.5\n", "output.width", 2, "whole number from 1 to 7680"},
        BadCase{"sensors:\n  seed: 0.5\n", "sensors.seed", 2, "whole number"},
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
        BadCase{"output:\n  fps: 30\n  antialias: 2x\n", "output.antialias", 3, "true or false"},
        BadCase{"bogus: 1\n", "bogus", 1, "unknown key"},
        BadCase{"ground: {heigth: 1}\n", "ground.heigth", 1, "did you mean 'height'"},
        BadCase{"ground: 3\n", "ground", 1, "mapping"},
        BadCase{"ground: {}\n", "ground.height", 1, "missing"},
        BadCase{"ground:\n  height: .inf\n", "ground.height", 2, "finite number"},
        BadCase{"ground:\n  height: low\n", "ground.height", 2, "finite number"},
        BadCase{"ground:\n  height: [1]\n", "ground.height", 2, "expected a number"},
        BadCase{"initial_state: {o: [0, 0, 2]}\nground:\n  height: 1\n", "ground.height", 3,
                "starts below the ground: its lowest point (hub or rotor centre) is at o3 = 2 m"},
        // Tilted 30 degrees: the hub is above, rotor 1 (0.5 m out) is 0.25 m lower.
        BadCase{"initial_state: {theta_deg: [0, -30, 0]}\nground:\n  height: 0.2\n", "ground.height", 3,
                "starts below the ground"},
        BadCase{"controller:\n  config: {k: \"\xae\"}\n", "controller.config", 2, "UTF-8"},
        BadCase{"", "", 0, "empty"}));

// The message of the InputError that parse_scene(yaml) throws; fails the test if it accepts.
std::string refusal(const std::string& yaml, const std::string& path = "bad.yaml") {
  try {
    parse_scene(yaml, path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml.substr(0, 2000);
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// If this fails, a key given twice in some mapping is silently resolved (yaml-cpp keeps both: the
// scene reads the first, controller.config's JSON the last) instead of refused with the line of the
// second occurrence, its column, the key path and the line of the first.
TEST(SceneDuplicateKeys, RefusedInEveryMappingAtAnyDepth) {
  EXPECT_EQ(refusal("vehicle:\n  mass: 1\n  kF: 1e-5\n  mass: 2\n"),
            "bad.yaml:4:3: vehicle.mass: duplicate key 'mass' (first at line 2)");
  struct Case {
    const char* yaml;
    const char* key;
    int line;
  };
  for (const Case& c : {
           Case{"name: a\nname: b\n", "name", 2},
           Case{"vehicle: {}\nvehicle: {mass: 1}\n", "vehicle", 2},
           Case{"vehicle:\n  rotors:\n"
                "    - {position: [0.5, 0, 0], axis: [0, 0, -1], spin: ccw, spin: cw}\n"
                "    - {position: [0, 0.5, 0], axis: [0, 0, -1], spin: cw}\n"
                "    - {position: [-0.5, 0, 0], axis: [0, 0, -1], spin: ccw}\n"
                "    - {position: [0, -0.5, 0], axis: [0, 0, -1], spin: cw}\n",
                "vehicle.rotors[0].spin", 3},
           Case{"controller:\n  config:\n    gains:\n      k: 1\n      k: 2\n", "controller.config.gains.k",
                5},
           Case{"controller:\n  config:\n    list:\n      - {a: 1}\n      - {a: 1, b: 2, a: 3}\n",
                "controller.config.list[1].a", 5},
           Case{"controller:\n  config: {\"q\": 1, q: 2}\n", "controller.config.q", 2},
           Case{"output:\n  camera: {position: [1, 2, 3], target: [0, 0, 0], position: [1, 2, 4]}\n",
                "output.camera.position", 2},
           Case{"simulation: {dt: 0.01}\ncompare: {}\nsimulation: {dt: 0.02}\n", "simulation", 3},
       }) {
    try {
      parse_scene(c.yaml, "bad.yaml");
      ADD_FAILURE() << "accepted:\n" << c.yaml;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_TRUE(has(e.what(), "duplicate key")) << e.what();
    }
  }
  // The same key in different mappings is no duplicate.
  EXPECT_NO_THROW(parse_scene("controller:\n  config: {a: {a: 1}, b: [{a: 1}, {a: 2}]}\n", "ok.yaml"));
}

// If this fails, a key that is not text (a '?' complex key, or null) reaches the scene readers or the
// JSON of controller.config, where it would silently become "".
TEST(SceneDuplicateKeys, NonTextKeysAreRefused) {
  EXPECT_TRUE(has(refusal("? [a]\n: 1\n"), "expected a text key"));
  EXPECT_TRUE(has(refusal("controller:\n  config: {~: 1}\n"), "controller.config: expected a text key"));
  EXPECT_TRUE(has(refusal("controller:\n  config:\n    null: 1\n"), "empty or null"));
  const Scene s = parse_scene("controller:\n  config: {'null': 1}\n", "ok.yaml");
  EXPECT_EQ(s.controller.config_json, "{\"null\":1}");
}

// "Billion laughs": `a: &a [x, x, ...]`, `b: &b [*a, *a, ...]`, ... n levels of m aliases.
std::string alias_tree(int levels, int width) {
  std::string y = "controller:\n  config:\n    l0: &l0 [";
  for (int j = 0; j < width; ++j) y += j ? ", x" : "x";
  y += "]\n";
  for (int i = 1; i < levels; ++i) {
    y += "    l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < width; ++j) y += (j ? ", *l" : "*l") + std::to_string(i - 1);
    y += "]\n";
  }
  return y;
}

// If this fails, a small document can make the loader do unbounded work: a tree of YAML aliases that
// expands to 1e9 nodes, an alias inside its own anchor (a cycle), deep nesting, a huge list, or an
// aliased long text must be refused quickly, naming where the cap was crossed and the caps' values.
TEST(SceneDocumentCaps, AliasExpansionIsBounded) {
  const auto start = std::chrono::steady_clock::now();
  const std::string laughs = refusal(alias_tree(9, 10));  // 1e9 nodes once expanded.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_TRUE(has(laughs, "controller.config.l")) << laughs;
  EXPECT_TRUE(has(laughs, "YAML aliases")) << laughs;
  EXPECT_TRUE(has(laughs, "more than " + std::to_string(kMaxYamlNodes))) << laughs;

  const std::string cycle = refusal("controller:\n  config:\n    x: &a [1, *a]\n");
  EXPECT_TRUE(has(cycle, "controller.config.x[1][1]")) << cycle;
  EXPECT_TRUE(has(cycle, std::to_string(kMaxYamlDepth) + " levels deep")) << cycle;
  EXPECT_TRUE(has(cycle, "YAML aliases")) << cycle;

  // An aliased long text: under 1 MiB as written, 18 MB as expanded.
  std::string text = "controller:\n  config:\n    t: &t " + std::string(600'000, 'x') + "\n    u: [";
  for (int i = 0; i < 30; ++i) text += i ? ", *t" : "*t";
  const std::string bytes = refusal(text + "]\n");
  EXPECT_TRUE(has(bytes, "controller.config.u[")) << bytes.substr(0, 300);
  EXPECT_TRUE(has(bytes, std::to_string(kMaxYamlExpandedBytes) + " bytes")) << bytes.substr(0, 300);

  // A few levels of aliases are fine, and expand in the JSON the plugin gets.
  const Scene s = parse_scene(alias_tree(3, 3), "ok.yaml");
  EXPECT_TRUE(has(s.controller.config_json, "\"l2\":[[[\"x\",\"x\",\"x\"]")) << s.controller.config_json;
}

// If this fails, a document that is large or deep as written (no aliases) is built into a tree of
// unbounded size, or a second document after '---' is silently ignored.
TEST(SceneDocumentCaps, SizeDepthAndDocumentCount) {
  std::string deep = "controller:\n  config: {a: ";
  deep += std::string(kMaxYamlDepth, '[') + std::string(kMaxYamlDepth, ']') + "}\n";
  EXPECT_TRUE(has(refusal(deep), "levels deep"));
  std::string ok = "controller:\n  config: {a: " + std::string(40, '[') + std::string(40, ']') + "}\n";
  EXPECT_NO_THROW(parse_scene(ok, "ok.yaml"));

  std::string many = "controller:\n  config: {a: [";
  for (long i = 0; i <= kMaxYamlNodes; ++i) many += "0,";
  many += "0]}\n";
  EXPECT_TRUE(has(refusal(many), "more than " + std::to_string(kMaxYamlNodes) + " YAML nodes"));

  const std::string big = "# " + std::string(kMaxSceneBytes, 'x') + "\n";
  EXPECT_TRUE(has(refusal(big), "more than the " + std::to_string(kMaxSceneBytes)));

  const std::string two = refusal("name: a\n---\nname: b\n");
  EXPECT_TRUE(has(two, "bad.yaml:2:1: a second YAML document")) << two;
}

// A fresh empty folder for one test's files.
std::filesystem::path temp_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("hb_scene_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string load_refusal(const std::string& path) {
  try {
    load_scene(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "loaded " << path;
  return "";
}

// If this fails, load_scene names the wrong cause for a path that is not a scene file (a folder read
// as "the scene is empty", /dev/zero read forever), loses the system's reason for a missing file,
// reads a file beyond the size cap, or no longer reads a FIFO such as bash's <(...).
TEST(SceneFiles, KindsOfPathAreNamed) {
  const auto dir = temp_dir("files");
  EXPECT_EQ(load_refusal(dir.string()), dir.string() + ": is a directory, expected a scene file (YAML)");
  EXPECT_TRUE(has(load_refusal("/dev/zero"), "/dev/zero: is not a regular file (a character device)"));
  EXPECT_TRUE(has(load_refusal("/dev/null"), "is not a regular file"));
  EXPECT_EQ(load_refusal((dir / "missing.yaml").string()),
            (dir / "missing.yaml").string() +
                ": cannot open the scene file (does it exist?): No such file or directory");

  const std::string big = (dir / "big.yaml").string();
  {
    std::ofstream out(big);
    out << "# " << std::string(kMaxSceneBytes, 'x') << "\n";
  }
  EXPECT_TRUE(has(load_refusal(big), "larger than " + std::to_string(kMaxSceneBytes) + " bytes"));

  const std::string fifo = (dir / "piped.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    std::ofstream out(fifo);
    out << "simulation: {duration: 2}\n";
  });
  const Scene s = load_scene(fifo);
  writer.join();
  EXPECT_EQ(s.name, "piped");
  EXPECT_EQ(s.simulation.samples(), 201);
  std::filesystem::remove_all(dir);
}

// If this fails, a scene name (or the file stem used when name: is absent) that makes a surprising
// output folder is accepted: '.' or '..' (the working directory, output/ itself), a hidden folder, an
// option-like '-x', a path, or a name longer than kMaxNameLength.
TEST(SceneName, MustStartWithLetterOrDigitAndBeShort) {
  for (const std::string& bad :
       std::vector<std::string>{".", "..", ".hidden", "-rf", "_x", "a/b", "a b", "\xc3\xa9t\xc3\xa9", "a:b",
                                std::string(kMaxNameLength + 1, 'a')}) {
    try {
      parse_scene("name: '" + bad + "'\n", "bad.yaml");
      ADD_FAILURE() << "accepted name " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "name") << e.what();
      EXPECT_EQ(e.line(), 1) << e.what();
      EXPECT_TRUE(has(e.what(), "starts with a letter or digit")) << e.what();
    }
  }
  for (const std::string& good :
       std::vector<std::string>{"a", "0", "hover-2.v1_x", std::string(kMaxNameLength, 'z')})
    EXPECT_EQ(parse_scene("name: '" + good + "'\n", "ok.yaml").name, good);

  for (const std::string path : {"dir/.yaml", "dir/.hidden.yaml", "-x.yaml", "dir/..", "dir/.", "a b.yaml"}) {
    const std::string msg = refusal("simulation: {dt: 0.01}\n", path);
    EXPECT_TRUE(has(msg, "add a name: key")) << msg;
    EXPECT_EQ(msg.rfind(path + ": name: ", 0), 0u) << msg;
  }
  EXPECT_EQ(parse_scene("simulation: {dt: 0.01}\n", "dir/my_scene.v2.yaml").name, "my_scene.v2");
}

// If this fails, a number outside a documented cap is accepted (and could later overflow a conversion
// or make a run unbounded) or a number at a cap is refused.
TEST(SceneNumberCaps, AccuraciesTimeLimitAndSampleCount) {
  for (const std::string key :
       {"simulation.accuracy", "compare.reference_accuracy", "compare.simulation_accuracy"}) {
    const std::string section = key.substr(0, key.find('.'));
    const std::string name = key.substr(key.find('.') + 1);
    const auto yaml = [&](const std::string& v) { return section + ":\n  " + name + ": " + v + "\n"; };
    EXPECT_NO_THROW(parse_scene(yaml("1e-14"), "ok.yaml")) << key;
    EXPECT_NO_THROW(parse_scene(yaml("0.5"), "ok.yaml")) << key;
    for (const std::string v : {"9.9e-15", "1e-300", "1", "2", "0"}) {
      const std::string msg = refusal(yaml(v));
      EXPECT_TRUE(has(msg, "bad.yaml:2:") && has(msg, key + ": expected")) << msg;
    }
  }
  EXPECT_DOUBLE_EQ(parse_scene("controller: {time_limit: 0.001}", "ok.yaml").controller.time_limit, 1e-3);
  EXPECT_DOUBLE_EQ(parse_scene("controller: {time_limit: 86400}", "ok.yaml").controller.time_limit, 86400);
  for (const std::string v : {"0.0009", "86401", "1e300", "-1", "0"})
    EXPECT_TRUE(has(refusal("controller: {time_limit: " + v + "}"),
                    "controller.time_limit: expected a time limit (s) from 0.001 to 86400, got " + v));

  EXPECT_TRUE(has(refusal("simulation:\n  duration: 1e308\n"),
                  "bad.yaml:2:13: simulation.duration: duration / dt = inf asks for infinitely many samples"))
      << refusal("simulation:\n  duration: 1e308\n");
  EXPECT_TRUE(has(refusal("simulation:\n  dt: 5e-324\n"),
                  "simulation.dt: duration / dt = inf asks for infinitely many"));
  EXPECT_TRUE(
      has(refusal("simulation: {duration: 100000, dt: 0.01}"),
          "duration / dt = 10000000 asks for 10000001 samples (t = 0, dt, ..., duration), more than the "
          "10000000 one flight may have"));
  EXPECT_EQ(parse_scene("simulation: {duration: 99999.99, dt: 0.01}", "ok.yaml").simulation.samples(),
            kMaxSamples);
}

// If this fails, the checked sample count that --duration reuses accepts a bad pair, converts an
// out-of-range double to an integer, or throws something the caller cannot wrap with its own key.
TEST(SceneNumberCaps, CheckedSampleCount) {
  EXPECT_EQ(checked_sample_count(10, 0.01), 1001);
  EXPECT_EQ(checked_sample_count(0.01, 0.01), 2);
  EXPECT_EQ(checked_sample_count(99999.99, 0.01), 10'000'000);  // The most: N + 1 = 10^7.
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  struct Case {
    double duration, dt;
    const char* expected;
  };
  for (const Case& c :
       {Case{1, 0.3, "expected duration to be a whole number of control periods dt = 0.3 s"},
        Case{1e308, 1e-308, "more than the 10000000 one flight may have"},
        Case{9.3e18, 1, "duration / dt = 9.3e18 asks for 9300000000000000001 samples"},
        Case{100000, 0.01, "duration / dt = 10000000 asks for 10000001 samples"},
        Case{1000, 0.0001, "asks for 10000001 samples (t = 0, dt, ..., duration), more than the 10000000"},
        Case{20000, 0.001, "duration / dt = 20000000 asks for 20000001 samples"},
        Case{0.01, 1, "expected dt <= duration"}, Case{inf, 0.01, "positive finite duration"},
        Case{nan, 0.01, "positive finite duration"}, Case{-1, 0.01, "positive finite duration"},
        Case{0, 0.01, "positive finite duration"}, Case{1, 0, "positive finite control period"},
        Case{1, nan, "positive finite control period"}, Case{1, -inf, "positive finite control period"}}) {
    try {
      checked_sample_count(c.duration, c.dt);
      ADD_FAILURE() << "accepted " << c.duration << " " << c.dt;
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(has(e.what(), c.expected)) << e.what();
    }
  }
}

// Every numeric key of a scene, as YAML with '@' where the number goes. List entries are separate
// keys: vehicle.inertia[1], vehicle.rotors[2].position[0], analysis.bounding_examples[0][3], ...
struct NumericKey {
  std::string key;
  std::string yaml;
};

std::string vec(int at, const std::vector<std::string>& values) {
  std::string out = "[";
  for (size_t i = 0; i < values.size(); ++i)
    out += (i ? ", " : "") + (static_cast<int>(i) == at ? std::string("@") : values[i]);
  return out + "]";
}

std::vector<NumericKey> numeric_keys() {
  std::vector<NumericKey> keys;
  const auto idx = [](int i) { return "[" + std::to_string(i) + "]"; };
  for (const std::string k : {"mass", "gravity", "kF", "kM", "sigma_max", "arm_length"})
    keys.push_back({"vehicle." + k, "vehicle: {" + k + ": @}\n"});
  for (int i = 0; i < 3; ++i)
    keys.push_back({"vehicle.inertia" + idx(i),
                    "vehicle: {inertia: " + vec(i, {"3.65e-3", "3.68e-3", "7.03e-3"}) + "}\n"});
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      std::string m = "vehicle: {inertia: [";
      for (int r = 0; r < 3; ++r) {
        std::vector<std::string> row = {"0", "0", "0"};
        row[r] = std::string("5e-3");
        m += (r ? ", " : "") + vec(r == i ? j : r == j ? i : -1, row);
      }
      keys.push_back({"vehicle.inertia" + idx(i) + idx(j), m + "]}\n"});
    }
  const std::vector<std::vector<std::string>> positions = {
      {"0.5", "0", "0"}, {"0", "0.5", "0"}, {"-0.5", "0", "0"}, {"0", "-0.5", "0"}};
  const char* spins[] = {"ccw", "cw", "ccw", "cw"};
  for (const char* field : {"position", "axis"})
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 3; ++c) {
        std::string y = "vehicle:\n  rotors:\n";
        for (int q = 0; q < 4; ++q) {
          const bool here = q == r;
          y += "    - {position: " + vec(here && field[0] == 'p' ? c : -1, positions[q]) +
               ", axis: " + vec(here && field[0] == 'a' ? c : -1, {"0", "0", "-1"}) + ", spin: " + spins[q] +
               "}\n";
        }
        keys.push_back({"vehicle.rotors" + idx(r) + "." + field + idx(c), y});
      }
  for (const char* k : {"o", "theta", "theta_deg", "v", "w"})
    for (int i = 0; i < 3; ++i)
      keys.push_back({std::string("initial_state.") + k + idx(i),
                      std::string("initial_state: {") + k + ": " + vec(i, {"0.1", "0.2", "0.3"}) + "}\n"});
  for (const char* k : {"duration", "dt", "accuracy"})
    keys.push_back({std::string("simulation.") + k, std::string("simulation: {") + k + ": @}\n"});
  keys.push_back({"controller.time_limit", "controller: {time_limit: @}\n"});
  for (const char* k : {"position", "speed", "angular_speed"})
    keys.push_back({std::string("limits.") + k, std::string("limits: {") + k + ": @}\n"});
  for (const char* k : {"fps", "width", "height"})
    keys.push_back({std::string("output.") + k, std::string("output: {") + k + ": @}\n"});
  for (const char* k : {"position", "target"})
    for (int i = 0; i < 3; ++i)
      keys.push_back({std::string("output.camera.") + k + idx(i),
                      std::string("output: {camera: {") + k + ": " + vec(i, {"1", "2", "3"}) + "}}\n"});
  for (int i = 0; i < 4; ++i)
    keys.push_back({"analysis.bounding_examples[0]" + idx(i),
                    "analysis: {bounding_examples: [" + vec(i, {"0", "0", "0", "5"}) + "]}\n"});
  for (const char* k : {"reference_accuracy", "simulation_accuracy", "singular_cos_theta2"})
    keys.push_back({std::string("compare.") + k, std::string("compare: {") + k + ": @}\n"});
  // The realism effects.
  keys.push_back({"motors.time_constant", "motors: {time_constant: @}\n"});
  keys.push_back({"aero.rotor_drag", "aero: {rotor_drag: @}\n"});
  for (int i = 0; i < 3; ++i) {
    keys.push_back(
        {"aero.body_drag" + idx(i), "aero: {body_drag: " + vec(i, {"0.005", "0.005", "0.01"}) + "}\n"});
    keys.push_back({"wind.velocity" + idx(i), "wind: {velocity: " + vec(i, {"3", "0", "0"}) + "}\n"});
    keys.push_back(
        {"wind.gusts.std" + idx(i), "wind: {gusts: {std: " + vec(i, {"0.5", "0.5", "0.2"}) + "}}\n"});
  }
  keys.push_back({"wind.gusts.correlation_time", "wind: {gusts: {correlation_time: @}}\n"});
  keys.push_back({"wind.gusts.seed", "wind: {gusts: {seed: @}}\n"});
  for (const char* k : {"o", "theta", "v", "w"})
    keys.push_back(
        {std::string("sensors.noise_std.") + k, std::string("sensors: {noise_std: {") + k + ": @}}\n"});
  keys.push_back({"sensors.delay_samples", "sensors: {delay_samples: @}\n"});
  keys.push_back({"sensors.seed", "sensors: {seed: @}\n"});
  keys.push_back({"ground.height", "ground: {height: @}\n"});
  // The reference (and its deprecated spellings in controller.config).
  for (int i = 0; i < 3; ++i) {
    keys.push_back(
        {"reference.hover.o" + idx(i), "reference: {hover: {o: " + vec(i, {"0", "0", "-1"}) + "}}\n"});
    keys.push_back(
        {"reference.waypoints.points[1]" + idx(i),
         "reference: {waypoints: {points: [[0, 0, 0], " + vec(i, {"1", "0", "-1"}) + "], times: [0, 2]}}\n"});
    keys.push_back({"controller.config.o_des" + idx(i),
                    "controller: {config: {o_des: " + vec(i, {"0", "0", "-1"}) + "}}\n"});
  }
  // kind: {center: [0, 0, -1], name: value, ...} with the value of `at` replaced by '@'.
  const auto fields = [](const std::string& kind, const std::vector<std::pair<std::string, std::string>>& kv,
                         const std::string& at) {
    std::string y = "reference: {" + kind + ": {center: [0, 0, -1]";
    for (const auto& [k, v] : kv) y += ", " + k + ": " + (k == at ? "@" : v);
    return y + "}}\n";
  };
  for (const char* k : {"radius", "period", "phase"})
    keys.push_back({std::string("reference.circle.") + k,
                    fields("circle", {{"radius", "1"}, {"period", "6"}, {"phase", "0"}}, k)});
  for (const char* k : {"size", "period"})
    keys.push_back({std::string("reference.lemniscate.") + k,
                    fields("lemniscate", {{"size", "1"}, {"period", "8"}}, k)});
  keys.push_back(
      {"reference.waypoints.times[1]",
       "reference: {waypoints: {points: [[0, 0, 0], [1, 0, -1], [1, 1, -1]], times: [0, @, 1e5]}}\n"});
  keys.push_back({"reference.yaw", "reference: {hover: {o: [0, 0, 0]}, yaw: @}\n"});
  keys.push_back({"controller.config.z_des", "controller: {plugin: pd_hover, config: {z_des: @}}\n"});
  keys.push_back({"controller.config.yaw", "controller: {config: {yaw: @}}\n"});
  return keys;
}

// yaml with every '@' replaced by value (an off-diagonal inertia entry appears twice).
std::string substitute(std::string yaml, const std::string& value) {
  for (size_t at; (at = yaml.find('@')) != std::string::npos;) yaml.replace(at, 1, value);
  return yaml;
}

// The quantities derived from the vehicle that the mixer, the controller and the dynamics use.
bool vehicle_derived_finite(const Vehicle& v) {
  const Mixer m(v);
  const HoverPoint h = hover_point(v, m);
  return m.W().allFinite() && m.W_inv().allFinite() && std::isfinite(m.s_max()) && m.s_max() > 0 &&
         h.bounded.s_desired.allFinite() && v.J.inverse().allFinite() && std::isfinite(1 / v.m);
}

// If this fails, an extreme vehicle number is accepted with a W, W^-1, sigma_max^2, hover input or
// J^-1 that is not finite, or is refused under another key (for example kF: 1e308 reported as "the
// mixer W is singular (det W = -nan)" on vehicle).
TEST(SceneVehicleMagnitudes, EveryVehicleNumberLoadsFiniteOrNamesItsKey) {
  int loaded = 0, refused = 0;
  for (const NumericKey& k : numeric_keys()) {
    if (k.key.rfind("vehicle.", 0) != 0) continue;
    const bool is_axis = has(k.key, ".axis");
    for (const char* value : {"1e308", "-1e308", "1e-308", "5e-324", "1.7976931348623157e308", "1e50",
                              "1e-50", "1e51", "1e-51", "-1e-51"}) {
      const std::string yaml = substitute(k.yaml, value);
      try {
        const Scene s = parse_scene(yaml, "v.yaml");
        EXPECT_TRUE(vehicle_derived_finite(s.vehicle)) << yaml;
        ++loaded;
      } catch (const InputError& e) {
        ++refused;
        const double x = std::strtod(value, nullptr);
        const bool beyond_caps = std::abs(x) > kMaxVehicleMagnitude || std::abs(x) < kMinVehicleMagnitude;
        // Out of the caps: the key itself. Within them, a consequence for the vehicle as a whole
        // (cannot hover, singular W, triangle inequality) may be named on the vehicle, the inertia or
        // the rotors.
        if (beyond_caps && !is_axis)
          EXPECT_EQ(e.key(), k.key) << value << ": " << e.what();
        else
          EXPECT_EQ(k.key.rfind(e.key(), 0), 0u) << k.key << " = " << value << ": " << e.what();
      }
    }
  }
  EXPECT_GT(loaded, 0);
  EXPECT_GT(refused, 0);
}

// If this fails, some numeric key given an extreme value makes parse_scene throw something other than
// an InputError, or (under scripts/test.sh's UBSan with -fsanitize=float-cast-overflow) do undefined
// behaviour such as converting 1e308 to an integer; or the accepted scene's sample count is unsafe.
TEST(SceneNumericBattery, EveryNumericKeyEveryExtremeValue) {
  int loaded = 0, refused = 0;
  for (const NumericKey& k : numeric_keys()) {
    for (const char* value :
         {"1e308", "-1e308", "1e-308", "5e-324", "0", "-0.0", "9.3e18", "-9.3e18", "1e19", "4294967296",
          ".inf", ".nan", "1e-15", "1e309", "-1e-400", "9007199254740993"}) {
      const std::string yaml = substitute(k.yaml, value);
      try {
        const Scene s = parse_scene(yaml, "n.yaml");
        const long n = s.simulation.samples();
        EXPECT_GE(n, 2) << yaml;
        EXPECT_LE(n, kMaxSamples) << yaml;
        if (k.key.rfind("vehicle.", 0) == 0) {
          EXPECT_TRUE(vehicle_derived_finite(s.vehicle)) << yaml;
        }
        ++loaded;
      } catch (const InputError& e) {
        ++refused;
        // Named in the key's own section (vehicle, initial_state, ...).
        const std::string section = k.key.substr(0, k.key.find_first_of(".["));
        EXPECT_EQ(e.key().rfind(section, 0), 0u) << k.key << " = " << value << ": " << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << k.key << " = " << value << ": not an InputError: " << e.what();
      }
    }
  }
  EXPECT_GT(loaded, 0);
  EXPECT_GT(refused, 0);
}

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
