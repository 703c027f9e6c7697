// A sweep's maps from a results.csv written here (no flights): a tracking sweep colours its successes
// by tracking RMS in cm, with the colour box saying so, and writes each completed flight's RMS (cm) in
// its cell; a sweep that does not track keeps the settle time. Checked on the script and on the
// pixels of the map (the palette's ends and middle at the cells of the lowest, highest and middle RMS).
#include "figures/sweep_plots.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <thread>

#include "figures/sweep_sets.h"
#include "flight/stop.h"
#include "output/picture_files.h"
#include "platform/cores.h"

#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>

namespace hummingbird {
namespace {
namespace fs = std::filesystem;

// A 2 x 2 grid over the period and the wind of scenes/circle_windy.yaml's circle, one controller.
Sweep tracking_sweep() {
  return parse_sweep(
      "name: t\nscene: ../scenes/circle_windy.yaml\nvary:\n"
      "  - key: reference.circle.period\n    grid: {from: 4, to: 8, count: 2}\n"
      "  - key: \"wind.velocity[0]\"\n    grid: {from: 0, to: 2, count: 2}\n"
      "success: {tracking_rms: 0.05, from: 2.0}\n",
      std::string(HB_SOURCE_DIR) + "/sweeps/t.yaml");
}

// RMS 1 cm and 4 cm at the palette's ends, 2.5 cm in its middle; one near miss at 8 cm.
const char* kTrackingResults =
    "index,controller,reference.circle.period,wind.velocity[0],status,verdict,success,settle_time,"
    "final_position_error,final_angle_error,max_tilt,peak_sigma,saturation_fraction,tracking_rms,"
    "integrator_steps\n"
    "0,se3_tracking,4,0,completed,success,1,,0.01,0.01,0.1,400,0,0.01,100\n"
    "1,se3_tracking,4,2,completed,near_miss,0,,0.09,0.01,0.1,400,0,0.08,100\n"
    "2,se3_tracking,8,0,completed,success,1,,0.01,0.01,0.1,400,0,0.04,100\n"
    "3,se3_tracking,8,2,completed,success,1,,0.01,0.01,0.1,400,0,0.025,100\n";

std::string temp_dir(const std::string& what) {
  const fs::path d = fs::temp_directory_path() / ("hb_sweep_plots_" + what + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Pixels within 14 of colour rgb (0xRRGGBB) on every channel.
long pixels_near(const std::string& png, unsigned rgb) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(png.c_str(), &w, &h, &n, 3);
  if (!data) return -1;
  const int c[3] = {int(rgb >> 16), int((rgb >> 8) & 0xff), int(rgb & 0xff)};
  long count = 0;
  for (long i = 0; i < long(w) * h; ++i)
    count += std::abs(data[3 * i] - c[0]) <= 14 && std::abs(data[3 * i + 1] - c[1]) <= 14 &&
             std::abs(data[3 * i + 2] - c[2]) <= 14;
  stbi_image_free(data);
  return count;
}

// Every cbrange of a script, in order.
std::vector<std::string> cbranges(const std::string& gp) {
  std::vector<std::string> out;
  const std::regex re("set cbrange \\[([^\\]]*)\\]");
  for (auto it = std::sregex_iterator(gp.begin(), gp.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

// If this fails, a tracking sweep's map colours its successes by something other than the tracking
// RMS (results.csv's column 14 here), its colour box does not say so or spans other values, or the
// RMS numbers are not written in the cells.
TEST(SweepPlots, TrackingSweepColoursSuccessesByTrackingRms) {
  const Sweep sweep = tracking_sweep();
  ASSERT_TRUE(sweep.tracks);
  const std::string dir = temp_dir("tracking");
  std::ofstream(dir + "/results.csv") << kTrackingResults;
  const std::string gp = sweep_plots_script(sweep, {"se3_tracking"}, dir);
  ASSERT_FALSE(gp.empty());
  EXPECT_NE(gp.find("set cblabel 'tracking RMS (cm) of a success'"), std::string::npos);
  EXPECT_EQ(gp.find("settle time"), std::string::npos);
  EXPECT_NE(gp.find("set cbrange [1:4]"), std::string::npos);
  EXPECT_NE(gp.find(":(100 * $14) with boxxyerror fs solid 1.0 noborder lc palette"), std::string::npos);
  EXPECT_NE(gp.find("sprintf('%.1f', 100 * $14)) with labels boxed"), std::string::npos);
  EXPECT_NE(gp.find("set xlabel 'circle period T (s)'"), std::string::npos);
  EXPECT_NE(gp.find("set ylabel 'wind v_{1} (m/s)'"), std::string::npos);

  const PlotResult r = write_sweep_plots(sweep, {"se3_tracking"}, dir);
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  const std::string png = dir + "/plots/roa_se3_tracking.png";
  // A cell is about a quarter of the plot area (some 60 000 pixels); the colour box's ends are
  // under 2 000.
  const long low = pixels_near(png, 0x440154), high = pixels_near(png, 0xfde725),
             middle = pixels_near(png, 0x21918c), grey = pixels_near(png, 0xc8c8c8);
  std::printf("map pixels: RMS 1 cm %ld, 4 cm %ld, 2.5 cm %ld, near miss %ld\n", low, high, middle, grey);
  EXPECT_GT(low, 20000);
  EXPECT_GT(high, 20000);
  EXPECT_GT(middle, 20000);
  EXPECT_GT(grey, 20000);
  fs::remove_all(dir);
}

// If this fails, a sweep that does not track lost its settle-time colouring (the same rows without
// tracking_rms, on the hover scene: no cell is in the palette's colours but the colour box).
TEST(SweepPlots, SweepWithoutTrackingKeepsTheSettleTime) {
  const Sweep sweep = parse_sweep(
      "name: h\nscene: ../scenes/hover.yaml\nvary:\n"
      "  - key: initial_state.theta_deg[2]\n    grid: {from: 0, to: 10, count: 2}\n"
      "  - key: initial_state.theta_deg[1]\n    grid: {from: 0, to: 10, count: 2}\n",
      std::string(HB_SOURCE_DIR) + "/sweeps/h.yaml");
  ASSERT_FALSE(sweep.tracks);
  const std::string dir = temp_dir("hover");
  std::ofstream(dir + "/results.csv")
      << "index,controller,initial_state.theta_deg[2],initial_state.theta_deg[1],status,verdict,success,"
         "settle_time,final_position_error,final_angle_error,max_tilt,peak_sigma,saturation_fraction,"
         "integrator_steps\n"
         "0,lqr_hover,0,0,completed,success,1,1.5,0,0,0.1,400,0,100\n"
         "1,lqr_hover,0,10,completed,success,1,2.5,0,0,0.1,400,0,100\n"
         "2,lqr_hover,10,0,completed,success,1,2,0,0,0.1,400,0,100\n"
         "3,lqr_hover,10,10,completed,near_miss,0,,0.05,0,0.1,400,0,100\n";
  const std::string gp = sweep_plots_script(sweep, {"lqr_hover"}, dir);
  ASSERT_FALSE(gp.empty());
  EXPECT_NE(gp.find("set cblabel 'settle time (s) of a success'"), std::string::npos);
  EXPECT_NE(gp.find("set cbrange [1.5:2.5]"), std::string::npos);
  EXPECT_NE(gp.find(":($8) with boxxyerror fs solid 1.0 noborder lc palette"), std::string::npos);
  EXPECT_EQ(gp.find("tracking RMS"), std::string::npos);
  EXPECT_EQ(gp.find("with labels"), std::string::npos);
  // The tracking sweep's results read as this sweep's: refused (one column too many).
  std::ofstream(dir + "/results.csv") << kTrackingResults;
  EXPECT_TRUE(sweep_plots_script(sweep, {"lqr_hover"}, dir).empty());
  fs::remove_all(dir);
}

// Two controllers of a 2 x 2 grid of initial roll and pitch: lqr_hover settles in 1.5 to 2.5 s, pd_hover
// in 3 to 8 s (and diverges once, crashes once).
Sweep two_controller_sweep() {
  return parse_sweep(
      "name: two\nscene: ../scenes/hover.yaml\ncontrollers: [lqr_hover, pd_hover]\nvary:\n"
      "  - key: initial_state.theta_deg[2]\n    grid: {from: 0, to: 10, count: 2}\n"
      "  - key: initial_state.theta_deg[1]\n    grid: {from: 0, to: 10, count: 2}\n",
      std::string(HB_SOURCE_DIR) + "/sweeps/two.yaml");
}
const char* kTwoResults =
    "index,controller,initial_state.theta_deg[2],initial_state.theta_deg[1],status,verdict,success,"
    "settle_time,final_position_error,final_angle_error,max_tilt,peak_sigma,saturation_fraction,"
    "integrator_steps\n"
    "0,lqr_hover,0,0,completed,success,1,1.5,0,0,0.1,400,0,100\n"
    "1,lqr_hover,0,10,completed,success,1,2.5,0,0,0.1,400,0,100\n"
    "2,lqr_hover,10,0,completed,success,1,2,0,0,0.1,400,0,100\n"
    "3,lqr_hover,10,10,completed,near_miss,0,,0.05,0,0.1,400,0,100\n"
    "4,pd_hover,0,0,completed,success,1,3,0,0,0.1,400,0,100\n"
    "5,pd_hover,0,10,completed,success,1,8,0,0,0.1,400,0,100\n"
    "6,pd_hover,10,0,diverged,diverged,0,,,,,,,\n"
    "7,pd_hover,10,10,crashed,crashed,0,,,,,,,\n";

// If this fails, the controllers' maps of one sweep are drawn on scales of their own (lqr_hover's
// 1.5 to 2.5 s against pd_hover's 3 to 8 s), so two maps side by side cannot be compared.
TEST(SweepPlots, EveryControllersMapHasTheSameColourScale) {
  const Sweep sweep = two_controller_sweep();
  const std::string dir = temp_dir("scale");
  std::ofstream(dir + "/results.csv") << kTwoResults;
  const std::string gp = sweep_plots_script(sweep, {"lqr_hover", "pd_hover"}, dir);
  ASSERT_FALSE(gp.empty());
  const std::vector<std::string> ranges = cbranges(gp);
  // Each controller's map as PNG and PDF, then the two side by side (a panel each), twice.
  ASSERT_EQ(ranges.size(), 8u) << gp;
  EXPECT_EQ(std::set<std::string>(ranges.begin(), ranges.end()), std::set<std::string>{"1.5:8"});
  // The comparison can fail: one controller's own range is not the shared one.
  EXPECT_EQ(cbranges(sweep_plots_script(sweep, {"lqr_hover"}, dir)).front(), "1.5:2.5");
  fs::remove_all(dir);
}

// If this fails, a picture of the sweep is missing as PNG or as PDF (each controller's map and the
// side-by-side roa.png), or one is not whole.
TEST(SweepPlots, EveryMapIsWrittenAsPngAndPdf) {
  const Sweep sweep = two_controller_sweep();
  const std::vector<std::string> files = sweep_plot_files(sweep, {"lqr_hover", "pd_hover"});
  EXPECT_EQ(files, (std::vector<std::string>{"plots/roa_lqr_hover.png", "plots/roa_lqr_hover.pdf",
                                             "plots/roa_pd_hover.png", "plots/roa_pd_hover.pdf", "plots/roa.png",
                                             "plots/roa.pdf"}));
  const std::string dir = temp_dir("files");
  std::ofstream(dir + "/results.csv") << kTwoResults;
  const PlotResult r = write_sweep_plots(sweep, {"lqr_hover", "pd_hover"}, dir);
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  for (const std::string& f : files) EXPECT_TRUE(picture_complete(dir + "/" + f)) << f;
  fs::remove_all(dir);
}

// If this fails, sharing the pictures out among two gnuplot processes drawing at once (a sweep at
// --jobs 2 or more), or feeding gnuplots started ahead of the maps (as a sweep does while its flights
// fly), gives other pictures than one fresh process does, or leaves one out.
TEST(SweepPlots, TwoProcessesAndStartedOnesDrawTheSamePictures) {
  const Sweep sweep = two_controller_sweep();
  const std::vector<std::string> files = sweep_plot_files(sweep, {"lqr_hover", "pd_hover"});
  std::string dirs[3];
  for (int k = 0; k < 3; ++k) {
    dirs[k] = temp_dir(k == 0 ? "one" : k == 1 ? "two" : "started");
    std::ofstream(dirs[k] + "/results.csv") << kTwoResults;
    std::vector<StartedGnuplot> started;
    if (k == 2)
      for (int g = 0; g < 2; ++g) started.emplace_back(dirs[k]);
    const PlotResult r =
        write_sweep_plots(sweep, {"lqr_hover", "pd_hover"}, dirs[k], k ? 2 : 1, k == 2 ? &started : nullptr);
    ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  }
  const auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const std::string& f : files)
    for (int k = 1; k < 3; ++k) {
      EXPECT_TRUE(picture_complete(dirs[k] + "/" + f)) << f;
      // The PNGs carry no date, so they are the same bytes; a PDF records when it was made.
      if (f.size() > 4 && f.compare(f.size() - 4, 4, ".png") == 0) {
        EXPECT_EQ(bytes(dirs[0] + "/" + f), bytes(dirs[k] + "/" + f)) << dirs[k] << "/" << f;
      }
    }
  for (const std::string& d : dirs) fs::remove_all(d);
}

static int children_running(const std::string& name);

// A small picture for run_gnuplot_pictures: plots/NAME.png, after `before` (a pause, a mistake).
static GnuplotPicture small_picture(const std::string& name, const std::string& before = "") {
  return {before + "set terminal pngcairo size 120,90\nset output 'plots/" + name +
              ".png'\nplot x notitle\nunset output\n",
          {"plots/" + name + ".png"}};
}

// If this fails, gnuplot is given a picture before it has drawn the one before (so a busy gnuplot
// would hoard pictures another, free one could draw), or a picture is left out.
TEST(GnuplotPictures, TheNextPictureIsGivenOnlyOnceTheLastIsDrawn) {
  const std::string dir = temp_dir("next");
  int given = 0;
  std::vector<bool> drawn_before_next;
  const PlotResult r = run_gnuplot_pictures(
      dir,
      [&](GnuplotPicture* p) {
        if (given > 0) drawn_before_next.push_back(picture_complete(dir + "/plots/p" + std::to_string(given - 1) + ".png"));
        if (given == 4) return false;
        *p = small_picture("p" + std::to_string(given++));
        return true;
      },
      "test pictures", Feed::kEachWhenDrawn);
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_EQ(drawn_before_next, std::vector<bool>(4, true));
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(picture_complete(dir + "/plots/p" + std::to_string(k) + ".png")) << k;
  fs::remove_all(dir);
}

// If this fails, two gnuplots drawing at once do not share the pictures by which is free: the one
// held up by a slow picture (as one started late is, or one given the costliest map) takes more
// than that picture, while the other could have drawn them.
TEST(GnuplotPictures, TheGnuplotFreeFirstTakesTheNextPicture) {
  const std::string dir = temp_dir("shared");
  std::mutex m;
  int handed = 0;
  std::map<int, int> taken_by;  // Which of the two drew each picture.
  const auto next_for = [&](int who) {
    return [&, who](GnuplotPicture* p) {
      const std::lock_guard<std::mutex> lock(m);
      if (handed == 6) return false;
      taken_by[handed] = who;
      *p = small_picture("s" + std::to_string(handed), handed == 0 ? "pause 1.5\n" : "");
      ++handed;
      return true;
    };
  };
  PlotResult r0, r1;
  std::thread slow([&] { r0 = run_gnuplot_pictures(dir, next_for(0), "test pictures", Feed::kEachWhenDrawn); });
  while (true) {  // The first picture, the slow one, goes to gnuplot 0.
    const std::lock_guard<std::mutex> lock(m);
    if (handed > 0) break;
  }
  r1 = run_gnuplot_pictures(dir, next_for(1), "test pictures", Feed::kEachWhenDrawn);
  slow.join();
  ASSERT_TRUE(r0.warnings.empty() && r1.warnings.empty());
  EXPECT_EQ(taken_by[0], 0);
  for (int k = 1; k < 6; ++k) EXPECT_EQ(taken_by[k], 1) << "picture " << k;
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(picture_complete(dir + "/plots/s" + std::to_string(k) + ".png")) << k;
  fs::remove_all(dir);
}

// If this fails, a stop request does not end a gnuplot that is drawing a picture handed out one at
// a time (the wait for its "drawn" marker), or the stop is not reported.
TEST(GnuplotPictures, AStopEndsTheWaitForAPicture) {
  const std::string dir = temp_dir("stop");
  int given = 0;
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    request_stop(SIGTERM);
  });
  const auto t0 = std::chrono::steady_clock::now();
  const PlotResult r = run_gnuplot_pictures(
      dir,
      [&](GnuplotPicture* p) {
        if (given++ == 1) return false;
        *p = small_picture("slow", "pause 60\n");
        return true;
      },
      "test pictures", Feed::kEachWhenDrawn);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stopper.join();
  clear_stop();
  EXPECT_EQ(r.stop_signal, SIGTERM);
  EXPECT_LT(took, 5.0);
  EXPECT_EQ(given, 1);  // No picture after the stop.
  EXPECT_EQ(children_running("gnuplot"), 0);
  fs::remove_all(dir);
}

// If this fails, the warning of a gnuplot that failed on a picture handed out one at a time loses
// what gnuplot said, or shows our own "drawn" markers among it.
TEST(GnuplotPictures, AFailedPictureIsWarnedOfInGnuplotsWords) {
  const std::string dir = temp_dir("fails");
  int given = 0;
  const PlotResult r = run_gnuplot_pictures(
      dir,
      [&](GnuplotPicture* p) {
        if (given == 3) return false;
        *p = small_picture("f" + std::to_string(given), given == 1 ? "print no_such_variable\n" : "");
        ++given;
        return true;
      },
      "test pictures", Feed::kEachWhenDrawn);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("gnuplot failed (exit status"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("no_such_variable"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(r.warnings[0].find("picture drawn"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(picture_complete(dir + "/plots/f0.png"));
  fs::remove_all(dir);
}

// This process's children that run `name` (read off /proc).
static int children_running(const std::string& name) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    std::ifstream stat(e.path() / "stat");
    std::string pid, comm, state;
    long ppid = 0;
    if (stat >> pid >> comm >> state >> ppid && ppid == ::getpid() && comm == "(" + name + ")") ++n;
  }
  return n;
}

// A "gnuplot" first on PATH for its lifetime: a shell script of one line.
class FakeGnuplot {
 public:
  explicit FakeGnuplot(const std::string& body) : dir_(temp_dir("fake_bin")), path_(std::getenv("PATH")) {
    std::ofstream(dir_ + "/gnuplot") << "#!/bin/sh\n" << body << "\n";
    fs::permissions(dir_ + "/gnuplot", fs::perms::owner_all);
    ::setenv("PATH", (dir_ + ":" + path_).c_str(), 1);
  }
  ~FakeGnuplot() {
    ::setenv("PATH", path_.c_str(), 1);
    fs::remove_all(dir_);
  }

 private:
  std::string dir_, path_;
};

std::vector<GnuplotPicture> small_pictures(const std::string& prefix, int n) {
  std::vector<GnuplotPicture> pictures;
  for (int k = 0; k < n; ++k) pictures.push_back(small_picture(prefix + std::to_string(k)));
  return pictures;
}

// If this fails, gnuplots sharing the pictures wait for ever on a program that never answers
// gnuplot's `print` (here one that reads its input to its end and leaves a process holding its
// output), so the sweep or run never ends. Each must be fed the rest at once after the handshake's
// limit, be ended by the end of its input, and every picture it did not draw be named.
TEST(GnuplotPictures, AProgramThatDoesNotAnswerIsFedAtOnceNotWaitedForForEver) {
  const FakeGnuplot fake("sleep 60 & cat >/dev/null; exit 0");
  const std::string dir = temp_dir("silent");
  const auto t0 = std::chrono::steady_clock::now();
  const PlotResult r = run_gnuplots(dir, small_pictures("q", 4), "test pictures", 2);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 10.0);
  ASSERT_EQ(r.warnings.size(), 4u);
  for (const std::string& w : r.warnings) EXPECT_NE(w.find("gnuplot did not draw '"), std::string::npos) << w;
  EXPECT_EQ(children_running("sleep"), 0);
  fs::remove_all(dir);
}

// If this fails, a gnuplot that fails partway leaves pictures missing without a word for each: the
// warning said only "may be incomplete", so a folder short of a picture read as a whole one. One
// fake gnuplot reads a little of its input and exits 3 (one gnuplot, and two sharing them).
TEST(GnuplotPictures, EveryPictureAFailedGnuplotDidNotDrawIsNamed) {
  const FakeGnuplot fake("head -c 10 >/dev/null; exit 3");
  for (int processes : {1, 2}) {
    const std::string dir = temp_dir("unnamed" + std::to_string(processes));
    const PlotResult r = run_gnuplots(dir, small_pictures("n", 3), "test pictures", processes);
    EXPECT_NE(r.warnings.front().find("gnuplot failed (exit status 3)"), std::string::npos) << r.warnings.front();
    for (int k = 0; k < 3; ++k) {
      const std::string named = "gnuplot did not draw '" + dir + "/plots/n" + std::to_string(k) + ".png'";
      EXPECT_NE(std::find(r.warnings.begin(), r.warnings.end(), named), r.warnings.end()) << named;
    }
    fs::remove_all(dir);
  }
}

// If this fails, the gnuplots (and a sweep's default --jobs, which counts the same way) count the
// machine's cores, not those this process may use: under `taskset -c 0` on two cores, two gnuplots
// took turns on the one. This thread is kept to one of its CPUs, then given its mask back.
TEST(GnuplotProcesses, NoMoreThanTheCoresThisProcessMayUse) {
  cpu_set_t all;
  ASSERT_EQ(sched_getaffinity(0, sizeof all, &all), 0);
  const int cores = CPU_COUNT(&all);
  EXPECT_EQ(usable_cores(), cores);
  EXPECT_EQ(gnuplot_processes(14, 0), std::min(cores, 14));
  int first = 0;
  while (!CPU_ISSET(first, &all)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  const int usable = usable_cores(), processes = gnuplot_processes(14, 0), asked = gnuplot_processes(14, 4);
  ASSERT_EQ(sched_setaffinity(0, sizeof all, &all), 0);
  EXPECT_EQ(usable, 1);
  EXPECT_EQ(processes, 1);
  EXPECT_EQ(asked, 1);  // More than the cores would only queue.
}

// What gnuplot prints of SCRIPT run in DIR (its stdout and stderr).
std::string gnuplot_prints(const std::string& dir, const std::string& script) {
  std::ofstream(dir + "/script.gp") << script;
  const std::string cmd = "cd '" + dir + "' && gnuplot script.gp 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[256];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  if (p) ::pclose(p);
  return out;
}

// If this fails, text from a folder read back (a sweep's label, a controller's name in sweep.json)
// runs as a shell command: gnuplot runs `...` inside a double-quoted string. Each text must print
// as it is, and nothing run.
TEST(GnuplotText, AQuotedStringHoldsAnyTextAndRunsNothing) {
  const std::string dir = temp_dir("quoted");
  for (const std::string& text : {std::string("x`touch ran`y"), std::string("a \"b\" \\c `d` $e @f 'g'")}) {
    fs::remove(dir + "/ran");
    EXPECT_EQ(quoted(text).find('`'), std::string::npos) << quoted(text);
    EXPECT_EQ(gnuplot_prints(dir, "print " + quoted(text) + "\n"), text + "\n");
    EXPECT_FALSE(fs::exists(dir + "/ran")) << text;
  }
  fs::remove_all(dir);
}

// If this fails, a file read back into a datablock (a sweep's results.csv, which anyone may edit)
// can end the block early with a line beginning "EOD", and gnuplot runs the lines after it as
// commands. Its lines must all be data, whatever they say.
TEST(GnuplotText, ADatablockHoldsEveryLineOfItsTextAsData) {
  const std::string dir = temp_dir("datablock");
  const std::string text = "1,2\nEOD\nsystem(\"touch ran\")\nEOD1 and more\n$junk << EOD\n3,4";
  const std::string block = datablock("$d", text);
  EXPECT_EQ(block.substr(0, 13), "$d << EOD2\n1,");
  EXPECT_EQ(gnuplot_prints(dir, block + "print |$d|\nprint $d[3]\n"), "6\nsystem(\"touch ran\")\n");
  EXPECT_FALSE(fs::exists(dir + "/ran"));
  EXPECT_EQ(datablock("$e", "1,2\n"), "$e << EOD\n1,2\nEOD\n");
  fs::remove_all(dir);
}

// If this fails, a picture a gnuplot left cut short is named twice: removed as incomplete, then
// again as not drawn. Each picture missing is named once.
TEST(GnuplotPictures, ACutPictureIsNamedOnce) {
  const FakeGnuplot fake("cat >/dev/null; mkdir -p plots; printf x >plots/c0.png; exit 0");
  const std::string dir = temp_dir("cut_once");
  const PlotResult r = run_gnuplots(dir, small_pictures("c", 2), "test pictures", 1);
  for (const char* name : {"c0", "c1"}) {
    const std::string path = "'" + dir + "/plots/" + std::string(name) + ".png'";
    EXPECT_EQ(std::count_if(r.warnings.begin(), r.warnings.end(),
                            [&](const std::string& w) { return w.find(path) != std::string::npos; }),
              1)
        << path;
  }
  EXPECT_FALSE(fs::exists(dir + "/plots/c0.png"));
  fs::remove_all(dir);
}

// If this fails, the comparator's error plot, drawn by a gnuplot that fails, goes missing with only
// "may be incomplete" said: it drew through a runner of its own that skipped the naming.
TEST(GnuplotPictures, TheErrorPlotAFailedGnuplotDidNotDrawIsNamed) {
  const FakeGnuplot fake("head -c 10 >/dev/null; exit 3");
  const std::string dir = temp_dir("compare_unnamed");
  const PlotResult r = write_compare_plot(dir, 1e-6);
  for (const char* ext : {".png", ".pdf"}) {
    const std::string named = "gnuplot did not draw '" + dir + "/plots/compare_errors" + ext + "'";
    EXPECT_NE(std::find(r.warnings.begin(), r.warnings.end(), named), r.warnings.end()) << named;
  }
  fs::remove_all(dir);
}

// If this fails, a gnuplot that exits while a process it started still holds its output open is
// waited for for ever (its output never ends), instead of being reported as failed.
TEST(GnuplotPictures, AGnuplotThatExitsIsNotWaitedForWhileItsOutputStaysOpen) {
  const FakeGnuplot fake("read line; sleep 60 & exit 3");
  const std::string dir = temp_dir("exits");
  const auto t0 = std::chrono::steady_clock::now();
  int given = 0;
  const PlotResult r = run_gnuplot_pictures(
      dir,
      [&](GnuplotPicture* p) {
        if (given == 2) return false;
        *p = small_picture("e" + std::to_string(given++));
        return true;
      },
      "test pictures", Feed::kEachWhenDrawn);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(took, 1.5);  // Under the handshake's 2 s limit: seen as exited, not as silent.
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("gnuplot failed (exit status 3)"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(children_running("sleep"), 0);
  fs::remove_all(dir);
}

// If this fails, a gnuplot started ahead of the maps of a sweep that draws none (it failed, or was
// stopped) is left running, or one is not started at all.
TEST(SweepPlots, AStartedGnuplotLeftUnfedEndsWithItsOwner) {
  const std::string dir = temp_dir("unfed");
  {
    std::vector<StartedGnuplot> started;
    for (int g = 0; g < 2; ++g) started.emplace_back(dir);
    EXPECT_EQ(children_running("gnuplot"), 2);
  }
  EXPECT_EQ(children_running("gnuplot"), 0);
  fs::remove_all(dir);
}

// If this fails, an axis is labelled with its raw key rather than its quantity's name, symbol and
// unit, or a legend does not say what a failure's shade means.
TEST(SweepPlots, AxesCarryNamesSymbolsAndUnitsAndTheLegendSaysWhatEachShadeMeans) {
  const Sweep sweep = two_controller_sweep();
  const std::string dir = temp_dir("labels");
  std::ofstream(dir + "/results.csv") << kTwoResults;
  const std::string gp = sweep_plots_script(sweep, {"lqr_hover", "pd_hover"}, dir);
  EXPECT_NE(gp.find("set xlabel 'initial roll θ_{3} (deg)'"), std::string::npos);
  EXPECT_NE(gp.find("set ylabel 'initial pitch θ_{2} (deg)'"), std::string::npos);
  EXPECT_EQ(gp.find("initial_state.theta_deg[2] (deg)"), std::string::npos);
  for (const char* meaning : {"diverged: beyond the limits of |o|, |v| or |w|", "crashed: hit the ground",
                              "near miss: missed the criterion by < 10×", "a cross: not a success"})
    EXPECT_NE(gp.find(meaning), std::string::npos) << meaning;
  EXPECT_NE(gp.find("set cblabel 'settle time (s) of a success'"), std::string::npos);
  fs::remove_all(dir);
}

// If this fails, the one-axis figure's panels do not share their left and right edges (each set's
// verdict strip and the measure panel below at fixed screen margins), so their x axes do not line up.
TEST(SweepPlots, OneAxisPanelsLineUp) {
  const Sweep sweep = parse_sweep(
      "name: one\nscene: ../scenes/hover.yaml\ncontrollers: [lqr_hover, pd_hover]\nvary:\n"
      "  - key: motors.time_constant\n    grid: {from: 0, to: 0.1, count: 2}\n",
      std::string(HB_SOURCE_DIR) + "/sweeps/one.yaml");
  const std::string dir = temp_dir("one");
  std::ofstream(dir + "/results.csv")
      << "index,controller,motors.time_constant,status,verdict,success,settle_time,final_position_error,"
         "final_angle_error,max_tilt,peak_sigma,saturation_fraction,integrator_steps\n"
         "0,lqr_hover,0,completed,success,1,1.5,0,0,0.1,400,0,100\n"
         "1,lqr_hover,0.1,completed,far,0,,5,0,0.1,400,0,100\n"
         "2,pd_hover,0,completed,success,1,2.5,0,0,0.1,400,0,100\n"
         "3,pd_hover,0.1,diverged,diverged,0,,,,,,,\n";
  const std::string gp = sweep_plots_script(sweep, {"lqr_hover", "pd_hover"}, dir);
  EXPECT_NE(gp.find("set xlabel 'motor time constant τ (s)'"), std::string::npos);
  for (const char* side : {"lmargin", "rmargin"}) {
    std::set<std::string> at;
    size_t panels = 0;
    const std::regex re(std::string("set ") + side + " at screen ([0-9.]+)");
    for (auto it = std::sregex_iterator(gp.begin(), gp.end(), re); it != std::sregex_iterator(); ++it, ++panels)
      at.insert((*it)[1]);
    // Two controllers' figures of 2 panels and the figure of both (3), each as PNG and PDF.
    EXPECT_EQ(panels, 2u * (2 + 2 + 3)) << side;
    EXPECT_EQ(at.size(), 1u) << side;
  }
  const PlotResult r = write_sweep_plots(sweep, {"lqr_hover", "pd_hover"}, dir);
  ASSERT_TRUE(r.warnings.empty()) << r.warnings.front();
  for (const std::string& f : sweep_plot_files(sweep, {"lqr_hover", "pd_hover"}))
    EXPECT_TRUE(picture_complete(dir + "/" + f)) << f;
  EXPECT_TRUE(fs::exists(dir + "/plots/sweep.pdf"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hummingbird
