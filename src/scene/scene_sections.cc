// The scene's sections other than vehicle: (vehicle_reader.cc), one reader each: initial_state,
// simulation, controller, limits, ground, output, analysis, compare and the realism effects (motors,
// aero, wind, sensors). Each checks its keys with SceneReader and fills in the defaults of what is
// not given; parse_scene (scene.cc) calls them in the file's order of sections. Also the warnings
// for keys that have no effect without another.
#include "scene/scene_schema.h"
#include "scene/scene_sections.h"

#include <cmath>

namespace hummingbird {

State12 read_initial_state(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "initial_state";
  r.map(n, k, scene_keys(k));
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

SimulationSettings read_simulation(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "simulation";
  r.map(n, k, scene_keys(k));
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

ControllerSettings read_controller(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "controller";
  r.map(n, k, scene_keys(k));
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

DivergenceLimits read_limits(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "limits";
  r.map(n, k, scene_keys(k));
  DivergenceLimits l;
  r.positive_if_given(n, k, "position", &l.position);
  r.positive_if_given(n, k, "speed", &l.speed);
  r.positive_if_given(n, k, "angular_speed", &l.angular_speed);
  return l;
}

Ground read_ground(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "ground";
  r.map(n, k, scene_keys(k));
  if (!n["height"]) r.fail(n, k + ".height", "missing; expected the ground's o3 (m, frame 0, z down)");
  return {true, r.number(n["height"], k + ".height")};
}

// The vehicle may not start below the ground: neither its hub centre nor a rotor centre.
void check_start_above_ground(const SceneReader& r, const YAML::Node& n, const Scene& s) {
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

OutputSettings read_output(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "output";
  r.map(n, k, scene_keys(k));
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
      r.map(cam, ck, scene_keys("output.camera"));
      if (cam["position"]) o.camera_position = r.vec3(cam["position"], ck + ".position");
      if (cam["target"]) o.camera_target = r.vec3(cam["target"], ck + ".target");
      if (cam["follow"]) o.camera_follow = r.boolean(cam["follow"], ck + ".follow");
      if (o.camera_position && o.camera_target && (*o.camera_position - *o.camera_target).norm() < 1e-9)
        r.fail(cam, ck, "expected the camera position and target to differ");
    }
  }
  return o;
}

AnalysisSettings read_analysis(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "analysis";
  r.map(n, k, scene_keys(k));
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

CompareSettings read_compare(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "compare";
  r.map(n, k, scene_keys(k));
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

namespace {

// A seed: a whole number in [0, kMaxSeed].
uint64_t read_seed(const SceneReader& r, const YAML::Node& n, const std::string& key) {
  return static_cast<uint64_t>(r.whole(n, key, 0, kMaxSeed));
}

}  // namespace

MotorModel read_motors(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "motors";
  r.map(n, k, scene_keys(k));
  MotorModel m;
  if (const YAML::Node tau = n["time_constant"]) {
    m.time_constant = r.non_negative(tau, k + ".time_constant");
    if (m.time_constant != 0 &&
        (m.time_constant < kMinMotorTimeConstant || m.time_constant > kMaxMotorTimeConstant))
      r.fail(tau, k + ".time_constant",
             "expected 0 (no lag) or a time constant from " + format_number(kMinMotorTimeConstant) + " to " +
                 format_number(kMaxMotorTimeConstant) + " s, got " + shown_text(tau.Scalar()));
  }
  return m;
}

AeroModel read_aero(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "aero";
  r.map(n, k, scene_keys(k));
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

namespace {

// A list of 3 numbers of magnitude at most max (or in [0, max] when non_negative).
Eigen::Vector3d bounded_vec3(const SceneReader& r, const YAML::Node& n, const std::string& key, double max,
                             bool non_negative, const std::string& what) {
  r.numbers(n, key, 3);
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i)
    v(i) = r.in_range(n[i], key + "[" + std::to_string(i) + "]", non_negative ? 0 : -max, max, false, what);
  return v;
}

}  // namespace

WindModel read_wind(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "wind";
  r.map(n, k, scene_keys(k));
  WindModel w;
  if (n["velocity"])
    w.velocity = bounded_vec3(r, n["velocity"], k + ".velocity", kMaxWindSpeed, false, "a wind speed (m/s)");
  if (const YAML::Node g = n["gusts"]) {
    const std::string gk = k + ".gusts";
    r.map(g, gk, scene_keys(gk));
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

SensorModel read_sensors(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "sensors";
  r.map(n, k, scene_keys(k));
  SensorModel m;
  if (const YAML::Node sd = n["noise_std"]) {
    const std::string sk = k + ".noise_std";
    r.map(sd, sk, scene_keys(sk));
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

}  // namespace hummingbird
