// Scene overrides (--set) and the schema table: an override is exactly an edit of the file, two of
// one value are refused, a refusal names the option and the key, and the schema's key paths are the
// keys the scene reader takes.
#include "scene/scene_overrides.h"

#include <gtest/gtest.h>

#include <string>

#include "scene/scene_keys.h"
#include "scene/scene_schema.h"

namespace hummingbird {
namespace {

const std::string kHover = std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml";

// If this fails, --set theta_deg[1]=10 is not the scene whose file gives 10 deg in radians.
TEST(SceneOverrides, ThetaDegreesAreTheReadersRadians) {
  const Scene s = load_scene(kHover, parse_overrides({"initial_state.theta_deg[1]=10", "simulation.duration=2"}));
  EXPECT_EQ(s.x0(kTheta + 1), 10 * (M_PI / 180));  // Exactly, as the reader makes theta_deg.
  EXPECT_EQ(s.x0(kTheta), -0.785398163397448);      // The other elements untouched.
  EXPECT_EQ(s.simulation.duration, 2);
  ASSERT_EQ(s.overrides.size(), 2u);
  EXPECT_EQ(s.overrides[0].canonical, "initial_state.theta[1]");
  const Scene plain = load_scene(kHover, {});
  EXPECT_TRUE(plain.overrides.empty());
  EXPECT_EQ(plain.simulation.duration, 10);  // The comparison above can fail: the file says 10.
}

// If this fails, a flow list does not replace the value whole (or theta_deg sits beside theta).
TEST(SceneOverrides, FlowValuesReplaceWholeValues) {
  const Scene s = load_scene(kHover, parse_overrides({"initial_state.theta_deg=[0, 90.5, 0]", "controller.config={Q: [1, 2]}"}));
  EXPECT_EQ(s.x0(kTheta + 1), 90.5 * (M_PI / 180));
  EXPECT_EQ(s.controller.config_json, R"({"Q":[1,2]})");
}

// If this fails, two overrides of one scene value would both be applied, the last silently winning.
TEST(SceneOverrides, DuplicatesAndPartsAreRefused) {
  for (const auto& pair : std::vector<std::vector<std::string>>{
           {"initial_state.theta[1]=0", "initial_state.theta_deg[01]=3"},
           {"simulation.duration=1", "simulation.duration=2"},
           {"initial_state.o=[0, 0, 0]", "initial_state.o[2]=1"},
           {"controller.config.Q[0]=1", "controller.config={}"},
           {"initial_state.theta_deg=[0, 0, 0]", "initial_state.theta[0]=1"}}) {
    try {
      parse_overrides(pair);
      ADD_FAILURE() << pair[0] << " and " << pair[1] << " were both taken";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "--set");
      EXPECT_EQ(e.key(), pair[1].substr(0, pair[1].find('=')));
    }
  }
  EXPECT_NO_THROW(parse_overrides({"initial_state.o[0]=1", "initial_state.o[1]=1"}));  // Distinct values.
}

// If this fails, a refused override is reported at a line of the edited text, or not as --set's.
TEST(SceneOverrides, RefusalsNameTheOptionAndKey) {
  const auto refusal = [](const std::string& kv) -> InputError {
    try {
      load_scene(kHover, parse_overrides({kv}));
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << kv << " was taken";
    return InputError("", "", 0, 0, "");
  };
  const InputError unknown = refusal("vehicle.mas=1");
  EXPECT_EQ(unknown.file(), "--set");
  EXPECT_EQ(unknown.key(), "vehicle.mas");
  EXPECT_EQ(unknown.line(), 0);
  EXPECT_NE(unknown.expected().find("did you mean 'mass'?"), std::string::npos) << unknown.what();
  EXPECT_NE(refusal("vehicle.mass=-1").expected().find("'-1' is refused"), std::string::npos);
  EXPECT_EQ(refusal("simulation.duration").key(), "simulation.duration");  // No '='.
  EXPECT_NE(refusal("simulation.dt=0.03").expected().find("whole number of control periods"), std::string::npos);
}

// If this fails, a key the completion offers is one the scene reader refuses (or the other way).
TEST(SceneSchema, EveryListedKeyIsAKeyTheReaderTakes) {
  const std::vector<std::string> keys = scene_key_paths();
  EXPECT_GE(keys.size(), 60u);
  for (const std::string& k : keys) {
    if (k.find("[0]") != std::string::npos) continue;  // Elements of the rotor list.
    try {
      load_scene(kHover, parse_overrides({k + "=0"}));
    } catch (const InputError& e) {
      EXPECT_EQ(e.expected().find("unknown key"), std::string::npos) << k << ": " << e.what();
    }
  }
  EXPECT_THROW(scene_keys("no_such_section"), std::logic_error);
}

}  // namespace
}  // namespace hummingbird
