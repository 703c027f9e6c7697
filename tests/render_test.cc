// Headless rendering end to end (no display; OSMesa's llvmpipe): a one-second run of the homework
// scene leaves 31 frames of the right size that decode and are not blank, the hub is drawn where the
// camera's projection of the simulated position says, the movie has the right length, and the six
// plots exist.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "figures/gnuplot.h"
#include "output/picture_files.h"
#include "platform/child_process.h"
#include "render/media.h"
#include "render/movie_view.h"
#include "host/plugin_host.h"

#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>

namespace hummingbird {
namespace {
namespace fs = std::filesystem;

const std::string kHover = std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml";

struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
};

Image decode(const std::string& path) {
  Image im;
  int n = 0;
  unsigned char* data = stbi_load(path.c_str(), &im.w, &im.h, &n, 3);
  if (data) im.rgb.assign(data, data + static_cast<size_t>(im.w) * im.h * 3);
  stbi_image_free(data);
  return im;
}

// The pixel centroid of the hub's magenta, or (-1, -1) when none is visible.
Eigen::Vector2d hub_centroid(const Image& im) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const uint8_t* p = &im.rgb[(static_cast<size_t>(y) * im.w + x) * 3];
      if (p[0] > 90 && p[2] > 90 && p[1] * 2 < std::min(p[0], p[2])) {
        sx += x;
        sy += y;
        ++n;
      }
    }
  return n > 20 ? Eigen::Vector2d(sx / n, sy / n) : Eigen::Vector2d(-1, -1);
}

std::string ffprobe(const std::string& args) {
  FILE* p = ::popen(("ffprobe -v error " + args + " 2>&1").c_str(), "r");
  std::string out;
  char buf[256];
  while (p && std::fgets(buf, sizeof buf, p)) out += buf;
  if (p) ::pclose(p);
  return out;
}

class RenderedRun : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Each CTest process runs its own copy of this fixture: give each its own folder.
    out_ = fs::temp_directory_path() / ("hb_render_test_" + std::to_string(::getpid()));
    RunArgs args;
    args.scene = kHover;
    args.out = out_;
    args.duration = 1.0;
    args.progress = false;
    status_ = cmd_run(args, HB_BUILD_DIR);
  }
  static void TearDownTestSuite() { fs::remove_all(out_); }
  static std::string out_;
  static int status_;
};
std::string RenderedRun::out_;
int RenderedRun::status_ = -1;

// If this fails, a run does not produce one decodable 1280x720 frame per 1/30 s including both ends.
TEST_F(RenderedRun, FramesCountSizeAndDecode) {
  ASSERT_EQ(status_, kExitOk);
  int count = 0;
  for (const auto& e : fs::directory_iterator(out_ + "/frames")) count += e.path().extension() == ".png";
  EXPECT_EQ(count, 31);
  for (int k : {0, 15, 30}) {
    char name[64];
    std::snprintf(name, sizeof name, "/frames/frame_%05d.png", k);
    const Image im = decode(out_ + name);
    ASSERT_EQ(im.w, 1280) << name;
    ASSERT_EQ(im.h, 720) << name;
    // Not blank: a good share of pixels differ from the background.
    const uint8_t* bg = im.rgb.data() + (static_cast<size_t>(im.h / 2) * im.w + 5) * 3;
    size_t differ = 0;
    for (size_t i = 0; i < im.rgb.size(); i += 3)
      differ +=
          std::abs(im.rgb[i] - bg[0]) + std::abs(im.rgb[i + 1] - bg[1]) + std::abs(im.rgb[i + 2] - bg[2]) >
          30;
    EXPECT_GT(differ, 2000u) << name;
  }
}

// If this fails, the frames do not show the simulated flight: the hub's pixels must sit where the
// camera projects the simulated o(t), and move as it moves.
TEST_F(RenderedRun, HubFollowsProjectedTrajectory) {
  ASSERT_EQ(status_, kExitOk);
  // The same frames the run rendered, with the same camera.
  Scene scene = load_scene(kHover);
  scene.simulation.duration = 1.0;
  const ControllerPlugin p(resolve_plugin(scene.controller.plugin, HB_BUILD_DIR));
  auto c = p.create(scene.vehicle, scene.controller.config_json, scene.simulation.dt);
  FrameRecorder rec;
  simulate(scene, *c, &rec, FrameRecorder::frame_times(1.0, scene.output.fps));
  ASSERT_EQ(rec.frames().size(), 31u);
  const MovieView view = plan_movie(scene, rec.frames(), scene_target(scene));
  Eigen::Vector2d first = Eigen::Vector2d::Zero(), last = Eigen::Vector2d::Zero();
  for (int k : {0, 10, 20, 30}) {
    char name[64];
    std::snprintf(name, sizeof name, "/frames/frame_%05d.png", k);
    const Eigen::Vector2d seen = hub_centroid(decode(out_ + name));
    const Eigen::Vector2d expected =
        project(view.cameras[k], scene.output.width, scene.output.height, rec.frames()[k].x.segment<3>(kO));
    ASSERT_GE(seen.x(), 0) << "no hub in " << name;
    EXPECT_LT((seen - expected).norm(), 3.0)
        << name << ": hub at " << seen.transpose() << ", projected " << expected.transpose();
    if (k == 0) first = seen;
    last = seen;
  }
  // It moved on screen by as much as the projection says (the flight starts 0.87 m from the target).
  EXPECT_GT((last - first).norm(), 50.0);
}

// If this fails, movie.mp4 is not H.264/yuv420p with one frame per rendered frame at 30 fps.
TEST_F(RenderedRun, MovieMatchesFrames) {
  ASSERT_EQ(status_, kExitOk);
  const std::string movie = out_ + "/movie.mp4";
  ASSERT_TRUE(fs::exists(movie));
  const std::string info = ffprobe(
      "-count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,pix_fmt,nb_read_frames,r_frame_rate -of default=nw=1 '" +
      movie + "'");
  EXPECT_NE(info.find("codec_name=h264"), std::string::npos) << info;
  EXPECT_NE(info.find("pix_fmt=yuv420p"), std::string::npos) << info;
  EXPECT_NE(info.find("nb_read_frames=31"), std::string::npos) << info;
  EXPECT_NE(info.find("r_frame_rate=30/1"), std::string::npos) << info;
}

// If this fails, one of homework 4's six plots is missing or empty.
TEST_F(RenderedRun, SixPlots) {
  ASSERT_EQ(status_, kExitOk);
  for (const char* p : {"position", "orientation", "velocity", "angular_velocity", "input", "spin_rates"}) {
    const std::string path = out_ + "/plots/" + p + ".png";
    const Image im = decode(path);
    EXPECT_EQ(im.w, 1000) << p;
    EXPECT_EQ(im.h, 600) << p;
    EXPECT_GT(fs::file_size(path), 15000u) << p;  // Axes, a legend and curves, not a blank canvas.
  }
  nlohmann::json j;
  std::ifstream(out_ + "/summary.json") >> j;
  EXPECT_EQ(j["frames"], 31);
  EXPECT_TRUE(j["movie"].get<bool>());
  EXPECT_TRUE(j["warnings"].empty());
}

// If this fails, write_png does not round-trip pixels exactly.
TEST(Png, RoundTrip) {
  std::vector<uint8_t> rgb(64 * 32 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 7 % 251);
  const std::string path = fs::temp_directory_path() / "hb_png_test.png";
  write_png(path, rgb, 64, 32);
  const Image im = decode(path);
  EXPECT_EQ(im.w, 64);
  EXPECT_EQ(im.rgb, rgb);
}

}  // namespace
}  // namespace hummingbird

namespace hummingbird {
namespace {

// If this fails, a large flight (or a far target) draws more ground-grid lines than the cap, and
// rendering time grows with the flight's size instead of staying bounded.
TEST(Grid, SpacingKeepsLinesWithinTheCap) {
  for (double half : {1.0, 2.5, 10.0, 12.5, 99.0, 1e3, 3.6e4, 1e6, 1e12, 1e50}) {
    const double s = grid_spacing(half);
    EXPECT_GE(s, 0.25);
    EXPECT_LE(2 * half / s, kMaxGridLines + 1e-9) << "half extent " << half;
  }
  EXPECT_DOUBLE_EQ(grid_spacing(1.0), 0.25);
  EXPECT_DOUBLE_EQ(grid_spacing(12.5), 0.25);     // 100 lines exactly.
  EXPECT_DOUBLE_EQ(grid_spacing(3.6e4), 1000.0);  // Not 500: that would draw 144 lines.
}

}  // namespace
}  // namespace hummingbird

namespace hummingbird {
namespace {

// If this fails, the rendering module is looked for outside the build's and the install's own folders
// (once exe_dir/../../, which for a build in /tmp/x/build is /tmp, writable by anyone).
TEST(RenderModulePaths, OnlyTheBuildsOrTheInstallsOwnFolder) {
  const std::string build = fs::canonical(HB_BUILD_DIR).string();
  for (const std::string& dir : {build, build + "/tests", build + "/plugins"})
    EXPECT_EQ(render_module_paths(dir), std::vector<std::string>{build + "/hummingbird_render.so"}) << dir;
  const std::string tmp = fs::temp_directory_path().string() + "/hb_render_paths_test";
  fs::create_directories(tmp + "/prefix/bin");
  fs::create_directories(tmp + "/prefix/lib/hummingbird");
  const std::vector<std::string> installed = render_module_paths(tmp + "/prefix/bin");
  ASSERT_GE(installed.size(), 1u);
  EXPECT_EQ(installed.front(), tmp + "/prefix/lib/hummingbird/hummingbird_render.so");
  for (const std::string& p : installed) {
    EXPECT_EQ(p.compare(0, 1, "/"), 0) << p;
    EXPECT_NE(p, tmp + "/prefix/hummingbird_render.so");
    EXPECT_NE(p, tmp + "/hummingbird_render.so");
    EXPECT_NE(p, tmp + "/prefix/bin/hummingbird_render.so");
    EXPECT_EQ(p.substr(p.size() - 34), "/hummingbird/hummingbird_render.so") << p;
  }
  fs::remove_all(tmp);
}

}  // namespace
}  // namespace hummingbird
