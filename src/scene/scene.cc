// Scene loading: YAML text -> validated Scene. Before any key is read, the document as a whole is
// checked: its size, node count and depth (aliases followed, see the caps in scene.h), and duplicate
// or non-text keys at any depth. Then every key is checked for type, length and range; unknown keys
// are errors with the nearest known key suggested. The vehicle is checked as a whole too:
// positive-definite inertia, a non-singular W, and a hover input inside the rotors' range.
#include "scene/scene.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "core/mixer.h"
#include "scene/yaml_document.h"
#include "scene/yaml_reader.h"

namespace hummingbird {

const std::vector<std::string> kIntegrators = {"runge_kutta_merson",   "runge_kutta_3",
                                               "runge_kutta_feldberg", "verlet",
                                               "semi_explicit_euler2", "cpodes"};

namespace {

// The shortest text that reads back as x: 0.01 (not 0.01000000000000000021), 86400, 1e50, 1e-14.
std::string format_number(double x) {
  char buf[40];
  if (std::abs(x) < 1e15 && x == std::floor(x)) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  std::string out = buf;  // 1e+50 -> 1e50, 1e-05 -> 1e-5.
  const size_t e = out.find('e');
  if (e != std::string::npos) {
    std::string mantissa = out.substr(0, e), exponent = out.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent = exponent.substr(exponent[0] == '-' || exponent[0] == '+' ? 1 : 0);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    out = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return out;
}

// User text inside a message, shortened so a huge value does not flood the terminal.
std::string shown(const std::string& text) { return shown_text(text); }

}  // namespace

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

class Reader : public YamlReader {
 public:
  using YamlReader::YamlReader;

  // x, read from n, as a vehicle number: 0 or of magnitude within [kMinVehicleMagnitude,
  // kMaxVehicleMagnitude], so that W, W^-1, the hover input and the dynamics stay finite.
  double vehicle_magnitude(const YAML::Node& n, const std::string& key, double x, bool zero_allowed) const {
    const double a = std::abs(x);
    if (a > kMaxVehicleMagnitude)
      fail(n, key,
           shown(n.Scalar()) +
               " is too large: W, W^-1, the hover input and the dynamics multiply the "
               "vehicle's numbers together and would overflow double precision; expected a magnitude of at "
               "most " +
               format_number(kMaxVehicleMagnitude) + " (SI units)");
    if (a > 0 && a < kMinVehicleMagnitude)
      fail(n, key,
           shown(n.Scalar()) +
               " is too small: W, W^-1, the hover input and the dynamics multiply the "
               "vehicle's numbers together and would underflow double precision; expected " +
               std::string(zero_allowed ? "0 or " : "") + "a magnitude of at least " +
               format_number(kMinVehicleMagnitude) + " (SI units)");
    return x;
  }

  Eigen::Vector3d vehicle_vec3(const YAML::Node& n, const std::string& key) const {
    const Eigen::Vector3d v = vec3(n, key);
    for (int i = 0; i < 3; ++i) vehicle_magnitude(n[i], key + "[" + std::to_string(i) + "]", v(i), true);
    return v;
  }

  double positive(const YAML::Node& n, const std::string& key) const {
    const double x = number(n, key);
    if (!(x > 0)) fail(n, key, "expected a positive number, got " + shown(n.Scalar()));
    return x;
  }

  // A number in [lo, hi] (hi_open: [lo, hi)); `what` names the quantity and its unit for the message.
  double in_range(const YAML::Node& n, const std::string& key, double lo, double hi, bool hi_open,
                  const std::string& what) const {
    const double x = number(n, key);
    if (!(x >= lo) || (hi_open ? !(x < hi) : !(x <= hi)))
      fail(n, key,
           "expected " + what + " from " + format_number(lo) +
               (hi_open ? " up to (not including) " : " to ") + format_number(hi) + ", got " +
               shown(n.Scalar()));
    return x;
  }

  // Reads map[name] into *out when the key is present, as a positive number; keeps the default otherwise.
  void positive_if_given(const YAML::Node& map, const std::string& prefix, const char* name,
                         double* out) const {
    if (const YAML::Node v = map[name]) *out = positive(v, join(prefix, name));
  }

  double non_negative(const YAML::Node& n, const std::string& key) const {
    const double x = number(n, key);
    if (x < 0) fail(n, key, "expected a number >= 0, got " + shown(n.Scalar()));
    return x;
  }

  int positive_int(const YAML::Node& n, const std::string& key, int max) const {
    return static_cast<int>(whole(n, key, 1, max));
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
    std::string msg = "expected one of " + list + ", got '" + shown(s) + "'";
    const std::string near = nearest(s, allowed);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    fail(n, key, msg);
  }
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
  // A positive vehicle number, within the vehicle magnitude caps.
  const auto positive = [&](const char* name, double* out) {
    if (const YAML::Node x = n[name])
      *out = r.vehicle_magnitude(x, k + "." + name, r.positive(x, k + "." + name), false);
  };
  positive("mass", &v.m);
  if (const YAML::Node g = n["gravity"])
    v.g = r.vehicle_magnitude(g, "vehicle.gravity", r.non_negative(g, "vehicle.gravity"), true);
  positive("kF", &v.kF);
  positive("kM", &v.kM);
  positive("sigma_max", &v.sigma_max);

  v.J = Eigen::Vector3d(3.65e-3, 3.68e-3, 7.03e-3).asDiagonal();
  if (const YAML::Node J = n["inertia"]) {
    const std::string key = "vehicle.inertia";
    if (J.IsSequence() && J.size() == 3 && J[0].IsSequence()) {
      for (int i = 0; i < 3; ++i)
        v.J.row(i) = r.vehicle_vec3(J[i], key + "[" + std::to_string(i) + "]").transpose();
      if ((v.J - v.J.transpose()).norm() > 1e-12 * v.J.norm())
        r.fail(J, key, "expected a symmetric 3x3 matrix");
    } else if (J.IsSequence() && J.size() == 3) {
      v.J = r.vehicle_vec3(J, key).asDiagonal();
    } else {
      r.fail(J, key, "expected the diagonal [J1, J2, J3] or a 3x3 list of rows (kg m^2)");
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(v.J);
    const Eigen::Vector3d I = es.eigenvalues();  // Principal moments, ascending.
    if (!(I(0) > 0)) r.fail(J, key, "expected a positive-definite inertia (every eigenvalue > 0)");
    // Entries within the caps can still make a nearly singular J, whose inverse (in the dynamics)
    // would overflow.
    if (!(I(0) >= kMinVehicleMagnitude))
      r.fail(J, key,
             "expected principal moments of at least " + format_number(kMinVehicleMagnitude) +
                 " kg m^2 (the smallest is " + format_number(I(0)) + ": J^-1 would overflow)");
    // A rigid body's principal moments obey the triangle inequality (Simbody refuses others).
    if (I(0) + I(1) < I(2) * (1 - 1e-12))
      r.fail(J, key,
             "expected principal moments that satisfy the triangle inequality J1 + J2 >= J3 "
             "(no rigid body has these)");
  }

  double arm_length = 0.5;  // l of homework 1d.
  positive("arm_length", &arm_length);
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
      rot.position = r.vehicle_vec3(rn["position"], rk + ".position");
      // A direction only: scaled by its largest entry first so that neither 1e308 nor 5e-324 entries
      // overflow or underflow the norm.
      const Eigen::Vector3d axis = r.vec3(rn["axis"], rk + ".axis");
      const double largest = axis.cwiseAbs().maxCoeff();
      if (!(largest > 0)) r.fail(rn["axis"], rk + ".axis", "expected a non-zero vector");
      rot.axis = (axis / largest).normalized();
      rot.spin = r.choice(rn["spin"], rk + ".spin", {"ccw", "cw"}) == "ccw" ? Spin::kCcw : Spin::kCw;
    }
  }

  // The vehicle as a whole: W must be invertible and hover reachable.
  const YAML::Node at = n["rotors"] ? n["rotors"] : n;
  const std::string at_key = n["rotors"] ? "vehicle.rotors" : k;
  try {
    const Mixer mixer(v);
    const HoverPoint h = hover_point(v, mixer);
    // Inside the magnitude caps these are always finite; checked so that no later step sees inf or NaN.
    if (!mixer.W_inv().allFinite() || !std::isfinite(mixer.s_max()) || !(mixer.s_max() > 0) ||
        !h.bounded.s_desired.allFinite())
      r.fail(at, at_key,
             "W^-1, sigma_max^2 or the hover input W^-1 (0, 0, 0, m g) is not finite in double precision; "
             "bring the vehicle's numbers closer to 1 in SI units");
    if (!h.feasible) {
      std::ostringstream msg;
      msg << "this vehicle cannot hover: W^-1 (0, 0, 0, m g) = (" << h.bounded.s_desired.transpose()
          << ") has an entry outside [0, sigma_max^2] = [0, " << v.s_max()
          << "]; raise sigma_max or kF, or lower mass";
      r.fail(n, k, msg.str());
    }
  } catch (const std::invalid_argument& e) {
    r.fail(at, at_key, e.what());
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
  if (n["duration"]) s.duration_line = n["duration"].Mark().line + 1;
  r.positive_if_given(n, k, "dt", &s.dt);
  if (n["integrator"]) s.integrator = r.choice(n["integrator"], k + ".integrator", kIntegrators);
  if (n["accuracy"])
    s.accuracy = r.in_range(n["accuracy"], k + ".accuracy", kMinAccuracy, 1, true, "a relative accuracy");
  // Blame dt when it is given (it is what usually needs fixing), else duration.
  const YAML::Node at = n["dt"] ? n["dt"] : n["duration"] ? n["duration"] : n;
  try {
    checked_sample_count(s.duration, s.dt);
  } catch (const std::invalid_argument& e) {
    r.fail(at, k + (n["dt"] || !n["duration"] ? ".dt" : ".duration"), e.what());
  }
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
  if (n["time_limit"])
    c.time_limit = r.in_range(n["time_limit"], k + ".time_limit", kMinTimeLimit, kMaxTimeLimit, false,
                              "a time limit (s)");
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

Ground read_ground(const Reader& r, const YAML::Node& n) {
  const std::string k = "ground";
  r.map(n, k, {"height"});
  if (!n["height"]) r.fail(n, k + ".height", "missing; expected the ground's o3 (m, frame 0, z down)");
  return {true, r.number(n["height"], k + ".height")};
}

// The vehicle may not start below the ground: neither its hub centre nor a rotor centre.
void check_start_above_ground(const Reader& r, const YAML::Node& n, const Scene& s) {
  const Eigen::Matrix3d R = R_ZYX(s.x0(kTheta), s.x0(kTheta + 1), s.x0(kTheta + 2));
  double lowest = s.x0(kO + 2);
  for (const Rotor& rotor : s.vehicle.rotors)
    lowest = std::max(lowest, s.x0(kO + 2) + (R * rotor.position)(2));
  if (lowest > s.ground.height)
    r.fail(n, "ground.height",
           "the vehicle starts below the ground: its lowest point (hub or rotor centre) is at o3 = " +
               format_number(lowest) + " m, below ground.height = " + format_number(s.ground.height) +
               " m (z down: below means larger o3)");
}

OutputSettings read_output(const Reader& r, const YAML::Node& n) {
  const std::string k = "output";
  r.map(n, k, {"fps", "width", "height", "camera", "antialias"});
  OutputSettings o;
  r.positive_if_given(n, k, "fps", &o.fps);
  if (n["fps"]) o.fps_line = n["fps"].Mark().line + 1;
  if (o.fps > kMaxFps || o.fps < kMinFps)
    r.fail(
        n["fps"], k + ".fps",
        "expected from " + format_number(kMinFps) + " to " + format_number(kMaxFps) + " frames per second");
  if (n["width"]) o.width = r.positive_int(n["width"], k + ".width", kMaxWidth);
  if (n["height"]) o.height = r.positive_int(n["height"], k + ".height", kMaxHeight);
  if (o.width % 2 || o.height % 2)
    r.fail(n, k, "expected an even width and height (H.264 with yuv420p needs them)");
  if (n["antialias"]) o.antialias = r.boolean(n["antialias"], k + ".antialias");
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
    c.reference_accuracy = r.in_range(n["reference_accuracy"], k + ".reference_accuracy", kMinAccuracy, 1,
                                      true, "an absolute and relative tolerance");
  if (n["simulation_accuracy"])
    c.simulation_accuracy = r.in_range(n["simulation_accuracy"], k + ".simulation_accuracy", kMinAccuracy, 1,
                                       true, "a relative accuracy");
  if (n["singular_cos_theta2"]) {
    c.singular_cos_theta2 = r.positive(n["singular_cos_theta2"], k + ".singular_cos_theta2");
    if (c.singular_cos_theta2 >= 1)
      r.fail(n["singular_cos_theta2"], k + ".singular_cos_theta2", "expected a number in (0, 1)");
  }
  return c;
}

// A seed: a whole number in [0, kMaxSeed].
uint64_t read_seed(const Reader& r, const YAML::Node& n, const std::string& key) {
  return static_cast<uint64_t>(r.whole(n, key, 0, kMaxSeed));
}

MotorModel read_motors(const Reader& r, const YAML::Node& n) {
  const std::string k = "motors";
  r.map(n, k, {"time_constant"});
  MotorModel m;
  if (const YAML::Node tau = n["time_constant"]) {
    m.time_constant = r.non_negative(tau, k + ".time_constant");
    if (m.time_constant != 0 &&
        (m.time_constant < kMinMotorTimeConstant || m.time_constant > kMaxMotorTimeConstant))
      r.fail(tau, k + ".time_constant",
             "expected 0 (no lag) or a time constant from " + format_number(kMinMotorTimeConstant) + " to " +
                 format_number(kMaxMotorTimeConstant) + " s, got " + shown(tau.Scalar()));
  }
  return m;
}

AeroModel read_aero(const Reader& r, const YAML::Node& n) {
  const std::string k = "aero";
  r.map(n, k, {"rotor_drag", "body_drag"});
  AeroModel a;
  if (const YAML::Node kd = n["rotor_drag"])
    a.rotor_drag =
        r.in_range(kd, k + ".rotor_drag", 0, kMaxRotorDrag, false, "a rotor drag coefficient (kg/rad)");
  if (const YAML::Node c = n["body_drag"]) {
    r.numbers(c, k + ".body_drag", 3);
    for (int i = 0; i < 3; ++i)
      a.body_drag(i) = r.in_range(c[i], k + ".body_drag[" + std::to_string(i) + "]", 0, kMaxBodyDrag, false,
                                  "a body drag coefficient (N/(m/s)^2)");
  }
  return a;
}

// A list of 3 numbers of magnitude at most max (or in [0, max] when non_negative).
Eigen::Vector3d bounded_vec3(const Reader& r, const YAML::Node& n, const std::string& key, double max,
                             bool non_negative, const std::string& what) {
  r.numbers(n, key, 3);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v(i) = r.in_range(n[i], key + "[" + std::to_string(i) + "]", non_negative ? 0 : -max, max, false, what);
  return v;
}

WindModel read_wind(const Reader& r, const YAML::Node& n) {
  const std::string k = "wind";
  r.map(n, k, {"velocity", "gusts"});
  WindModel w;
  if (n["velocity"])
    w.velocity = bounded_vec3(r, n["velocity"], k + ".velocity", kMaxWindSpeed, false, "a wind speed (m/s)");
  if (const YAML::Node g = n["gusts"]) {
    const std::string gk = k + ".gusts";
    r.map(g, gk, {"std", "correlation_time", "seed"});
    if (g["std"])
      w.gusts.std = bounded_vec3(r, g["std"], gk + ".std", kMaxWindSpeed, true, "a standard deviation (m/s)");
    if (g["correlation_time"])
      w.gusts.correlation_time =
          r.in_range(g["correlation_time"], gk + ".correlation_time", kMinGustCorrelationTime,
                     kMaxGustCorrelationTime, false, "a correlation time (s)");
    if (g["seed"]) w.gusts.seed = read_seed(r, g["seed"], gk + ".seed");
  }
  return w;
}

SensorModel read_sensors(const Reader& r, const YAML::Node& n) {
  const std::string k = "sensors";
  r.map(n, k, {"noise_std", "delay_samples", "seed"});
  SensorModel m;
  if (const YAML::Node sd = n["noise_std"]) {
    const std::string sk = k + ".noise_std";
    r.map(sd, sk, {"o", "theta", "v", "w"});
    const auto read = [&](const char* name, double max, const char* what, double* out) {
      if (const YAML::Node x = sd[name]) *out = r.in_range(x, sk + "." + name, 0, max, false, what);
    };
    read("o", kMaxNoiseStdPosition, "a standard deviation (m)", &m.std_o);
    read("theta", kMaxNoiseStdAngle, "a standard deviation (rad)", &m.std_theta);
    read("v", kMaxNoiseStdSpeed, "a standard deviation (m/s)", &m.std_v);
    read("w", kMaxNoiseStdAngularSpeed, "a standard deviation (rad/s)", &m.std_w);
  }
  if (const YAML::Node d = n["delay_samples"]) {
    m.delay_samples = static_cast<int>(r.whole(d, k + ".delay_samples", 0, kMaxDelaySamples));
  }
  if (n["seed"]) m.seed = read_seed(r, n["seed"], k + ".seed");
  return m;
}

// Sections and keys that have no effect without another one, each a warning naming both.
std::vector<std::string> no_effect_warnings(const Scene& s, const YAML::Node& root) {
  std::vector<std::string> out;
  const auto at = [&](const YAML::Node& n, const std::string& key) {
    return s.path + ":" + std::to_string(n.Mark().line + 1) + ": " + key + ": ";
  };
  if (s.effects.wind.on() && !s.effects.aero.on())
    out.push_back(at(root["wind"], "wind") +
                  (root["aero"] ? "has no effect: aero: gives no drag (rotor_drag and body_drag are 0), and "
                                : "has no effect without aero: ") +
                  "the wind moves the vehicle only through aero.rotor_drag and aero.body_drag");
  const YAML::Node wind = root["wind"];
  if (wind && wind.IsMap() && wind["gusts"] && !s.effects.wind.gusts.on())
    for (const char* key : {"seed", "correlation_time"})
      if (wind["gusts"][key])
        out.push_back(at(wind["gusts"][key], std::string("wind.gusts.") + key) +
                      "has no effect without wind.gusts.std (the gusts are off while every std is 0)");
  const YAML::Node sensors = root["sensors"];
  if (sensors && sensors.IsMap() && sensors["seed"] &&
      !(s.sensors.std_o > 0 || s.sensors.std_theta > 0 || s.sensors.std_v > 0 || s.sensors.std_w > 0))
    out.push_back(at(sensors["seed"], "sensors.seed") +
                  "has no effect without sensors.noise_std (the seed picks the noise; every std is 0)");
  return out;
}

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

// Pass 1, on the parser's events before any tree is built: at most kMaxYamlNodes nodes (aliases once
// each here) and kMaxYamlDepth levels, so the tree YAML::Load builds next is of bounded size.
class EventBounds : public YAML::EventHandler {
 public:
  struct Exceeded {
    YAML::Mark mark;
    std::string what;
  };
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(m);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(m);
  }
  void OnMapEnd() override { --depth_; }

 private:
  void node(const YAML::Mark& m) {
    if (++nodes_ > kMaxYamlNodes)
      throw Exceeded{m, "the document has more than " + std::to_string(kMaxYamlNodes) +
                            " YAML nodes (keys, values and list items; the most a scene may have)"};
  }
  void open(const YAML::Mark& m) {
    node(m);
    if (++depth_ > kMaxYamlDepth)
      throw Exceeded{m, "the document nests mappings and lists more than " + std::to_string(kMaxYamlDepth) +
                            " levels deep (the most a scene may have)"};
  }
  long nodes_ = 0;
  int depth_ = 0;
};

// Pass 2, over the loaded tree, following every alias each time it is reached, as the scene readers
// and the JSON conversion of controller.config do: at most kMaxYamlNodes nodes, kMaxYamlDepth levels
// and kMaxYamlExpandedBytes of text, so a "billion laughs" tree of aliases (or an alias inside its own
// anchor, a cycle) is refused before anything is expanded. Also refuses, in every mapping at any
// depth, a key that is not plain text and a key given twice (YAML forbids it; yaml-cpp would keep
// both, and the scene would read the first, controller.config the last).
class DocumentBounds {
 public:
  explicit DocumentBounds(const std::string& file) : file_(file) {}

  void check(const YAML::Node& root) { walk(root, 0); }

 private:
  static constexpr const char* kAliasHint =
      "; YAML aliases (*name), each counted every time it is used, may be the cause";

  [[noreturn]] void fail(const YAML::Node& at, const std::string& msg) const {
    int line = 0, col = 0;
    if (at.Mark().line >= 0) {
      line = at.Mark().line + 1;
      col = at.Mark().column + 1;
    }
    throw InputError(file_, path(), line, col, msg);
  }

  std::string path() const {
    std::string out;
    for (const auto& p : path_) out += (out.empty() || p[0] == '[' ? "" : ".") + p;
    return out;
  }

  void count(const YAML::Node& n) {
    if (++nodes_ > kMaxYamlNodes)
      fail(n, "the document has more than " + std::to_string(kMaxYamlNodes) +
                  " YAML nodes (keys, values and list items) when expanded here" + kAliasHint);
    if (n.IsScalar() && (bytes_ += static_cast<long>(n.Scalar().size())) > kMaxYamlExpandedBytes)
      fail(n, "the document's text is longer than " + std::to_string(kMaxYamlExpandedBytes) +
                  " bytes when expanded here" + kAliasHint);
  }

  void walk(const YAML::Node& n, int depth) {
    count(n);
    if (depth > kMaxYamlDepth)
      fail(n, "the document nests mappings and lists more than " + std::to_string(kMaxYamlDepth) +
                  " levels deep when expanded here" + kAliasHint +
                  " (an alias inside its own anchor never ends)");
    if (n.IsSequence()) {
      size_t i = 0;
      for (const auto& e : n) {
        path_.push_back("[" + std::to_string(i++) + "]");
        walk(e, depth + 1);
        path_.pop_back();
      }
    } else if (n.IsMap()) {
      std::unordered_map<std::string, int> first_line;
      for (const auto& kv : n) {
        const YAML::Node& key = kv.first;
        count(key);
        if (!key.IsScalar())
          fail(key, key.IsNull()
                        ? "expected a text key, got an empty or null one (quote it, 'null', if the "
                          "word is meant)"
                        : "expected a text key, got a " + std::string(key.IsMap() ? "mapping" : "list") +
                              " (a '?' complex key)");
        path_.push_back(key.Scalar());
        const auto [it, inserted] = first_line.emplace(key.Scalar(), key.Mark().line + 1);
        if (!inserted)
          fail(key, "duplicate key '" + shown(key.Scalar()) + "' (first at line " +
                        std::to_string(it->second) + ")");
        walk(kv.second, depth + 1);
        path_.pop_back();
      }
    }
  }

  const std::string& file_;
  std::vector<std::string> path_;
  long nodes_ = 0;
  long bytes_ = 0;
};

}  // namespace

YAML::Node load_yaml_document(const std::string& text, const std::string& path, const std::string& noun) {
  if (text.size() > static_cast<size_t>(kMaxSceneBytes))
    throw InputError(path, "", 0, 0,
                     "the " + noun + " is " + std::to_string(text.size()) + " bytes, more than the " +
                         std::to_string(kMaxSceneBytes) + " (1 MiB) a " + noun + " may have");
  YAML::Node loaded;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    EventBounds bounds;
    parser.HandleNextDocument(bounds);
    YAML::Mark second;
    struct SecondDocument : EventBounds {
      YAML::Mark* start;
      explicit SecondDocument(YAML::Mark* s) : start(s) {}
      void OnDocumentStart(const YAML::Mark& m) override { *start = m; }
    } next(&second);
    if (parser.HandleNextDocument(next))
      throw InputError(path, "", second.line + 1, second.column + 1,
                       "a second YAML document starts here; a " + noun + " holds one document");
    loaded = YAML::Load(text);
  } catch (const EventBounds::Exceeded& e) {
    throw InputError(path, "", e.mark.line + 1, e.mark.column + 1, e.what);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", e.mark.line + 1, e.mark.column + 1, "YAML syntax error: " + e.msg);
  }
  if (!loaded.IsNull()) DocumentBounds(path).check(loaded);
  return loaded;
}

std::string output_name_problem(const std::string& name) { return name_problem(name); }

Scene parse_scene(const std::string& text, const std::string& path) {
  const Reader r(path);
  const YAML::Node root = load_yaml_document(text, path, "scene file");  // Const: a look-up adds no key.
  if (root.IsNull()) throw InputError(path, "", 0, 0, "the scene is empty; see scenes/hover.yaml");
  try {
    r.map(root, "",
          {"name", "vehicle", "initial_state", "simulation", "controller", "limits", "output", "analysis",
           "compare", "motors", "aero", "wind", "sensors", "ground"});
    Scene s;
    s.path = path;
    if (root["name"]) {
      s.name = r.string(root["name"], "name");
      const std::string problem = name_problem(s.name);
      if (!problem.empty()) r.fail(root["name"], "name", problem + ", got '" + shown(s.name) + "'");
    } else {
      s.name = stem(path);
      const std::string problem = name_problem(s.name);
      if (!problem.empty())
        throw InputError(path, "name", 0, 0,
                         "the scene has no name: key and its file name gives '" + shown(s.name) +
                             "', which cannot name the output folder; add a name: key (" + problem + ")");
    }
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
    if (root["motors"]) s.effects.motors = read_motors(r, root["motors"]);
    if (root["aero"]) s.effects.aero = read_aero(r, root["aero"]);
    if (root["wind"]) s.effects.wind = read_wind(r, root["wind"]);
    if (root["sensors"]) s.sensors = read_sensors(r, root["sensors"]);
    s.warnings = no_effect_warnings(s, root);
    if (root["ground"]) {
      s.ground = read_ground(r, root["ground"]);
      check_start_above_ground(r, root["ground"]["height"], s);
    }
    return s;
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", e.mark.line + 1, e.mark.column + 1, e.msg);
  }
}

std::string read_yaml_file(const std::string& path, const std::string& noun) {
  // Look before opening: opening a device can block or have effects, and reading /dev/zero never ends.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    throw InputError(
        path, "", 0, 0,
        "cannot open the " + noun + (err == ENOENT ? " (does it exist?)" : "") + ": " + std::strerror(err));
  }
  if (S_ISDIR(st.st_mode)) throw InputError(path, "", 0, 0, "is a directory, expected a " + noun + " (YAML)");
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode))
    throw InputError(path, "", 0, 0,
                     std::string("is not a regular file (a ") +
                         (S_ISCHR(st.st_mode)    ? "character device"
                          : S_ISBLK(st.st_mode)  ? "block device"
                          : S_ISSOCK(st.st_mode) ? "socket"
                                                 : "special file") +
                         "), expected a " + noun + " (YAML)");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw InputError(
        path, "", 0, 0,
        "cannot open the " + noun + (err == ENOENT ? " (does it exist?)" : "") + ": " + std::strerror(err));
  }
  // Read at most one byte more than the cap: enough to tell that a file (or a FIFO) is too large.
  std::string text;
  char buf[65536];
  int err = 0;
  while (text.size() <= static_cast<size_t>(kMaxSceneBytes)) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    // EINTR: a stop request's handler ran (installed without SA_RESTART for this): a FIFO that never
    // ends must not hold the stop; the caller, seeing the stop request, reports it instead.
    if (got < 0) err = errno;
    if (got <= 0) break;
    text.append(buf, static_cast<size_t>(got));
  }
  ::close(fd);
  if (err != 0) throw InputError(path, "", 0, 0, "cannot read the " + noun + ": " + std::strerror(err));
  if (text.size() > static_cast<size_t>(kMaxSceneBytes))
    throw InputError(path, "", 0, 0,
                     "the " + noun + " is larger than " + std::to_string(kMaxSceneBytes) +
                         " bytes (1 MiB), the most a " + noun + " may have");
  return text;
}

std::string plugin_relative_to(const std::string& plugin, const std::string& file) {
  const bool is_path = plugin.find('/') != std::string::npos ||
                       (plugin.size() >= 3 && plugin.compare(plugin.size() - 3, 3, ".so") == 0);
  struct stat st;
  // A pipe (bash's <(...)) has no folder of its own: its paths stay relative to the working folder.
  if (!is_path || plugin[0] == '/' || ::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return plugin;
  const std::string::size_type slash = file.find_last_of('/');
  return slash == std::string::npos ? plugin : file.substr(0, slash + 1) + plugin;
}

Scene load_scene(const std::string& path) {
  Scene s = parse_scene(read_yaml_file(path, "scene file"), path);
  s.controller.plugin = plugin_relative_to(s.controller.plugin, path);
  return s;
}

}  // namespace hummingbird
