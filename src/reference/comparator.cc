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

CompareResult compare_flight(const Scene& flown, const ControllerPlugin& plugin, const std::string& mode,
                             double tolerance, const ModelErrors& model_errors,
                             const CompareStuckHandler& on_stuck, const ControllerFactory& create) {
  // Both sides integrate tightly, so what remains is a difference of models, not of step sizes.
  Scene scene = flown;
  scene.simulation.accuracy = flown.compare.simulation_accuracy;
  CompareResult c;
  c.mode = mode;
  c.tolerance = tolerance;
  auto make_controller = [&] {
    return create ? create(scene) : plugin.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt);
  };
  const auto sim_controller = make_controller();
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
  const RunResult sim = simulate(scene, *sim_controller, nullptr, {}, sim_stuck);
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
  const ReferenceModel ref(scene.vehicle, scene.compare.reference_accuracy, scene.compare.singular_cos_theta2,
                           model_errors, scene.effects);
  // The reference's own sensors: the same seeded noise and delay, applied to the reference's states.
  Sensors ref_sensors(scene.sensors, model_errors.sensor_noise_reseeded ? 1 : 0);
  const Mixer mixer(scene.vehicle);
  std::unique_ptr<ControllerPlugin::Instance> ref_controller;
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
  const std::function<bool()> should_stop = [] { return stop_signal() != 0; };
  RefState x_ref{scene.x0, initial_sigma(scene)};
  for (size_t i = 0; i < sim.trajectory.size(); ++i) {
    if (const int sig = stop_signal()) {
      c.status = "interrupted";
      c.stage = "reference";
      c.signal = sig;
      c.message = stop_message(
          sig, "while integrating the reference, at t = " + std::to_string(sim.trajectory[i].t) + " s");
      break;
    }
    const Sample& s = sim.trajectory[i];
    CompareRow row{s.t, s.x, x_ref.x, errors_between(s.x, s.R_1in0, x_ref.x)};
    c.rows.push_back(row);
    for (int k = 0; k < kMeasures; ++k)
      if (!(row.error[k] <= c.max_error[k])) {  // NaN counts as a new maximum.
        c.max_error[k] = row.error[k];
        c.t_max_error[k] = s.t;
      }
    if (i + 1 == sim.trajectory.size()) break;
    BoundedInput held = s.input;
    if (ref_controller) {
      try {
        if (watchdog) watchdog->arm(s.t);
        held = mixer.bound(ref_controller->update(s.t, ref_sensors.measure(static_cast<long>(i), x_ref.x)));
        if (watchdog) watchdog->disarm();
      } catch (const ControllerError& e) {
        if (watchdog) watchdog->disarm();
        c.status = "sim_failed";
        c.message = std::string("the reference's controller failed: ") + e.what();
        break;
      }
    }
    try {
      x_ref = ref.advance(x_ref, held, s.t, sim.trajectory[i + 1].t, should_stop);
    } catch (const ReferenceStopped& e) {
      c.status = "interrupted";
      c.stage = "reference";
      c.signal = stop_signal();
      c.message = stop_message(c.signal, std::string("while integrating the reference: ") + e.what());
      break;
    } catch (const SingularityReached& e) {
      c.status = "singular";
      c.message = e.what();
      break;
    } catch (const std::runtime_error& e) {
      c.status = "sim_failed";
      c.message = e.what();
      break;
    }
  }
  return c;
}

}  // namespace hummingbird
