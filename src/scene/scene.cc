// Scene loading: YAML text -> validated Scene. Every key is checked for type, length and range;
// unknown keys are errors with the nearest known key suggested. The vehicle is checked as a whole
// too: positive-definite inertia, a non-singular W, and a hover input inside the rotors' range.
#include "scene/scene.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/mixer.h"

namespace hummingbird {

const std::vector<std::string> kIntegrators = {"runge_kutta_merson",   "runge_kutta_3",
                                               "runge_kutta_feldberg", "verlet",
                                               "semi_explicit_euler2", "cpodes"};

// duration / dt must be this close to a whole number of control periods.
constexpr double kWholePeriodsTolerance = 1e-9;
// Largest number of control samples a scene may ask for (a typo guard: 1e7 samples is ~1 GB CSV).
constexpr long kMaxSamples = 10'000'000;

long SimulationSettings::samples() const { return std::lround(duration / dt) + 1; }

namespace {

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& msg) const {
    int line = 0, col = 0;
    if (at.IsDefined() && at.Mark().line >= 0) {
      line = at.Mark().line + 1;
      col = at.Mark().column + 1;
    }
    throw InputError(file_, key, line, col, msg);
  }

  void map(const YAML::Node& n, const std::string& key, const std::vector<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, key, "expected a mapping of keys to values");
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
      std::string msg = "unknown key '" + k + "'";
      const std::string near = nearest(k, allowed);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      std::string known;
      for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
      fail(kv.first, join(key, k), msg + "; known keys here: " + known);
    }
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a number");
    double value;
    if (!YAML::convert<double>::decode(n, value) || !std::isfinite(value))
      fail(n, key, "expected a finite number, got '" + n.Scalar() + "'");
    return value;
  }

  double positive(const YAML::Node& n, const std::string& key) const {
    const double x = number(n, key);
    if (!(x > 0)) fail(n, key, "expected a positive number, got " + n.Scalar());
    return x;
  }

  // Reads map[name] into *out when the key is present, as a positive number; keeps the default otherwise.
  void positive_if_given(const YAML::Node& map, const std::string& prefix, const char* name,
                         double* out) const {
    if (const YAML::Node v = map[name]) *out = positive(v, join(prefix, name));
  }

  double non_negative(const YAML::Node& n, const std::string& key) const {
    const double x = number(n, key);
    if (x < 0) fail(n, key, "expected a number >= 0, got " + n.Scalar());
    return x;
  }

  int positive_int(const YAML::Node& n, const std::string& key, int max) const {
    const double x = positive(n, key);
    if (x != std::floor(x) || x > max)
      fail(n, key, "expected a whole number from 1 to " + std::to_string(max) + ", got " + n.Scalar());
    return static_cast<int>(x);
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& key, size_t count) const {
    if (!n.IsSequence() || n.size() != count)
      fail(n, key, "expected a list of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    for (size_t i = 0; i < count; ++i) out.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
    return out;
  }

  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const {
    const auto v = numbers(n, key, 3);
    return {v[0], v[1], v[2]};
  }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(n, key, "expected a non-empty text");
    return n.Scalar();
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    bool b;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) fail(n, key, "expected true or false");
    return b;
  }

  std::string choice(const YAML::Node& n, const std::string& key,
                     const std::vector<std::string>& allowed) const {
    const std::string s = string(n, key);
    if (std::find(allowed.begin(), allowed.end(), s) != allowed.end()) return s;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    std::string msg = "expected one of " + list + ", got '" + s + "'";
    const std::string near = nearest(s, allowed);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    fail(n, key, msg);
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

nlohmann::json to_json(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) j[kv.first.Scalar()] = to_json(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : n) j.push_back(to_json(e));
    return j;
  }
  if (n.IsScalar()) {
    if (n.Tag() == "!") return n.Scalar();  // Quoted: keep as text.
    long long i;
    double d;
    bool b;
    if (YAML::convert<long long>::decode(n, i)) return i;
    if (YAML::convert<double>::decode(n, d) && std::isfinite(d)) return d;
    if (YAML::convert<bool>::decode(n, b)) return b;
    return n.Scalar();
  }
  return nullptr;
}

Vehicle read_vehicle(const Reader& r, const YAML::Node& n) {
  const std::string k = "vehicle";
  r.map(n, k, {"mass", "gravity", "inertia", "kF", "kM", "sigma_max", "rotors", "arm_length"});
  Vehicle v;
  r.positive_if_given(n, k, "mass", &v.m);
  if (n["gravity"]) v.g = r.non_negative(n["gravity"], "vehicle.gravity");
  r.positive_if_given(n, k, "kF", &v.kF);
  r.positive_if_given(n, k, "kM", &v.kM);
  r.positive_if_given(n, k, "sigma_max", &v.sigma_max);

  v.J = Eigen::Vector3d(3.65e-3, 3.68e-3, 7.03e-3).asDiagonal();
  if (const YAML::Node J = n["inertia"]) {
    const std::string key = "vehicle.inertia";
    if (J.IsSequence() && J.size() == 3 && J[0].IsSequence()) {
      for (int i = 0; i < 3; ++i) v.J.row(i) = r.vec3(J[i], key + "[" + std::to_string(i) + "]").transpose();
      if ((v.J - v.J.transpose()).norm() > 1e-12 * v.J.norm())
        r.fail(J, key, "expected a symmetric 3x3 matrix");
    } else if (J.IsSequence() && J.size() == 3) {
      v.J = r.vec3(J, key).asDiagonal();
    } else {
      r.fail(J, key, "expected the diagonal [J1, J2, J3] or a 3x3 list of rows (kg m^2)");
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(v.J);
    const Eigen::Vector3d I = es.eigenvalues();  // Principal moments, ascending.
    if (!(I(0) > 0)) r.fail(J, key, "expected a positive-definite inertia (every eigenvalue > 0)");
    // A rigid body's principal moments obey the triangle inequality (Simbody refuses others).
    if (I(0) + I(1) < I(2) * (1 - 1e-12))
      r.fail(J, key,
             "expected principal moments that satisfy the triangle inequality J1 + J2 >= J3 "
             "(no rigid body has these)");
  }

  double arm_length = 0.5;  // l of homework 1d.
  r.positive_if_given(n, k, "arm_length", &arm_length);
  v.rotors = plus_layout(arm_length);
  if (const YAML::Node rotors = n["rotors"]) {
    const std::string key = "vehicle.rotors";
    if (n["arm_length"]) r.fail(rotors, key, "give either rotors or arm_length, not both");
    if (!rotors.IsSequence() || rotors.size() != 4)
      r.fail(rotors, key,
             "expected a list of exactly 4 rotors (W = u/s is 4x4, as in the homework), got " +
                 std::to_string(rotors.IsSequence() ? rotors.size() : 0));
    for (size_t i = 0; i < 4; ++i) {
      const std::string rk = key + "[" + std::to_string(i) + "]";
      const YAML::Node rn = rotors[i];
      r.map(rn, rk, {"position", "axis", "spin"});
      for (const char* req : {"position", "axis", "spin"})
        if (!rn[req]) r.fail(rn, rk, std::string("missing key '") + req + "'");
      Rotor& rot = v.rotors[i];
      rot.position = r.vec3(rn["position"], rk + ".position");
      const Eigen::Vector3d axis = r.vec3(rn["axis"], rk + ".axis");
      if (!(axis.norm() > 1e-12)) r.fail(rn["axis"], rk + ".axis", "expected a non-zero vector");
      rot.axis = axis.normalized();
      rot.spin = r.choice(rn["spin"], rk + ".spin", {"ccw", "cw"}) == "ccw" ? Spin::kCcw : Spin::kCw;
    }
  }

  // The vehicle as a whole: W must be invertible and hover reachable.
  try {
    const Mixer mixer(v);
    const HoverPoint h = hover_point(v, mixer);
    if (!h.feasible) {
      std::ostringstream msg;
      msg << "this vehicle cannot hover: W^-1 (0, 0, 0, m g) = (" << h.bounded.s_desired.transpose()
          << ") has an entry outside [0, sigma_max^2] = [0, " << v.s_max()
          << "]; raise sigma_max or kF, or lower mass";
      r.fail(n, k, msg.str());
    }
  } catch (const std::invalid_argument& e) {
    r.fail(n["rotors"] ? n["rotors"] : n, n["rotors"] ? "vehicle.rotors" : k, e.what());
  }
  return v;
}

State12 read_initial_state(const Reader& r, const YAML::Node& n) {
  const std::string k = "initial_state";
  r.map(n, k, {"o", "theta", "theta_deg", "v", "w"});
  State12 x = State12::Zero();
  if (n["o"]) x.segment<3>(kO) = r.vec3(n["o"], k + ".o");
  if (n["theta"] && n["theta_deg"])
    r.fail(n["theta_deg"], k + ".theta_deg", "give either theta (rad) or theta_deg, not both");
  if (n["theta"]) x.segment<3>(kTheta) = r.vec3(n["theta"], k + ".theta");
  if (n["theta_deg"]) x.segment<3>(kTheta) = r.vec3(n["theta_deg"], k + ".theta_deg") * (M_PI / 180);
  if (n["v"]) x.segment<3>(kV) = r.vec3(n["v"], k + ".v");
  if (n["w"]) x.segment<3>(kW) = r.vec3(n["w"], k + ".w");
  return x;
}

SimulationSettings read_simulation(const Reader& r, const YAML::Node& n) {
  const std::string k = "simulation";
  r.map(n, k, {"duration", "dt", "integrator", "accuracy"});
  SimulationSettings s;
  r.positive_if_given(n, k, "duration", &s.duration);
  r.positive_if_given(n, k, "dt", &s.dt);
  if (n["integrator"]) s.integrator = r.choice(n["integrator"], k + ".integrator", kIntegrators);
  if (n["accuracy"]) {
    s.accuracy = r.positive(n["accuracy"], k + ".accuracy");
    if (s.accuracy >= 1) r.fail(n["accuracy"], k + ".accuracy", "expected a number in (0, 1)");
  }
  const YAML::Node at = n["dt"] ? n["dt"] : n;
  if (s.dt > s.duration) r.fail(at, k + ".dt", "expected dt <= duration");
  const double periods = s.duration / s.dt;
  if (std::abs(periods - std::round(periods)) > kWholePeriodsTolerance * std::max(1.0, periods))
    r.fail(at, k + ".dt", "expected duration to be a whole number of control periods dt");
  if (std::round(periods) + 1 > kMaxSamples)
    r.fail(at, k + ".dt", "duration / dt asks for more than " + std::to_string(kMaxSamples) + " samples");
  return s;
}

ControllerSettings read_controller(const Reader& r, const YAML::Node& n) {
  const std::string k = "controller";
  r.map(n, k, {"plugin", "config", "time_limit"});
  ControllerSettings c;
  if (n["plugin"]) c.plugin = r.string(n["plugin"], k + ".plugin");
  if (const YAML::Node cfg = n["config"]) {
    if (!cfg.IsMap() && !cfg.IsNull()) r.fail(cfg, k + ".config", "expected a mapping (or nothing)");
    try {
      c.config_json = cfg.IsMap() ? to_json(cfg).dump() : "{}";
    } catch (const nlohmann::json::exception&) {
      r.fail(cfg, k + ".config", "expected UTF-8 text in every key and value");
    }
    c.config_line = cfg.Mark().line + 1;
  }
  r.positive_if_given(n, k, "time_limit", &c.time_limit);
  return c;
}

DivergenceLimits read_limits(const Reader& r, const YAML::Node& n) {
  const std::string k = "limits";
  r.map(n, k, {"position", "speed", "angular_speed"});
  DivergenceLimits l;
  r.positive_if_given(n, k, "position", &l.position);
  r.positive_if_given(n, k, "speed", &l.speed);
  r.positive_if_given(n, k, "angular_speed", &l.angular_speed);
  return l;
}

OutputSettings read_output(const Reader& r, const YAML::Node& n) {
  const std::string k = "output";
  r.map(n, k, {"fps", "width", "height", "camera"});
  OutputSettings o;
  r.positive_if_given(n, k, "fps", &o.fps);
  if (o.fps > 1000) r.fail(n["fps"], k + ".fps", "expected at most 1000 frames per second");
  if (n["width"]) o.width = r.positive_int(n["width"], k + ".width", 7680);
  if (n["height"]) o.height = r.positive_int(n["height"], k + ".height", 4320);
  if (o.width % 2 || o.height % 2)
    r.fail(n, k, "expected an even width and height (H.264 with yuv420p needs them)");
  if (const YAML::Node cam = n["camera"]) {
    const std::string ck = k + ".camera";
    if (cam.IsScalar() && cam.Scalar() == "follow") {
      o.camera_follow = true;
    } else {
      r.map(cam, ck, {"position", "target", "follow"});
      if (cam["position"]) o.camera_position = r.vec3(cam["position"], ck + ".position");
      if (cam["target"]) o.camera_target = r.vec3(cam["target"], ck + ".target");
      if (cam["follow"]) o.camera_follow = r.boolean(cam["follow"], ck + ".follow");
      if (o.camera_position && o.camera_target && (*o.camera_position - *o.camera_target).norm() < 1e-9)
        r.fail(cam, ck, "expected the camera position and target to differ");
    }
  }
  return o;
}

AnalysisSettings read_analysis(const Reader& r, const YAML::Node& n) {
  const std::string k = "analysis";
  r.map(n, k, {"discretization", "bounding_examples"});
  AnalysisSettings a;
  a.bounding_examples = {Eigen::Vector4d(0, 0, 0, 5), Eigen::Vector4d(0.50, -0.50, 0.05, 5)};
  if (n["discretization"])
    a.discretization = r.choice(n["discretization"], k + ".discretization", {"forward_euler", "zoh"}) == "zoh"
                           ? Discretization::kZeroOrderHold
                           : Discretization::kForwardEuler;
  if (const YAML::Node ex = n["bounding_examples"]) {
    if (!ex.IsSequence()) r.fail(ex, k + ".bounding_examples", "expected a list of [u1, u2, u3, u4]");
    a.bounding_examples.clear();
    for (size_t i = 0; i < ex.size(); ++i) {
      const auto u = r.numbers(ex[i], k + ".bounding_examples[" + std::to_string(i) + "]", 4);
      a.bounding_examples.emplace_back(u[0], u[1], u[2], u[3]);
    }
  }
  return a;
}

CompareSettings read_compare(const Reader& r, const YAML::Node& n) {
  const std::string k = "compare";
  r.map(n, k, {"reference_accuracy", "simulation_accuracy", "singular_cos_theta2"});
  CompareSettings c;
  if (n["reference_accuracy"])
    c.reference_accuracy = r.positive(n["reference_accuracy"], k + ".reference_accuracy");
  if (n["simulation_accuracy"])
    c.simulation_accuracy = r.positive(n["simulation_accuracy"], k + ".simulation_accuracy");
  if (n["singular_cos_theta2"]) {
    c.singular_cos_theta2 = r.positive(n["singular_cos_theta2"], k + ".singular_cos_theta2");
    if (c.singular_cos_theta2 >= 1)
      r.fail(n["singular_cos_theta2"], k + ".singular_cos_theta2", "expected a number in (0, 1)");
  }
  return c;
}

std::string stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& path) {
  const Reader r(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", e.mark.line + 1, e.mark.column + 1, "YAML syntax error: " + e.msg);
  }
  if (root.IsNull()) throw InputError(path, "", 0, 0, "the scene is empty; see scenes/hover.yaml");
  try {
    r.map(root, "",
          {"name", "vehicle", "initial_state", "simulation", "controller", "limits", "output", "analysis",
           "compare"});
    Scene s;
    s.path = path;
    s.name = root["name"] ? r.string(root["name"], "name") : stem(path);
    for (char c : s.name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
        r.fail(root["name"], "name",
               "expected letters, digits, '_', '-' or '.' (it names the output folder)");
    s.vehicle = read_vehicle(r, root["vehicle"] ? root["vehicle"] : YAML::Node(YAML::NodeType::Map));
    if (root["initial_state"]) s.x0 = read_initial_state(r, root["initial_state"]);
    if (std::abs(std::cos(s.x0(kTheta + 1))) < 1e-9)
      r.fail(root["initial_state"], "initial_state.theta",
             "theta2 = +-pi/2 is the ZYX Euler angles' singularity; start elsewhere");
    if (root["simulation"]) s.simulation = read_simulation(r, root["simulation"]);
    if (root["controller"]) s.controller = read_controller(r, root["controller"]);
    if (root["limits"]) s.limits = read_limits(r, root["limits"]);
    if (root["output"]) s.output = read_output(r, root["output"]);
    s.analysis = read_analysis(r, root["analysis"] ? root["analysis"] : YAML::Node(YAML::NodeType::Map));
    if (root["compare"]) s.compare = read_compare(r, root["compare"]);
    return s;
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", e.mark.line + 1, e.mark.column + 1, e.msg);
  }
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", 0, 0, "cannot open the scene file (does it exist?)");
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError(path, "", 0, 0, "cannot read the scene file");
  return parse_scene(buf.str(), path);
}

}  // namespace hummingbird
