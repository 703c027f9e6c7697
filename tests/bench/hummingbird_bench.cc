// Benchmarks behind the performance figures of docs/performance.md (run: build/tests/bench/hummingbird_bench).
// 1 a 10 s hover flight (scenes/hover.yaml) without outputs, and with state.csv written
// 2 the hover LQR design (linearize, discretize, both Riccati solvers) and the Riccati solve alone
// 3 compare on the hover scene (replay), to set against the plain run
// 4 one movie frame rendered with and without anti-aliasing; with PNG encoding; the whole pipeline
// 5 sweeps: one flight of sweeps/roa_tilt.yaml whole and its set-up alone (the per-flight overhead),
//   and the thread pool with 1 and 2 threads (flights per second: the scaling)
// 6 our overhead against a bare Simbody loop on the same hover flight (overhead_bench.cc)
#include <benchmark/benchmark.h>

#include <cstdio>
#include <ctime>
#include <filesystem>

#include "reference/comparator.h"
#include "figures/gnuplot.h"
#include "output/picture_files.h"
#include "platform/child_process.h"
#include "render/media.h"
#include "render/movie_view.h"
#include "output/writers.h"
#include "core/lqr_design.h"
#include "flight/flight.h"
#include "sweep/runner.h"
#include "sweep/sweep.h"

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
  for (auto _ : st)
    benchmark::DoNotOptimize(design_hover_lqr(s.vehicle, s.simulation.dt, default_lqr_settings()));
}
BENCHMARK(BM_HoverLqrDesign)->Unit(benchmark::kMillisecond);

// One Riccati solver on the hover scene's Ad, Bd, Qd, Rd.
template <Eigen::MatrixXd (*Solve)(const Eigen::MatrixXd&, const Eigen::MatrixXd&, const Eigen::MatrixXd&,
                                   const Eigen::MatrixXd&)>
void BM_Riccati(benchmark::State& st) {
  const Scene s = load_scene(kHover);
  const LqrSettings q = default_lqr_settings();
  const HoverLqr h = design_hover_lqr(s.vehicle, s.simulation.dt, q);
  for (auto _ : st) benchmark::DoNotOptimize(Solve(h.discrete.Ad, h.discrete.Bd, q.Qd, q.Rd));
}
Eigen::MatrixXd doubling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                         const Eigen::MatrixXd& R) {
  return dare_doubling(A, B, Q, R);
}
BENCHMARK(BM_Riccati<dare_slicot>)->Name("BM_RiccatiSlicot")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Riccati<doubling>)->Name("BM_RiccatiDoubling")->Unit(benchmark::kMicrosecond);

void BM_CompareHoverReplay(benchmark::State& st) {
  Fixture f;
  for (auto _ : st) {
    const CompareResult c = compare_flight(f.scene, f.plugin, "replay", 1e-6);
    if (!c.passed()) st.SkipWithError("comparison failed");
  }
}
BENCHMARK(BM_CompareHoverReplay)->Unit(benchmark::kMillisecond)->MinTime(2);

// The hover flight's frames as the movie plans them, and a renderer set up for them.
struct MovieFixture {
  Fixture f;
  FrameRecorder rec;
  Eigen::Vector3d target;
  MovieView view;
  std::unique_ptr<Renderer> renderer;
  explicit MovieFixture(bool antialias) {
    f.scene.output.antialias = antialias;
    auto c = f.plugin.create(f.scene.vehicle, f.scene.controller.config_json, f.scene.simulation.dt);
    simulate(f.scene, *c, &rec, FrameRecorder::frame_times(f.scene.simulation.duration, f.scene.output.fps));
    target = scene_target(f.scene);
    view = plan_movie(f.scene, rec.frames(), target);
    renderer = load_renderer(f.scene.output.width, f.scene.output.height);
    renderer->set_grid(view.grid);
  }
};

// Render one 1280x720 frame of the hover flight as the movie draws it (planned camera, shadow,
// overlay panel) and read it back, anti-aliased (arg 1, the default: 2 x 2 supersampling) or not
// (arg 0). The PNG encoding runs on another thread in `run` (see BM_RenderFramesPipelined).
void BM_RenderFrame(benchmark::State& st) {
  MovieFixture m(st.range(0) != 0);
  const Fixture& f = m.f;
  const FrameRecorder& rec = m.rec;
  const Eigen::Vector3d& target = m.target;
  const MovieView& view = m.view;
  Renderer& r = *m.renderer;
  std::vector<uint8_t> rgb;
  size_t k = 0;
  // Process CPU time (every thread: llvmpipe rasterizes on its own threads): the work per frame,
  // which a loaded shared machine does not change the way it changes the wall time.
  const std::clock_t cpu0 = std::clock();
  for (auto _ : st) {
    const size_t i = k++ % rec.frames().size();
    const FrameContent content = frame_content(f.scene, "lqr_hover", view, rec.frames(), i, target);
    r.set_camera(view.cameras[i]);
    r.draw(content);
    r.read_rgb(rgb);
    benchmark::DoNotOptimize(rgb.data());
  }
  st.counters["frames_per_s"] = benchmark::Counter(st.iterations(), benchmark::Counter::kIsRate);
  st.counters["cpu_ms_per_frame"] = 1e3 * double(std::clock() - cpu0) / CLOCKS_PER_SEC / st.iterations();
}
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3);

// One frame rendered (anti-aliased) and PNG-encoded on this thread.
void BM_RenderAndEncodeFrame(benchmark::State& st) {
  MovieFixture m(true);
  const Fixture& f = m.f;
  const FrameRecorder& rec = m.rec;
  const Eigen::Vector3d& target = m.target;
  const MovieView& view = m.view;
  Renderer& r = *m.renderer;
  std::vector<uint8_t> rgb;
  const std::string path = std::filesystem::temp_directory_path() / "hb_bench_frame.png";
  size_t k = 0;
  for (auto _ : st) {
    const size_t i = k++ % rec.frames().size();
    r.set_camera(view.cameras[i]);
    r.draw(frame_content(f.scene, "lqr_hover", view, rec.frames(), i, target));
    r.read_rgb(rgb);
    write_png(path, rgb, r.width(), r.height());
  }
  st.counters["frames_per_s"] = benchmark::Counter(st.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderAndEncodeFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

// The app's frame pipeline as `run` uses it: render on this thread, PNG on a worker, no movie.
void BM_RenderFramesPipelined(benchmark::State& st) {
  Fixture f;
  auto c = f.plugin.create(f.scene.vehicle, f.scene.controller.config_json, f.scene.simulation.dt);
  FrameRecorder rec;
  simulate(f.scene, *c, &rec, FrameRecorder::frame_times(f.scene.simulation.duration, f.scene.output.fps));
  const std::string dir = std::filesystem::temp_directory_path() / "hb_bench_frames";
  for (auto _ : st) render_frames(f.scene, rec.frames(), dir, {true, false, nullptr, "lqr_hover"});
  st.counters["frames_per_s"] =
      benchmark::Counter(double(st.iterations()) * rec.frames().size(), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_RenderFramesPipelined)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5);

// One sweep flight as the pool flies it: its scenes from (sweep, index), the plugin's create() with
// its dlqr, then simulate(). With duration one sample, what is left is the per-flight set-up (scene
// copy and parse, Simbody topology and initialization, create()): set against the whole flight.
const std::string kRoa = std::string(HB_SOURCE_DIR) + "/sweeps/roa_tilt.yaml";
void sweep_flight(benchmark::State& st, bool setup_only) {
  const Sweep sweep = load_sweep(kRoa);
  const ControllerPlugin plugin(resolve_plugin("lqr_hover", HB_BUILD_DIR));
  const long index = 16 * 33 + 20;  // theta3 0 deg, theta2 20 deg: recovers, a whole 10 s flight.
  for (auto _ : st) {
    FlightScenes f = make_flight(sweep, index);
    if (setup_only) f.plant.simulation.duration = f.plant.simulation.dt;
    auto c = plugin.create(f.nominal.vehicle, f.nominal.controller.config_json, f.nominal.simulation.dt);
    const RunResult r = simulate(f.plant, *c, nullptr, {}, nullptr, &f.nominal.vehicle);
    benchmark::DoNotOptimize(r.trajectory.back().x(0));
  }
}
void BM_SweepFlight(benchmark::State& st) { sweep_flight(st, false); }
void BM_SweepFlightSetupOnly(benchmark::State& st) { sweep_flight(st, true); }
BENCHMARK(BM_SweepFlight)->Unit(benchmark::kMillisecond)->MinTime(2);
BENCHMARK(BM_SweepFlightSetupOnly)->Unit(benchmark::kMillisecond)->MinTime(2);

// The pool: the 5 x 33 flights of roa_tilt's lqr_hover half around zero roll, with 1 and 2 threads.
void BM_SweepPool(benchmark::State& st) {
  const Sweep sweep = load_sweep(kRoa);
  const ControllerPlugin plugin(resolve_plugin("lqr_hover", HB_BUILD_DIR));
  std::vector<long> indices;
  for (long i = 14 * 33; i < 19 * 33; ++i) indices.push_back(i);
  RunnerOptions opts;
  opts.jobs = static_cast<int>(st.range(0));
  opts.on_done = [](const FlightRecord&, const FlightScenes*, const RunResult*, RunObserver*) {};
  opts.on_hung = [](const FlightRecord&, const FlightScenes&, const RunResult&, int, RunObserver*) {
    std::abort();
  };
  long flights = 0;
  for (auto _ : st) flights += run_flights(sweep, {&plugin}, indices, opts).done;
  st.counters["flights_per_s"] = benchmark::Counter(static_cast<double>(flights), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SweepPool)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->MinTime(10);

}  // namespace

int fly_hover_once(const std::string& which);  // overhead_bench.cc

}  // namespace hummingbird

// `hummingbird_bench --once bare|lean|run|simulate`: one hover flight of overhead_bench.cc and
// nothing else, for callgrind (docs/performance.md); otherwise the benchmarks.
int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--once") return hummingbird::fly_hover_once(argv[2]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
