// Acceptance tests on the rendered pixels of the movie (no files: the frames are drawn here exactly as
// render_frames draws them, from the planned cameras): the vehicle is at least 1/8 of the frame high
// over whole flights at the default camera; the body's x (red) and y (green) axes show in frame 15;
// edges have intermediate colours with anti-aliasing and none without; the shadow lies below the
// vehicle on screen; nothing the overlay draws leaves its panel. Each measure compares two
// renderings that differ in one thing only, so it sees that thing and nothing else.
#include <gtest/gtest.h>

#include <cstdio>

#include "render/media.h"
#include "render/movie_view.h"
#include "flight/flight.h"
#include "host/plugin_host.h"
#include "render/renderer.h"

namespace hummingbird {
namespace {

struct Flight {
  Scene scene;
  std::vector<FrameRecorder::Frame> frames;
  Eigen::Vector3d target;
  MovieView view;
};

Flight fly(const std::string& scene_file, const std::string& controller = "") {
  Flight f;
  f.scene = load_scene(std::string(HB_SOURCE_DIR) + "/scenes/" + scene_file);
  if (!controller.empty()) f.scene.controller.plugin = controller;
  const ControllerPlugin p(resolve_plugin(f.scene.controller.plugin, HB_BUILD_DIR));
  auto c = p.create(f.scene.vehicle, f.scene.controller.config_json, f.scene.simulation.dt);
  FrameRecorder rec;
  simulate(f.scene, *c, &rec, FrameRecorder::frame_times(f.scene.simulation.duration, f.scene.output.fps));
  f.frames = rec.frames();
  f.target = scene_target(f.scene);
  f.view = plan_movie(f.scene, f.frames, f.target);
  return f;
}

std::vector<uint8_t> draw(Renderer& r, const Camera& camera, const FrameContent& content) {
  r.set_camera(camera);
  r.draw(content);
  std::vector<uint8_t> rgb;
  r.read_rgb(rgb);
  return rgb;
}

int differ(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b, size_t i) {
  return std::abs(a[3 * i] - b[3 * i]) + std::abs(a[3 * i + 1] - b[3 * i + 1]) + std::abs(a[3 * i + 2] - b[3 * i + 2]);
}

// Content without the overlay panel and without text labels: the scene only.
FrameContent scene_only(FrameContent c) {
  c.overlay.clear();
  c.gauges.clear();
  c.legend.clear();
  std::vector<Primitive> kept;
  for (const Primitive& p : c.primitives)
    if (p.kind != Primitive::Kind::kText) kept.push_back(p);
  c.primitives = kept;
  return c;
}

// The least share of the frame height the vehicle's pixels cover over the flight: each frame drawn
// with and without the vehicle (no shadow, no overlay, no labels); the rows that differ are its.
double least_vehicle_share(const Flight& f, int* worst_frame) {
  const int W = f.scene.output.width, H = f.scene.output.height;
  const auto rp = load_renderer(W, H);
  Renderer& r = *rp;
  r.set_grid(f.view.grid);
  double least = 1;
  for (size_t k = 0; k < f.frames.size(); ++k) {
    FrameContent c = scene_only(frame_content(f.scene, "test", f.view, f.frames, k, f.target));
    c.shadow = false;
    c.antialias = false;  // The same extent to a pixel, four times faster.
    const auto with = draw(r, f.view.cameras[k], c);
    c.primitives.clear();
    const auto without = draw(r, f.view.cameras[k], c);
    int top = H, bottom = -1;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        if (differ(with, without, static_cast<size_t>(y) * W + x) > 0) {
          top = std::min(top, y);
          bottom = std::max(bottom, y);
        }
    const double share = bottom >= top ? double(bottom - top + 1) / H : 0;
    if (share < least) {
      least = share;
      *worst_frame = static_cast<int>(k);
    }
  }
  return least;
}

// If this fails, at the default camera the vehicle shrinks below 1/8 of the frame height at some
// time of the homework's hover (a fixed camera) or of the tumble (92 m of fall: a following camera).
TEST(Frames, VehicleAtLeastAnEighthOfTheFrameOverWholeFlights) {
  for (const char* scene : {"hover.yaml", "tumble.yaml"}) {
    const Flight f = fly(scene);
    int worst = -1;
    const double least = least_vehicle_share(f, &worst);
    std::printf("%s: %s camera, least vehicle height %.3f of the frame (frame %d of %zu)\n", scene,
                f.view.following ? "following" : "fixed", least, worst, f.frames.size());
    EXPECT_GE(least, kMinVehicleShare) << scene << " frame " << worst;
  }
  // The homework's small flight is filmed by one fixed camera that frames it whole; the tumble's
  // large one needs the following camera.
  EXPECT_FALSE(fly("hover.yaml").view.following);
  EXPECT_TRUE(fly("tumble.yaml").view.following);
}

// If this fails, the body's x (red) or y (green) axis is hidden (inside the arms, under the discs)
// in frame 15 of the homework's flight: the pixels that the body axes add, of each colour.
TEST(Frames, BodyAxesVisibleInFrame15) {
  const Flight f = fly("hover.yaml");
  const auto rp = load_renderer(f.scene.output.width, f.scene.output.height);
  Renderer& r = *rp;
  r.set_grid(f.view.grid);
  const FrameContent c = frame_content(f.scene, "test", f.view, f.frames, 15, f.target);
  FrameContent no_axes = c;
  no_axes.primitives.clear();
  for (const Primitive& p : c.primitives)
    if (p.kind != Primitive::Kind::kFrame) no_axes.primitives.push_back(p);
  ASSERT_EQ(no_axes.primitives.size() + 1, c.primitives.size());
  const auto with = draw(r, f.view.cameras[15], c), without = draw(r, f.view.cameras[15], no_axes);
  auto count = [](const std::vector<uint8_t>& im, int channel) {
    int n = 0;
    for (size_t i = 0; i < im.size() / 3; ++i) {
      const int v = im[3 * i + channel], o1 = im[3 * i + (channel + 1) % 3], o2 = im[3 * i + (channel + 2) % 3];
      n += v > 120 && o1 < 0.4 * v && o2 < 0.4 * v;  // Clearly red (or green), not orange or yellow.
    }
    return n;
  };
  const int red = count(with, 0) - count(without, 0), green = count(with, 1) - count(without, 1);
  std::printf("frame 15: body x axis adds %d red pixels, y axis %d green pixels\n", red, green);
  EXPECT_GE(red, 150);
  EXPECT_GE(green, 150);
}

// A flat square facing the camera, turned 30 degrees on screen, over the plain background.
FrameContent square() {
  FrameContent c;
  Primitive p;
  p.kind = Primitive::Kind::kBox;
  p.size = Eigen::Vector3d(0.5, 0.5, 1e-5);
  p.X_0D.linear() = Eigen::AngleAxisd(0.5236, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  p.color = Eigen::Vector3d(0.9, 0.2, 0.1);
  c.primitives.push_back(p);
  c.shadow = false;
  return c;
}

// If this fails, anti-aliasing does not blend edges (no pixel between the square's colour and the
// background's), or with it off some edge pixel is still blended.
TEST(Frames, EdgesBlendedWithAntialiasingOnlyWithIt) {
  const auto rp = load_renderer(320, 240);
  Renderer& r = *rp;
  Grid far;
  far.center = Eigen::Vector3d(0, 0, -1e3);  // Behind the camera: no grid lines in view.
  far.axes_length = 0;
  r.set_grid(far);
  Camera cam;
  cam.eye = Eigen::Vector3d(0, 0, -3);
  cam.target = Eigen::Vector3d::Zero();
  cam.up = Eigen::Vector3d(1, 0, 0);
  int blended[2];
  for (bool aa : {false, true}) {
    FrameContent c = square();
    c.antialias = aa;
    const auto im = draw(r, cam, c);
    const uint8_t* bg = &im[0];
    const uint8_t* face = &im[3 * (120 * 320 + 160)];
    int n = 0;
    for (size_t i = 0; i < im.size() / 3; ++i) {
      auto near = [&](const uint8_t* ref) {
        return std::abs(im[3 * i] - ref[0]) + std::abs(im[3 * i + 1] - ref[1]) + std::abs(im[3 * i + 2] - ref[2]) <= 3;
      };
      n += !near(bg) && !near(face);
    }
    blended[aa] = n;
  }
  std::printf("edge pixels between the square and the background: %d without, %d with anti-aliasing\n",
              blended[0], blended[1]);
  EXPECT_EQ(blended[0], 0);
  EXPECT_GT(blended[1], 200);  // The square's edge is about 4 x 110 = 440 pixels long.
}

// If this fails, the shadow is not where the light puts it: its pixels (the frame with the shadow
// against the same without) must lie below the vehicle's projected position on screen, and about
// under it.
TEST(Frames, ShadowBelowTheVehicle) {
  const Flight f = fly("hover.yaml");
  const auto rp = load_renderer(f.scene.output.width, f.scene.output.height);
  Renderer& r = *rp;
  r.set_grid(f.view.grid);
  for (size_t k : {size_t(0), size_t(15), size_t(150)}) {
    FrameContent c = scene_only(frame_content(f.scene, "test", f.view, f.frames, k, f.target));
    const auto with = draw(r, f.view.cameras[k], c);
    c.shadow = false;
    const auto without = draw(r, f.view.cameras[k], c);
    double sx = 0, sy = 0;
    int n = 0;
    for (size_t i = 0; i < with.size() / 3; ++i)
      if (differ(with, without, i) > 6) {
        sx += i % f.scene.output.width;
        sy += i / f.scene.output.width;
        ++n;
      }
    ASSERT_GT(n, 500) << "frame " << k;
    const Eigen::Vector2d centroid(sx / n, sy / n);
    const Eigen::Vector2d vehicle = project(f.view.cameras[k], f.scene.output.width, f.scene.output.height,
                                            f.frames[k].x.segment<3>(kO));
    std::printf("frame %zu: shadow centroid (%.0f, %.0f), vehicle at (%.0f, %.0f)\n", k, centroid.x(),
                centroid.y(), vehicle.x(), vehicle.y());
    EXPECT_GT(centroid.y(), vehicle.y() + 20) << "frame " << k;
    EXPECT_LT(std::abs(centroid.x() - vehicle.x()), 150) << "frame " << k;
  }
}

// If this fails, the overlay changes pixels outside its panel: text lines (one far too long for
// the panel), gauges and the legend must all be clipped to the rectangle the renderer reports.
TEST(Frames, OverlayStaysInsideItsPanel) {
  const Flight f = fly("hover.yaml");
  const auto rp = load_renderer(f.scene.output.width, f.scene.output.height);
  Renderer& r = *rp;
  r.set_grid(f.view.grid);
  FrameContent c = frame_content(f.scene, "test", f.view, f.frames, 15, f.target);
  c.overlay.push_back(std::string(300, 'W'));  // Wider than the panel may be.
  FrameContent bare = c;
  bare.overlay.clear();
  bare.gauges.clear();
  bare.legend.clear();
  const auto with = draw(r, f.view.cameras[15], c);
  const Eigen::Vector4i panel = r.overlay_panel();
  const auto without = draw(r, f.view.cameras[15], bare);
  EXPECT_EQ(r.overlay_panel(), Eigen::Vector4i::Zero());
  ASSERT_GT(panel(2), 0);
  EXPECT_LE(panel(0) + panel(2), f.scene.output.width / 2 + 8);  // At most half the frame wide.
  int inside = 0, outside = 0;
  for (size_t i = 0; i < with.size() / 3; ++i) {
    if (!differ(with, without, i)) continue;
    const int x = static_cast<int>(i % f.scene.output.width), y = static_cast<int>(i / f.scene.output.width);
    const bool in = x >= panel(0) && x < panel(0) + panel(2) && y >= panel(1) && y < panel(1) + panel(3);
    (in ? inside : outside) += 1;
  }
  EXPECT_EQ(outside, 0);
  EXPECT_GT(inside, panel(2) * panel(3) / 2);  // The translucent panel itself changes what it covers.
}

// If this fails, the frames do not show the ground the flight can crash into: with ground.height the
// grid lies on o3 = height (and the shadow with it); without, a little below the lowest point flown.
TEST(Frames, GridOnTheSceneGround) {
  Scene scene = parse_scene("name: g\n", "g.yaml");
  std::vector<FrameRecorder::Frame> frames;
  for (int k = 0; k < 3; ++k) {
    State12 x = State12::Zero();
    x(kO + 2) = 0.4 * k;  // Down to o3 = 0.8.
    frames.push_back({k / 30.0, x, Eigen::Vector4d::Zero(), {}});
  }
  EXPECT_NEAR(plan_movie(scene, frames, Eigen::Vector3d::Zero()).grid.center.z(), 0.8 + 0.3, 1e-12);
  scene.ground = {true, 2.5};
  EXPECT_EQ(plan_movie(scene, frames, Eigen::Vector3d::Zero()).grid.center.z(), 2.5);
}

// If this fails, a moving reference's frame does not draw its path to come (green, over the next
// kReferenceAhead seconds, from the desired point at the frame's time) or keeps the fixed start as
// its target; or a hover frame gained either.
TEST(Frames, MovingReferenceDrawsThePathToComeAndTheDesiredPoint) {
  const Flight f = fly("circle.yaml");
  ASSERT_TRUE(f.view.reference);
  const size_t k = 200;  // t = 6.667 s, on the circle's second lap.
  const double t = f.frames[k].t;
  FrameContent c = scene_only(frame_content(f.scene, "test", f.view, f.frames, k, f.target));
  const Eigen::Vector3d desired = f.view.reference->at(t).o;
  ASSERT_TRUE(c.target);
  EXPECT_LT((*c.target - desired).norm(), 1e-12);
  EXPECT_GT((*c.target - f.target).norm(), 0.5);  // Not the start (1, 0, -1): o_des(6.667 s).
  ASSERT_GE(c.reference_ahead.size(), 2u);
  EXPECT_LT((c.reference_ahead.front() - desired).norm(), 1e-12);
  EXPECT_LT((c.reference_ahead.back() - f.view.reference->at(t + kReferenceAhead).o).norm(), 1e-12);
  EXPECT_EQ(c.reference_ahead.size(), static_cast<size_t>(kReferenceAhead / kReferenceStep + 1.5));
  const auto rp = load_renderer(f.scene.output.width, f.scene.output.height);
  Renderer& r = *rp;
  r.set_grid(f.view.grid);
  FrameContent no_path = c;
  no_path.reference_ahead.clear();
  const auto with = draw(r, f.view.cameras[k], c), without = draw(r, f.view.cameras[k], no_path);
  // The pixels the path adds are green (the target's colour); count them.
  int changed = 0, green = 0;
  for (size_t i = 0; i < with.size() / 3; ++i) {
    if (!differ(with, without, i)) continue;
    ++changed;
    green += with[3 * i + 1] > 120 && with[3 * i] < 0.6 * with[3 * i + 1] && with[3 * i + 2] < 0.6 * with[3 * i + 1];
  }
  std::printf("frame %zu of circle: the path to come changes %d pixels, %d of them green\n", k, changed, green);
  EXPECT_GT(green, 400);
  EXPECT_GT(green, changed / 2);
  // A hover frame: the fixed target, no path to come.
  const Flight h = fly("hover.yaml");
  EXPECT_FALSE(h.view.reference);
  const FrameContent hc = frame_content(h.scene, "test", h.view, h.frames, 15, h.target);
  EXPECT_TRUE(hc.reference_ahead.empty());
  EXPECT_EQ(*hc.target, h.target);
}

// If this fails, a finite reference's path to come does not run to its end, or is drawn after it.
TEST(Frames, FinitePathToComeEndsWithTheReference) {
  ReferenceSpec spec;
  spec.kind = ReferenceSpec::Kind::kWaypoints;
  spec.times = {0, 2, 4};
  spec.points = {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, -1.5), Eigen::Vector3d(1, 1, -1)};
  const auto ref = make_reference(spec);
  const std::vector<Eigen::Vector3d> ahead = reference_ahead(*ref, spec.end_time(), 3.0);
  ASSERT_EQ(ahead.size(), 51u);  // 1 s at 0.02 s.
  EXPECT_LT((ahead.back() - Eigen::Vector3d(1, 1, -1)).norm(), 1e-9);
  EXPECT_LT((ahead.front() - ref->at(3.0).o).norm(), 1e-12);
  EXPECT_TRUE(reference_ahead(*ref, spec.end_time(), 4.0).empty());
  // A long span is thinned to kMaxPathPoints.
  EXPECT_EQ(reference_points(*ref, 0, 1e4).size(), kMaxPathPoints);
}

}  // namespace
}  // namespace hummingbird
