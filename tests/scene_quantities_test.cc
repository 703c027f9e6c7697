// The figures' table of what each scene key measures (scene/scene_quantities.h) against the scene
// schema: every key of the schema is described, every number with a name and a unit, so a sweep over
// any key gets a labelled axis; the labels the figures print for the common keys.
#include "scene/scene_quantities.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "scene/scene_schema.h"

namespace hummingbird {
namespace {

// A schema path with no key below it (a value, not a mapping).
bool leaf(const std::vector<std::string>& paths, const std::string& p) {
  for (const std::string& q : paths)
    if (q.size() > p.size() && q.compare(0, p.size(), p) == 0 && (q[p.size()] == '.' || q[p.size()] == '['))
      return false;
  return true;
}

// The quantity of a number's key with as many list indices as it takes (none, [0], [0][0]).
std::optional<Quantity> with_indices(const std::string& path) {
  for (const char* idx : {"", "[0]", "[0][0]"})
    if (auto q = scene_quantity(path + idx)) return q;
  return std::nullopt;
}

// If this fails, a key of the scene schema has no entry in the quantity table (add its name, symbol
// and unit to src/scene/scene_quantities.cc, or mark it text), or a number's entry lacks its unit.
TEST(SceneQuantities, EveryKeyOfTheSchemaIsDescribedAndEveryNumberHasAUnit) {
  const std::vector<std::string> paths = scene_key_paths();
  std::set<std::string> numbers;
  for (const std::string& p : paths) {
    if (!leaf(paths, p)) continue;
    const std::string kind = scene_key_kind(p);
    ASSERT_TRUE(kind == "number" || kind == "text" || kind == "plugin") << p << ": not in the quantity table";
    if (kind != "number") continue;
    const std::optional<Quantity> q = with_indices(p);
    ASSERT_TRUE(q) << p << ": no quantity for the key or its elements";
    EXPECT_FALSE(q->name.empty()) << p;
    numbers.insert(p);
  }
  // The walk reached the keys a sweep varies most, each a number.
  for (const char* k : {"initial_state.theta_deg", "initial_state.o", "wind.velocity", "wind.gusts.std",
                        "motors.time_constant", "ground.height", "reference.circle.period", "reference.hover.o",
                        "reference.waypoints.times", "vehicle.mass", "aero.rotor_drag", "sensors.noise_std.o"})
    EXPECT_TRUE(numbers.count(k)) << k;
  EXPECT_GE(numbers.size(), 45u);
  // Every number but the pure ones has a unit.
  for (const std::string& p : numbers) {
    const std::optional<Quantity> q = with_indices(p);
    const bool pure = p.find("accuracy") != std::string::npos || p.find("seed") != std::string::npos ||
                      p == "compare.singular_cos_theta2" || p == "vehicle.rotors[0].axis";
    EXPECT_EQ(q->unit.empty(), pure) << p << ": unit '" << q->unit << "'";
  }
}

// If this fails, the figures name a common sweep axis otherwise than the examples.
TEST(SceneQuantities, LabelsNameTheQuantitySymbolAndUnit) {
  EXPECT_EQ(quantity_label("initial_state.theta_deg[2]"), "initial roll θ3 (deg)");
  EXPECT_EQ(quantity_label("initial_state.theta[0]"), "initial yaw θ1 (rad)");
  EXPECT_EQ(quantity_label("wind.velocity[0]"), "wind v1 (m/s)");
  EXPECT_EQ(quantity_label("motors.time_constant"), "motor time constant τ (s)");
  EXPECT_EQ(quantity_label("ground.height"), "ground height (m)");
  EXPECT_EQ(quantity_label("reference.circle.period"), "circle period T (s)");
  EXPECT_EQ(quantity_label("initial_state.o[2]"), "initial position o3 (m)");
  EXPECT_EQ(quantity_label("vehicle.inertia[1]"), "inertia J22 (kg m²)");
  EXPECT_EQ(quantity_label("vehicle.inertia[0][2]"), "inertia J13 (kg m²)");
  EXPECT_EQ(quantity_label("vehicle.rotors[1].position[0]"), "rotor 2 position p1 (m)");
  EXPECT_EQ(quantity_label("reference.waypoints.points[2][1]"), "waypoint 3 o2 (m)");
  EXPECT_EQ(quantity_label("analysis.bounding_examples[0][3]"), "bounding example 1 ū4 (N)");
  EXPECT_EQ(quantity_label("wind.gusts.std[2]"), "gust standard deviation σg,3 (m/s)");
  EXPECT_EQ(quantity_label("plant.vehicle.mass"), "plant mass m (kg)");
  EXPECT_EQ(quantity_label("plant.vehicle.kF_scale"), "plant thrust coefficient scale (× nominal)");
  EXPECT_EQ(quantity_label("simulation.accuracy"), "Simbody accuracy");
  // A key the table does not know keeps its own text: the comparisons above can fail.
  EXPECT_EQ(quantity_label("controller.config.kp_z"), "controller.config.kp_z");
  EXPECT_FALSE(scene_quantity("initial_state.theta_deg[3]"));  // No fourth Euler angle.
  EXPECT_FALSE(scene_quantity("vehicle.mass[0]"));
  EXPECT_FALSE(scene_quantity("name"));
  EXPECT_EQ(scene_key_kind("vehicle.no_such_key"), "");
}

// If this fails, a shipped sweep varies a key the figures cannot name.
TEST(SceneQuantities, EveryShippedSweepsAxisHasAQuantity) {
  for (const char* sweep : {"roa_tilt", "mass_error", "monte_carlo", "roa_flip", "circle_period", "tiny", "wind"}) {
    std::ifstream in(std::string(HB_SOURCE_DIR) + "/sweeps/" + sweep + ".yaml");
    ASSERT_TRUE(in) << sweep;
    int axes = 0;
    // An axis line: "  - key: K", "  - {key: K, ...}" or with K quoted. (Parsed by hand: GCC 12's
    // std::regex trips -Wmaybe-uninitialized under the sanitizer build.)
    for (std::string line; std::getline(in, line);) {
      std::string rest = line.rfind("  - ", 0) == 0 ? line.substr(4) : "";
      if (!rest.empty() && rest[0] == '{') rest = rest.substr(1);
      if (rest.rfind("key: ", 0) != 0) continue;
      rest = rest.substr(5);
      if (!rest.empty() && rest[0] == '"') rest = rest.substr(1);
      const std::string key = rest.substr(0, rest.find_first_of("\",} "));
      EXPECT_TRUE(scene_quantity(key)) << sweep << ": " << key;
      ++axes;
    }
    EXPECT_GE(axes, 2) << sweep;
  }
}

}  // namespace
}  // namespace hummingbird
