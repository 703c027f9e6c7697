// A scene: the data of one flight (vehicle, initial state, simulation settings, controller, outputs).
// load_scene() parses a YAML file and validates every key; any problem is an InputError naming the
// file, key and line. The Scene it returns is complete: every default is filled in.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "core/effects.h"
#include "core/euler_ode.h"
#include "core/linearize.h"
#include "core/vehicle.h"
#include "scene/scene_error.h"
#include "trajectory/reference.h"

namespace hummingbird {

// Caps on what a scene may ask for, so that every scene file is read, checked and run in bounded time
// and memory, and no arithmetic on its numbers overflows. Anything beyond them is an InputError.
// The scene file: at most this many bytes (1 MiB) are read; a larger file is refused.
constexpr long kMaxSceneBytes = 1L << 20;
// YAML nodes in the document (keys, values, list items), each alias (*name) counted every time it is
// reached: a "billion laughs" tree of aliases is refused before anything is expanded.
constexpr long kMaxYamlNodes = 100'000;
// Nesting of mappings and lists, following aliases (an alias inside its own anchor is a cycle).
constexpr int kMaxYamlDepth = 64;
// Total length of the document's text values and keys, aliases counted every time they are reached.
constexpr long kMaxYamlExpandedBytes = 16L << 20;
// The scene name (it names the output folder output/<name>).
constexpr int kMaxNameLength = 100;
// Control samples N + 1 of one flight (a typo guard: 1e7 samples is ~1 GB of CSV).
constexpr long kMaxSamples = 10'000'000;
// duration / dt must be this close (relative) to a whole number of control periods.
constexpr double kWholePeriodsTolerance = 1e-9;
// simulation.accuracy, compare.reference_accuracy and compare.simulation_accuracy: in [this, 1).
constexpr double kMinAccuracy = 1e-14;
// controller.time_limit (s): in [kMinTimeLimit, kMaxTimeLimit] (one day).
constexpr double kMinTimeLimit = 1e-3;
constexpr double kMaxTimeLimit = 86'400;
// output.fps in [kMinFps, kMaxFps]; output.width and height in [1, kMaxWidth] and [1, kMaxHeight] (8K).
constexpr double kMaxFps = 1000;
// Fewest frames per second (fewer gives a movie ffmpeg cannot time, and no picture of the flight).
constexpr double kMinFps = 1;
constexpr int kMaxWidth = 7680;
constexpr int kMaxHeight = 4320;
// Every vehicle number (mass, gravity, kF, kM, sigma_max, arm_length, inertia entries, rotor
// positions) is 0 or of magnitude within [kMinVehicleMagnitude, kMaxVehicleMagnitude] in SI units.
// W, W^-1, the hover input and the dynamics multiply up to five or six of them together; inside these
// bounds every such product stays far inside double precision (about 1e+-308). Rotor axes are
// directions only and may be of any finite non-zero size.
constexpr double kMinVehicleMagnitude = 1e-50;
constexpr double kMaxVehicleMagnitude = 1e50;
// The realism effects (motors, aero, wind, sensors): every number is checked against one of these.
// motors.time_constant: 0 (off) or in [kMinMotorTimeConstant, kMaxMotorTimeConstant] s (a faster
// motor makes the system stiff for the explicit integrators; a slower one is not a motor).
constexpr double kMinMotorTimeConstant = 1e-4;
constexpr double kMaxMotorTimeConstant = 10;
// aero.rotor_drag (kg/rad) and each aero.body_drag entry (N/(m/s)^2): in [0, this].
constexpr double kMaxRotorDrag = 1;
constexpr double kMaxBodyDrag = 100;
// Each entry of wind.velocity and wind.gusts.std (m/s): magnitude at most this.
constexpr double kMaxWindSpeed = 100;
// wind.gusts.correlation_time (s).
constexpr double kMinGustCorrelationTime = 1e-2;
constexpr double kMaxGustCorrelationTime = 1e4;
// sensors.noise_std.o (m), .theta (rad), .v (m/s), .w (rad/s): in [0, this].
constexpr double kMaxNoiseStdPosition = 100;
constexpr double kMaxNoiseStdAngle = 10;
constexpr double kMaxNoiseStdSpeed = 100;
constexpr double kMaxNoiseStdAngularSpeed = 1000;
// sensors.delay_samples: a whole number in [0, this].
constexpr int kMaxDelaySamples = 1000;
// Every seed: a whole number in [0, kMaxSeed] (2^53, so it reads back exactly from YAML and JSON),
// read exactly from its text (2^53 + 1 is refused, not rounded).
constexpr long long kMaxSeed = 9007199254740992LL;
// reference: (see docs/references.md). Waypoints or a file's rows: at least 2, at most
// kMaxReferencePoints; the CSV file at most kMaxReferenceFileBytes (16 MiB: 1e5 rows of 5 numbers at
// full precision). Every position (hover.o, center, points, a file's o1..o3) and radius or size (m) of
// magnitude at most kMaxReferenceDistance; every time in [0, kMaxReferenceTime] s; a period in
// [kMinReferencePeriod, kMaxReferenceTime] s; a phase or yaw (rad) of magnitude at most
// kMaxReferenceAngle. Within these the snap (radius (4 pi / period)^4 at most) stays finite.
constexpr long kMaxReferencePoints = 100'000;
constexpr long kMaxReferenceFileBytes = 16L << 20;
constexpr double kMaxReferenceDistance = 1e6;
constexpr double kMaxReferenceTime = 1e6;
constexpr double kMinReferencePeriod = 1e-2;
constexpr double kMaxReferenceAngle = 1e3;

// The number of control samples N + 1 (t_i = i dt, i = 0..N) of a flight of `duration` seconds at
// control period `dt` seconds, checked: both positive and finite, dt <= duration, N + 1 <= kMaxSamples,
// and duration a whole number of periods (within kWholePeriodsTolerance). Every check is done in double
// before the one conversion to an integer, so no input overflows. Throws std::invalid_argument whose
// what() says what was expected, without a file or key: the caller adds them (the scene uses
// simulation.dt or simulation.duration; the command line uses --duration).
long checked_sample_count(double duration, double dt);

struct SimulationSettings {
  double duration = 10;                           // Flight time (s).
  double dt = 0.01;                               // Control period (s); the input is held over it.
  std::string integrator = "runge_kutta_merson";  // Simbody integrator, see kIntegrators.
  double accuracy = 1e-9;                         // Integrator's relative accuracy.
  long samples() const;                           // checked_sample_count(duration, dt).
  int duration_line = 0;                          // Where simulation.duration is (0: not given).
};
extern const std::vector<std::string> kIntegrators;

struct ControllerSettings {
  std::string plugin = "lqr_hover";  // Name or path of the controller plugin.
  std::string config_json = "{}";    // controller.config as JSON text, passed to the plugin.
  int config_line = 0;               // Where controller.config starts, for the plugin's messages.
  double time_limit = 1.0;           // Longest one update() may take (s) before the run stops.
                                     // In [kMinTimeLimit, kMaxTimeLimit].
};

// Bounds beyond which a run is stopped as diverged.
struct DivergenceLimits {
  double position = 1e3;       // |o| (m).
  double speed = 1e2;          // |v| (m/s).
  double angular_speed = 1e3;  // |w| (rad/s).
};

// ground: an optional plane o3 = height in frame 0 (z down, so "below" it means o3 > height). A flight
// whose hub centre or any rotor centre passes below it ends as crashed. Off by default.
struct Ground {
  bool on = false;
  double height = 0;  // m, o3 of the plane.
};

struct OutputSettings {
  double fps = 30;
  int fps_line = 0;  // Where output.fps is (0: not given), for messages about the frame count.
  int width = 1280;
  int height = 720;
  bool camera_follow = false;
  bool antialias = true;                           // Supersample the frames 2 x 2 (output.antialias).
  std::optional<Eigen::Vector3d> camera_position;  // Frame 0 (m).
  std::optional<Eigen::Vector3d> camera_target;    // Frame 0 (m).
};

struct AnalysisSettings {
  Discretization discretization = Discretization::kForwardEuler;
  std::vector<Eigen::Vector4d> bounding_examples;  // Homework 1d's two ubar by default.
};

struct CompareSettings {
  double reference_accuracy = 1e-13;   // Odeint's absolute and relative tolerance.
  double simulation_accuracy = 3e-13;  // Simbody's accuracy for the compared run (tight: see docs/comparator.md).
  double singular_cos_theta2 = 1e-3;   // Stop the comparison where |cos theta2| falls below this.
};

// One override of a scene value from the command line (`--set KEY=VALUE`, scene_overrides.h).
struct SceneOverride {
  std::string key;        // As given, in the sweep's key syntax (initial_state.theta_deg[1]).
  std::string value;      // The YAML flow value as given (8, pd_hover, [1, 2, 3]).
  std::string canonical;  // canonical_key(key): the one spelling of the value it sets.
};

struct Scene {
  std::string path;  // The file it came from.
  std::string name;
  Vehicle vehicle;
  State12 x0 = State12::Zero();
  SimulationSettings simulation;
  ControllerSettings controller;
  DivergenceLimits limits;
  OutputSettings output;
  AnalysisSettings analysis;
  CompareSettings compare;
  Effects effects;      // motors, aero, wind: what the plant flies beyond the homework's model.
  SensorModel sensors;  // sensors: what the controller is handed.
  // "file:line: key: ..." for a section or key that has no effect without another one (wind: without
  // aero: drag, a gust seed without gusts). The commands print them as warnings.
  std::vector<std::string> warnings;
  Ground ground;
  // reference: what the flight tracks (absent: hover at the origin, yaw 0): its one target, which the
  // controller is handed and the summary, the sweeps, the plots and the frames measure against. Also set, with a warning,
  // from the deprecated controller.config keys (lqr_hover's o_des and yaw, pd_hover's z_des), which
  // are then removed from controller.config_json. file: is resolved relative to the scene file.
  ReferenceSpec reference;
  // The overrides applied to the file's text before it was parsed (summary.json's overrides).
  std::vector<SceneOverride> overrides;
};

// Reads and checks a scene file. Throws InputError naming the file, key, line and column and what was
// expected. Regular files and FIFOs (for example bash's <(...)) are read, up to kMaxSceneBytes;
// directories and devices are refused without being read.
Scene load_scene(const std::string& path);
// A plugin path named in `file` (controller.plugin of a scene, controllers: of a sweep), as a path
// to open: a relative path (one with a '/' or ending in .so, as resolve_plugin takes it) is joined to
// the folder of `file`, like a sweep's scene:. A plugin name, an absolute path, or any path named in
// a file that is not a regular file (a pipe) is returned as it is. load_scene() applies it.
std::string plugin_relative_to(const std::string& plugin, const std::string& file);
// A file's path named in `file` (reference.file of a scene): a relative path is joined to the folder of
// `file` when `file` is a regular file; an absolute path, or any path named in a pipe, is returned as it
// is. parse_scene applies it to reference.file.
std::string path_relative_to(const std::string& path, const std::string& file);
// The same from YAML text (path is used in messages only). For tests and the fuzzer. The text must hold
// one YAML document within the caps above; duplicate keys anywhere in it are refused.
Scene parse_scene(const std::string& yaml_text, const std::string& path);

}  // namespace hummingbird
