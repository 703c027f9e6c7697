// Scene loading: YAML text -> validated Scene. The document as a whole is checked first
// (yaml_document.cc: its size, node count and depth with aliases followed, duplicate or non-text
// keys); then parse_scene reads each section (scene_sections.cc, vehicle_reader.cc), every key
// checked for type, length and range (scene_reader.cc), unknown keys refused with the nearest known
// key suggested. Here: parse_scene itself, the scene's name, the sample count of a flight and the
// paths relative to the scene file (the plugin, a reference file).
#include "scene/scene.h"

#include <sys/stat.h>

#include <cmath>
#include <stdexcept>

#include "scene/scene_schema.h"
#include "scene/scene_sections.h"
#include "scene/yaml_document.h"

namespace hummingbird {

const std::vector<std::string> kIntegrators = {"runge_kutta_merson",   "runge_kutta_3",
                                               "runge_kutta_feldberg", "verlet",
                                               "semi_explicit_euler2", "cpodes"};

namespace {

// N + 1 for a whole N >= 1, counted exactly (9.3e18 + 1 is 9300000000000000001).
std::string samples_text(double n) {
  if (n < 1.8e19) return std::to_string(static_cast<unsigned long long>(n) + 1);
  return std::isinf(n) ? "infinitely many" : format_number(n) + " + 1";
}

}  // namespace

long checked_sample_count(double duration, double dt) {
  if (!(duration > 0) || !std::isfinite(duration))
    throw std::invalid_argument("expected a positive finite duration (s), got " + format_number(duration));
  if (!(dt > 0) || !std::isfinite(dt))
    throw std::invalid_argument("expected a positive finite control period dt (s), got " + format_number(dt));
  if (dt > duration)
    throw std::invalid_argument("expected dt <= duration (dt = " + format_number(dt) +
                                " s, duration = " + format_number(duration) + " s)");
  const double periods = duration / dt;  // Finite or +inf; >= 1.
  // NaN (inf periods) compares false: such a flight is refused by the cap below.
  if (std::abs(periods - std::round(periods)) > kWholePeriodsTolerance * periods)
    throw std::invalid_argument("expected duration to be a whole number of control periods dt = " +
                                format_number(dt) + " s (duration / dt = " + format_number(periods) + ")");
  // t_i = i dt for i = 0..N: N + 1 samples.
  if (!(std::round(periods) + 1 <= static_cast<double>(kMaxSamples)))
    throw std::invalid_argument("duration / dt = " + format_number(periods) + " asks for " +
                                samples_text(std::round(periods)) +
                                " samples (t = 0, dt, ..., duration), more than the " +
                                std::to_string(kMaxSamples) + " one flight may have");
  return static_cast<long>(std::round(periods)) + 1;  // periods <= kMaxSamples - 1: no overflow.
}

long SimulationSettings::samples() const { return checked_sample_count(duration, dt); }

namespace {

std::string stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

bool ascii_alnum(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

// The scene name becomes the output folder output/<name>: it must not be '.', '..', a hidden folder or
// look like an option, nor hold a '/'. Returns what was expected, or "" when the name is fine.
std::string name_problem(const std::string& name) {
  const std::string expected = "expected a name that starts with a letter or digit, has at most " +
                               std::to_string(kMaxNameLength) +
                               " characters, and holds only letters, digits, '_', '-' and '.' (it names "
                               "the output folder output/<name>)";
  if (name.empty() || !ascii_alnum(name[0]) || name.size() > static_cast<size_t>(kMaxNameLength))
    return expected;
  for (char c : name)
    if (!(ascii_alnum(c) || c == '_' || c == '-' || c == '.')) return expected;
  return "";
}

}  // namespace

std::string output_name_problem(const std::string& name) { return name_problem(name); }

Scene parse_scene(const std::string& text, const std::string& path) {
  const SceneReader r(path);
  const YAML::Node root = load_yaml_document(text, path, "scene file");  // Const: a look-up adds no key.
  if (root.IsNull()) throw InputError(path, "", 0, 0, "the scene is empty; see scenes/hover.yaml");
  try {
    r.map(root, "", scene_keys(""));
    Scene s;
    s.path = path;
    if (root["name"]) {
      s.name = r.string(root["name"], "name");
      const std::string problem = name_problem(s.name);
      if (!problem.empty()) r.fail(root["name"], "name", problem + ", got '" + shown_text(s.name) + "'");
    } else {
      s.name = stem(path);
      const std::string problem = name_problem(s.name);
      if (!problem.empty())
        throw InputError(path, "name", 0, 0,
                         "the scene has no name: key and its file name gives '" + shown_text(s.name) +
                             "', which cannot name the output folder; add a name: key (" + problem + ")");
    }
    s.vehicle = read_vehicle(r, root["vehicle"] ? root["vehicle"] : YAML::Node(YAML::NodeType::Map));
    if (root["initial_state"]) s.x0 = read_initial_state(r, root["initial_state"]);
    if (std::abs(std::cos(s.x0(kTheta + 1))) < 1e-9)
      r.fail(root["initial_state"], "initial_state.theta",
             "theta2 = +-pi/2 is the ZYX Euler angles' singularity; start elsewhere");
    if (root["simulation"]) s.simulation = read_simulation(r, root["simulation"]);
    if (root["controller"]) s.controller = read_controller(r, root["controller"]);
    if (root["reference"]) s.reference = read_reference(r, root["reference"]);
    if (root["limits"]) s.limits = read_limits(r, root["limits"]);
    if (root["output"]) s.output = read_output(r, root["output"]);
    s.analysis = read_analysis(r, root["analysis"] ? root["analysis"] : YAML::Node(YAML::NodeType::Map));
    if (root["compare"]) s.compare = read_compare(r, root["compare"]);
    if (root["motors"]) s.effects.motors = read_motors(r, root["motors"]);
    if (root["aero"]) s.effects.aero = read_aero(r, root["aero"]);
    if (root["wind"]) s.effects.wind = read_wind(r, root["wind"]);
    if (root["sensors"]) s.sensors = read_sensors(r, root["sensors"]);
    s.warnings = no_effect_warnings(s, root);
    move_deprecated_reference_keys(r, root, &s);  // Adds its warnings.
    if (root["ground"]) {
      s.ground = read_ground(r, root["ground"]);
      check_start_above_ground(r, root["ground"]["height"], s);
    }
    return s;
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", e.mark.line + 1, e.mark.column + 1, e.msg);
  }
}

std::string path_relative_to(const std::string& path, const std::string& file) {
  struct stat st;
  // A pipe (bash's <(...)) has no folder of its own: its paths stay relative to the working folder.
  if (path.empty() || path[0] == '/' || ::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return path;
  const std::string::size_type slash = file.find_last_of('/');
  return slash == std::string::npos ? path : file.substr(0, slash + 1) + path;
}

std::string plugin_relative_to(const std::string& plugin, const std::string& file) {
  const bool is_path = plugin.find('/') != std::string::npos ||
                       (plugin.size() >= 3 && plugin.compare(plugin.size() - 3, 3, ".so") == 0);
  return is_path ? path_relative_to(plugin, file) : plugin;
}

Scene load_scene(const std::string& path) {
  Scene s = parse_scene(read_yaml_file(path, "scene file"), path);
  s.controller.plugin = plugin_relative_to(s.controller.plugin, path);
  return s;
}

}  // namespace hummingbird
