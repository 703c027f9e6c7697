// Both sides start from the scene's x0; the reference's state at each sample comes from integrating
// its own ODE over one period with the period's held s, never from Simbody's state.
#include "reference/comparator.h"

#include "core/mixer.h"
#include "flight/sensors.h"
#include "flight/stop.h"

namespace hummingbird {

const std::array<const char*, kMeasures> kMeasureNames = {"position", "attitude", "velocity",
                                                          "angular_velocity"};
const std::array<const char*, kMeasures> kMeasureUnits = {"m", "rad", "m/s", "rad/s"};

bool CompareResult::passed() const {
  if (status != "completed") return false;
  for (double e : max_error)
    if (!(e <= tolerance)) return false;
  return true;
}

std::array<double, kMeasures> errors_between(const State12& x_sim, const Eigen::Matrix3d& R_sim,
                                             const State12& x_ref) {
  const Eigen::Matrix3d R_ref = R_ZYX(x_ref(kTheta), x_ref(kTheta + 1), x_ref(kTheta + 2));
  return {(x_sim.segment<3>(kO) - x_ref.segment<3>(kO)).norm(), rotation_angle_between(R_sim, R_ref),
          (x_sim.segment<3>(kV) - x_ref.segment<3>(kV)).norm(),
          (x_sim.segment<3>(kW) - x_ref.segment<3>(kW)).norm()};
}

namespace {

// The Simbody side: the flight of `scene` with its own controller; with on_stuck, a stuck controller
// call reports the comparison so far (c, as it is then) as the Simbody run's failure.
RunResult fly_simbody(const Scene& scene, Controller& controller,
                      const CompareStuckHandler& on_stuck, const CompareResult& c) {
  StuckHandler sim_stuck;
  if (on_stuck)
    sim_stuck = [&](const RunResult& so_far) {
      CompareResult stuck = c;
      stuck.status = so_far.signal ? "interrupted" : "sim_failed";
      stuck.stage = "simbody";
      stuck.signal = so_far.signal;
      stuck.message = "the Simbody run stopped: " + so_far.message;
      on_stuck(stuck);
    };
  return simulate(scene, controller, nullptr, {}, sim_stuck);
}

// The sample's errors as a row, and the maxima and their times.
void record(const Sample& s, const State12& x_ref, CompareResult* c) {
  CompareRow row{s.t, s.x, x_ref, errors_between(s.x, s.R_1in0, x_ref)};
  c->rows.push_back(row);
  for (int k = 0; k < kMeasures; ++k)
    if (!(row.error[k] <= c->max_error[k])) {  // NaN counts as a new maximum.
      c->max_error[k] = row.error[k];
      c->t_max_error[k] = s.t;
    }
}

// The reference side: its model, its own sensors (the same seeded noise and delay, applied to the
// reference's states) and, closed-loop, its own controller (held to the time limit by watchdog).
struct ReferenceSide {
  const ReferenceModel& model;
  Sensors& sensors;
  const Mixer& mixer;
  Controller* controller;                  // Null in replay.
  ControllerWatchdog* watchdog;            // Null without on_stuck.

  // The reference over sample i's period, from x_ref with the input held (replay: Simbody's; closed
  // loop: its own controller's). False, with c's status and message, when the comparison ends here.
  bool advance(const std::vector<Sample>& traj, size_t i, RefState* x_ref, CompareResult* c) const {
    const Sample& s = traj[i];
    BoundedInput held = s.input;
    if (controller) {
      try {
        if (watchdog) watchdog->arm(s.t);
        held = mixer.bound(controller->update(s.t, sensors.measure(static_cast<long>(i), x_ref->x), s.ref));
        if (watchdog) watchdog->disarm();
      } catch (const ControllerError& e) {
        if (watchdog) watchdog->disarm();
        c->status = "sim_failed";
        c->message = std::string("the reference's controller failed: ") + e.what();
        return false;
      }
    }
    const std::function<bool()> should_stop = [] { return stop_signal() != 0; };
    try {
      *x_ref = model.advance(*x_ref, held, s.t, traj[i + 1].t, should_stop);
    } catch (const ReferenceStopped& e) {
      c->status = "interrupted";
      c->stage = "reference";
      c->signal = stop_signal();
      c->message = stop_message(c->signal, std::string("while integrating the reference: ") + e.what());
      return false;
    } catch (const SingularityReached& e) {
      c->status = "singular";
      c->message = e.what();
      return false;
    } catch (const std::runtime_error& e) {
      c->status = "sim_failed";
      c->message = e.what();
      return false;
    }
    return true;
  }
};

// The reference integrated alongside the Simbody trajectory, sample by sample from x0, into c.
void follow(const Scene& scene, const RunResult& sim, const ReferenceSide& ref, CompareResult* c) {
  RefState x_ref{scene.x0, initial_sigma(scene)};
  for (size_t i = 0; i < sim.trajectory.size(); ++i) {
    if (const int sig = stop_signal()) {
      c->status = "interrupted";
      c->stage = "reference";
      c->signal = sig;
      c->message = stop_message(
          sig, "while integrating the reference, at t = " + std::to_string(sim.trajectory[i].t) + " s");
      break;
    }
    record(sim.trajectory[i], x_ref.x, c);
    if (i + 1 == sim.trajectory.size()) break;
    if (!ref.advance(sim.trajectory, i, &x_ref, c)) break;
  }
}

}  // namespace

CompareResult compare_flight(const Scene& flown, const ControllerPlugin& plugin, const std::string& mode,
                             double tolerance, const ModelErrors& model_errors,
                             const CompareStuckHandler& on_stuck, const ControllerFactory& create) {
  if (create) return compare_flight(flown, create, mode, tolerance, model_errors, on_stuck);
  const ControllerFactory of_plugin = [&](const Scene& scene) -> std::unique_ptr<Controller> {
    return plugin.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt,
                         start_reference(scene));
  };
  return compare_flight(flown, of_plugin, mode, tolerance, model_errors, on_stuck);
}

CompareResult compare_flight(const Scene& flown, const ControllerFactory& create, const std::string& mode,
                             double tolerance, const ModelErrors& model_errors,
                             const CompareStuckHandler& on_stuck) {
  // Both sides integrate tightly, so what remains is a difference of models, not of step sizes.
  Scene scene = flown;
  scene.simulation.accuracy = flown.compare.simulation_accuracy;
  CompareResult c;
  c.mode = mode;
  c.tolerance = tolerance;
  auto make_controller = [&] { return create(scene); };
  const auto sim_controller = make_controller();
  const RunResult sim = fly_simbody(scene, *sim_controller, on_stuck, c);
  if (sim.outcome == Outcome::kInterrupted) {
    c.status = "interrupted";
    c.stage = "simbody";
    c.signal = sim.signal;
    c.message = sim.message + " (Simbody's side)";
    return c;
  }
  if (!sim.ok()) {
    c.status = "sim_failed";
    c.message = "the Simbody run stopped: " + sim.message;
  }
  const ReferenceModel model(scene.vehicle, scene.compare.reference_accuracy,
                             scene.compare.singular_cos_theta2, model_errors, scene.effects);
  Sensors ref_sensors(scene.sensors, model_errors.sensor_noise_reseeded ? 1 : 0);
  const Mixer mixer(scene.vehicle);
  std::unique_ptr<Controller> ref_controller;
  if (mode == "closed-loop") {
    ref_controller = make_controller();
    ref_controller->reset();
  }
  std::unique_ptr<ControllerWatchdog> watchdog;
  if (on_stuck && ref_controller)
    watchdog =
        std::make_unique<ControllerWatchdog>(scene.controller.time_limit, [&](const std::string& m, int sig) {
          CompareResult stuck = c;
          stuck.status = sig ? "interrupted" : "sim_failed";
          stuck.signal = sig;
          stuck.message = "the reference's controller: " + m;
          on_stuck(stuck);
        });
  follow(scene, sim, {model, ref_sensors, mixer, ref_controller.get(), watchdog.get()}, &c);
  return c;
}

}  // namespace hummingbird
