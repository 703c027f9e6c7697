// What each frame of the movie shows and from where, as data (no drawing, no files):
// - the cameras, one per frame: a fixed one framing the whole flight when the vehicle stays at least
//   kMinVehicleShare of the frame height in it, else one that follows the vehicle and zooms smoothly
//   so that it does (output.camera overrides both: a fixed position/target, or follow at 3 m);
// - the ground grid sized to the flight, with the world-axes triad;
// - each frame's content: the model's decorations, the path so far, the target, and the overlay
//   panel (scene, controller, t, o, theta in degrees, the grid's spacing, sigma gauges, a legend);
//   with a moving reference the target is the desired point at the frame's time, the reference's
//   path to come is drawn (the next kReferenceAhead seconds of an endless one, the rest of a finite
//   one), the
//   panel says how far the vehicle is from the desired point and the legend names the reference.
//   Without one, frames are as they were: the fixed target, no path to come.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/media.h"
#include "render/renderer.h"
#include "trajectory/reference.h"

namespace hummingbird {

// The least share of the frame height the vehicle covers at the default camera.
constexpr double kMinVehicleShare = 1.0 / 8;
// The share the following camera aims at (well above the least, so rounding never breaks it).
constexpr double kFollowVehicleShare = 0.2;
// Distance of the camera from the vehicle with output.camera: follow (m).
constexpr double kFollowDistance = 3.0;
// How far ahead a moving reference's path to come is drawn (s), and its spacing in time at most (s).
constexpr double kReferenceAhead = 3.0, kReferenceStep = 0.02;

// Points of the vehicle's solids, lines and axes (text left out), frame 0: its outline for framing.
std::vector<Eigen::Vector3d> vehicle_points(const std::vector<Primitive>& decorations);
// The vehicle's height on screen (pixels, top to bottom of its projected points) for this camera.
double vehicle_pixel_height(const Camera& camera, int width, int height,
                            const std::vector<Primitive>& decorations);

struct MovieView {
  std::vector<Camera> cameras;  // One per frame.
  Grid grid;
  bool following = false;  // The default camera follows and zooms (the flight is large).
  std::shared_ptr<const Reference> reference;  // A moving reference; none for hover.
};
MovieView plan_movie(const Scene& scene, const std::vector<FrameRecorder::Frame>& frames,
                     const Eigen::Vector3d& target);

// The reference's positions from t0 to t1 (both included), kReferenceStep apart or, over a long
// span, kMaxPathPoints of them evenly.
std::vector<Eigen::Vector3d> reference_points(const Reference& reference, double t0, double t1);
// The path to come at t: from t to t + kReferenceAhead for an endless reference (end infinite), to
// its end for a finite one (end: ReferenceSpec::end_time()); nothing once a finite one has ended.
std::vector<Eigen::Vector3d> reference_ahead(const Reference& reference, double end, double t);

// The content of frame k (path: every position up to it, thinned to kMaxPathPoints).
FrameContent frame_content(const Scene& scene, const std::string& controller, const MovieView& view,
                           const std::vector<FrameRecorder::Frame>& frames, size_t k,
                           const Eigen::Vector3d& target);

}  // namespace hummingbird
