// Our overhead against the floor (docs/performance.md, "Our share of a flight"): the 10 s hover of
// scenes/hover.yaml flown by simulate() and by a bare Simbody loop written here. The bare loop steps
// the same MultibodySystem (built by src/model, so the same rotor force elements), with the same
// integrator and accuracy, and holds at each sample the input the same controller asks for:
// u = u_hover - Kd (x - x_des) with Kd and u_hover designed once as lqr_hover designs them, s = W^-1 u
// clipped to [0, s_max], sigma = sqrt(s). Nothing else: no plugin call, no mixer object, no sample
// record, no divergence, ground or stop checks, no observers. Its final state must be simulate()'s to
// the bit, else the benchmark reports an error (it would not be the same flight).
// `hummingbird_bench --once bare|simulate|run` flies one of them once, for callgrind.
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <cstdio>

#include "core/lqr_design.h"
#include "core/mixer.h"
#include "flight/flight.h"
#include "flight/target.h"
#include "host/plugin_host.h"
#include "model/simbody_parts.h"
#include "scene/scene.h"

namespace hummingbird {
namespace {

const std::string kHoverScene = std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml";

// What the floor is handed before the flight: the controller's law and the mixer's numbers.
struct HeldLaw {
  Eigen::Vector4d u_hover;
  Eigen::Matrix<double, 4, 12> Kd;
  State12 x_des = State12::Zero();
  Eigen::Matrix4d W_inv;
  double s_max;
};

// lqr_hover's design for the scene (plugins/lqr_hover.cc), at the reference's start.
HeldLaw held_law(const Scene& scene) {
  LqrSettings settings = lqr_settings_from_config(nlohmann::json::parse(scene.controller.config_json));
  const FlatOutputs ref0 = start_reference(scene);
  settings.o_des = ref0.o;
  settings.yaw = ref0.yaw;
  const HoverLqr design = design_hover_lqr(scene.vehicle, scene.simulation.dt, settings);
  const Mixer mixer(scene.vehicle);
  HeldLaw law{design.hover.u, design.lqr.Kd, State12::Zero(), mixer.W_inv(), mixer.s_max()};
  law.x_des.segment<3>(kO) = ref0.o;
  law.x_des(kTheta) = ref0.yaw;
  return law;
}

// The bare loop: read the state, compute the held sigma, hold it, step Simbody to the next sample.
// Returns the state at the last sample.
__attribute__((noinline)) State12 bare_flight(const Scene& scene, const HeldLaw& law) {
  SimbodyModel model(scene.vehicle, scene.simulation.integrator, scene.simulation.accuracy, scene.effects);
  model.initialize(scene.x0);
  const SimbodyParts p = simbody_parts(model);
  const double dt = scene.simulation.dt;
  const long last = scene.simulation.samples() - 1;
  State12 x;
  for (long i = 0;; ++i) {
    const SimTK::State& s = p.integrator.getState();
    p.system.realize(s, SimTK::Stage::Velocity);
    const SimTK::Rotation& R = p.body.getBodyRotation(s);
    const SimTK::Vec3 o = p.body.getBodyOriginLocation(s), v = p.body.getBodyOriginVelocity(s),
                      w = ~R * p.body.getBodyAngularVelocity(s),
                      theta = R.convertThreeAxesRotationToThreeAngles(
                          SimTK::BodyRotationSequence, SimTK::ZAxis, SimTK::YAxis, SimTK::XAxis);
    for (int k = 0; k < 3; ++k) {
      x(kO + k) = o[k];
      x(kTheta + k) = theta[k];
      x(kV + k) = v[k];
      x(kW + k) = w[k];
    }
    if (i == last) return x;
    const Eigen::Vector4d u = law.u_hover - law.Kd * hover_error(x, law.x_des);
    const Eigen::Vector4d sbar = law.W_inv * u;
    SimTK::Vec4 sigma;
    for (int k = 0; k < 4; ++k) sigma[k] = std::sqrt(std::clamp(sbar(k), 0.0, law.s_max));
    p.sigma.setValue(p.integrator.updAdvancedState(), sigma);
    p.integrator.reinitialize(SimTK::Stage::Dynamics, false);
    const double t = static_cast<double>(i + 1) * dt;
    while (p.integrator.getTime() < t) p.integrator.stepTo(t, t);
  }
}

// The last sample's state, the one observer a lean flight is given here.
struct LastState : RunObserver {
  State12 x = State12::Zero();
  void on_sample(const Sample& s) override { x = s.x; }
};

struct Overhead {
  Scene scene = load_scene(kHoverScene);
  HeldLaw law = held_law(scene);
  ControllerPlugin plugin{resolve_plugin(scene.controller.plugin, HB_BUILD_DIR)};
  std::unique_ptr<ControllerPlugin::Instance> controller =
      plugin.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt, start_reference(scene));

  // simulate() as the library flies by default: every sample kept, no observer.
  RunResult library() { return simulate(scene, *controller); }
  // As `run` flies, less its files: no trajectory, summary.json's tracker, the controller watchdog.
  State12 as_run() {
    SamplesTracker tracker(scene);
    FlightOptions options;
    options.observer = &tracker;
    options.keep_trajectory = false;
    options.on_stuck = [](const RunResult&) { std::abort(); };
    const RunResult r = simulate(scene, *controller, options);
    return tracker.report(r).x_last;
  }
  // The loop alone: no trajectory, one observer taking the last state.
  State12 lean() {
    LastState last;
    FlightOptions options;
    options.observer = &last;
    options.keep_trajectory = false;
    simulate(scene, *controller, options);
    return last.x;
  }
};

void BM_HoverBareSimbody(benchmark::State& st) {
  Overhead o;
  if (bare_flight(o.scene, o.law) != o.library().trajectory.back().x)
    st.SkipWithError("the bare loop's final state is not simulate()'s: not the same flight");
  for (auto _ : st) benchmark::DoNotOptimize(bare_flight(o.scene, o.law)(0));
}
BENCHMARK(BM_HoverBareSimbody)->Unit(benchmark::kMillisecond)->MinTime(2);

// This thread's CPU time (s): on a shared machine the wall time of a flight mostly measures the others.
double thread_cpu() {
  timespec ts;
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Paired: each iteration flies the bare loop, simulate() lean, simulate() as `run` and simulate() as
// the library, in turn, so a change of the machine's load weighs on all alike. *_ms: the thread's
// CPU time per flight; share_* = (flight - bare) / bare over all iterations.
void BM_HoverOverheadPaired(benchmark::State& st) {
  Overhead o;
  double bare = 0, lean = 0, run = 0, library = 0;
  const auto timed = [](double* sum, auto&& fly) {
    const double t0 = thread_cpu();
    fly();
    *sum += thread_cpu() - t0;
  };
  for (auto _ : st) {
    timed(&bare, [&] { benchmark::DoNotOptimize(bare_flight(o.scene, o.law)(0)); });
    timed(&lean, [&] { benchmark::DoNotOptimize(o.lean()(0)); });
    timed(&run, [&] { benchmark::DoNotOptimize(o.as_run()(0)); });
    timed(&library, [&] { benchmark::DoNotOptimize(o.library().samples); });
  }
  const double n = static_cast<double>(st.iterations());
  st.counters["bare_ms"] = 1e3 * bare / n;
  st.counters["lean_ms"] = 1e3 * lean / n;
  st.counters["run_ms"] = 1e3 * run / n;
  st.counters["library_ms"] = 1e3 * library / n;
  st.counters["share_lean"] = (lean - bare) / bare;
  st.counters["share_run"] = (run - bare) / bare;
  st.counters["share_library"] = (library - bare) / bare;
}
BENCHMARK(BM_HoverOverheadPaired)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(10);

}  // namespace

int fly_hover_once(const std::string& which) {
  Overhead o;
  if (which == "bare") return bare_flight(o.scene, o.law).allFinite() ? 0 : 1;
  if (which == "lean") return o.lean().allFinite() ? 0 : 1;
  if (which == "run") return o.as_run().allFinite() ? 0 : 1;
  if (which == "simulate") return o.library().ok() ? 0 : 1;
  std::fprintf(stderr, "hummingbird_bench --once: expected bare, lean, run or simulate, not '%s'\n",
               which.c_str());
  return 2;
}

}  // namespace hummingbird
