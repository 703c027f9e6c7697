// The sweep file reader, the flights' values (grid and counter-based random numbers), the scene of
// each flight (the base scene's YAML with the values set, parsed by parse_scene so the scene schema
// checks it) and the metrics of a flown trajectory.
#include "sweep/sweep.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "scene/yaml_document.h"
#include "scene/yaml_reader.h"

namespace hummingbird {
namespace fs = std::filesystem;

std::string shortest(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

double shortest_near(double x) {
  if (!std::isfinite(x) || x == 0) return x;
  const double a = std::abs(x), up = std::nextafter(a, INFINITY);
  const double ulp = std::isinf(up) ? a - std::nextafter(a, 0.0) : up - a;
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, x);
    const double y = std::strtod(buf, nullptr);
    if (std::isfinite(y) && std::abs(y - x) <= ulp) return y;
  }
  return x;
}

double grid_value(double from, double to, long count, long k) {
  if (count <= 1 || k <= 0) return from;
  if (k >= count - 1) return to;
  const double t = static_cast<double>(k) / static_cast<double>(count - 1);
  // to - from overflows for ends near +-1.8e308; the weighted sum of the ends cannot.
  const double x = std::isfinite(to - from) ? from + (to - from) * t : from * (1 - t) + to * t;
  return shortest_near(x);
}

namespace {

uint64_t splitmix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

double random_unit(uint64_t seed, uint64_t point, uint64_t stream) {
  const uint64_t h = splitmix64(splitmix64(splitmix64(seed) ^ point) ^ stream);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

double random_value(const SweepAxis& axis, uint64_t seed, uint64_t point, int axis_index) {
  const uint64_t stream = 2 * static_cast<uint64_t>(axis_index);
  if (axis.kind == SweepAxis::Kind::kUniform) {
    const double u = random_unit(seed, point, stream);
    // b - a overflows for ends near +-1.8e308; the weighted sum of the ends cannot.
    return std::isfinite(axis.b - axis.a) ? axis.a + (axis.b - axis.a) * u : axis.a * (1 - u) + axis.b * u;
  }
  // Box-Muller: u1 in (0, 1] so the logarithm is finite.
  const double u1 = 1.0 - random_unit(seed, point, stream), u2 = random_unit(seed, point, stream + 1);
  return axis.a + axis.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

long Sweep::points() const {
  if (random) return samples;
  long n = 1;
  for (const auto& a : axes) n *= a.count;  // Checked against the caps when read.
  return n;
}

std::vector<std::string> Sweep::axes_overriding(const std::string& name) const {
  std::vector<std::string> out;
  std::string block;
  try {
    block = canonical_key("plant.vehicle." + name);
  } catch (const std::invalid_argument&) {
    return out;
  }
  for (const auto& a : axes) {
    const std::string& c = a.canonical;
    if (c == block || (c.size() > block.size() && c.compare(0, block.size(), block) == 0 &&
                       (c[block.size()] == '[' || c[block.size()] == '.')))
      out.push_back(a.key);
  }
  return out;
}

long Sweep::flights() const { return points() * static_cast<long>(controllers.size()); }

std::vector<double> Sweep::values(long point) const {
  std::vector<double> out(axes.size());
  if (random) {
    for (size_t i = 0; i < axes.size(); ++i)
      out[i] = random_value(axes[i], seed, static_cast<uint64_t>(point), static_cast<int>(i));
    return out;
  }
  // Row-major: the last axis varies fastest.
  long rest = point;
  for (size_t j = axes.size(); j-- > 0;) {
    const long k = rest % axes[j].count;
    rest /= axes[j].count;
    out[j] = grid_value(axes[j].a, axes[j].b, axes[j].count, k);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Setting a key in a scene document.

namespace {

struct Segment {
  bool is_index = false;
  std::string name;
  long index = 0;
};

std::vector<Segment> parse_key(const std::string& key) {
  std::vector<Segment> out;
  size_t i = 0;
  const auto bad = [&](const std::string& why) {
    throw std::invalid_argument("'" + key + "' is not a key path (" + why +
                                "); expected names joined by '.' with list elements as [i], e.g. "
                                "initial_state.theta_deg[1]");
  };
  if (key.empty()) bad("it is empty");
  while (i < key.size()) {
    if (key[i] == '[') {
      const size_t close = key.find(']', i);
      if (close == std::string::npos || close == i + 1) bad("an unclosed or empty [");
      long v = 0;
      for (size_t j = i + 1; j < close; ++j) {
        if (!std::isdigit(static_cast<unsigned char>(key[j]))) bad("a list index is not a whole number");
        if (v > 100000) bad("a list index is too large");
        v = v * 10 + (key[j] - '0');
      }
      if (out.empty()) bad("it starts with a list index");
      out.push_back({true, "", v});
      i = close + 1;
      if (i < key.size() && key[i] == '.') {
        ++i;
        if (i == key.size()) bad("it ends with '.'");
      }
      continue;
    }
    size_t j = i;
    while (j < key.size() && (std::isalnum(static_cast<unsigned char>(key[j])) || key[j] == '_')) ++j;
    if (j == i) bad("an empty name or an unexpected character");
    out.push_back({false, key.substr(i, j - i), 0});
    i = j;
    if (i < key.size() && key[i] == '.') {
      ++i;
      if (i == key.size()) bad("it ends with '.'");
    } else if (i < key.size() && key[i] != '[') {
      bad("an unexpected character '" + std::string(1, key[i]) + "'");
    }
  }
  return out;
}

std::string join_path(const std::vector<Segment>& segs, size_t n) {
  std::string out;
  for (size_t k = 0; k < n; ++k)
    out += segs[k].is_index ? "[" + std::to_string(segs[k].index) + "]" : (k ? "." : "") + segs[k].name;
  return out;
}

// initial_state.theta_deg -> theta: a base that gives degrees is turned into radians, each element
// v as the double v * (pi/180), exactly what the scene reader makes of theta_deg. (The other way,
// radians to degrees and back, is not exact.)
void theta_to_radians(YAML::Node root) {
  const YAML::Node& croot = root;
  const YAML::Node given_init = croot["initial_state"];
  if (!given_init.IsDefined() || !given_init.IsMap()) return;  // A missing key is a zombie node: test first.
  YAML::Node init = root["initial_state"];
  const YAML::Node& cinit = init;
  const YAML::Node given = cinit["theta_deg"];
  if (!given.IsDefined() || !given.IsSequence() || given.size() != 3) return;
  YAML::Node converted(YAML::NodeType::Sequence);
  for (size_t k = 0; k < 3; ++k) {
    double v;
    if (!given[k].IsScalar() || !YAML::convert<double>::decode(given[k], v)) return;  // The scene says why.
    converted.push_back(shortest(v * (M_PI / 180)));
  }
  init.remove("theta_deg");
  init["theta"] = converted;
}

bool is_theta_element(const std::vector<Segment>& segs) {
  return segs.size() == 3 && !segs[0].is_index && segs[0].name == "initial_state" && !segs[1].is_index &&
         (segs[1].name == "theta" || segs[1].name == "theta_deg") && segs[2].is_index;
}

}  // namespace

std::string canonical_key(const std::string& key) {
  std::vector<Segment> segs = parse_key(key);
  if (is_theta_element(segs)) segs[1].name = "theta";
  if (segs.size() == 3 && segs[0].name == "plant" && segs[1].name == "vehicle" && !segs[2].is_index)
    for (const char* q : {"mass", "kF", "kM"})
      if (segs[2].name == std::string(q) + "_scale") segs[2].name = q;
  return join_path(segs, segs.size());
}

void set_scene_key(YAML::Node root, const std::string& key, const std::string& value) {
  std::vector<Segment> segs = parse_key(key);
  if (!root.IsMap()) throw std::invalid_argument("the base scene is not a mapping");
  std::string text = value;
  if (is_theta_element(segs)) {
    theta_to_radians(root);
    if (segs[1].name == "theta_deg") {
      double deg;
      if (!YAML::convert<double>::decode(YAML::Node(value), deg))
        throw std::invalid_argument(key + ": expected a number, got '" + value + "'");
      text = shortest(deg * (M_PI / 180));
      segs[1].name = "theta";
    }
  }
  YAML::Node cur;
  cur.reset(root);
  for (size_t k = 0; k + 1 < segs.size(); ++k) {
    const Segment& s = segs[k];
    const Segment& next = segs[k + 1];
    const std::string here = join_path(segs, k + 1);
    const YAML::Node& ccur = cur;
    if (!s.is_index) {
      if (!cur.IsMap()) throw std::invalid_argument(join_path(segs, k) + " is not a mapping");
      const YAML::Node found = ccur[s.name];
      if (!found.IsDefined() || found.IsNull()) {
        if (next.is_index) {
          static const char* const kZeroLists[] = {"initial_state.o", "initial_state.v", "initial_state.w",
                                                   "initial_state.theta", "initial_state.theta_deg"};
          bool zero = false;
          for (const char* z : kZeroLists) zero = zero || here == z;
          if (!zero)
            throw std::invalid_argument("the base scene gives no list " + here +
                                        "; give the whole list there, then vary its elements");
          YAML::Node list(YAML::NodeType::Sequence);
          for (int i = 0; i < 3; ++i) list.push_back("0");
          cur[s.name] = list;
        } else {
          cur[s.name] = YAML::Node(YAML::NodeType::Map);
        }
      }
      const YAML::Node child = ccur[s.name];
      cur.reset(child);
    } else {
      if (!cur.IsSequence())
        throw std::invalid_argument(join_path(segs, k) + " is not a list in the base scene");
      if (s.index >= static_cast<long>(cur.size()))
        throw std::invalid_argument(join_path(segs, k) + " has " + std::to_string(cur.size()) +
                                    " elements in the base scene; there is no [" + std::to_string(s.index) +
                                    "]");
      const YAML::Node child = ccur[static_cast<size_t>(s.index)];
      cur.reset(child);
    }
  }
  const Segment& last = segs.back();
  const YAML::Node& ccur = cur;
  if (!last.is_index && !cur.IsMap())
    throw std::invalid_argument(join_path(segs, segs.size() - 1) + " is not a mapping");
  if (last.is_index) {
    if (!cur.IsSequence())
      throw std::invalid_argument(join_path(segs, segs.size() - 1) + " is not a list in the base scene");
    if (last.index >= static_cast<long>(cur.size()))
      throw std::invalid_argument(join_path(segs, segs.size() - 1) + " has " + std::to_string(cur.size()) +
                                  " elements in the base scene; there is no [" + std::to_string(last.index) +
                                  "]");
  }
  const YAML::Node existing = last.is_index ? ccur[static_cast<size_t>(last.index)] : ccur[last.name];
  if (existing.IsDefined() && (existing.IsMap() || existing.IsSequence()))
    throw std::invalid_argument(
        key + " is a " + (existing.IsMap() ? "mapping" : "list") + ", not a number; vary one of its " +
        (existing.IsMap() ? "keys" : "elements") + (existing.IsSequence() ? " (" + key + "[0], ...)" : ""));
  if (!last.is_index)
    cur[last.name] = text;
  else
    cur[static_cast<size_t>(last.index)] = text;
}

// ---------------------------------------------------------------------------------------------------
// The scenes of a flight.

namespace {

const char* const kScaleKeys[] = {"mass_scale", "kF_scale", "kM_scale"};

std::string emit(const YAML::Node& doc) {
  YAML::Emitter out;
  out << doc;
  return out.c_str();
}

// Thrown when a key cannot be set: which axis (-1: the plant block, -2: the controller) and why.
struct KeyProblem {
  int axis;
  std::string why;
};

// The nominal and plant scenes for `values` (NaN: that axis is not applied, for the checks).
void build_scenes(const Sweep& sweep, int controller, const std::vector<double>& values, Scene* nominal,
                  Scene* plant) {
  YAML::Node doc = YAML::Load(sweep.scene_text);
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
  *nominal = parse_scene(emit(doc), sweep.scene_path);
  if (plugin.empty()) nominal->controller.plugin = sweep.base.controller.plugin;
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
    const auto& [name, text] = keys[k];
    try {
      const YAML::Node v = YAML::Load(text);
      bool scale = false;
      for (const char* s : kScaleKeys) scale = scale || name == s;
      if (scale) {
        double f;
        if (!v.IsScalar() || !YAML::convert<double>::decode(v, f) || !std::isfinite(f) || !(f > 0))
          throw std::invalid_argument("plant.vehicle." + name + ": expected a positive number, got '" + text +
                                      "'");
        const Vehicle& nv = nominal->vehicle;
        const std::string target = name.substr(0, name.size() - 6);  // mass, kF, kM.
        const double base = target == "mass" ? nv.m : target == "kF" ? nv.kF : nv.kM;
        set_scene_key(doc, "vehicle." + target, shortest(base * f));
      } else if (v.IsScalar()) {
        set_scene_key(doc, "vehicle." + name, text);
      } else {
        // A whole list or mapping (inertia, rotors): replaces the nominal one.
        if (name.find_first_of(".[") != std::string::npos)
          throw std::invalid_argument("plant.vehicle." + name + ": expected a number");
        doc["vehicle"][name] = v;
      }
    } catch (const std::invalid_argument& e) {
      throw KeyProblem{from_axis[k] >= 0 ? from_axis[k] : -1, e.what()};
    } catch (const YAML::Exception& e) {
      throw KeyProblem{from_axis[k] >= 0 ? from_axis[k] : -1, e.what()};
    }
  }
  *plant = parse_scene(emit(doc), sweep.scene_path + " (with the sweep's plant error)");
}

// ---------------------------------------------------------------------------------------------------
// The sweep file.

using SweepReader = YamlReader;

// Two axes that set one scene value (initial_state.theta[0] and theta_deg[0], o[0] and o[00],
// plant.vehicle.mass and mass_scale), or one axis inside another's value, are refused.
void check_distinct(const SweepReader& r, const YAML::Node& key_node, const std::string& k,
                    const SweepAxis& axis, const std::vector<SweepAxis>& others) {
  for (size_t j = 0; j < others.size(); ++j) {
    const SweepAxis& o = others[j];
    const std::string first =
        "'" + o.key + "' (vary[" + std::to_string(j) + "], line " + std::to_string(o.line) + ")";
    if (o.canonical == axis.canonical)
      r.fail(key_node, k,
             "'" + axis.key + "' sets the same scene value as " + first +
                 (o.key == axis.key ? "" : " (both mean " + axis.canonical + ")") + "; vary each value once");
    const auto inside = [](const std::string& a, const std::string& b) {  // b is a part of a.
      return b.size() > a.size() && b.compare(0, a.size(), a) == 0 &&
             (b[a.size()] == '.' || b[a.size()] == '[');
    };
    if (inside(o.canonical, axis.canonical) || inside(axis.canonical, o.canonical))
      r.fail(key_node, k, "'" + axis.key + "' and " + first + " set parts of one scene value; vary only one");
  }
}

// The grid's values: count 1 means from alone (to must equal it), and every value must be finite.
void check_grid(const SweepReader& r, const YAML::Node& g, const std::string& k, const SweepAxis& axis) {
  if (axis.count == 1 && axis.b != axis.a)
    r.fail(g["to"], k + ".grid.to",
           "count 1 flies from alone, yet to (" + shortest(axis.b) + ") differs from from (" +
               shortest(axis.a) + "); give to = from, or a count of at least 2");
  for (long i = 0; i < axis.count; ++i)
    if (!std::isfinite(grid_value(axis.a, axis.b, axis.count, i)))
      r.fail(g, k + ".grid", "value " + std::to_string(i) + " of the grid is not a finite number");
}

std::string stem_of(const std::string& path) { return fs::path(path).stem().string(); }

// An axis of wind: on a base scene without aero drag varies nothing the plant feels: one warning.
void warn_no_effect(Sweep& s, int axis, const Scene& plant) {
  if (axis < 0 || s.axes[axis].canonical.rfind("wind.", 0) != 0) return;
  if (!plant.effects.wind.on() || plant.effects.aero.on()) return;
  const std::string w = s.path + ":" + std::to_string(s.axes[axis].line) + ": vary[" + std::to_string(axis) +
                        "].key: " + s.axes[axis].key +
                        " has no effect without aero: (the wind moves the vehicle only through "
                        "aero.rotor_drag and aero.body_drag, and the base scene " +
                        s.scene_path + " gives no drag)";
  if (std::find(s.warnings.begin(), s.warnings.end(), w) == s.warnings.end()) s.warnings.push_back(w);
}

}  // namespace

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

Sweep parse_sweep(const std::string& text, const std::string& path, const std::string& installed_dir) {
  const SweepReader r(path);
  const YAML::Node root = load_yaml_document(text, path, "sweep file");
  if (root.IsNull()) throw InputError(path, "", 0, 0, "the sweep file is empty; see sweeps/roa_tilt.yaml");
  r.map(root, "", {"name", "scene", "controllers", "vary", "samples", "seed", "plant", "success"});
  Sweep s;
  s.path = path;
  s.text = text;
  s.name = root["name"] ? r.string(root["name"], "name") : stem_of(path);
  if (const std::string problem = output_name_problem(s.name); !problem.empty())
    r.fail(root["name"], "name", problem + ", got '" + s.name.substr(0, 80) + "'");

  if (!root["scene"]) r.fail(root, "scene", "missing: the base scene file, relative to the sweep file");
  const std::string scene = r.string(root["scene"], "scene");
  const fs::path dir = fs::path(path).parent_path();
  s.scene_path = scene[0] == '/' || dir.empty() ? scene : (dir / scene).lexically_normal().string();
  std::error_code ec;
  if (scene[0] != '/' && !installed_dir.empty() && !fs::exists(s.scene_path, ec)) {
    const fs::path installed = fs::path(installed_dir) / scene;
    if (fs::is_regular_file(installed, ec)) {
      s.scene_installed = s.scene_path;
      s.scene_path = installed.lexically_normal().string();
    }
  }
  try {
    s.scene_text = read_yaml_file(s.scene_path, "scene file");
    s.base = parse_scene(s.scene_text, s.scene_path);
    s.base.controller.plugin = plugin_relative_to(s.base.controller.plugin, s.scene_path);
  } catch (const InputError& e) {
    r.fail(root["scene"], "scene", "the base scene is refused: " + std::string(e.what()));
  }

  if (const YAML::Node c = root["controllers"]) {
    if (!c.IsSequence() || c.size() == 0)
      r.fail(c, "controllers", "expected a list of controller plugin names or .so paths");
    if (c.size() > static_cast<size_t>(kMaxSweepControllers))
      r.fail(c, "controllers", "at most " + std::to_string(kMaxSweepControllers) + " controllers");
    for (size_t i = 0; i < c.size(); ++i) {
      const std::string key = "controllers[" + std::to_string(i) + "]";
      // A relative plugin path is relative to the sweep file, as scene: is.
      SweepController sc{plugin_relative_to(r.string(c[i], key), path), c[i].Mark().line + 1,
                         c[i].Mark().column + 1};
      for (const auto& other : s.controllers)
        if (other.plugin == sc.plugin) r.fail(c[i], key, "'" + sc.plugin + "' is listed twice");
      s.controllers.push_back(sc);
    }
  } else {
    s.controllers.push_back({"", 0, 0});
  }

  const YAML::Node vary = root["vary"];
  if (!vary)
    r.fail(root, "vary",
           "missing: the list of axes to vary, e.g. [{key: vehicle.mass, grid: {from: 0.4, to: 0.6, count: "
           "5}}]");
  if (!vary.IsSequence()) r.fail(vary, "vary", "expected a list of axes");
  if (vary.size() == 0) r.fail(vary, "vary", "is empty: give at least one axis");
  if (vary.size() > static_cast<size_t>(kMaxSweepAxes))
    r.fail(vary, "vary", "at most " + std::to_string(kMaxSweepAxes) + " axes");
  bool any_grid = false, any_random = false;
  double grid_points = 1;
  for (size_t i = 0; i < vary.size(); ++i) {
    const YAML::Node a = vary[i];
    const std::string k = "vary[" + std::to_string(i) + "]";
    r.map(a, k, {"key", "grid", "uniform", "normal"});
    SweepAxis axis;
    if (!a["key"]) r.fail(a, k + ".key", "missing: the scene key this axis varies, e.g. vehicle.mass");
    axis.key = r.string(a["key"], k + ".key");
    if (axis.key.size() > kMaxKeyLength || std::count(axis.key.begin(), axis.key.end(), '.') > 16)
      r.fail(a["key"], k + ".key",
             "expected a scene key of at most " + std::to_string(kMaxKeyLength) +
                 " characters and 16 levels, got " + shown_text(axis.key));
    try {
      axis.canonical = canonical_key(axis.key);
    } catch (const std::invalid_argument& e) {
      r.fail(a["key"], k + ".key", e.what());
    }
    for (const char* fixed : {"controller.plugin", "name"})
      if (axis.canonical == fixed || axis.canonical.rfind(std::string(fixed) + ".", 0) == 0 ||
          axis.canonical.rfind(std::string(fixed) + "[", 0) == 0)
        r.fail(a["key"], k + ".key",
               std::string("'") + fixed + "' cannot be varied" +
                   (std::string(fixed) == "name" ? " (the sweep's own name names its folder)"
                                                 : " (list the controllers under controllers: instead)"));
    axis.line = a["key"].Mark().line + 1;
    axis.column = a["key"].Mark().column + 1;
    check_distinct(r, a["key"], k + ".key", axis, s.axes);
    const int kinds = !!a["grid"] + !!a["uniform"] + !!a["normal"];
    if (kinds != 1)
      r.fail(a, k, "expected exactly one of grid: {from, to, count}, uniform: [a, b], normal: {mean, std}");
    if (const YAML::Node g = a["grid"]) {
      r.map(g, k + ".grid", {"from", "to", "count"});
      for (const char* need : {"from", "to", "count"})
        if (!g[need]) r.fail(g, k + ".grid." + need, "missing");
      axis.kind = SweepAxis::Kind::kGrid;
      axis.a = r.number(g["from"], k + ".grid.from");
      axis.b = r.number(g["to"], k + ".grid.to");
      axis.count = static_cast<long>(r.whole(g["count"], k + ".grid.count", 1, kMaxGridCount));
      check_grid(r, g, k, axis);
      grid_points *= axis.count;
      any_grid = true;
    } else if (const YAML::Node u = a["uniform"]) {
      if (!u.IsSequence() || u.size() != 2) r.fail(u, k + ".uniform", "expected [a, b]");
      axis.kind = SweepAxis::Kind::kUniform;
      axis.a = r.number(u[0], k + ".uniform[0]");
      axis.b = r.number(u[1], k + ".uniform[1]");
      if (!(axis.a <= axis.b)) r.fail(u, k + ".uniform", "expected a <= b");
      any_random = true;
    } else {
      const YAML::Node n = a["normal"];
      r.map(n, k + ".normal", {"mean", "std"});
      for (const char* need : {"mean", "std"})
        if (!n[need]) r.fail(n, k + ".normal." + need, "missing");
      axis.kind = SweepAxis::Kind::kNormal;
      axis.a = r.number(n["mean"], k + ".normal.mean");
      axis.b = r.number(n["std"], k + ".normal.std");
      if (axis.b < 0) r.fail(n["std"], k + ".normal.std", "expected a number >= 0");
      // Box-Muller's |z| is below 8.6 (u1 >= 2^-53): every sample lies within mean +- 9 std.
      if (!std::isfinite(std::abs(axis.a) + 9 * axis.b))
        r.fail(n["std"], k + ".normal.std",
               "mean +- 9 std (where the samples may reach) is beyond what a double can hold");
      any_random = true;
    }
    if (axis.plant() && axis.key.rfind("plant.vehicle.", 0) != 0)
      r.fail(a["key"], k + ".key", "a plant axis is plant.vehicle.<key> (e.g. plant.vehicle.mass_scale)");
    s.axes.push_back(axis);
  }
  if (any_grid && any_random)
    r.fail(vary, "vary",
           "mixes grid and random axes; a sweep is either a full grid or random samples (samples, seed)");
  s.random = any_random;
  if (s.random) {
    if (!root["seed"])
      r.fail(vary, "seed",
             "random axes need a seed: (a whole number), so every flight's values can be reproduced");
    if (!root["samples"]) r.fail(vary, "samples", "random axes need samples: (how many points to draw)");
    s.seed = static_cast<uint64_t>(r.whole(root["seed"], "seed", 0, kMaxSeed));
    s.samples = static_cast<long>(r.whole(root["samples"], "samples", 1, kMaxSweepFlights));
  } else {
    if (root["seed"]) r.fail(root["seed"], "seed", "a grid sweep has no seed (only random axes do)");
    if (root["samples"])
      r.fail(root["samples"], "samples",
             "a grid sweep has no samples (its size is the product of the counts)");
  }
  const double total = (s.random ? static_cast<double>(s.samples) : grid_points) * s.controllers.size();
  if (total > kMaxSweepFlights)
    r.fail(vary, "vary",
           "asks for " + shortest(total) + " flights (points x controllers), more than the " +
               std::to_string(kMaxSweepFlights) + " a sweep may have");

  if (const YAML::Node p = root["plant"]) {
    r.map(p, "plant", {"vehicle"});
    s.plant_line = p.Mark().line + 1;
    const YAML::Node v = p["vehicle"];
    if (v) {
      r.map(v, "plant.vehicle",
            {"mass_scale", "kF_scale", "kM_scale", "mass", "gravity", "inertia", "kF", "kM", "sigma_max",
             "rotors", "arm_length"});
      for (const auto& kv : v) {
        const std::string name = kv.first.Scalar();
        for (const char* sc : kScaleKeys)
          if (name == sc && v[name.substr(0, name.size() - 6)])
            r.fail(kv.first, "plant.vehicle." + name,
                   "give either " + name.substr(0, name.size() - 6) + " or " + name + ", not both");
        if (name == "mass_scale" || name == "kF_scale" || name == "kM_scale") {
          const double f = r.number(kv.second, "plant.vehicle." + name);
          if (!(f > 0)) r.fail(kv.second, "plant.vehicle." + name, "expected a positive number");
        }
        s.plant_vehicle.emplace_back(name, emit(kv.second));
      }
    }
  }

  if (const YAML::Node sc = root["success"]) {
    r.map(sc, "success", {"position", "angle", "by"});
    if (sc["position"]) s.success.position = r.number(sc["position"], "success.position");
    if (sc["angle"]) s.success.angle = r.number(sc["angle"], "success.angle");
    if (sc["by"]) s.success.by = r.number(sc["by"], "success.by");
    if (!(s.success.position > 0))
      r.fail(sc["position"], "success.position", "expected a positive distance (m)");
    if (!(s.success.angle > 0)) r.fail(sc["angle"], "success.angle", "expected a positive angle (rad)");
    if (s.success.by < 0 || s.success.by > s.base.simulation.duration)
      r.fail(sc["by"], "success.by",
             "expected a time from 0 to the base scene's duration, " + shortest(s.base.simulation.duration) +
                 " s");
  } else {
    s.success.by = s.base.simulation.duration / 2;
  }

  // Every axis against the scene schema: each applied alone, at its ends (the mean of a normal axis),
  // then all together at the first point.
  const auto blame = [&](int axis, const std::string& why) {
    if (axis >= 0) {
      const YAML::Node key_node = vary[axis]["key"];
      r.fail(key_node, "vary[" + std::to_string(axis) + "].key", s.axes[axis].key + ": " + why);
    }
    if (axis == -1) r.fail(root["plant"], "plant", why);
    r.fail(root["controllers"], "controllers", why);
  };
  const auto check = [&](int axis, const std::vector<double>& values) {
    Scene nominal, plant;
    try {
      build_scenes(s, 0, values, &nominal, &plant);
      warn_no_effect(s, axis, plant);
    } catch (const KeyProblem& p) {
      blame(p.axis, p.why);
    } catch (const InputError& e) {
      std::string why = e.expected();
      if (!e.key().empty() && e.key() != (axis >= 0 ? s.axes[axis].key : "")) why = e.key() + ": " + why;
      if (axis == -3) r.fail(vary, "vary", "the first flight's scene is refused: " + why);
      blame(axis, "the scene refuses it: " + why);
    }
  };
  const std::vector<double> none(s.axes.size(), std::nan(""));
  for (size_t c = 0; c < s.controllers.size(); ++c) {
    Scene nominal, plant;
    try {
      build_scenes(s, static_cast<int>(c), none, &nominal, &plant);
    } catch (const KeyProblem& p) {
      r.fail(root["controllers"], "controllers", p.why);
    } catch (const InputError& e) {
      if (c == 0 && s.controllers[0].plugin.empty())
        r.fail(root["plant"], "plant", "the scene refuses it: " + e.expected());
      r.fail(root["controllers"], "controllers[" + std::to_string(c) + "]",
             "the scene refuses it: " + e.expected());
    }
  }
  for (size_t i = 0; i < s.axes.size(); ++i) {
    const SweepAxis& a = s.axes[i];
    std::vector<double> ends;
    if (a.kind == SweepAxis::Kind::kNormal)
      ends = {a.a};
    else
      ends = {a.a, a.b};
    for (double v : ends) {
      std::vector<double> values = none;
      values[i] = v;
      check(static_cast<int>(i), values);
    }
  }
  check(-3, s.values(0));
  return s;
}

Sweep load_sweep(const std::string& path, const std::string& installed_dir) {
  return parse_sweep(read_yaml_file(path, "sweep file"), path, installed_dir);
}

// ---------------------------------------------------------------------------------------------------
// Metrics.

FlightMetrics flight_metrics(const RunResult& r, const Target& target, const SuccessCriterion& c) {
  FlightMetrics m;
  const auto& traj = r.trajectory;
  m.integrator_steps = r.integrator_steps;
  for (double f : r.saturation_fraction) m.saturation_fraction = std::max(m.saturation_fraction, f);
  if (traj.empty()) return m;
  const Tolerance tol{c.position, c.angle};
  long last_out = -1;
  for (size_t i = 0; i < traj.size(); ++i) {
    const Sample& s = traj[i];
    const double ct = std::cos(s.x(kTheta + 1)) * std::cos(s.x(kTheta + 2));
    m.max_tilt = std::max(m.max_tilt, std::acos(std::clamp(ct, -1.0, 1.0)));
    m.peak_sigma = std::max(m.peak_sigma, s.input.sigma.maxCoeff());
    if (!within(s.x, target, tol)) last_out = static_cast<long>(i);
  }
  m.final_position_error = position_error(traj.back().x, target);
  m.final_angle_error = attitude_error(traj.back().x, target);
  if (r.ok() && last_out + 1 < static_cast<long>(traj.size())) m.settle_time = traj[last_out + 1].t;
  // A flight that ends before `by` has no window to judge: not a success.
  m.success =
      r.ok() && !traj.empty() && traj.back().t >= c.by - 1e-12 && (last_out < 0 || traj[last_out].t < c.by);
  return m;
}

const std::vector<std::string> kVerdicts = {"success", "near_miss", "far", "crashed", "diverged", "error"};

const char* flight_verdict(const std::string& status, const FlightMetrics& m, const SuccessCriterion& c) {
  if (status == "completed") {
    if (m.success) return "success";
    // NaN compares false: a non-finite end is far.
    const bool near =
        m.final_position_error <= kFarFactor * c.position && m.final_angle_error <= kFarFactor * c.angle;
    return near ? "near_miss" : "far";
  }
  if (status == "crashed") return "crashed";
  if (status == "diverged") return "diverged";
  return "error";
}

}  // namespace hummingbird
