// Scene key paths: one scene value named the way sweep axes and `--set` name it
// (initial_state.theta_deg[1], vehicle.inertia[2], controller.config.Q): parsing a path, its one
// canonical spelling, and setting it in a scene document (the sweeps' flights and the command line's
// overrides are built this way, then parsed again by parse_scene so the schema checks every value).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace hummingbird {

// Sets one scalar key path (name(.name|[i])*) in a scene document to `value` (YAML text). Varying an
// element of initial_state.theta_deg on a document that gives theta (rad) turns theta into theta_deg
// first (and the other way round); a missing initial_state list starts as zeros. Throws
// std::invalid_argument saying why the key cannot be set.
void set_scene_key(YAML::Node root, const std::string& key, const std::string& value);

// The same for any YAML value (a flow value's text: 8, pd_hover, [1, 2, 3], {a: 1}): a scalar is set
// as set_scene_key sets it; a list or mapping replaces the key's value whole (initial_state.theta_deg
// given whole replaces initial_state.theta, and the other way round). Throws std::invalid_argument
// for a key path that cannot be set or a value that is not YAML.
void set_scene_value(YAML::Node root, const std::string& key, const std::string& yaml_value);

// The one spelling of the scene value a key sets: list indices without leading zeros (o[00] is o[0]),
// initial_state.theta_deg (whole or an element) as initial_state.theta, plant.vehicle.<q>_scale as
// plant.vehicle.<q> (q: mass, kF, kM). Two keys set one value exactly when their canonical keys are
// equal. Throws std::invalid_argument when the key is not a key path.
std::string canonical_key(const std::string& key);

// Whether canonical key `part` names a part of canonical key `whole` (initial_state.o[1] of
// initial_state.o, controller.config.Q of controller).
bool key_inside(const std::string& whole, const std::string& part);

// Shortest text that reads back to the same double.
std::string shortest(double x);

}  // namespace hummingbird
