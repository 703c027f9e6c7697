// The table of what each scene key measures (scene_quantities.h), one row per key of the scene schema
// (scene_schema.cc), in its order. A list's index goes into the symbol's subscript (1-based, as the
// homework counts o1, o2, o3); an index before the last (a rotor, a waypoint) fills the name's '#'.
#include "scene/scene_quantities.h"

#include <cctype>
#include <iterator>
#include <vector>

namespace hummingbird {
namespace {

enum class Kind { kNumber, kText, kPlugin };
// How a row's list indices are shown: none (a scalar), the last in the subscript (a vector), or an
// inertia matrix's two (J23; a diagonal's one index i as J_ii).
enum class Shape { kScalar, kVector, kNested, kInertia };

struct Row {
  const char* path;  // Schema key path without list indices: vehicle.rotors.position.
  Kind kind;
  const char* name = "";  // '#': the outer list position (rotor, waypoint), 1-based.
  const char* symbol = "";
  const char* subscript = "";  // The symbol's own subscript ("max", "g"); the index follows it.
  const char* unit = "";       // "1": a pure number.
  Shape shape = Shape::kScalar;
  std::vector<const char*> elements = {};  // Per index of a vector: a word after the name ("roll").
  std::vector<const char*> units = {};     // Per index of a vector whose elements differ in unit.
};

const char* const kPure = "1";

Row num(const char* path, const char* name, const char* symbol, const char* unit, Shape shape = Shape::kScalar,
        const char* subscript = "") {
  return Row{path, Kind::kNumber, name, symbol, subscript, unit, shape};
}
Row text(const char* path) { return Row{path, Kind::kText}; }

using S = Shape;
// Every schema key but the Euler angles and the bounding examples, whose elements differ (table()).
const Row kListed[] = {
    text("name"),
    num("vehicle.mass", "mass", "m", "kg"),
    num("vehicle.gravity", "gravity", "g", "m/s²"),
    num("vehicle.inertia", "inertia", "J", "kg m²", S::kInertia),
    num("vehicle.kF", "thrust coefficient", "k", "N/(rad/s)²", S::kScalar, "F"),
    num("vehicle.kM", "reaction-torque coefficient", "k", "N m/(rad/s)²", S::kScalar, "M"),
    num("vehicle.sigma_max", "largest spin rate", "σ", "rad/s", S::kScalar, "max"),
    num("vehicle.rotors.position", "rotor # position", "p", "m", S::kNested),
    num("vehicle.rotors.axis", "rotor # axis", "a", kPure, S::kNested),
    text("vehicle.rotors.spin"),
    num("vehicle.arm_length", "arm length", "l", "m"),
    num("initial_state.o", "initial position", "o", "m", S::kVector),
    num("initial_state.v", "initial velocity", "v", "m/s", S::kVector),
    num("initial_state.w", "initial angular velocity", "w", "rad/s", S::kVector),
    num("simulation.duration", "flight duration", "", "s"),
    num("simulation.dt", "control period", "Δt", "s"),
    text("simulation.integrator"),
    num("simulation.accuracy", "Simbody accuracy", "", kPure),
    text("controller.plugin"),
    {"controller.config", Kind::kPlugin},
    num("controller.time_limit", "update time limit", "", "s"),
    num("limits.position", "position limit", "|o|", "m", S::kScalar, "max"),
    num("limits.speed", "speed limit", "|v|", "m/s", S::kScalar, "max"),
    num("limits.angular_speed", "angular speed limit", "|w|", "rad/s", S::kScalar, "max"),
    num("output.fps", "frame rate", "", "frames/s"),
    num("output.width", "frame width", "", "pixels"),
    num("output.height", "frame height", "", "pixels"),
    num("output.camera.position", "camera position", "", "m", S::kVector),
    num("output.camera.target", "camera target", "", "m", S::kVector),
    text("output.camera.follow"),
    text("output.antialias"),
    text("analysis.discretization"),
    num("compare.reference_accuracy", "reference accuracy", "", kPure),
    num("compare.simulation_accuracy", "simulation accuracy", "", kPure),
    num("compare.singular_cos_theta2", "singular |cos θ2| below", "", kPure),
    num("motors.time_constant", "motor time constant", "τ", "s"),
    num("aero.rotor_drag", "rotor drag", "k", "kg/rad", S::kScalar, "d"),
    num("aero.body_drag", "body drag", "c", "N/(m/s)²", S::kVector),
    num("wind.velocity", "wind", "v", "m/s", S::kVector),
    num("wind.gusts.std", "gust standard deviation", "σ", "m/s", S::kVector, "g"),
    num("wind.gusts.correlation_time", "gust correlation time", "T", "s"),
    num("wind.gusts.seed", "gust seed", "", kPure),
    num("sensors.noise_std.o", "position noise std", "", "m"),
    num("sensors.noise_std.theta", "angle noise std", "", "rad"),
    num("sensors.noise_std.v", "velocity noise std", "", "m/s"),
    num("sensors.noise_std.w", "angular velocity noise std", "", "rad/s"),
    num("sensors.delay_samples", "sensor delay", "", "control periods"),
    num("sensors.seed", "sensor noise seed", "", kPure),
    num("ground.height", "ground height", "", "m"),
    num("reference.hover.o", "hover point", "o", "m", S::kVector),
    num("reference.circle.center", "circle centre", "c", "m", S::kVector),
    num("reference.circle.radius", "circle radius", "r", "m"),
    num("reference.circle.period", "circle period", "T", "s"),
    num("reference.circle.phase", "circle phase", "φ", "rad", S::kScalar, "0"),
    num("reference.lemniscate.center", "figure-8 centre", "c", "m", S::kVector),
    num("reference.lemniscate.size", "figure-8 size", "a", "m"),
    num("reference.lemniscate.period", "figure-8 period", "T", "s"),
    num("reference.waypoints.points", "waypoint #", "o", "m", S::kNested),
    num("reference.waypoints.times", "waypoint time", "t", "s", S::kVector),
    text("reference.file"),
    num("reference.yaw", "reference yaw", "θ", "rad", S::kScalar, "1"),
};

const std::vector<Row>& table() {
  static const std::vector<Row> kRows = [] {
    std::vector<Row> r(std::begin(kListed), std::end(kListed));
    // The ZYX Euler angles: one name per element (theta1 yaw, theta2 pitch, theta3 roll).
    for (const auto& [path, unit] : {std::pair{"initial_state.theta", "rad"}, std::pair{"initial_state.theta_deg", "deg"}}) {
      Row t = num(path, "initial", "θ", unit, S::kVector);
      t.elements = {"yaw", "pitch", "roll"};
      r.push_back(t);
    }
    Row examples = num("analysis.bounding_examples", "bounding example #", "ū", "", S::kNested);
    examples.units = {"N m", "N m", "N m", "N"};  // Three torques, then the thrust.
    r.push_back(examples);
    return r;
  }();
  return kRows;
}

const Row* find_row(const std::string& path) {
  for (const Row& r : table())
    if (path == r.path) return &r;
  return nullptr;
}

// A key path's names joined by '.' and its list indices, in order; false when it is not a key path.
bool split_key(const std::string& key, std::string* path, std::vector<long>* indices) {
  size_t i = 0;
  while (i < key.size()) {
    if (key[i] == '[') {
      const size_t close = key.find(']', i);
      if (close == std::string::npos || close == i + 1 || close - i > 7) return false;
      long v = 0;
      for (size_t j = i + 1; j < close; ++j) {
        if (!std::isdigit(static_cast<unsigned char>(key[j]))) return false;
        v = v * 10 + (key[j] - '0');
      }
      indices->push_back(v);
      i = close + 1;
    } else if (key[i] == '.') {
      ++i;
    } else {
      size_t j = i;
      while (j < key.size() && key[j] != '.' && key[j] != '[') ++j;
      *path += (path->empty() ? "" : ".") + key.substr(i, j - i);
      i = j;
    }
  }
  return !path->empty();
}

// The row's name with each '#' replaced by the next outer index (1-based).
std::string named(const char* name, const std::vector<long>& outer) {
  std::string out;
  size_t k = 0;
  for (const char* p = name; *p; ++p)
    if (*p == '#' && k < outer.size()) out += std::to_string(outer[k++] + 1);
    else out += *p;
  return out;
}

// A plant.vehicle key: what Simbody flies, a vehicle key or a scale of the nominal mass, kF or kM.
std::optional<Quantity> plant_quantity(const std::string& rest) {
  const std::string suffix = "_scale";
  if (rest.size() > suffix.size() && rest.compare(rest.size() - suffix.size(), suffix.size(), suffix) == 0) {
    const std::optional<Quantity> q = scene_quantity("vehicle." + rest.substr(0, rest.size() - suffix.size()));
    if (!q) return std::nullopt;
    return Quantity{"plant " + q->name + " scale", "", "", "× nominal"};
  }
  std::optional<Quantity> q = scene_quantity("vehicle." + rest);
  if (q) q->name = "plant " + q->name;
  return q;
}

}  // namespace

std::optional<Quantity> scene_quantity(const std::string& key) {
  if (key.rfind("plant.vehicle.", 0) == 0) return plant_quantity(key.substr(14));
  std::string path;
  std::vector<long> idx;
  if (!split_key(key, &path, &idx)) return std::nullopt;
  const Row* r = find_row(path);
  if (!r || r->kind != Kind::kNumber) return std::nullopt;
  const size_t want = r->shape == Shape::kScalar ? 0 : r->shape == Shape::kVector ? 1 : 2;
  if (idx.size() != want && !(r->shape == Shape::kInertia && idx.size() == 1)) return std::nullopt;
  Quantity q{named(r->name, idx), r->symbol, r->subscript, r->unit == std::string(kPure) ? "" : r->unit};
  if (idx.empty()) return q;
  const long last = idx.back();
  std::string index = std::to_string(last + 1);
  if (r->shape == Shape::kInertia)  // J_ij; a diagonal's element i is J_ii.
    index = idx.size() == 2 ? std::to_string(idx[0] + 1) + index : index + index;
  q.subscript += (q.subscript.empty() ? "" : ",") + index;
  if (!r->elements.empty()) {
    if (last >= static_cast<long>(r->elements.size())) return std::nullopt;
    q.name += std::string(" ") + r->elements[static_cast<size_t>(last)];
  }
  if (!r->units.empty()) {
    if (last >= static_cast<long>(r->units.size())) return std::nullopt;
    q.unit = r->units[static_cast<size_t>(last)];
  }
  return q;
}

std::string quantity_label(const std::string& key) {
  const std::optional<Quantity> q = scene_quantity(key);
  if (!q) return key;
  std::string label = q->name;
  if (!q->symbol.empty() || !q->subscript.empty()) label += " " + q->symbol + q->subscript;
  return q->unit.empty() ? label : label + " (" + q->unit + ")";
}

std::string scene_key_kind(const std::string& path) {
  std::string p;
  std::vector<long> idx;
  if (!split_key(path, &p, &idx)) return "";
  const Row* r = find_row(p);
  if (!r) return "";
  if (r->kind == Kind::kText) return "text";
  if (r->kind == Kind::kPlugin) return "plugin";
  const bool has_unit = *r->unit || !r->units.empty();
  return *r->name && has_unit ? "number" : "";
}

}  // namespace hummingbird
