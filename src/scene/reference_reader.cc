// The scene's reference: section (see docs/references.md): exactly one kind (hover, circle,
// lemniscate, waypoints, file) and an optional yaw (a number or `tangent`), every number checked
// against the reference caps of scene.h; the spec is then built once with make_reference so that a
// spec it refuses (a numerically singular minimum-snap system) is an InputError at load. Also the
// deprecated spellings of the reference in controller.config (lqr_hover's o_des and yaw, pd_hover's
// z_des), moved into the reference with a warning.
#include <nlohmann/json.hpp>

#include "scene/scene_schema.h"
#include "scene/scene_sections.h"

namespace hummingbird {
namespace {

const std::vector<std::string> kKinds = {"hover", "circle", "lemniscate", "waypoints", "file"};

double bounded(const SceneReader& r, const YAML::Node& n, const std::string& key, double max,
               const std::string& what) {
  return r.in_range(n, key, -max, max, false, what);
}

Eigen::Vector3d position(const SceneReader& r, const YAML::Node& n, const std::string& key) {
  r.numbers(n, key, 3);
  Eigen::Vector3d o;
  for (int i = 0; i < 3; ++i)
    o(i) = bounded(r, n[i], key + "[" + std::to_string(i) + "]", kMaxReferenceDistance,
                   "a position (m, frame 0)");
  return o;
}

YAML::Node required(const SceneReader& r, const YAML::Node& map, const std::string& key, const char* name,
                    const std::string& what) {
  const YAML::Node v = map[name];
  if (!v) r.fail(map, key + "." + name, "missing; expected " + what);
  return v;
}

double length(const SceneReader& r, const YAML::Node& n, const std::string& key) {
  const double x = r.positive(n, key);
  if (x > kMaxReferenceDistance)
    r.fail(n, key,
           "expected a length (m) of at most " + format_number(kMaxReferenceDistance) + ", got " +
               shown_text(n.Scalar()));
  return x;
}

double period(const SceneReader& r, const YAML::Node& n, const std::string& key) {
  return r.in_range(n, key, kMinReferencePeriod, kMaxReferenceTime, false, "a period (s)");
}

void read_waypoints(const SceneReader& r, const YAML::Node& n, const std::string& k, ReferenceSpec* s) {
  r.map(n, k, scene_keys("reference.waypoints"));
  const YAML::Node points = required(r, n, k, "points", "a list of [o1, o2, o3] (m, frame 0)");
  const YAML::Node times = required(r, n, k, "times", "a list of times (s), one per point");
  if (!points.IsSequence() || points.size() < 2 || points.size() > static_cast<size_t>(kMaxReferencePoints))
    r.fail(points, k + ".points",
           "expected a list of 2 to " + std::to_string(kMaxReferencePoints) +
               " points [o1, o2, o3] (m, frame 0)");
  if (!times.IsSequence() || times.size() != points.size())
    r.fail(times, k + ".times",
           "expected a list of " + std::to_string(points.size()) + " times (s), one per point");
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string ti = k + ".times[" + std::to_string(i) + "]";
    const double t = r.in_range(times[i], ti, 0, kMaxReferenceTime, false, "a time (s)");
    if (!s->times.empty() && !(t > s->times.back()))
      r.fail(times[i], ti,
             "expected times strictly increasing, got " + format_number(t) + " after " +
                 format_number(s->times.back()));
    s->times.push_back(t);
    s->points.push_back(position(r, points[i], k + ".points[" + std::to_string(i) + "]"));
  }
}

void read_kind(const SceneReader& r, const YAML::Node& n, const std::string& kind, ReferenceSpec* s) {
  const std::string k = "reference." + kind;
  using K = ReferenceSpec::Kind;
  if (kind == "hover") {
    s->kind = K::kHover;
    r.map(n, k, scene_keys("reference.hover"));
    s->center = position(r, required(r, n, k, "o", "the position [o1, o2, o3] (m, frame 0)"), k + ".o");
  } else if (kind == "circle") {
    s->kind = K::kCircle;
    r.map(n, k, scene_keys("reference.circle"));
    s->center =
        position(r, required(r, n, k, "center", "the centre [o1, o2, o3] (m, frame 0)"), k + ".center");
    s->radius = length(r, required(r, n, k, "radius", "the radius (m)"), k + ".radius");
    s->period = period(r, required(r, n, k, "period", "the period of one turn (s)"), k + ".period");
    if (n["phase"]) s->phase = bounded(r, n["phase"], k + ".phase", kMaxReferenceAngle, "a phase (rad)");
  } else if (kind == "lemniscate") {
    s->kind = K::kLemniscate;
    r.map(n, k, scene_keys("reference.lemniscate"));
    s->center =
        position(r, required(r, n, k, "center", "the centre [o1, o2, o3] (m, frame 0)"), k + ".center");
    s->size = length(r, required(r, n, k, "size", "the half-width along o1 (m)"), k + ".size");
    s->period = period(r, required(r, n, k, "period", "the period of one figure-8 (s)"), k + ".period");
  } else if (kind == "waypoints") {
    s->kind = K::kWaypoints;
    read_waypoints(r, n, k, s);
  } else {
    s->kind = K::kFile;
    s->file = path_relative_to(r.string(n, k), r.file());
    read_reference_csv(s->file, s);
  }
}

}  // namespace

ReferenceSpec read_reference(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "reference";
  r.map(n, k, scene_keys(k));
  std::vector<std::string> given;
  for (const std::string& kind : kKinds)
    if (n[kind]) given.push_back(kind);
  if (given.empty())
    r.fail(n, k, "expected one of hover, circle, lemniscate, waypoints, file (and optionally yaw)");
  if (given.size() > 1)
    r.fail(n[given[1]], k + "." + given[1],
           "give one kind of reference, not both " + given[0] + " and " + given[1]);
  ReferenceSpec s;
  s.given = true;
  read_kind(r, n[given[0]], given[0], &s);
  if (const YAML::Node y = n["yaw"]) {
    double number;
    if (y.IsScalar() && y.Scalar() == "tangent") {
      s.yaw_tangent = true;
    } else if (!y.IsScalar() || !YAML::convert<double>::decode(y, number)) {
      r.fail(y, k + ".yaw", "expected a yaw (rad) or the word tangent");
    } else {
      s.yaw = bounded(r, y, k + ".yaw", kMaxReferenceAngle, "a yaw (rad)");
    }
    if (!s.file_yaw.empty())
      r.fail(y, k + ".yaw", "the file " + s.file + " has a yaw column; give yaw: or the column, not both");
  }
  try {
    make_reference(s);
  } catch (const std::invalid_argument& e) {
    r.fail(n[given[0]], k + "." + given[0], e.what());
  }
  return s;
}

void move_deprecated_reference_keys(const SceneReader& r, const YAML::Node& root, Scene* s) {
  const YAML::Node controller = root["controller"];
  const YAML::Node cfg = controller ? controller["config"] : YAML::Node();
  if (!cfg || !cfg.IsMap()) return;
  const std::string& plugin = s->controller.plugin;
  const std::string base = plugin.substr(plugin.find_last_of('/') + 1);
  std::vector<std::string> keys;
  if (plugin == "lqr_hover" || base == "lqr_hover.so") keys = {"o_des", "yaw"};
  if (plugin == "pd_hover" || base == "pd_hover.so") keys = {"z_des"};
  std::vector<std::string> present;
  for (const std::string& key : keys)
    if (cfg[key]) present.push_back(key);
  if (present.empty()) return;
  const YAML::Node section = root["reference"];
  ReferenceSpec ref;
  ref.given = true;
  for (const std::string& key : present) {
    const std::string ck = "controller.config." + key;
    if (section)
      r.fail(cfg[key], ck,
             "is the deprecated spelling of the reference, and a reference: section (line " +
                 std::to_string(section.Mark().line + 1) +
                 ") is given too; give the target in reference: only");
    if (key == "o_des") ref.center = position(r, cfg[key], ck);
    if (key == "z_des") ref.center(2) = bounded(r, cfg[key], ck, kMaxReferenceDistance, "a position o3 (m)");
    if (key == "yaw") ref.yaw = bounded(r, cfg[key], ck, kMaxReferenceAngle, "a yaw (rad)");
  }
  const auto& o = ref.center;
  const std::string use = "reference: {hover: {o: [" + format_number(o(0)) + ", " + format_number(o(1)) +
                          ", " + format_number(o(2)) + "]}" +
                          (cfg["yaw"] ? ", yaw: " + format_number(ref.yaw) : "") + "}";
  nlohmann::json config = nlohmann::json::parse(s->controller.config_json);
  for (const std::string& key : present) {
    s->warnings.push_back(s->path + ":" + std::to_string(cfg[key].Mark().line + 1) + ": controller.config." +
                          key + ": is deprecated: use " + use +
                          " (the scene's reference is the target; the controller is handed it)");
    config.erase(key);
  }
  s->controller.config_json = config.dump();
  s->reference = ref;
}

}  // namespace hummingbird
