// The sweep file: parse_sweep reads and checks each top-level key in turn (name, scene, controllers,
// vary with its grid or random axes and the points they make, plant, success), every problem an
// InputError naming the sweep file, line, column and key; then every axis is tried against the scene
// schema at its ends (SceneChecks), so that a sweep that loads has flights the scene reader accepts.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "scene/scene_overrides.h"
#include "scene/yaml_document.h"
#include "scene/yaml_reader.h"
#include "sweep/flight_scenes.h"
#include "sweep/sweep.h"

namespace hummingbird {
namespace fs = std::filesystem;
namespace {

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

// samples: and seed: for random axes; a grid has neither.
void read_points(const SweepReader& r, const YAML::Node& root, const YAML::Node& vary, Sweep* s) {
  if (s->random) {
    if (!root["seed"])
      r.fail(vary, "seed",
             "random axes need a seed: (a whole number), so every flight's values can be reproduced");
    if (!root["samples"]) r.fail(vary, "samples", "random axes need samples: (how many points to draw)");
    s->seed = static_cast<uint64_t>(r.whole(root["seed"], "seed", 0, kMaxSeed));
    s->samples = static_cast<long>(r.whole(root["samples"], "samples", 1, kMaxSweepFlights));
  } else {
    if (root["seed"]) r.fail(root["seed"], "seed", "a grid sweep has no seed (only random axes do)");
    if (root["samples"])
      r.fail(root["samples"], "samples",
             "a grid sweep has no samples (its size is the product of the counts)");
  }
}

// name: (or the sweep file's stem), which names the output folder.
void read_name(const SweepReader& r, const YAML::Node& root, Sweep* s) {
  s->name = root["name"] ? r.string(root["name"], "name") : stem_of(s->path);
  if (const std::string problem = output_name_problem(s->name); !problem.empty())
    r.fail(root["name"], "name", problem + ", got '" + s->name.substr(0, 80) + "'");
}

// scene: the base scene, relative to the sweep file (else the installed copy), read and parsed once.
void read_scene(const SweepReader& r, const YAML::Node& root, const std::string& installed_dir, Sweep* s) {
  if (!root["scene"]) r.fail(root, "scene", "missing: the base scene file, relative to the sweep file");
  const std::string scene = r.string(root["scene"], "scene");
  const fs::path dir = fs::path(s->path).parent_path();
  s->scene_path = scene[0] == '/' || dir.empty() ? scene : (dir / scene).lexically_normal().string();
  std::error_code ec;
  if (scene[0] != '/' && !installed_dir.empty() && !fs::exists(s->scene_path, ec)) {
    const fs::path installed = fs::path(installed_dir) / scene;
    if (fs::is_regular_file(installed, ec)) {
      s->scene_installed = s->scene_path;
      s->scene_path = installed.lexically_normal().string();
    }
  }
  try {
    s->scene_text = read_yaml_file(s->scene_path, "scene file");
    s->base = parse_scene(s->scene_text, s->scene_path);
  } catch (const InputError& e) {
    r.fail(root["scene"], "scene", "the base scene is refused: " + std::string(e.what()));
  }
  // The overrides' own refusals name --set: they are the command line's, not the sweep file's.
  s->scene_flown = apply_overrides(s->scene_text, s->scene_path, s->overrides);
  if (!s->overrides.empty()) s->base = parse_scene(s->scene_flown, s->scene_path);
  s->base.overrides = s->overrides;
  s->base.controller.plugin = plugin_relative_to(s->base.controller.plugin, s->scene_path);
}

// --set against the sweep file: a value an axis varies is set in one place only, and a sweep that
// lists its controllers takes none from the base scene.
void check_overrides(const SweepReader& r, const YAML::Node& root, const YAML::Node& vary, const Sweep& s) {
  for (size_t i = 0; i < s.axes.size(); ++i) {
    const SweepAxis& a = s.axes[i];
    if (a.plant()) continue;  // The plant's error, not the nominal value --set gives.
    if (const SceneOverride* o = overlapping(s.overrides, a.canonical))
      r.fail(vary[i]["key"], "vary[" + std::to_string(i) + "].key",
             "'" + a.key + "' varies the scene value " + kSetOption + " " + o->key + "=" + o->value +
                 " sets; give it in one place (drop the " + kSetOption + " or the axis)");
  }
  if (root["controllers"])
    if (const SceneOverride* o = overlapping(s.overrides, "controller.plugin"))
      throw InputError(kSetOption, o->key, 0, 0,
                       "the sweep file " + s.path + " lists its controllers (controllers:, line " +
                           std::to_string(root["controllers"].Mark().line + 1) +
                           "), which replace the base scene's controller.plugin; list it there instead");
}

// controllers: plugin names or paths, each once; none given: the base scene's controller.
void read_controllers(const SweepReader& r, const YAML::Node& root, Sweep* s) {
  const YAML::Node c = root["controllers"];
  if (!c) {
    s->controllers.push_back({"", 0, 0});
    return;
  }
  if (!c.IsSequence() || c.size() == 0)
    r.fail(c, "controllers", "expected a list of controller plugin names or .so paths");
  if (c.size() > static_cast<size_t>(kMaxSweepControllers))
    r.fail(c, "controllers", "at most " + std::to_string(kMaxSweepControllers) + " controllers");
  for (size_t i = 0; i < c.size(); ++i) {
    const std::string key = "controllers[" + std::to_string(i) + "]";
    // A relative plugin path is relative to the sweep file, as scene: is.
    SweepController sc{plugin_relative_to(r.string(c[i], key), s->path), c[i].Mark().line + 1,
                       c[i].Mark().column + 1};
    for (const auto& other : s->controllers)
      if (other.plugin == sc.plugin) r.fail(c[i], key, "'" + sc.plugin + "' is listed twice");
    s->controllers.push_back(sc);
  }
}

// vary[i].key: a key path of bounded size, neither the controller nor the name, set by no other axis.
void read_axis_key(const SweepReader& r, const YAML::Node& a, const std::string& k,
                   const std::vector<SweepAxis>& others, SweepAxis* axis) {
  if (!a["key"]) r.fail(a, k + ".key", "missing: the scene key this axis varies, e.g. vehicle.mass");
  axis->key = r.string(a["key"], k + ".key");
  if (axis->key.size() > kMaxKeyLength || std::count(axis->key.begin(), axis->key.end(), '.') > 16)
    r.fail(a["key"], k + ".key",
           "expected a scene key of at most " + std::to_string(kMaxKeyLength) +
               " characters and 16 levels, got " + shown_text(axis->key));
  try {
    axis->canonical = canonical_key(axis->key);
  } catch (const std::invalid_argument& e) {
    r.fail(a["key"], k + ".key", e.what());
  }
  for (const char* fixed : {"controller.plugin", "name"})
    if (axis->canonical == fixed || axis->canonical.rfind(std::string(fixed) + ".", 0) == 0 ||
        axis->canonical.rfind(std::string(fixed) + "[", 0) == 0)
      r.fail(a["key"], k + ".key",
             std::string("'") + fixed + "' cannot be varied" +
                 (std::string(fixed) == "name" ? " (the sweep's own name names its folder)"
                                               : " (list the controllers under controllers: instead)"));
  axis->line = a["key"].Mark().line + 1;
  axis->column = a["key"].Mark().column + 1;
  check_distinct(r, a["key"], k + ".key", *axis, others);
}

// grid: {from, to, count}.
void read_grid(const SweepReader& r, const YAML::Node& g, const std::string& k, SweepAxis* axis) {
  r.map(g, k + ".grid", {"from", "to", "count"});
  for (const char* need : {"from", "to", "count"})
    if (!g[need]) r.fail(g, k + ".grid." + need, "missing");
  axis->kind = SweepAxis::Kind::kGrid;
  axis->a = r.number(g["from"], k + ".grid.from");
  axis->b = r.number(g["to"], k + ".grid.to");
  axis->count = static_cast<long>(r.whole(g["count"], k + ".grid.count", 1, kMaxGridCount));
  check_grid(r, g, k, *axis);
}

// uniform: [a, b].
void read_uniform(const SweepReader& r, const YAML::Node& u, const std::string& k, SweepAxis* axis) {
  if (!u.IsSequence() || u.size() != 2) r.fail(u, k + ".uniform", "expected [a, b]");
  axis->kind = SweepAxis::Kind::kUniform;
  axis->a = r.number(u[0], k + ".uniform[0]");
  axis->b = r.number(u[1], k + ".uniform[1]");
  if (!(axis->a <= axis->b)) r.fail(u, k + ".uniform", "expected a <= b");
}

// normal: {mean, std}.
void read_normal(const SweepReader& r, const YAML::Node& n, const std::string& k, SweepAxis* axis) {
  r.map(n, k + ".normal", {"mean", "std"});
  for (const char* need : {"mean", "std"})
    if (!n[need]) r.fail(n, k + ".normal." + need, "missing");
  axis->kind = SweepAxis::Kind::kNormal;
  axis->a = r.number(n["mean"], k + ".normal.mean");
  axis->b = r.number(n["std"], k + ".normal.std");
  if (axis->b < 0) r.fail(n["std"], k + ".normal.std", "expected a number >= 0");
  // Box-Muller's |z| is below 8.6 (u1 >= 2^-53): every sample lies within mean +- 9 std.
  if (!std::isfinite(std::abs(axis->a) + 9 * axis->b))
    r.fail(n["std"], k + ".normal.std",
           "mean +- 9 std (where the samples may reach) is beyond what a double can hold");
}

// One axis, vary[i] (k), after the axes before it (others).
SweepAxis read_axis(const SweepReader& r, const YAML::Node& a, const std::string& k,
                    const std::vector<SweepAxis>& others) {
  r.map(a, k, {"key", "grid", "uniform", "normal"});
  SweepAxis axis;
  read_axis_key(r, a, k, others, &axis);
  const int kinds = !!a["grid"] + !!a["uniform"] + !!a["normal"];
  if (kinds != 1)
    r.fail(a, k, "expected exactly one of grid: {from, to, count}, uniform: [a, b], normal: {mean, std}");
  if (const YAML::Node g = a["grid"])
    read_grid(r, g, k, &axis);
  else if (const YAML::Node u = a["uniform"])
    read_uniform(r, u, k, &axis);
  else
    read_normal(r, a["normal"], k, &axis);
  if (axis.plant() && axis.key.rfind("plant.vehicle.", 0) != 0)
    r.fail(a["key"], k + ".key", "a plant axis is plant.vehicle.<key> (e.g. plant.vehicle.mass_scale)");
  return axis;
}

// vary: the axes, all grid or all random; then the points: a grid's product of counts, or samples:
// from seed:; within kMaxSweepFlights with the controllers. Returns the vary node.
YAML::Node read_vary(const SweepReader& r, const YAML::Node& root, Sweep* s) {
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
    s->axes.push_back(read_axis(r, vary[i], "vary[" + std::to_string(i) + "]", s->axes));
    const SweepAxis& axis = s->axes.back();
    if (axis.kind == SweepAxis::Kind::kGrid) grid_points *= axis.count;
    (axis.kind == SweepAxis::Kind::kGrid ? any_grid : any_random) = true;
  }
  if (any_grid && any_random)
    r.fail(vary, "vary",
           "mixes grid and random axes; a sweep is either a full grid or random samples (samples, seed)");
  s->random = any_random;
  read_points(r, root, vary, s);
  const double total = (s->random ? static_cast<double>(s->samples) : grid_points) * s->controllers.size();
  if (total > kMaxSweepFlights)
    r.fail(vary, "vary",
           "asks for " + shortest(total) + " flights (points x controllers), more than the " +
               std::to_string(kMaxSweepFlights) + " a sweep may have");
  return vary;
}

// plant: {vehicle: {...}}: the plant error, vehicle keys or scales of the nominal mass, kF and kM.
void read_plant(const SweepReader& r, const YAML::Node& root, Sweep* s) {
  const YAML::Node p = root["plant"];
  if (!p) return;
  r.map(p, "plant", {"vehicle"});
  s->plant_line = p.Mark().line + 1;
  const YAML::Node v = p["vehicle"];
  if (!v) return;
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
    s->plant_vehicle.emplace_back(name, emit(kv.second));
  }
}

// success: {tracking_rms, from}: the RMS of |o - o_des| from `from` on (default: half the duration).
void read_tracking_success(const SweepReader& r, const YAML::Node& sc, Sweep* s) {
  for (const char* other : {"position", "angle", "by"})
    if (sc[other])
      r.fail(sc[other], std::string("success.") + other,
             "give either tracking_rms (and from) or position, angle and by, not both");
  s->success.tracking_rms = r.number(sc["tracking_rms"], "success.tracking_rms");
  if (!(s->success.tracking_rms > 0))
    r.fail(sc["tracking_rms"], "success.tracking_rms", "expected a positive RMS distance (m)");
  s->success.from = sc["from"] ? r.number(sc["from"], "success.from") : s->base.simulation.duration / 2;
  if (s->success.from < 0 || s->success.from > s->base.simulation.duration)
    r.fail(sc["from"], "success.from",
           "expected a time from 0 to the base scene's duration, " + shortest(s->base.simulation.duration) +
               " s");
}

// success: {position, angle, by}; by defaults to half the base scene's duration. Or the tracking
// criterion above.
void read_success(const SweepReader& r, const YAML::Node& root, Sweep* s) {
  const YAML::Node sc = root["success"];
  if (!sc) {
    s->success.by = s->base.simulation.duration / 2;
    return;
  }
  r.map(sc, "success", {"position", "angle", "by", "tracking_rms", "from"});
  if (sc["from"] && !sc["tracking_rms"])
    r.fail(sc["from"], "success.from", "from belongs to tracking_rms; give it too, or use by");
  if (sc["tracking_rms"]) {
    read_tracking_success(r, sc, s);
    return;
  }
  if (sc["position"]) s->success.position = r.number(sc["position"], "success.position");
  if (sc["angle"]) s->success.angle = r.number(sc["angle"], "success.angle");
  if (sc["by"]) s->success.by = r.number(sc["by"], "success.by");
  if (!(s->success.position > 0))
    r.fail(sc["position"], "success.position", "expected a positive distance (m)");
  if (!(s->success.angle > 0)) r.fail(sc["angle"], "success.angle", "expected a positive angle (rad)");
  if (s->success.by < 0 || s->success.by > s->base.simulation.duration)
    r.fail(sc["by"], "success.by",
           "expected a time from 0 to the base scene's duration, " + shortest(s->base.simulation.duration) +
               " s");
}

// Every axis against the scene schema: each applied alone, at its ends (the mean of a normal axis),
// then all together at the first point. A refusal blames the sweep file's node that caused it.
class SceneChecks {
 public:
  SceneChecks(const SweepReader& r, const YAML::Node& root, const YAML::Node& vary, Sweep& s)
      : r_(r), root_(root), vary_(vary), s_(s) {}

  void run() {
    const std::vector<double> none(s_.axes.size(), std::nan(""));
    for (size_t c = 0; c < s_.controllers.size(); ++c) controller(static_cast<int>(c), none);
    for (size_t i = 0; i < s_.axes.size(); ++i) {
      const SweepAxis& a = s_.axes[i];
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
    check(-3, s_.values(0));
  }

 private:
  // axis >= 0: vary[axis].key; -1: the plant block; else the controllers.
  [[noreturn]] void blame(int axis, const std::string& why) const {
    if (axis >= 0) {
      const YAML::Node key_node = vary_[axis]["key"];
      r_.fail(key_node, "vary[" + std::to_string(axis) + "].key", s_.axes[axis].key + ": " + why);
    }
    if (axis == -1) r_.fail(root_["plant"], "plant", why);
    r_.fail(root_["controllers"], "controllers", why);
  }

  // Controller c with no axis applied.
  void controller(int c, const std::vector<double>& none) const {
    Scene nominal, plant;
    try {
      build_scenes(s_, c, none, &nominal, &plant);
    } catch (const KeyProblem& p) {
      r_.fail(root_["controllers"], "controllers", p.why);
    } catch (const InputError& e) {
      if (c == 0 && s_.controllers[0].plugin.empty())
        r_.fail(root_["plant"], "plant", "the scene refuses it: " + e.expected());
      r_.fail(root_["controllers"], "controllers[" + std::to_string(c) + "]",
              "the scene refuses it: " + e.expected());
    }
  }

  // The scenes of `values` (axis: the one applied, or -3 for the first point).
  void check(int axis, const std::vector<double>& values) {
    Scene nominal, plant;
    try {
      build_scenes(s_, 0, values, &nominal, &plant);
      warn_no_effect(s_, axis, plant);
    } catch (const KeyProblem& p) {
      blame(p.axis, p.why);
    } catch (const InputError& e) {
      std::string why = e.expected();
      if (!e.key().empty() && e.key() != (axis >= 0 ? s_.axes[axis].key : "")) why = e.key() + ": " + why;
      if (axis == -3) r_.fail(vary_, "vary", "the first flight's scene is refused: " + why);
      blame(axis, "the scene refuses it: " + why);
    }
  }

  const SweepReader& r_;
  const YAML::Node& root_;
  const YAML::Node& vary_;
  Sweep& s_;
};

}  // namespace

Sweep parse_sweep(const std::string& text, const std::string& path, const std::string& installed_dir,
                  const std::vector<SceneOverride>& overrides) {
  const SweepReader r(path);
  const YAML::Node root = load_yaml_document(text, path, "sweep file");
  if (root.IsNull()) throw InputError(path, "", 0, 0, "the sweep file is empty; see sweeps/roa_tilt.yaml");
  r.map(root, "", {"name", "scene", "controllers", "vary", "samples", "seed", "plant", "success"});
  Sweep s;
  s.path = path;
  s.text = text;
  s.overrides = overrides;
  for (const SceneOverride& o : overrides) s.overrides_text += o.key + "=" + o.value + "\n";
  read_name(r, root, &s);
  read_scene(r, root, installed_dir, &s);
  read_controllers(r, root, &s);
  const YAML::Node vary = read_vary(r, root, &s);
  read_plant(r, root, &s);
  read_success(r, root, &s);
  check_overrides(r, root, vary, s);
  SceneChecks(r, root, vary, s).run();
  s.tracks = s.base.reference.moving() || s.success.on_tracking() ||
             std::any_of(s.axes.begin(), s.axes.end(),
                         [](const SweepAxis& a) { return a.key.rfind("reference.", 0) == 0; });
  return s;
}

Sweep load_sweep(const std::string& path, const std::string& installed_dir,
                 const std::vector<SceneOverride>& overrides) {
  return parse_sweep(read_yaml_file(path, "sweep file"), path, installed_dir, overrides);
}

}  // namespace hummingbird
