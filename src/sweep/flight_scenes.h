// How a flight's two scenes are built from the sweep (internal to the sweep module): the base scene's
// YAML with the controller and every nominal axis set, parsed by parse_scene; then the plant, the
// same document with the plant block's vehicle keys and the plant axes applied. Used by make_flight
// and by the sweep file's checks (sweep_file.cc), which build the scenes of each axis at its ends.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sweep/sweep.h"

namespace hummingbird {

// plant.vehicle's keys that scale the nominal mass, kF and kM.
inline constexpr const char* kScaleKeys[] = {"mass_scale", "kF_scale", "kM_scale"};

// Thrown when a key cannot be set: which axis (-1: the plant block, -2: the controller) and why.
struct KeyProblem {
  int axis;
  std::string why;
};

// A YAML node as text.
std::string emit(const YAML::Node& doc);

// The nominal and plant scenes for `values` (NaN: that axis is not applied, for the checks). Throws
// KeyProblem, and InputError when the scene schema refuses a scene.
void build_scenes(const Sweep& sweep, int controller, const std::vector<double>& values, Scene* nominal,
                  Scene* plant);

}  // namespace hummingbird
