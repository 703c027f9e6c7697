// The streamed path against the keep-everything one. `run` and the sweeps' flights keep no trajectory:
// summary.json's figures (SamplesTracker), a sweep flight's metrics (MetricsTracker) and a kept sweep
// flight's state.csv (FlightTape) are taken by observers as the samples come. Here each is set
// against what the code before them computed from the whole kept trajectory (that code, copied
// below as it was), on hover, windy, circle, a crash, a divergence and an interrupted flight.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hummingbird/api.h"
#include "sweep/flight_tape.h"
#include "sweep/sweep.h"

namespace hummingbird {
namespace {
namespace fs = std::filesystem;

// summary.json as it was computed from the kept trajectory (output/writers.cc before streaming).
nlohmann::json kept_summary(const Scene& scene, const std::string& controller, const RunResult& r) {
  nlohmann::json j = scene_json(scene);
  j["version"] = version();
  j["controller"] = controller;
  j["status"] = to_string(r.outcome);
  j["message"] = r.message;
  j["samples"] = r.trajectory.size();
  j["saturation_fraction"] = r.saturation_fraction;
  j["integrator_steps"] = r.integrator_steps;
  j["wall_time_s"] = r.wall_time_s;
  if (!r.trajectory.empty()) {
    const Sample& last = r.trajectory.back();
    double peak_sigma = 0;
    for (const Sample& s : r.trajectory) peak_sigma = std::max(peak_sigma, s.input.sigma.maxCoeff());
    const auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json{v(0), v(1), v(2)}; };
    j["final_state"] = {{"t", last.t},
                        {"o", vec(last.x.segment<3>(kO))},
                        {"theta", vec(last.x.segment<3>(kTheta))},
                        {"v", vec(last.x.segment<3>(kV))},
                        {"w", vec(last.x.segment<3>(kW))}};
    j["peak_sigma"] = peak_sigma;
  }
  j["target"] = target_json(target_report(scene, r));
  TrackingTracker tracking(scene.simulation.duration / 2);
  for (const Sample& s : r.trajectory) tracking.on_sample(s);
  j["tracking"] = tracking_json(tracking.report());
  return j;
}

// A sweep flight's metrics as they were computed from the kept trajectory (sweep/flight_metrics.cc
// before streaming).
FlightMetrics kept_metrics(const RunResult& r, const SuccessCriterion& c, double g) {
  FlightMetrics m;
  const auto& traj = r.trajectory;
  m.integrator_steps = r.integrator_steps;
  for (double f : r.saturation_fraction) m.saturation_fraction = std::max(m.saturation_fraction, f);
  if (traj.empty()) return m;
  const Tolerance tol{c.position, c.angle};
  const double window = c.on_tracking() ? c.from : c.by;
  double sum2 = 0;
  long in_window = 0;
  long last_out = -1;
  for (size_t i = 0; i < traj.size(); ++i) {
    const Sample& s = traj[i];
    const double ct = std::cos(s.x(kTheta + 1)) * std::cos(s.x(kTheta + 2));
    m.max_tilt = std::max(m.max_tilt, std::acos(std::clamp(ct, -1.0, 1.0)));
    m.peak_sigma = std::max(m.peak_sigma, s.input.sigma.maxCoeff());
    if (!within(s.x, target_at(s.ref, g), tol)) last_out = static_cast<long>(i);
    if (s.t >= window - 1e-12) {
      const double e = (s.x.segment<3>(kO) - s.ref.o).norm();
      sum2 += e * e;
      ++in_window;
    }
  }
  m.tracking_rms = in_window ? std::sqrt(sum2 / in_window) : std::nan("");
  const Target target = target_at(traj.back().ref, g);
  m.final_position_error = position_error(traj.back().x, target);
  m.final_angle_error = attitude_error(traj.back().x, target);
  if (r.ok() && last_out + 1 < static_cast<long>(traj.size())) m.settle_time = traj[last_out + 1].t;
  if (c.on_tracking())
    m.success = r.ok() && traj.back().t >= c.from - 1e-12 && m.tracking_rms <= c.tracking_rms;
  else
    m.success =
        r.ok() && !traj.empty() && traj.back().t >= c.by - 1e-12 && (last_out < 0 || traj[last_out].t < c.by);
  return m;
}

// Every field the same to the bit (NaN the same as NaN).
void expect_same(const FlightMetrics& a, const FlightMetrics& b, const std::string& what) {
  const auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_EQ(a.success, b.success) << what;
  EXPECT_TRUE(same(a.settle_time, b.settle_time)) << what << ": " << a.settle_time << " " << b.settle_time;
  EXPECT_TRUE(same(a.final_position_error, b.final_position_error)) << what;
  EXPECT_TRUE(same(a.final_angle_error, b.final_angle_error)) << what;
  EXPECT_TRUE(same(a.max_tilt, b.max_tilt)) << what;
  EXPECT_TRUE(same(a.peak_sigma, b.peak_sigma)) << what;
  EXPECT_TRUE(same(a.saturation_fraction, b.saturation_fraction)) << what;
  EXPECT_TRUE(same(a.tracking_rms, b.tracking_rms))
      << what << ": " << a.tracking_rms << " " << b.tracking_rms;
  EXPECT_EQ(a.integrator_steps, b.integrator_steps) << what;
}

std::string dump(const nlohmann::json& j) { return ReservedFile::dump_json(j); }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir {
  static inline int made = 0;
  fs::path path = fs::temp_directory_path() /
                  ("hb_streaming_test_" + std::to_string(::getpid()) + "_" + std::to_string(made++));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

// Criteria a sweep could judge by: settled by 5 s, and tracking within 5 cm RMS from 5 s.
const SuccessCriterion kSettle{0.01, 0.01, 5, 0, 0};
const SuccessCriterion kTracking{0.01, 0.01, 0, 0.05, 5};

// A flight flown once, keeping its trajectory, with the streaming observers beside it.
struct Flown {
  api::Flight flight;
  FlightMetrics settle, tracking;  // MetricsTracker's.
};

Flown fly(const Scene& scene, const fs::path& dir, long stop_after = -1) {
  MetricsTracker settle(kSettle, scene.vehicle.g), tracking(kTracking, scene.vehicle.g);
  FlightTape tape(dir.string(), scene);
  std::atomic<bool> stop{false};
  api::FlyOptions options;
  options.observers = {&settle, &tracking, &tape};
  options.stop = &stop;
  options.progress = [&](double, long done, long) { stop = stop_after >= 0 && done >= stop_after; };
  Flown f{api::fly(scene, options), {}, {}};
  f.settle = settle.metrics(f.flight.result);
  f.tracking = tracking.metrics(f.flight.result);
  tape.write_csv((dir / "taped.csv").string());
  CsvWriter csv((dir / "kept.csv").string(), false, scene.reference.moving());
  for (const Sample& s : f.flight.result.trajectory) csv.on_sample(s);
  return f;
}

// The streamed summary, metrics and sweep state.csv are the kept trajectory's, to the byte.
void expect_streaming_is_keeping(const Scene& scene, Outcome outcome, long stop_after = -1) {
  TempDir dir;
  const Flown f = fly(scene, dir.path, stop_after);
  const RunResult& r = f.flight.result;
  ASSERT_EQ(r.outcome, outcome) << scene.name << ": " << r.message;
  ASSERT_GT(r.trajectory.size(), 10u) << scene.name;
  EXPECT_EQ(static_cast<long>(r.trajectory.size()), f.flight.report.samples) << scene.name;
  const std::string kept = dump(kept_summary(scene, "c", r));
  EXPECT_EQ(dump(summary_json(scene, "c", r, f.flight.report)), kept) << scene.name;
  RunResult lean = r;  // What `run` has: no trajectory.
  lean.trajectory.clear();
  EXPECT_EQ(dump(summary_json(scene, "c", lean, f.flight.report)), kept) << scene.name;
  expect_same(f.settle, kept_metrics(r, kSettle, scene.vehicle.g), scene.name + ", settle");
  expect_same(f.tracking, kept_metrics(r, kTracking, scene.vehicle.g), scene.name + ", tracking");
  expect_same(flight_metrics(r, kSettle, scene.vehicle.g), f.settle, scene.name + ", replayed");
  const std::string taped = read(dir.path / "taped.csv");
  EXPECT_EQ(taped.size(), read(dir.path / "kept.csv").size()) << scene.name;
  EXPECT_TRUE(taped == read(dir.path / "kept.csv")) << scene.name;
}

Scene scene_with(const std::string& shipped, const std::vector<std::pair<std::string, std::string>>& sets) {
  api::SceneFile file = api::SceneFile::load(api::shipped(shipped));
  for (const auto& [key, value] : sets) file.set(key, value);
  return file.scene();
}

TEST(Streaming, HoverIsTheSame) {
  expect_streaming_is_keeping(scene_with("scenes/hover.yaml", {}), Outcome::kCompleted);
}

TEST(Streaming, WindyWithMotorLagAndSensorsIsTheSame) {
  expect_streaming_is_keeping(scene_with("scenes/windy.yaml", {}), Outcome::kCompleted);
}

TEST(Streaming, CircleWithAMovingReferenceIsTheSame) {
  expect_streaming_is_keeping(scene_with("scenes/circle.yaml", {}), Outcome::kCompleted);
}

TEST(Streaming, CrashIsTheSame) {
  // The hover LQR flies from o3 = -0.5 m to the origin, through ground 0.2 m above it.
  expect_streaming_is_keeping(scene_with("scenes/hover.yaml", {{"ground", "{height: -0.2}"}}),
                              Outcome::kCrashed);
}

TEST(Streaming, DivergenceIsTheSame) {
  expect_streaming_is_keeping(scene_with("scenes/hover.yaml", {{"limits.speed", "1.5"}}), Outcome::kDiverged);
}

TEST(Streaming, InterruptedFlightIsTheSame) {
  expect_streaming_is_keeping(scene_with("scenes/hover.yaml", {}), Outcome::kInterrupted, 300);
}

// If this fails the comparison above could not tell: a kept path one sample short differs.
TEST(Streaming, TheComparisonSeesOneSampleLess) {
  const Scene scene = scene_with("scenes/hover.yaml", {{"simulation.duration", "2"}});
  TempDir dir;
  const Flown f = fly(scene, dir.path);
  RunResult shorter = f.flight.result;
  shorter.trajectory.pop_back();
  EXPECT_NE(dump(summary_json(scene, "c", f.flight.result, f.flight.report)),
            dump(kept_summary(scene, "c", shorter)));
  const FlightMetrics m = kept_metrics(shorter, kSettle, scene.vehicle.g);
  EXPECT_NE(m.final_position_error, f.settle.final_position_error);
  std::ofstream(dir.path / "kept.csv", std::ios::app) << "1\n";
  EXPECT_NE(read(dir.path / "taped.csv"), read(dir.path / "kept.csv"));
}

// A tape that cannot be made does not stop the flight; writing its state.csv says why.
TEST(Streaming, ATapeThatCannotBeMadeSaysSoWhenKept) {
  const Scene scene = scene_with("scenes/hover.yaml", {{"simulation.duration", "0.1"}});
  FlightTape tape("/no/such/folder", scene);
  api::FlyOptions options;
  options.observers = {&tape};
  const api::Flight f = api::fly(scene, options);
  EXPECT_EQ(f.result.outcome, Outcome::kCompleted);
  EXPECT_EQ(tape.report(f.result).samples, 11);
  TempDir dir;
  try {
    tape.write_csv((dir.path / "state.csv").string());
    FAIL() << "wrote a state.csv without a tape";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/folder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hummingbird
