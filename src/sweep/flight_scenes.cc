// The scenes of one flight (flight_scenes.h): the nominal scene the controller is made for, and the
// plant Simbody flies (the nominal with the sweep's plant error). Both are the base scene's text with
// keys set (set_scene_key), parsed again by parse_scene, so the scene schema checks every value.
#include "sweep/flight_scenes.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace hummingbird {

std::string emit(const YAML::Node& doc) {
  YAML::Emitter out;
  out << doc;
  return out.c_str();
}

namespace {

// The controller and every nominal axis (not NaN) set in doc.
void set_nominal_keys(YAML::Node doc, const Sweep& sweep, int controller, const std::vector<double>& values) {
  const std::string& plugin = sweep.controllers[controller].plugin;
  try {
    if (!plugin.empty()) set_scene_key(doc, "controller.plugin", plugin);
  } catch (const std::invalid_argument& e) {
    throw KeyProblem{-2, e.what()};
  }
  for (size_t i = 0; i < sweep.axes.size(); ++i) {
    if (sweep.axes[i].plant() || std::isnan(values[i])) continue;
    try {
      set_scene_key(doc, sweep.axes[i].key, shortest(values[i]));
    } catch (const std::invalid_argument& e) {
      throw KeyProblem{static_cast<int>(i), e.what()};
    }
  }
}

// One plant.vehicle key (name, YAML text) set in doc: a scale of the nominal mass, kF or kM, a number,
// or a whole list or mapping (inertia, rotors) that replaces the nominal one.
void set_plant_key(YAML::Node doc, const Vehicle& nv, const std::string& name, const std::string& text) {
  const YAML::Node v = YAML::Load(text);
  bool scale = false;
  for (const char* s : kScaleKeys) scale = scale || name == s;
  if (scale) {
    double f;
    if (!v.IsScalar() || !YAML::convert<double>::decode(v, f) || !std::isfinite(f) || !(f > 0))
      throw std::invalid_argument("plant.vehicle." + name + ": expected a positive number, got '" + text +
                                  "'");
    const std::string target = name.substr(0, name.size() - 6);  // mass, kF, kM.
    const double base = target == "mass" ? nv.m : target == "kF" ? nv.kF : nv.kM;
    set_scene_key(doc, "vehicle." + target, shortest(base * f));
  } else if (v.IsScalar()) {
    set_scene_key(doc, "vehicle." + name, text);
  } else {
    if (name.find_first_of(".[") != std::string::npos)
      throw std::invalid_argument("plant.vehicle." + name + ": expected a number");
    doc["vehicle"][name] = v;
  }
}

}  // namespace

void build_scenes(const Sweep& sweep, int controller, const std::vector<double>& values, Scene* nominal,
                  Scene* plant) {
  YAML::Node doc = YAML::Load(sweep.scene_flown);
  set_nominal_keys(doc, sweep, controller, values);
  *nominal = parse_scene(emit(doc), sweep.scene_path);
  nominal->overrides = sweep.overrides;
  if (sweep.controllers[controller].plugin.empty()) nominal->controller.plugin = sweep.base.controller.plugin;
  // The plant: explicit vehicle keys, then scales of the nominal mass, kF and kM.
  std::vector<std::pair<std::string, std::string>> keys = sweep.plant_vehicle;
  std::vector<int> from_axis(keys.size(), -1);
  for (size_t i = 0; i < sweep.axes.size(); ++i) {
    if (!sweep.axes[i].plant() || std::isnan(values[i])) continue;
    keys.emplace_back(sweep.axes[i].key.substr(std::string("plant.vehicle.").size()), shortest(values[i]));
    from_axis.push_back(static_cast<int>(i));
  }
  if (keys.empty()) {
    *plant = *nominal;
    return;
  }
  for (size_t k = 0; k < keys.size(); ++k) {
    try {
      set_plant_key(doc, nominal->vehicle, keys[k].first, keys[k].second);
    } catch (const std::invalid_argument& e) {
      throw KeyProblem{from_axis[k] >= 0 ? from_axis[k] : -1, e.what()};
    } catch (const YAML::Exception& e) {
      throw KeyProblem{from_axis[k] >= 0 ? from_axis[k] : -1, e.what()};
    }
  }
  *plant = parse_scene(emit(doc), sweep.scene_path + " (with the sweep's plant error)");
  plant->overrides = sweep.overrides;
}

FlightScenes make_flight(const Sweep& sweep, long index) {
  FlightScenes f;
  f.index = index;
  const long points = sweep.points();
  f.controller = static_cast<int>(index / points);
  f.values = sweep.values(index % points);
  try {
    build_scenes(sweep, f.controller, f.values, &f.nominal, &f.plant);
  } catch (const KeyProblem& p) {
    // The checks at load time make this unreachable for grid values; say so plainly if not.
    throw InputError(sweep.path, p.axis >= 0 ? sweep.axes[p.axis].key : "plant", 0, 0, p.why);
  }
  return f;
}

}  // namespace hummingbird
