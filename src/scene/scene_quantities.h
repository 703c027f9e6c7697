// What each scene key measures, for the figures' titles and axes: its name, symbol and unit, kept beside
// the scene schema (scene_schema.h). Every key of the schema has an entry here, a number's with its
// unit (tests/scene_overrides_test.cc walks the schema and fails on a key without one), so a sweep over
// a new key cannot be drawn with a bare key path. The homework's notation: o, theta (ZYX: theta1 yaw,
// theta2 pitch, theta3 roll), v, w, sigma, kF, kM, tau.
#pragma once

#include <optional>
#include <string>

namespace hummingbird {

// One scalar scene value as a figure names it: "initial roll θ3 (deg)" is name "initial roll", symbol
// "θ", subscript "3", unit "deg".
struct Quantity {
  std::string name;       // "initial roll", "wind", "motor time constant".
  std::string symbol;     // "θ", "v", "τ"; may be empty ("ground height (m)"; a list index then follows
                          // the name: "camera position 1 (m)").
  std::string subscript;  // The symbol's subscript with the list index (1-based) after it: "3", "max", "g,1".
  std::string unit;       // "deg", "m/s", "× nominal"; "" for a pure number (dimensionless).
};

// The quantity a scalar key path names (the sweep's and --set's syntax: initial_state.theta_deg[2],
// "wind.velocity[0]", vehicle.rotors[1].position[0], plant.vehicle.mass_scale); nullopt for a key the
// schema does not describe as a number (name, simulation.integrator, controller.config.*, a whole
// list, an unknown key).
std::optional<Quantity> scene_quantity(const std::string& key);

// "name symbol_subscript (unit)" in plain UTF-8 text: "initial roll θ3 (deg)", "wind v1 (m/s)",
// "motor time constant τ (s)", "Simbody accuracy" (dimensionless: no parentheses); the key itself when
// scene_quantity knows none.
std::string quantity_label(const std::string& key);

// How the schema's key path `path` (scene_key_paths(): no list indices but vehicle.rotors[0]) is
// described: "number" (scene_quantity gives its name and unit, for a list its elements'), "text" (a
// name, a choice, a path, a flag) or "plugin" (controller.config: the plugin's own keys); "" when
// the table lacks it.
std::string scene_key_kind(const std::string& path);

}  // namespace hummingbird
