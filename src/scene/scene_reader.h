// The key and value checks a scene file's readers share: class SceneReader adds to YamlReader the
// scene's own kinds of value (positive numbers, ranges, lists of three, choices, the vehicle's
// magnitude caps), each failure an InputError naming file, key, line and what was expected. Also the
// number text of every scene message and controller.config's YAML-to-JSON conversion. Internal to
// the scene module (scene.cc, scene_sections.cc, vehicle_reader.cc).
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/yaml_reader.h"

namespace hummingbird {

// The shortest text that reads back as x: 0.01 (not 0.01000000000000000021), 86400, 1e50, 1e-14.
std::string format_number(double x);

class SceneReader : public YamlReader {
 public:
  using YamlReader::YamlReader;

  // x, read from n, as a vehicle number: 0 or of magnitude within [kMinVehicleMagnitude,
  // kMaxVehicleMagnitude], so that W, W^-1, the hover input and the dynamics stay finite.
  double vehicle_magnitude(const YAML::Node& n, const std::string& key, double x, bool zero_allowed) const;
  Eigen::Vector3d vehicle_vec3(const YAML::Node& n, const std::string& key) const;
  double positive(const YAML::Node& n, const std::string& key) const;
  // A number in [lo, hi] (hi_open: [lo, hi)); `what` names the quantity and its unit for the message.
  double in_range(const YAML::Node& n, const std::string& key, double lo, double hi, bool hi_open,
                  const std::string& what) const;
  // Reads map[name] into *out when the key is present, as a positive number; keeps the default otherwise.
  void positive_if_given(const YAML::Node& map, const std::string& prefix, const char* name,
                         double* out) const;
  double non_negative(const YAML::Node& n, const std::string& key) const;
  int positive_int(const YAML::Node& n, const std::string& key, int max) const;
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, size_t count) const;
  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const;
  bool boolean(const YAML::Node& n, const std::string& key) const;
  std::string choice(const YAML::Node& n, const std::string& key,
                     const std::vector<std::string>& allowed) const;
};

// controller.config as JSON: quoted scalars stay text; others become a whole number, a finite
// number or a boolean when they read as one, else text.
nlohmann::json to_json(const YAML::Node& n);

}  // namespace hummingbird
