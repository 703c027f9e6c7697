// 1 the fixed framing of the whole flight (render/camera.h's frame_points) is kept when the vehicle's
//   projected height stays above kMinVehicleShare (with a margin) in every frame;
// 2 otherwise each frame gets a camera centred on the vehicle, from the same direction, at the
//   distance that makes it kFollowVehicleShare of the frame high; the log-distance is smoothed by a
//   running minimum then a running mean of the same width, which never exceeds the distance asked
//   for, so the zoom is smooth and the vehicle never smaller than planned; a few rounds correct
//   what perspective makes differ from the 1/distance estimate;
// 3 a moving reference's path over the whole flight (and the kReferenceAhead after it) is framed
//   and gridded with the flight.
#include "render/movie_view.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/vehicle_look.h"

namespace hummingbird {
namespace {

// The fixed framing must show the vehicle this much larger than the least, so drawing (line widths,
// anti-aliasing) never takes a frame below it.
constexpr double kFixedMargin = 1.25;
// Half-width of the zoom's smoothing window (s).
constexpr double kZoomSmoothing = 0.5;
// The following camera comes no nearer than this (m), and goes no farther than the fixed framing.
constexpr double kMinFollowDistance = 0.8;

Eigen::Vector3d axis_point(const Primitive& p, double x, double y, double z) {
  return p.X_0D * Eigen::Vector3d(x, y, z);
}

// A round shape's outline: the rims of its ends (its axis is its y; a circle's plane is its xy,
// drawn as a flat cylinder about its z), and a cone's apex.
void add_rim_points(const Primitive& p, std::vector<Eigen::Vector3d>* pts) {
  using K = Primitive::Kind;
  const Eigen::Vector3d& d = p.size;
  for (int a = 0; a < 16; ++a) {
    const double u = std::cos(2 * M_PI * a / 16) * d.x(), v = std::sin(2 * M_PI * a / 16) * d.x();
    if (p.kind == K::kCircle) {
      pts->push_back(axis_point(p, u, v, 0));
    } else if (p.kind == K::kCone) {
      pts->push_back(axis_point(p, u, 0, v));  // The base; the apex is added below.
    } else {
      pts->push_back(axis_point(p, u, d.y(), v));
      pts->push_back(axis_point(p, u, -d.y(), v));
    }
  }
  if (p.kind == K::kCone) pts->push_back(axis_point(p, 0, d.y(), 0));
}

// A sphere's or an ellipsoid's six extreme points along its own axes.
void add_extreme_points(const Primitive& p, std::vector<Eigen::Vector3d>* pts) {
  const Eigen::Vector3d r =
      p.kind == Primitive::Kind::kSphere ? Eigen::Vector3d::Constant(p.size.x()) : p.size;
  for (int k = 0; k < 3; ++k)
    for (int sgn : {-1, 1}) {
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      q(k) = sgn * r(k);
      pts->push_back(p.X_0D * q);
    }
}

// The running minimum over +-w samples, then the running mean over +-w of that (never above x).
std::vector<double> min_then_mean(const std::vector<double>& x, int w) {
  const int n = static_cast<int>(x.size());
  std::vector<double> lo(n), out(n);
  for (int i = 0; i < n; ++i) {
    double m = std::numeric_limits<double>::infinity();
    for (int j = std::max(0, i - w); j <= std::min(n - 1, i + w); ++j) m = std::min(m, x[j]);
    lo[i] = m;
  }
  for (int i = 0; i < n; ++i) {
    double sum = 0;
    int count = 0;
    for (int j = std::max(0, i - w); j <= std::min(n - 1, i + w); ++j, ++count) sum += lo[j];
    out[i] = sum / count;
  }
  return out;
}

Camera centred(const Camera& like, const Eigen::Vector3d& at, double distance) {
  Camera c = like;
  c.target = at;
  c.eye = at + (like.eye - like.target).normalized() * distance;
  return c;
}

}  // namespace

std::vector<Eigen::Vector3d> vehicle_points(const std::vector<Primitive>& decorations) {
  using K = Primitive::Kind;
  std::vector<Eigen::Vector3d> pts;
  for (const Primitive& p : decorations) {
    const Eigen::Vector3d& d = p.size;
    switch (p.kind) {
      case K::kBox:
        for (int c = 0; c < 8; ++c)
          pts.push_back(axis_point(p, (c & 1 ? 1 : -1) * d.x(), (c & 2 ? 1 : -1) * d.y(), (c & 4 ? 1 : -1) * d.z()));
        break;
      case K::kCylinder:
      case K::kCircle:
      case K::kTorus:
      case K::kCone:
        add_rim_points(p, &pts);
        break;
      case K::kSphere:
      case K::kEllipsoid:
        add_extreme_points(p, &pts);
        break;
      case K::kFrame:
        pts.push_back(p.X_0D.translation());
        for (int k = 0; k < 3; ++k) pts.push_back(p.X_0D.translation() + p.X_0D.linear().col(k) * d.x());
        break;
      case K::kLine:
      case K::kArrow:
        pts.push_back(p.p1);
        pts.push_back(p.p2);
        break;
      case K::kPoint:
        pts.push_back(p.p1);
        break;
      case K::kText:
        break;
    }
  }
  return pts;
}

double vehicle_pixel_height(const Camera& camera, int width, int height,
                            const std::vector<Primitive>& decorations) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Eigen::Vector3d& p : vehicle_points(decorations)) {
    if (depth(camera, p) <= 0) return 0;  // Part of it behind the camera: not a usable view.
    const double y = project(camera, width, height, p).y();
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  return hi > lo ? hi - lo : 0;
}

std::vector<Eigen::Vector3d> reference_points(const Reference& reference, double t0, double t1) {
  const double span = std::max(0.0, t1 - t0);
  const long n = std::min(static_cast<long>(kMaxPathPoints) - 1,
                          std::max(1L, static_cast<long>(std::ceil(span / kReferenceStep - 1e-9))));
  std::vector<Eigen::Vector3d> pts;
  for (long i = 0; i <= n; ++i) pts.push_back(reference.at(t0 + span * i / n).o);
  return pts;
}

std::vector<Eigen::Vector3d> reference_ahead(const Reference& reference, double end, double t) {
  if (t >= end) return {};
  return reference_points(reference, t, std::isfinite(end) ? end : t + kReferenceAhead);
}

namespace {

// What the fixed camera frames and the grid spans: the target, every position flown and, for a
// moving reference, its path over the flight and the kReferenceAhead after it.
std::vector<Eigen::Vector3d> framed_points(const Scene& scene, const std::vector<FrameRecorder::Frame>& frames,
                                           const Eigen::Vector3d& target, const Reference* reference) {
  std::vector<Eigen::Vector3d> points{target};
  for (const auto& f : frames) points.push_back(f.x.segment<3>(kO));
  if (reference) {
    const double last = frames.empty() ? 0 : frames.back().t;
    for (const Eigen::Vector3d& o :
         reference_points(*reference, 0, std::min(last + kReferenceAhead, scene.reference.end_time())))
      points.push_back(o);
  }
  return points;
}

// The grid lies on the scene's ground when it has one, else on the plane of the lowest point of the
// flight (largest z), a little below it; it spans the flight's extent in x and y with a metre to
// spare.
Grid plan_grid(const Scene& scene, const std::vector<Eigen::Vector3d>& points,
               const Eigen::Vector3d& target) {
  double z_floor = target.z();
  Eigen::Vector3d lo = target, hi = target;
  for (const Eigen::Vector3d& o : points) {
    z_floor = std::max(z_floor, o.z());
    lo = lo.cwiseMin(o);
    hi = hi.cwiseMax(o);
  }
  Grid grid;
  grid.center = Eigen::Vector3d((lo.x() + hi.x()) / 2, (lo.y() + hi.y()) / 2,
                                scene.ground.on ? scene.ground.height : z_floor + 0.3);
  grid.half_extent = std::max(1.0, 0.5 * std::max(hi.x() - lo.x(), hi.y() - lo.y()) + 1.0);
  if (!std::isfinite(grid.half_extent) || !grid.center.allFinite()) grid = Grid{};  // Far beyond any view.
  grid.spacing = grid_spacing(grid.half_extent);
  grid.axes_length = std::max(0.3, grid.spacing);
  return grid;
}

// Whether the fixed framing shows the vehicle large enough in every frame.
bool fixed_shows_the_vehicle(const Camera& fixed, const std::vector<FrameRecorder::Frame>& frames, int W,
                             int H) {
  for (const auto& f : frames)
    if (vehicle_pixel_height(fixed, W, H, f.decorations) < kFixedMargin * kMinVehicleShare * H) return false;
  return true;
}

// Follow and zoom (step 2 above): a camera per frame, centred on the vehicle from the fixed
// framing's direction, at the distance asked for in each frame, smoothed in log-distance.
std::vector<Camera> follow_and_zoom(const Camera& fixed, const std::vector<FrameRecorder::Frame>& frames,
                                    int W, int H, double fps) {
  const size_t n = frames.size();
  const double d_fixed = (fixed.eye - fixed.target).norm();
  const double goal = kFollowVehicleShare * H;
  std::vector<double> wanted(n);
  for (size_t k = 0; k < n; ++k) {
    const Camera at_fixed = centred(fixed, frames[k].x.segment<3>(kO), d_fixed);
    const double h = vehicle_pixel_height(at_fixed, W, H, frames[k].decorations);
    // Apparent size goes as 1 / distance.
    wanted[k] = std::log(std::clamp(h > 0 ? d_fixed * h / goal : kMinFollowDistance, kMinFollowDistance,
                                    std::max(d_fixed, kMinFollowDistance)));
  }
  const int w = std::max(1, static_cast<int>(std::lround(kZoomSmoothing * fps)));
  std::vector<double> smooth = min_then_mean(wanted, w);
  for (int round = 0; round < 4; ++round) {
    bool changed = false;
    for (size_t k = 0; k < n; ++k) {
      const double d = std::exp(smooth[k]);
      const double h = vehicle_pixel_height(centred(fixed, frames[k].x.segment<3>(kO), d), W, H,
                                            frames[k].decorations);
      if (h < kFixedMargin * kMinVehicleShare * H && d > kMinFollowDistance * 1.001) {
        wanted[k] = std::min(wanted[k], std::log(std::max(kMinFollowDistance, d * (h > 0 ? h / goal : 0.5))));
        changed = true;
      }
    }
    if (!changed) break;
    smooth = min_then_mean(wanted, w);
  }
  std::vector<Camera> cameras;
  for (size_t k = 0; k < n; ++k)
    cameras.push_back(centred(fixed, frames[k].x.segment<3>(kO), std::exp(smooth[k])));
  return cameras;
}

}  // namespace

MovieView plan_movie(const Scene& scene, const std::vector<FrameRecorder::Frame>& frames,
                     const Eigen::Vector3d& target) {
  MovieView view;
  const int W = scene.output.width, H = scene.output.height;
  if (scene.reference.moving()) view.reference = make_reference(scene.reference);
  const std::vector<Eigen::Vector3d> points = framed_points(scene, frames, target, view.reference.get());
  view.grid = plan_grid(scene, points, target);

  double arm = 0;
  for (const Rotor& r : scene.vehicle.rotors) arm = std::max(arm, r.position.norm());
  const Camera fixed = frame_points(points, arm + look::kRotorDiscRadius + 0.1, double(W) / H);
  if (scene.output.camera_position || scene.output.camera_target) {
    Camera c = fixed;
    if (scene.output.camera_target) c.target = *scene.output.camera_target;
    if (scene.output.camera_position) c.eye = *scene.output.camera_position;
    view.cameras.assign(frames.size(), c);
  } else if (scene.output.camera_follow) {
    for (const auto& f : frames) view.cameras.push_back(centred(fixed, f.x.segment<3>(kO), kFollowDistance));
  } else if (fixed_shows_the_vehicle(fixed, frames, W, H)) {
    view.cameras.assign(frames.size(), fixed);
  } else {
    view.following = true;
    view.cameras = follow_and_zoom(fixed, frames, W, H, scene.output.fps);
  }
  return view;
}

FrameContent frame_content(const Scene& scene, const std::string& controller, const MovieView& view,
                           const std::vector<FrameRecorder::Frame>& frames, size_t k,
                           const Eigen::Vector3d& target) {
  FrameContent c;
  const FrameRecorder::Frame& f = frames[k];
  c.primitives = f.decorations;
  c.target = target;
  if (view.reference) {  // The desired point at the frame's time, and the path to come.
    c.target = view.reference->at(f.t).o;
    c.reference_ahead = reference_ahead(*view.reference, scene.reference.end_time(), f.t);
  }
  c.antialias = scene.output.antialias;
  // The path so far: every point while few, else evenly thinned to at most kMaxPathPoints.
  const size_t stride = (k + 1 + kMaxPathPoints - 1) / kMaxPathPoints;
  for (size_t i = 0; i <= k; i += stride) c.path.push_back(frames[i].x.segment<3>(kO));
  if (k % stride) c.path.push_back(f.x.segment<3>(kO));
  char line[200];
  std::snprintf(line, sizeof line, "%s | %s", scene.name.c_str(), controller.c_str());
  c.overlay.push_back(line);
  std::snprintf(line, sizeof line, "t = %6.3f s", f.t);
  c.overlay.push_back(line);
  std::snprintf(line, sizeof line, "o = (%+.3f, %+.3f, %+.3f) m", f.x(kO), f.x(kO + 1), f.x(kO + 2));
  c.overlay.push_back(line);
  if (view.reference) {
    const Eigen::Vector3d& d = *c.target;
    std::snprintf(line, sizeof line, "o_des = (%+.3f, %+.3f, %+.3f) m, off by %.3f m", d.x(), d.y(), d.z(),
                  (f.x.segment<3>(kO) - d).norm());
    c.overlay.push_back(line);
  }
  const double deg = 180 / M_PI;
  std::snprintf(line, sizeof line, "theta = (%+.1f, %+.1f, %+.1f) deg",
                f.x(kTheta) * deg, f.x(kTheta + 1) * deg, f.x(kTheta + 2) * deg);
  c.overlay.push_back(line);
  std::snprintf(line, sizeof line, "grid: %g m squares", view.grid.spacing);
  c.overlay.push_back(line);
  for (int i = 0; i < 4 && i < static_cast<int>(scene.vehicle.rotors.size()); ++i) {
    const bool ccw = scene.vehicle.rotors[i].spin == Spin::kCcw;
    c.gauges.push_back({"sigma" + std::to_string(i + 1), f.sigma(i), scene.vehicle.sigma_max,
                        ccw ? look::kCcw : look::kCw});
  }
  // The legend names the rotors of each spin: "CCW 1,3", "CW 2,4" for the plus layout.
  std::string ccw, cw;
  for (size_t i = 0; i < scene.vehicle.rotors.size(); ++i) {
    std::string& list = scene.vehicle.rotors[i].spin == Spin::kCcw ? ccw : cw;
    list += (list.empty() ? "" : ",") + std::to_string(i + 1);
  }
  c.legend = {{"CCW " + ccw, look::kCcw}, {"CW " + cw, look::kCw}, {"front: rotor 1", look::kFrontArm}};
  if (view.reference) c.legend.push_back({"reference", look::kTarget});
  return c;
}

}  // namespace hummingbird
