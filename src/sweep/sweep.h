// A sweep: many flights of one base scene, each a pure function of (sweep file, flight index), so the
// same index gets the same numbers on any machine and with any number of threads (or, later, ranks).
// The sweep file (YAML) names the base scene, the controllers, the axes that vary (a full grid, or
// random samples from a seed), an optional plant error (what Simbody flies differs from what the
// controller is handed) and the success criterion. Every problem is an InputError naming the sweep
// file, line, column and key. This module writes no files: src/sweep/sweep_job.h does.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "flight/flight.h"
#include "flight/target.h"
#include "scene/scene.h"
#include "scene/scene_keys.h"

namespace hummingbird {

// Caps, so a typo cannot ask for a year of flights.
constexpr long kMaxSweepFlights = 1'000'000;  // Points x controllers.
constexpr long kMaxGridCount = 100'000;       // Values on one grid axis.
constexpr int kMaxSweepAxes = 16;
constexpr int kMaxSweepControllers = 16;
constexpr size_t kMaxKeyLength = 200;  // Characters of one varied key.

struct SweepAxis {
  enum class Kind { kGrid, kUniform, kNormal };
  std::string key;           // A scalar scene key path, e.g. initial_state.theta_deg[1]; or plant.vehicle.*.
  std::string canonical;     // canonical_key(key): the scene value it sets, one spelling per value.
  int line = 0, column = 0;  // Where the axis is in the sweep file.
  Kind kind = Kind::kGrid;
  double a = 0, b = 0;  // Grid: from, to. Uniform: [a, b]. Normal: mean, std.
  long count = 1;       // Grid only.
  bool plant() const { return key.rfind("plant.", 0) == 0; }
};

struct SuccessCriterion {
  double position = 0.01;  // m from the target (flight/target.h).
  double angle = 0.01;     // rad: the attitude error, the angle of rotation from the target's attitude.
  double by = 0;           // s: from this time on, every sample within both.
  // success: {tracking_rms, from}: judged on tracking instead. When tracking_rms > 0 a flight succeeds
  // when it completed and the RMS of |o - o_des| over the samples with t >= from is at most it.
  double tracking_rms = 0;  // m; 0: the position and angle criterion above.
  double from = 0;          // s.
  bool on_tracking() const { return tracking_rms > 0; }
};
// A flight whose final error is more than this many times the criterion is `far`, not a near miss.
constexpr double kFarFactor = 10;

struct SweepController {
  std::string plugin;  // Name, or path with a relative one joined to the sweep file's folder ("" = the
                       // base scene's controller.plugin, resolved against the scene file).
  int line = 0, column = 0;
};

struct Sweep {
  std::string path;                          // The sweep file.
  std::string name;                          // Names the output folder output/<name>.
  std::string scene_path;                    // The base scene, resolved relative to the sweep file.
  std::string scene_text;                    // Its text (read once, so every flight sees the same scene).
  // The command line's --set on the base scene (scene/scene_overrides.h), and the base scene's text with
  // them applied: what every flight's scenes are built from (scene_text itself without overrides).
  std::vector<SceneOverride> overrides;
  std::string overrides_text;  // "KEY=VALUE\n" each, in order: their provenance (--resume compares it).
  std::string scene_flown;
  Scene base;                                // The base scene as parsed.
  std::vector<SweepController> controllers;  // At least one.
  std::vector<SweepAxis> axes;
  bool random = false;
  long samples = 0;  // Random only.
  uint64_t seed = 0;
  // plant.vehicle: mass_scale, kF_scale, kM_scale, or any vehicle key (the YAML text of its value).
  std::vector<std::pair<std::string, std::string>> plant_vehicle;
  int plant_line = 0;
  SuccessCriterion success;
  // Whether results.csv has the tracking_rms column: the base scene's reference moves, an axis varies
  // the reference, or success is judged on tracking. (Without, results.csv is as before paths were.)
  bool tracks = false;
  std::string text;  // The sweep file's text (its fingerprint for --resume).

  std::vector<std::string> warnings;  // "file:line: key: ..." for an axis that has no effect (wind
                                      // without aero drag); the base scene's own are base.warnings.
  std::string scene_installed;        // The scene as given when it was not beside the sweep file and the
                                      // installed copy (scene_path) is flown instead; "" otherwise.

  // The axes (their keys as written) that set all or part of the plant block's vehicle key `name`
  // (mass_scale is overridden by plant.vehicle.mass as by plant.vehicle.mass_scale): what the plant
  // flies there is in results.csv, not the block's value.
  std::vector<std::string> axes_overriding(const std::string& name) const;
  long points() const;   // Grid: the product of the counts; random: samples.
  long flights() const;  // points() x controllers.size(). Index = controller * points() + point.
  // The value of each axis at a point (a point is a flight index modulo points()).
  std::vector<double> values(long point) const;
};

// Reads and checks a sweep file, its base scene and every axis against the scene schema (each axis
// applied at its ends to the base scene and parsed). Throws InputError. Does not load plugins.
// A relative scene: beside the sweep file, else (when installed_dir is given and the file is not
// there) installed_dir/<scene>, as `run` falls back to the installed scenes.
// overrides: set in the base scene (refused when an axis varies one of their values, or when the sweep
// lists controllers and one sets controller.plugin).
Sweep load_sweep(const std::string& path, const std::string& installed_dir = "",
                 const std::vector<SceneOverride>& overrides = {});
Sweep parse_sweep(const std::string& text, const std::string& path, const std::string& installed_dir = "",
                  const std::vector<SceneOverride>& overrides = {});

// The grid value k of count from `from` to `to`: from + k (to - from) / (count - 1) as the shortest
// decimal within an ulp of it (0.02, not 0.019999999999999997); k = 0 and k = count - 1 give `from`
// and `to` exactly. Computed so that no finite ends overflow (-1e308 to 1e308 gives 0 in the middle).
double grid_value(double from, double to, long count, long k);
// The double nearest the shortest decimal (fewest significant digits) within one ulp of x.
double shortest_near(double x);
// A counter-based random number: uniform in [0, 1), a pure function of (seed, point, stream).
double random_unit(uint64_t seed, uint64_t point, uint64_t stream);
// The value of a random axis (number axis_index) at a point: uniform in [a, b], or normal by Box-Muller.
double random_value(const SweepAxis& axis, uint64_t seed, uint64_t point, int axis_index);

// One flight's scenes: the controller is created with nominal.vehicle and flies plant (which is
// nominal with the plant error applied; the same when there is none).
struct FlightScenes {
  long index = 0;
  int controller = 0;  // Index into Sweep::controllers.
  std::vector<double> values;
  Scene nominal, plant;
};
// Throws InputError (naming the base scene) when the scene schema refuses the values of this flight,
// e.g. a normal sample that gives a negative mass.
FlightScenes make_flight(const Sweep& sweep, long index);

// What one flight measured (results.csv's columns after status).
struct FlightMetrics {
  bool success = false;
  double settle_time = -1;  // < 0: never settled.
  // final_angle_error: attitude_error of the last sample (rad), as summary.json's final_attitude_error.
  double final_position_error = 0, final_angle_error = 0, max_tilt = 0, peak_sigma = 0;
  double saturation_fraction = 0;  // Max over rotors.
  long integrator_steps = 0;
  // RMS of |o - o_des| (m) over the samples with t >= the criterion's `from` (tracking criterion) or
  // `by` (else); NaN without such samples.
  double tracking_rms = 0;
};
// settle_time: the first sample time from which every later sample is within the criterion (only for
// a completed flight); success: the flight completed (r.ok()) and every sample with t >= by is within.
// Distances to the target (the reference at each sample's time, g the vehicle's gravity) as
// flight/target.h defines them.
// The metrics of a flight that kept its trajectory: its samples replayed through a MetricsTracker.
FlightMetrics flight_metrics(const RunResult& r, const SuccessCriterion& criterion, double g);

// The same metrics taken sample by sample: an observer, so a sweep flight keeps only its metrics
// and memory is flat in the flight's length.
class MetricsTracker : public RunObserver {
 public:
  MetricsTracker(const SuccessCriterion& criterion, double g);
  void on_sample(const Sample& s) override;
  // r: the flight's outcome and counts (saturation, integrator steps).
  FlightMetrics metrics(const RunResult& r) const;

 private:
  SuccessCriterion c_;
  double g_, window_;  // window_: tracking_rms is taken over t >= window_.
  long samples_ = 0, in_window_ = 0;
  double max_tilt_ = 0, peak_sigma_ = 0, sum2_ = 0, t_last_ = 0;
  double last_out_ = -1;  // The time of the last sample outside the criterion's tolerance (< 0: none).
  double settle_ = -1;    // The first sample after it (< 0: none yet, or the last sample is outside).
  State12 x_last_ = State12::Zero();
  Target target_last_;  // The last sample's target.
};

// results.csv's verdict of a flight with this status (to_string(Outcome), or "rejected"):
// "success"; "near_miss" (completed, not a success, final errors within kFarFactor x the criterion);
// "far" (completed, a final error beyond that); "crashed"; "diverged"; "error" (controller_error,
// rejected, output_error).
const char* flight_verdict(const std::string& status, const FlightMetrics& m, const SuccessCriterion& c);
// Every verdict, in the order results and maps list them.
extern const std::vector<std::string> kVerdicts;

}  // namespace hummingbird
