// libhummingbird's API without the command line: this program links hb_api alone (no src/app) and
// loads, edits, flies, writes, analyzes, compares and sweeps through api/hummingbird/api.h. The hover
// flight it writes must be the bytes `hummingbird run scenes/hover.yaml` writes
// (tests/data/hover_state_csv.sha256), so the two front ends cannot drift apart.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hummingbird/api.h"
#include "provenance/provenance.h"

namespace hummingbird {
namespace {
namespace fs = std::filesystem;

std::string hover_path() { return api::shipped("scenes/hover.yaml"); }

std::string committed_hover_hash() {
  std::ifstream in(std::string(HB_SOURCE_DIR) + "/tests/data/hover_state_csv.sha256");
  std::string hash;
  in >> hash;
  return hash;
}

// A fresh folder of its own, removed with it.
struct TempDir {
  static inline int made = 0;
  fs::path path = fs::temp_directory_path() /
                  ("hb_api_test_" + std::to_string(::getpid()) + "_" + std::to_string(made++));
  TempDir() { fs::remove_all(path); }
  ~TempDir() { fs::remove_all(path); }
};

TEST(Api, ShippedSceneIsFoundFromTheLibrary) {
  EXPECT_TRUE(fs::is_regular_file(hover_path())) << hover_path();
  EXPECT_EQ(api::shipped("/no/such/scene.yaml"), "/no/such/scene.yaml");
  EXPECT_FALSE(api::home().empty());
}

TEST(Api, HoverFlightWritesTheCommandLinesBytes) {
  const api::SceneFile file = api::SceneFile::load(hover_path());
  const api::Flight flight = api::fly(file.scene());
  ASSERT_TRUE(flight.result.ok()) << flight.result.message;
  EXPECT_EQ(flight.controller, "lqr_hover");
  EXPECT_EQ(static_cast<long>(flight.result.trajectory.size()), file.scene().simulation.samples());
  EXPECT_TRUE(flight.report.target.reached);
  TempDir dir;
  const api::Written w = api::write_flight(flight, dir.path.string());
  EXPECT_EQ(w.frames, 0);
  EXPECT_EQ(sha256_file((dir.path / "state.csv").string()), committed_hover_hash());
  std::ifstream summary(dir.path / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(summary);
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["target"]["reached"], true);
  EXPECT_FALSE(j["provenance"]["plugins"].empty());
}

TEST(Api, FramesOfAFlightFlownWithFrames) {
  api::SceneFile file = api::SceneFile::load(hover_path());
  file.set("simulation.duration", 0.5);
  file.set("output.width", 320.0);
  file.set("output.height", 180.0);
  api::FlyOptions options;
  options.frames = true;
  const api::Flight flight = api::fly(file.scene(), options);
  ASSERT_EQ(flight.frames.size(), 16u);  // t = k / 30 s, k = 0 .. 15.
  TempDir dir;
  api::OutputSet outputs;
  outputs.frames = true;
  int last = 0;
  outputs.progress = [&](const char*, int done, int) { last = done; };
  const api::Written w = api::write_flight(flight, dir.path.string(), outputs);
  EXPECT_EQ(w.frames, 16);
  EXPECT_EQ(last, 16);
  EXPECT_TRUE(fs::is_regular_file(dir.path / "frames" / "frame_00015.png"));
  EXPECT_FALSE(fs::exists(dir.path / "frames" / "frame_00016.png"));
  // Flown without frames: there are none to write, and the library says so.
  const api::Flight plain = api::fly(file.scene());
  TempDir other;
  const api::Written none = api::write_flight(plain, other.path.string(), outputs);
  EXPECT_EQ(none.frames, 0);
  ASSERT_EQ(none.warnings.size(), 1u);
}

// read_flight gives back what write_flight wrote, to the bit; wrong if it parsed with less than
// round-trip precision or took a column for another.
TEST(Api, ReadFlightIsTheWrittenFlightToTheBit) {
  api::SceneFile file = api::SceneFile::load(hover_path());
  file.set("simulation.duration", 1.0);
  api::FlightArrays arrays;
  api::FlyOptions options;
  options.observers = {&arrays};
  const api::Flight flight = api::fly(file.scene(), options);
  TempDir dir;
  api::write_flight(flight, dir.path.string());
  const api::FlightFiles f = api::read_flight(dir.path.string());
  EXPECT_EQ(f.t, arrays.t());
  EXPECT_EQ(f.x, arrays.x());
  EXPECT_EQ(f.u, arrays.u());
  EXPECT_EQ(f.ubar, arrays.ubar());
  EXPECT_EQ(f.sigma, arrays.sigma());
  EXPECT_EQ(f.summary["status"], "completed");
  EXPECT_EQ(f.summary["controller"], "lqr_hover");
}

// state.csv's columns after ubar4 come back by name: a circle's reference (o_des, v_des, yaw_des), as
// `hummingbird plot` draws its dashed desired path from them; hover has none.
TEST(Api, ReadFlightGivesTheColumnsAfterUbarByName) {
  api::SceneFile file = api::SceneFile::load(api::shipped("scenes/circle.yaml"));
  file.set("simulation.duration", 0.5);
  TempDir dir;
  api::write_flight(api::fly(file.scene()), dir.path.string());
  const api::FlightFiles f = api::read_flight(dir.path.string());
  EXPECT_EQ(f.extra_columns, (std::vector<std::string>{"o_des1", "o_des2", "o_des3", "v_des1", "v_des2", "v_des3",
                                                       "yaw_des"}));
  ASSERT_EQ(f.extra.rows(), f.t.size());
  ASSERT_EQ(f.extra.cols(), 7);
  // At t = 0.25 s (row 25) the circle is at (cos phi, sin phi, -1), phi = 2 pi 0.25 / 6.
  const double phi = 2 * M_PI * 0.25 / 6;
  EXPECT_NEAR(f.extra(25, 0), std::cos(phi), 1e-12);
  EXPECT_NEAR(f.extra(25, 1), std::sin(phi), 1e-12);
  EXPECT_EQ(f.extra(25, 2), -1);
  TempDir hover;
  file = api::SceneFile::load(hover_path());
  file.set("simulation.duration", 0.1);
  api::write_flight(api::fly(file.scene()), hover.path.string());
  const api::FlightFiles h = api::read_flight(hover.path.string());
  EXPECT_TRUE(h.extra_columns.empty());
  EXPECT_EQ(h.extra.cols(), 0);
}

// A folder Hummingbird did not write is refused, naming the file and line.
TEST(Api, ReadFlightRefusesAForeignFolder) {
  TempDir dir;
  fs::create_directories(dir.path);
  std::ofstream(dir.path / "summary.json") << R"({"status": "completed", "controller": "x", "version": "1",
    "message": "", "provenance": {}, "samples": 1})";
  std::ofstream(dir.path / "state.csv") << "t,x\n0,1\n";
  try {
    api::read_flight(dir.path.string());
    FAIL() << "a foreign state.csv was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir.path / "state.csv").string());
    EXPECT_EQ(e.line(), 1);
  }
  std::ofstream(dir.path / "summary.json") << "{}";
  EXPECT_THROW(api::read_flight(dir.path.string()), InputError);
  EXPECT_THROW(api::read_flight((dir.path / "none").string()), InputError);
}

TEST(Api, ArraysAreTheFlightSampleBySample) {
  api::SceneFile file = api::SceneFile::load(hover_path());
  file.set("simulation.duration", 1.0);
  api::FlightArrays arrays;
  api::FlyOptions options;
  options.observers = {&arrays};
  const api::Flight flight = api::fly(file.scene(), options);
  ASSERT_EQ(arrays.size(), 101);
  const Eigen::MatrixXd x = arrays.x(), s = arrays.s(), u = arrays.u();
  ASSERT_EQ(x.rows(), 101);
  ASSERT_EQ(x.cols(), 12);
  for (long i = 0; i < arrays.size(); ++i) {
    const Sample& k = flight.result.trajectory[static_cast<size_t>(i)];
    EXPECT_EQ(arrays.t()(i), k.t);
    EXPECT_EQ(x.row(i).transpose(), k.x);
    EXPECT_EQ(s.row(i).transpose(), k.input.s);
    EXPECT_EQ(u.row(i).transpose(), k.input.u);
  }
  // The homework's x0 has theta = (0.1, 0.1, 0.1) rad at the start; the LQR brings it to hover.
  EXPECT_NEAR(x(0, kTheta), file.scene().x0(kTheta), 0);
  EXPECT_LT(std::abs(x(100, kTheta)), std::abs(x(0, kTheta)));
}

// A caller that wants only what its observer takes keeps no trajectory; the target report is the
// same as the one computed from the whole trajectory.
TEST(Api, FlightWithoutSamplesKeepsNoneAndReportsTheSameTarget) {
  const api::SceneFile file = api::SceneFile::load(hover_path());
  const api::Flight kept = api::fly(file.scene());
  api::FlightArrays arrays;
  api::FlyOptions options;
  options.keep_samples = false;
  options.observers = {&arrays};
  const api::Flight lean = api::fly(file.scene(), options);
  EXPECT_TRUE(lean.result.trajectory.empty());
  EXPECT_EQ(lean.result.samples, 1001);
  EXPECT_EQ(arrays.size(), 1001);
  EXPECT_EQ(lean.result.saturation_fraction, kept.result.saturation_fraction);
  const TargetReport from_all = target_report(file.scene(), kept.result);
  ASSERT_TRUE(from_all.reached);
  EXPECT_EQ(lean.report.target.settle_time, from_all.settle_time);
  EXPECT_EQ(kept.report.target.settle_time, from_all.settle_time);
  EXPECT_EQ(lean.report.target.final_position_error, from_all.final_position_error);
  EXPECT_EQ(lean.report.target.final_attitude_error, from_all.final_attitude_error);
  EXPECT_EQ(arrays.x().row(1000).transpose(), kept.result.trajectory.back().x);
  TempDir dir;
  EXPECT_THROW(api::write_flight(lean, dir.path.string()), OutputError);
}

// The streamed settle time is the reversed scan's on flights that leave the tolerance again late.
TEST(Api, TargetTrackerMatchesTheTrajectoryScan) {
  api::SceneFile file = api::SceneFile::load(hover_path());
  file.set("simulation.duration", 4.0);
  for (const char* tilt : {"0", "10", "45", "80"}) {
    file.set("initial_state.theta_deg[1]", tilt);
    const api::Flight f = api::fly(file.scene());
    const TargetReport scan = target_report(file.scene(), f.result);
    EXPECT_EQ(f.report.target.settle_time, scan.settle_time) << tilt;
    EXPECT_EQ(f.report.target.reached, scan.reached) << tilt;
  }
}

TEST(Api, SetUsesTheSweepKeySyntaxAndChecksAgain) {
  api::SceneFile file = api::SceneFile::load(hover_path());
  file.set("initial_state.theta_deg[1]", 20.0);
  EXPECT_NEAR(file.scene().x0(kTheta + 1), 20 * M_PI / 180, 1e-15);
  file.set("vehicle.mass", "0.9");
  EXPECT_EQ(file.scene().vehicle.m, 0.9);
  try {
    file.set("vehicle.mass", "-1");
    FAIL() << "a negative mass was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), hover_path());
    EXPECT_NE(std::string(e.what()).find("vehicle.mass"), std::string::npos) << e.what();
  }
  EXPECT_EQ(file.scene().vehicle.m, 0.9);  // Unchanged by the refused edit.
  try {
    file.set("simulation.durration", "3");
    FAIL() << "a misspelt key was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("durration"), std::string::npos) << e.what();
  }
  EXPECT_THROW(file.set("initial_state.o[x]", "1"), InputError);
  EXPECT_THROW(file.set("simulation.duration", std::nan("")), InputError);
}

TEST(Api, BadSceneFileNamesFileKeyAndLine) {
  try {
    api::SceneFile::parse("simulation:\n  dt: -0.01\n", "mine.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "mine.yaml");
    EXPECT_EQ(e.key(), "simulation.dt");
    EXPECT_EQ(e.line(), 2);
  }
  api::SceneFile file = api::SceneFile::parse("controller:\n  plugin: no_such_controller\n", "mine.yaml");
  try {
    api::fly(file.scene());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "controller.plugin");
    EXPECT_NE(std::string(e.what()).find("no_such_controller"), std::string::npos);
  }
}

// A caller's own controller, in process: here one that hands every call on to the lqr_hover plugin,
// so the flight must be the plugin's flight bit for bit.
class Forwarding : public Controller {
 public:
  explicit Forwarding(Controller& inner) : inner_(inner) {}
  void reset() override {
    ++resets;
    inner_.reset();
  }
  Eigen::Vector4d update(double t, const State12& y, const FlatOutputs& ref) override {
    ++updates;
    return inner_.update(t, y, ref);
  }
  int resets = 0, updates = 0;

 private:
  Controller& inner_;
};

TEST(Api, OwnControllerFliesLikeThePlugin) {
  api::SceneFile file = api::SceneFile::load(hover_path());
  file.set("simulation.duration", 2.0);
  const api::Flight by_plugin = api::fly(file.scene());
  api::ControllerOf lqr = api::make_controller(file.scene());
  Forwarding mine(*lqr.instance);
  const api::Flight own = api::fly(file.scene(), mine, "forwarding");
  ASSERT_TRUE(own.result.ok()) << own.result.message;
  EXPECT_EQ(mine.resets, 1);
  EXPECT_EQ(mine.updates, 201);
  ASSERT_EQ(own.result.trajectory.size(), by_plugin.result.trajectory.size());
  for (size_t i = 0; i < own.result.trajectory.size(); ++i)
    ASSERT_EQ(own.result.trajectory[i].x, by_plugin.result.trajectory[i].x) << "sample " << i;
  EXPECT_EQ(own.summary()["controller"], "forwarding");
}

class Failing : public Controller {
 public:
  explicit Failing(double bad) : bad_(bad) {}
  Eigen::Vector4d update(double t, const State12&, const FlatOutputs&) override {
    if (t >= 0.5) {
      if (std::isnan(bad_)) return Eigen::Vector4d::Constant(bad_);
      throw std::runtime_error("sensor unplugged");
    }
    return Eigen::Vector4d(0, 0, 0, 9.81);
  }

 private:
  double bad_;
};

TEST(Api, OwnControllerThatFailsIsAControllerError) {
  api::SceneFile file = api::SceneFile::load(hover_path());
  file.set("simulation.duration", 2.0);
  Failing throws(0);
  const api::Flight a = api::fly(file.scene(), throws, "throws");
  EXPECT_EQ(a.result.outcome, Outcome::kControllerError);
  EXPECT_EQ(a.result.message, "sensor unplugged");
  EXPECT_EQ(a.result.trajectory.size(), 50u);
  Failing nan(std::nan(""));
  const api::Flight b = api::fly(file.scene(), nan, "nan");
  EXPECT_EQ(b.result.outcome, Outcome::kControllerError);
  EXPECT_NE(b.result.message.find("non-finite ubar at t = 0.5 s"), std::string::npos) << b.result.message;
}

TEST(Api, StopFlagEndsTheFlightAtTheNextSample) {
  const api::SceneFile file = api::SceneFile::load(hover_path());
  std::atomic<bool> stop{false};
  api::FlyOptions options;
  options.stop = &stop;
  long last = 0, total = 0;
  options.progress = [&](double, long done, long all) {
    last = done;
    total = all;
    if (done == 40) stop = true;
  };
  const api::Flight f = api::fly(file.scene(), options);
  EXPECT_EQ(f.result.outcome, Outcome::kInterrupted);
  EXPECT_EQ(f.result.signal, 0);
  EXPECT_EQ(f.result.trajectory.size(), 40u);
  EXPECT_EQ(last, 40);
  EXPECT_EQ(total, file.scene().simulation.samples());
  EXPECT_NE(f.result.message.find("stopped on request"), std::string::npos) << f.result.message;
}

TEST(Api, AnalyzeWorksTheHomework) {
  const api::SceneFile file = api::SceneFile::load(hover_path());
  const Analysis a = api::analyze(file.scene());
  const Vehicle& v = file.scene().vehicle;
  const double l = v.rotors[0].position.norm();
  EXPECT_NEAR(a.det_W, 8 * l * l * std::pow(v.kF, 3) * v.kM, 1e-12 * std::abs(a.det_W));
  EXPECT_NEAR(a.design.hover.u(3), v.m * v.g, 1e-12);
  EXPECT_EQ(a.design.lqr.Kd.rows(), 4);
  EXPECT_EQ(a.design.lqr.Kd.cols(), 12);
  EXPECT_LT(a.design.lqr.spectral_radius, 1);
  EXPECT_EQ(analysis_json(a)["Kd"].size(), 4u);
}

TEST(Api, CompareAgreesAndWritesItsFiles) {
  api::SceneFile file = api::SceneFile::load(hover_path());
  file.set("simulation.duration", 2.0);
  const CompareResult c = api::compare(file.scene(), "replay", 1e-6);
  EXPECT_TRUE(c.passed()) << c.message;
  EXPECT_LT(c.max_error[kPositionError], 1e-9);
  EXPECT_EQ(c.rows.size(), 201u);
  EXPECT_THROW(api::compare(file.scene(), "sideways"), InputError);
  TempDir dir;
  api::write_comparison(c, file.scene(), dir.path.string());
  std::ifstream csv(dir.path / "compare.csv");
  long lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 202);
  std::ifstream json(dir.path / "compare.json");
  EXPECT_EQ(nlohmann::json::parse(json)["passed"], true);
}

std::string committed_tiny_hash() {
  std::ifstream in(std::string(HB_SOURCE_DIR) + "/tests/data/shipped_sweeps.sha256");
  for (std::string hash, file; in >> hash >> file;)
    if (file.find("tiny/results.csv") != std::string::npos) return hash;
  return "";
}

// The shipped tiny sweep (a 3 x 3 grid of initial roll and pitch) into dir/tiny.
SweepRequest tiny(const TempDir& dir, int jobs) {
  SweepRequest request;
  request.sweep = api::shipped("sweeps/tiny.yaml");
  request.out = (dir.path / "tiny").string();
  request.jobs = jobs;
  return request;
}

TEST(Api, SweepWritesTheShippedBytes) {
  TempDir dir;
  const SweepRequest request = tiny(dir, 2);
  std::vector<long> done;
  SweepCallbacks callbacks;
  callbacks.progress = [&](long d, long total) {
    done.push_back(d);
    EXPECT_EQ(total, 9);
  };
  const SweepReport r = api::sweep(request, callbacks);
  EXPECT_EQ(r.exit_status, 0) << r.message;
  ASSERT_EQ(r.rows.size(), 9u);
  EXPECT_EQ(done.back(), 9);
  ASSERT_FALSE(committed_tiny_hash().empty());
  EXPECT_EQ(sha256_file(request.out + "/results.csv"), committed_tiny_hash());
}

TEST(Api, SweepStopFlagEndsTheRunningFlight) {
  TempDir dir;
  SweepRequest request = tiny(dir, 1);
  std::atomic<bool> stop{false};
  SweepCallbacks callbacks;
  callbacks.stop = &stop;
  callbacks.progress = [&](long d, long) {
    if (d == 1) stop = true;
  };
  const SweepReport r = api::sweep(request, callbacks);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.rows.size(), 1u);
  request.resume = true;
  const SweepReport rest = api::sweep(request);
  EXPECT_EQ(rest.rows.size(), 9u);
  EXPECT_EQ(sha256_file(request.out + "/results.csv"), committed_tiny_hash());
}

}  // namespace
}  // namespace hummingbird
