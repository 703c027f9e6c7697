// The table of the scene schema (scene_schema.h): each mapping's path and the keys it allows, in the
// order the scene reference (docs) lists them.
#include "scene/scene_schema.h"

#include <stdexcept>
#include <utility>

namespace hummingbird {
namespace {

using Mapping = std::pair<std::string, std::vector<std::string>>;

const std::vector<Mapping>& schema() {
  static const std::vector<Mapping> kSchema = {
      {"",
       {"name", "vehicle", "initial_state", "simulation", "controller", "limits", "output", "analysis", "compare",
        "motors", "aero", "wind", "sensors", "ground", "reference"}},
      {"vehicle", {"mass", "gravity", "inertia", "kF", "kM", "sigma_max", "rotors", "arm_length"}},
      {"vehicle.rotors[]", {"position", "axis", "spin"}},
      {"initial_state", {"o", "theta", "theta_deg", "v", "w"}},
      {"simulation", {"duration", "dt", "integrator", "accuracy"}},
      {"controller", {"plugin", "config", "time_limit"}},
      {"limits", {"position", "speed", "angular_speed"}},
      {"output", {"fps", "width", "height", "camera", "antialias"}},
      {"output.camera", {"position", "target", "follow"}},
      {"analysis", {"discretization", "bounding_examples"}},
      {"compare", {"reference_accuracy", "simulation_accuracy", "singular_cos_theta2"}},
      {"motors", {"time_constant"}},
      {"aero", {"rotor_drag", "body_drag"}},
      {"wind", {"velocity", "gusts"}},
      {"wind.gusts", {"std", "correlation_time", "seed"}},
      {"sensors", {"noise_std", "delay_samples", "seed"}},
      {"sensors.noise_std", {"o", "theta", "v", "w"}},
      {"ground", {"height"}},
      {"reference", {"hover", "circle", "lemniscate", "waypoints", "file", "yaw"}},
      {"reference.hover", {"o"}},
      {"reference.circle", {"center", "radius", "period", "phase"}},
      {"reference.lemniscate", {"center", "size", "period"}},
      {"reference.waypoints", {"points", "times"}},
  };
  return kSchema;
}

const Mapping* find(const std::string& path) {
  for (const Mapping& m : schema())
    if (m.first == path) return &m;
  return nullptr;
}

// The paths under `prefix` (the mapping at schema path `at`), depth first.
void add_paths(const std::string& at, const std::string& prefix, std::vector<std::string>* out) {
  for (const std::string& key : find(at)->second) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    const std::string child = at.empty() ? key : at + "." + key;
    out->push_back(path);
    if (find(child)) add_paths(child, path, out);
    if (find(child + "[]"))  // A list of mappings: its first element stands for every one.
      add_paths(child + "[]", path + "[0]", out);
  }
}

}  // namespace

const std::vector<std::string>& scene_keys(const std::string& path) {
  const Mapping* m = find(path);
  if (!m) throw std::logic_error("scene schema: no mapping '" + path + "'");
  return m->second;
}

std::vector<std::string> scene_key_paths() {
  std::vector<std::string> out;
  add_paths("", "", &out);
  return out;
}

}  // namespace hummingbird
