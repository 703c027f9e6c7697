// Benchmarks behind the README's performance figures (run: build/tests/bench/hummingbird_bench).
// 1 a 10 s hover flight (scenes/hover.yaml) without outputs, and with state.csv written
// 2 the hover LQR design (linearize, discretize, both Riccati solvers) and the Riccati solve alone
// 3 compare on the hover scene (replay), to set against the plain run
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

#include "app/comparator.h"
#include "app/outputs.h"
#include "app/runner.h"
#include "core/lqr_design.h"

namespace hummingbird {
namespace {

const std::string kHover = std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml";

struct Fixture {
  Scene scene = load_scene(kHover);
  ControllerPlugin plugin{resolve_plugin(scene.controller.plugin, HB_BUILD_DIR)};
};

void BM_HoverRun(benchmark::State& st) {
  Fixture f;
  auto c = f.plugin.create(f.scene.vehicle, f.scene.controller.config_json, f.scene.simulation.dt);
  for (auto _ : st) {
    const RunResult r = simulate(f.scene, *c);
    if (!r.ok()) st.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.trajectory.back().x(0));
  }
  st.counters["realtime_factor"] =
      benchmark::Counter(f.scene.simulation.duration * st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_HoverRun)->Unit(benchmark::kMillisecond)->MinTime(2);

void BM_HoverRunWithCsv(benchmark::State& st) {
  Fixture f;
  auto c = f.plugin.create(f.scene.vehicle, f.scene.controller.config_json, f.scene.simulation.dt);
  const std::string path = std::filesystem::temp_directory_path() / "hb_bench_state.csv";
  for (auto _ : st) {
    CsvWriter csv(path);
    const RunResult r = simulate(f.scene, *c, &csv);
    benchmark::DoNotOptimize(r.trajectory.back().x(0));
  }
  std::remove(path.c_str());
}
BENCHMARK(BM_HoverRunWithCsv)->Unit(benchmark::kMillisecond)->MinTime(2);

void BM_HoverLqrDesign(benchmark::State& st) {
  const Scene s = load_scene(kHover);
  for (auto _ : st) benchmark::DoNotOptimize(design_hover_lqr(s.vehicle, s.simulation.dt, default_lqr_settings()));
}
BENCHMARK(BM_HoverLqrDesign)->Unit(benchmark::kMillisecond);

void BM_RiccatiSlicot(benchmark::State& st) {
  const Scene s = load_scene(kHover);
  const LqrSettings q = default_lqr_settings();
  const HoverLqr h = design_hover_lqr(s.vehicle, s.simulation.dt, q);
  for (auto _ : st) benchmark::DoNotOptimize(dare_slicot(h.discrete.Ad, h.discrete.Bd, q.Qd, q.Rd));
}
BENCHMARK(BM_RiccatiSlicot)->Unit(benchmark::kMicrosecond);

void BM_RiccatiDoubling(benchmark::State& st) {
  const Scene s = load_scene(kHover);
  const LqrSettings q = default_lqr_settings();
  const HoverLqr h = design_hover_lqr(s.vehicle, s.simulation.dt, q);
  for (auto _ : st) benchmark::DoNotOptimize(dare_doubling(h.discrete.Ad, h.discrete.Bd, q.Qd, q.Rd));
}
BENCHMARK(BM_RiccatiDoubling)->Unit(benchmark::kMicrosecond);

void BM_CompareHoverReplay(benchmark::State& st) {
  Fixture f;
  for (auto _ : st) {
    const CompareResult c = compare_flight(f.scene, f.plugin, "replay", 1e-6);
    if (!c.passed()) st.SkipWithError("comparison failed");
  }
}
BENCHMARK(BM_CompareHoverReplay)->Unit(benchmark::kMillisecond)->MinTime(2);

}  // namespace
}  // namespace hummingbird

BENCHMARK_MAIN();
