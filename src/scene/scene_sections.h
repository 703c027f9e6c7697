// The readers of a scene file's sections, one per top-level key, for parse_scene (scene.cc). Each
// takes the section's node, checks every key with SceneReader (scene_reader.h) and returns the
// settings with every default filled in. Internal to the scene module.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "scene/scene.h"
#include "scene/scene_reader.h"

namespace hummingbird {

Vehicle read_vehicle(const SceneReader& r, const YAML::Node& n);  // vehicle_reader.cc
State12 read_initial_state(const SceneReader& r, const YAML::Node& n);
SimulationSettings read_simulation(const SceneReader& r, const YAML::Node& n);
ControllerSettings read_controller(const SceneReader& r, const YAML::Node& n);
DivergenceLimits read_limits(const SceneReader& r, const YAML::Node& n);
Ground read_ground(const SceneReader& r, const YAML::Node& n);
// The vehicle may not start below the ground: neither its hub centre nor a rotor centre (n: the
// ground.height node, blamed).
void check_start_above_ground(const SceneReader& r, const YAML::Node& n, const Scene& s);
OutputSettings read_output(const SceneReader& r, const YAML::Node& n);
AnalysisSettings read_analysis(const SceneReader& r, const YAML::Node& n);
CompareSettings read_compare(const SceneReader& r, const YAML::Node& n);
MotorModel read_motors(const SceneReader& r, const YAML::Node& n);
AeroModel read_aero(const SceneReader& r, const YAML::Node& n);
WindModel read_wind(const SceneReader& r, const YAML::Node& n);
SensorModel read_sensors(const SceneReader& r, const YAML::Node& n);
// reference: (reference_reader.cc), checked and built once (a spec make_reference refuses is an
// InputError on its kind's key); a file: named relative to the scene file `r.file()`.
ReferenceSpec read_reference(const SceneReader& r, const YAML::Node& n);
// The deprecated spellings of the reference in controller.config (lqr_hover's o_des and yaw, pd_hover's
// z_des): moved into s->reference with a warning each, removed from s->controller.config_json; an
// InputError when a reference: section is given too. root: the scene document.
void move_deprecated_reference_keys(const SceneReader& r, const YAML::Node& root, Scene* s);
// A reference CSV (reference_csv.cc): header t,o1,o2,o3[,yaw], one row per time, into s->times,
// s->points and s->file_yaw. Errors name the CSV file, its line and the column.
void read_reference_csv(const std::string& path, ReferenceSpec* s);
// Sections and keys that have no effect without another one, each a warning naming both.
std::vector<std::string> no_effect_warnings(const Scene& s, const YAML::Node& root);

}  // namespace hummingbird
