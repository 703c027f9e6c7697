// libhummingbird's C++ API: what the `hummingbird` command line, and the Python and Octave front
// ends, stand on. Load and edit a scene, fly it with a controller (a plugin, or any object of the
// caller's), get the flight as arrays and its summary, write a flight's outputs into a folder,
// analyze, compare with the hand-derived model, sweep; or step a flight one control period at a time
// (Stepper, flight/stepper.h).
//
// The library never prints, never exits and never installs a signal handler. Bad input throws
// hummingbird::InputError (file(), key(), line(), column(), expected()); a controller plugin that
// cannot be loaded throws PluginLoadError; a folder that cannot be written throws OutputError. A
// flight or a sweep stops when the caller's stop flag is set, and also on a process-wide stop request
// (flight/stop.h), which a front end's signal handler may make. What acts on the whole process (the
// hard stop of a controller stuck inside update(), a plugin that ends the process, the output folder's
// lock and transaction, descriptors 0-2) is the command line's (src/app, src/platform), not the
// library's: a controller stuck here keeps its caller waiting.
#pragma once

#include <Eigen/Dense>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "analysis/analysis.h"
#include "flight/flight.h"
#include "flight/stepper.h"
#include "flight/target.h"
#include "host/plugin_host.h"
#include "output/writers.h"
#include "reference/comparator.h"
#include "render/media.h"
#include "scene/scene.h"
#include "scene/scene_error.h"
#include "scene/scene_overrides.h"
#include "sweep/sweep_job.h"

namespace hummingbird::api {

// The folder holding the library's own code (the executable, or the Python module or MEX file it is
// linked into): shipped plugins, scenes and the render module are found from here.
std::string home();
// A shipped file (e.g. "scenes/hover.yaml") as the library finds it: `path` itself when it exists or is
// absolute, else the installed copy under <home>/../share/hummingbird, else `path` unchanged.
std::string shipped(const std::string& path);

// A scene being edited: the YAML document as read, and the checked Scene it makes.
class SceneFile {
 public:
  // Reads and checks a scene file. Throws InputError.
  static SceneFile load(const std::string& path);
  // The same from YAML text; path names it in messages and anchors a relative controller.plugin.
  static SceneFile parse(const std::string& yaml_text, const std::string& path);
  // Sets one key with the sweep file's key syntax (simulation.duration, initial_state.o[2],
  // initial_state.theta_deg[1], controller.config.Q_diag[0], vehicle.m) to a YAML value (a scalar, or
  // a flow list or mapping that replaces the key's value: controller.config.Q=[1, 2, 3]), as the
  // command line's --set does, then checks the whole scene again. scene().overrides records the edits.
  // Throws InputError naming the file and the key; the scene is then unchanged.
  void set(const std::string& key, const std::string& yaml_value);
  void set(const std::string& key, double value);
  const Scene& scene() const { return scene_; }
  // The document as it now stands, as YAML text.
  std::string yaml() const;

 private:
  SceneFile() = default;
  std::string path_, text_;
  Scene scene_;
};

// A controller plugin, found by name along the plugin search path (from home()) or by path.
// Throws PluginLoadError.
std::shared_ptr<ControllerPlugin> load_plugin(const std::string& name_or_path);
// The scene's controller.plugin, loaded. Throws InputError naming controller.plugin.
std::shared_ptr<ControllerPlugin> scene_plugin(const Scene& scene);
// An instance of the scene's controller (controller.plugin with controller.config). Throws
// InputError naming controller.plugin or controller.config.
struct ControllerOf {
  std::shared_ptr<ControllerPlugin> plugin;
  std::unique_ptr<ControllerPlugin::Instance> instance;
};
ControllerOf make_controller(const Scene& scene);

// The flight as arrays, one row per control sample: t, the state x (o, theta, v, w), what the
// controller was handed (y), ubar asked, the input u held, s = sigma^2 held and the rotors' sigma at t.
// An observer: a flight flown without one keeps no arrays of its own beyond the result.
class FlightArrays : public RunObserver {
 public:
  void on_sample(const Sample& s) override;
  Eigen::VectorXd t() const;
  Eigen::MatrixXd x() const;      // N x 12.
  Eigen::MatrixXd y() const;      // N x 12.
  Eigen::MatrixXd ubar() const;   // N x 4.
  Eigen::MatrixXd u() const;      // N x 4.
  Eigen::MatrixXd s() const;      // N x 4.
  Eigen::MatrixXd sigma() const;  // N x 4.
  long size() const { return static_cast<long>(t_.size()); }

 private:
  std::vector<double> t_;
  std::vector<std::array<double, 12>> x_, y_;
  std::vector<std::array<double, 4>> ubar_, u_, s_, sigma_;
};

// Called after every sample with (t, samples done, samples in all); may set the stop flag.
using FlightProgress = std::function<void(double t, long done, long total)>;

struct FlyOptions {
  std::vector<RunObserver*> observers;  // Each sees every sample, in order.
  bool frames = false;                  // Record the state at t = k / output.fps for write_flight.
  // Keep every sample in Flight::result.trajectory (write_flight's CSV and plots need them). Without
  // it memory is flat in the flight's length: Flight::report and your observers see every sample.
  bool keep_samples = true;
  const std::atomic<bool>* stop = nullptr;
  FlightProgress progress;
  // For a command that owns its process only (flight/flight.h): holds every controller call to
  // controller.time_limit and is called when one is stuck, or when the plugin ends the process, with
  // the flight so far and the report of its samples so far.
  std::function<void(const RunResult& so_far, const SamplesReport& report)> on_stuck;
};

// A flight and what it is judged by.
struct Flight {
  Scene scene;
  std::string controller;   // Its name, as summary.json has it.
  std::string plugin_path;  // The plugin file flown ("" for a caller's own controller).
  RunResult result;
  // What summary.json says of the samples, taken as they came: their number, the last one, the peak
  // sigma, the target block and how closely it followed the reference (the tracking block).
  SamplesReport report;
  std::vector<FrameRecorder::Frame> frames;  // With FlyOptions::frames.
  // summary.json's content: the scene with defaults filled in, the outcome, the target block, the
  // provenance of the numbers.
  nlohmann::json summary() const;
};

// Flies the scene with its own controller (controller.plugin and config), or with `controller`.
Flight fly(const Scene& scene, const FlyOptions& options = {});
Flight fly(const Scene& scene, Controller& controller, const std::string& controller_name,
           const FlyOptions& options = {});

// What write_flight writes into a folder; each part optional.
struct OutputSet {
  bool csv = true;      // state.csv (and measured.csv with sensors on).
  bool summary = true;  // summary.json.
  bool frames = false;  // frames/frame_00000.png ... (needs a flight flown with FlyOptions::frames).
  bool movie = false;   // movie.mp4 (ffmpeg on PATH; needs the frames).
  bool plots = false;   // plots/*.png: the homework's six (gnuplot on PATH).
  std::function<void(const char* what, int done, int total)> progress;  // Frames rendered, encoded.
};
// What went wrong or is missing (ffmpeg or gnuplot not on PATH) as warnings; a file that cannot
// be written throws OutputError. The folder is created; files of the same names are replaced.
struct Written {
  int frames = 0;
  bool movie = false, plots = false;
  std::vector<std::string> warnings;
};
Written write_flight(const Flight& flight, const std::string& dir, const OutputSet& outputs = {});

// A flight's output folder read back: state.csv and summary.json as `hummingbird run` or write_flight
// wrote them, the numbers to the bit (from_chars of the writer's shortest round-trip text). Throws
// InputError naming the file (and line) and what was expected, for a folder Hummingbird did not write.
struct FlightFiles {
  Eigen::VectorXd t;                  // N.
  Eigen::MatrixXd x, u, sigma, ubar;  // N x 12; N x 4: u held, the rotors' sigma at t, ubar asked.
  nlohmann::json summary;             // summary.json; its status, message and controller are strings.
  // state.csv's columns after ubar4 as its header names them (sigma_cmd1.. with motor lag, o_des1..
  // with a moving reference, ...), and their numbers (N x extra_columns.size()).
  std::vector<std::string> extra_columns;
  Eigen::MatrixXd extra;
};
FlightFiles read_flight(const std::string& folder);

// Homework problems 1, 3 and 4 for the scene's vehicle: W, its inverse and determinant, the bounding
// examples, hover, Ac, Bc, Ad, Bd and the dlqr gain Kd (from the scene's lqr_hover config, if any).
Analysis analyze(const Scene& scene);

// The comparator (reference/comparator.h): Simbody's flight against the hand-derived Euler-angle
// ODEs, mode "replay" or "closed-loop", with the scene's controller.
CompareResult compare(const Scene& scene, const std::string& mode = "replay", double tolerance = 1e-6);
// The same with the controllers `create` makes (a plugin's instances, or the caller's own objects: one
// for the Simbody side and, closed-loop, one for the reference's, reset before its first sample).
CompareResult compare(const Scene& scene, const ControllerFactory& create, const std::string& mode,
                      double tolerance = 1e-6);
// compare.csv and compare.json (and plots/compare_errors.png with plots) into dir.
std::vector<std::string> write_comparison(const CompareResult& c, const Scene& scene, const std::string& dir,
                                          bool plots = false);

// A sweep (sweep/sweep_job.h): many flights of one scene into an output folder, results.csv in index
// order, sweep.json, the maps. Plugins and installed scenes are found from the library (an empty
// plugin_dir or data_dir); progress, warnings and notes go to the callbacks, and the stop flag ends
// it with every finished flight kept (a later request with resume flies the rest). Never forks:
// request.supervise is the command line's.
SweepReport sweep(SweepRequest request, const SweepCallbacks& callbacks = {});

}  // namespace hummingbird::api
