// run_sweep (src/sweep/sweep_job.h) called directly, with no CLI: the shipped tiny sweep's rows are
// the committed bytes, the progress callback counts every row up to the total, a stop flag set from
// that callback ends the sweep with the finished rows kept (and --resume finishes it to the same
// bytes), and bad input throws the message the CLI prints, naming file, key and line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "provenance/provenance.h"
#include "scene/scene_error.h"
#include "sweep/sweep_job.h"

namespace hummingbird {
namespace {
namespace fs = std::filesystem;

// tests/data/shipped_sweeps.sha256's line for tiny/results.csv.
constexpr const char* kTinySha256 = "2a54eb4814ee18579358c3ceead4dac28b609257b16cd50530051ee932528a25";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class SweepApi : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hb-sweep-api-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  SweepRequest tiny(const std::string& out, int jobs) const {
    SweepRequest r;
    r.sweep = std::string(HB_SOURCE_DIR) + "/sweeps/tiny.yaml";
    r.jobs = jobs;
    r.out = (dir_ / out).string();
    r.keep = "none";
    r.plugin_dir = HB_BUILD_DIR;
    return r;
  }
  // results.csv as written: the header, then the report's rows.
  static std::string csv_of(const SweepReport& r, const std::string& header) {
    std::string s = header;
    for (const auto& row : r.rows) s += row + "\n";
    return s;
  }
  fs::path dir_;
};

TEST_F(SweepApi, TinySweepRowsProgressAndFiles) {
  std::vector<std::pair<long, long>> calls;
  std::vector<std::string> warnings;
  SweepCallbacks cb;
  cb.progress = [&](long done, long total) { calls.emplace_back(done, total); };
  cb.warning = [&](const std::string& w) { warnings.push_back(w); };
  const SweepReport r = run_sweep(tiny("whole", 2), cb);
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_TRUE(r.written);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.status, "completed");
  EXPECT_EQ(r.done, 9);
  EXPECT_EQ(r.flights, 9);
  EXPECT_EQ(r.flown, 9);
  EXPECT_EQ(r.jobs, 2);
  ASSERT_EQ(r.rows.size(), 9u);
  for (size_t i = 0; i < r.rows.size(); ++i)
    EXPECT_EQ(r.rows[i].substr(0, r.rows[i].find(',')), std::to_string(i)) << r.rows[i];
  // Index 0 flies the grid's first point: roll -30, pitch -30 (the last axis varies fastest).
  EXPECT_EQ(r.rows[0].rfind("0,lqr_hover,-30,-30,", 0), 0u) << r.rows[0];
  EXPECT_EQ(r.rows[1].rfind("1,lqr_hover,-30,0,", 0), 0u) << r.rows[1];
  const std::string csv = read(dir_ / "whole" / "results.csv");
  EXPECT_EQ(sha256_hex(csv), kTinySha256);
  EXPECT_EQ(csv_of(r, csv.substr(0, csv.find('\n') + 1)), csv);
  // One call per row, done counting up by one to the total.
  ASSERT_EQ(calls.size(), 9u);
  for (size_t k = 0; k < calls.size(); ++k) {
    EXPECT_EQ(calls[k].first, static_cast<long>(k + 1));
    EXPECT_EQ(calls[k].second, 9);
  }
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}

TEST_F(SweepApi, StopFlagFromProgressKeepsTheFinishedRowsAndResumeFinishes) {
  std::atomic<bool> stop{false};
  long calls = 0;
  SweepCallbacks cb;
  cb.stop = &stop;
  cb.progress = [&](long done, long total) {
    ++calls;
    EXPECT_EQ(total, 9);
    if (done == 2) stop = true;
  };
  const SweepReport r = run_sweep(tiny("stopped", 1), cb);
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(r.written);
  EXPECT_EQ(r.status, "interrupted");
  EXPECT_EQ(r.exit_status, 1);
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].rfind("0,lqr_hover,-30,-30,", 0), 0u) << r.rows[0];
  EXPECT_EQ(r.rows[1].rfind("1,lqr_hover,-30,0,", 0), 0u) << r.rows[1];
  const std::string csv = read(dir_ / "stopped" / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(read(dir_ / "stopped" / "sweep.json").find("\"status\": \"interrupted\""), std::string::npos);
  // --resume flies the 7 left; the whole is the committed bytes.
  SweepRequest again = tiny("stopped", 1);
  again.resume = true;
  const SweepReport done = run_sweep(again, {});
  EXPECT_EQ(done.exit_status, 0);
  EXPECT_EQ(done.status, "completed");
  EXPECT_EQ(done.flown, 7);
  EXPECT_EQ(done.done, 9);
  EXPECT_EQ(sha256_hex(read(dir_ / "stopped" / "results.csv")), kTinySha256);
}

TEST_F(SweepApi, BadInputThrowsNamingFileKeyAndLine) {
  std::ofstream(dir_ / "base.yaml") << "name: base\n";
  const std::string sweep = (dir_ / "bad_key.yaml").string();
  std::ofstream(sweep)
      << "scene: base.yaml\nvary:\n  - key: vehicle.maas\n    grid: {from: 1, to: 2, count: 2}\n";
  SweepRequest r = tiny("never", 1);
  r.sweep = sweep;
  try {
    run_sweep(r, {});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), sweep);
    EXPECT_EQ(e.key(), "vary[0].key");
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(std::string(e.what()).rfind(sweep + ":3:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'mass'"), std::string::npos) << e.what();
  }
  // A controller that is not there: blamed on its entry of controllers:, with its line.
  const std::string missing = (dir_ / "missing.yaml").string();
  std::ofstream(missing) << "scene: " << HB_SOURCE_DIR << "/scenes/hover.yaml\ncontrollers:\n"
                         << "  - lqr_hover\n  - no_such_controller\n"
                         << "vary:\n  - key: vehicle.mass\n    grid: {from: 0.5, to: 0.6, count: 2}\n";
  r.sweep = missing;
  try {
    run_sweep(r, {});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "controllers[1]");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(std::string(e.what()).rfind(missing + ":4:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_controller"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

}  // namespace
}  // namespace hummingbird
