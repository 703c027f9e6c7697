// The comparator: Simbody's flight against the hand-derived Euler-angle ODEs of homework problem 2.
// replay: the reference gets exactly the s the Simbody run held in each period (isolates dynamics).
// closed-loop: the reference runs its own instance of the same controller on its own state.
// At every sample: |do|, |dv|, |dw| and the rotation angle of R_sim^T R_ref; maxima and their times.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "flight/flight.h"
#include "reference/reference_sim.h"

namespace hummingbird {

enum Measure { kPositionError, kAttitudeError, kVelocityError, kAngularVelocityError, kMeasures };
extern const std::array<const char*, kMeasures> kMeasureNames;  // "position", "attitude", ...
extern const std::array<const char*, kMeasures> kMeasureUnits;  // "m", "rad", "m/s", "rad/s"

struct CompareRow {
  double t;
  State12 x_sim, x_ref;
  std::array<double, kMeasures> error;
};

struct CompareResult {
  std::string mode;
  std::string status = "completed";  // completed | singular | sim_failed | interrupted
  int signal = 0;                    // The stop request's signal when interrupted.
  std::string stage;                 // Where it was interrupted: "simbody", "reference", "plotting".
  std::string message;
  double tolerance = 0;
  std::array<double, kMeasures> max_error{};
  std::array<double, kMeasures> t_max_error{};
  std::vector<CompareRow> rows;
  bool passed() const;
};

// The errors between a Simbody sample and a reference state.
std::array<double, kMeasures> errors_between(const State12& x_sim, const Eigen::Matrix3d& R_sim,
                                             const State12& x_ref);

// Called from the watchdog's thread when a controller call (on either side) is stuck past
// controller.time_limit, or after a stop request; gets the comparison so far and must end the process.
using CompareStuckHandler = std::function<void(const CompareResult& so_far)>;

// Makes one controller instance for the (comparison's) scene: plugin.create() by default; the CLI's
// holds create() to controller.time_limit; a front end's may make any Controller of its own.
using ControllerFactory = std::function<std::unique_ptr<Controller>(const Scene&)>;

// Runs both sides, honouring stop requests (flight/stop.h) on both. With on_stuck, every controller
// call on both sides is held to controller.time_limit. Throws PluginLoadError when the plugin cannot
// make a second instance.
CompareResult compare_flight(const Scene& scene, const ControllerPlugin& plugin, const std::string& mode,
                             double tolerance, const ModelErrors& errors = {},
                             const CompareStuckHandler& on_stuck = nullptr,
                             const ControllerFactory& create = nullptr);
// The same with the controllers `create` makes (one for each side; closed-loop resets the second
// before its first sample).
CompareResult compare_flight(const Scene& scene, const ControllerFactory& create, const std::string& mode,
                             double tolerance, const ModelErrors& errors = {},
                             const CompareStuckHandler& on_stuck = nullptr);

}  // namespace hummingbird
