// The homework's movie: frames rendered offscreen at t = k / fps from the Simbody run,
// DIR/frames/frame_00000.png... and DIR/movie.mp4 (H.264, yuv420p, by ffmpeg when on PATH). Missing
// ffmpeg: a warning, the frames are still written.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "flight/flight.h"
#include "render/renderer.h"

namespace hummingbird {

// Collects the state and decorations at each frame time during the run.
class FrameRecorder : public RunObserver {
 public:
  struct Frame {
    double t;
    State12 x;
    Eigen::Vector4d sigma;
    std::vector<Primitive> decorations;
  };
  // The frame times k / fps, k = 0 .. floor(duration * fps), both ends included.
  static std::vector<double> frame_times(double duration, double fps);
  void on_observe(double t, const State12& x, const Eigen::Vector4d& sigma,
                  const std::vector<Primitive>& decorations) override;
  const std::vector<Frame>& frames() const { return frames_; }

 private:
  std::vector<Frame> frames_;
};

// The target drawn in frames: flight_target(scene).o (flight/target.h).
Eigen::Vector3d scene_target(const Scene& scene);

struct MediaOptions {
  bool frames = true, movie = true;
  // Called after each frame is drawn with ("rendering", frames drawn, frames in all); none: nothing
  // is shown. The library prints nothing itself: the CLI passes its progress bar here.
  std::function<void(const char* what, int done, int total)> progress;
  std::string controller;  // The controller's name, shown in the overlay.
};
struct MediaResult {
  int frames_written = 0;
  bool movie_written = false;
  std::vector<std::string> warnings;  // ffmpeg missing or failing: the rest goes on.
  double wall_time_s = 0;
  int stop_signal = 0;  // A stop request ended rendering (the frames so far are kept).
  std::string stage;    // Where it stopped or failed: "rendering" or "encoding".
  std::string error;    // A frame could not be written (a full disk): the run fails.
};
// The most frames a run renders (10 minutes at 30 frames/s); more is refused as bad input.
constexpr double kMaxFrames = 18000;
// Largest number of grid lines drawn in each direction; the spacing grows to keep within it.
constexpr int kMaxGridLines = 100;
// Points of the flown path drawn at most (older points are thinned out evenly).
constexpr size_t kMaxPathPoints = 4000;

// Renders every recorded frame (as app/movie_view.h plans it) to DIR/frames (PNG, encoded on a worker thread)
// and, when ffmpeg is on PATH, streams them to DIR/movie.mp4 (written as movie.partial.mp4 and renamed when
// complete). Never throws for a write error or a stop: both are reported in the result.
MediaResult render_frames(const Scene& scene, const std::vector<FrameRecorder::Frame>& frames,
                          const std::string& dir, const MediaOptions& options);
// The grid spacing (m) for a ground grid of this half extent: 0.25 m while that draws at most
// kMaxGridLines lines in each direction, else the smallest 1, 2 or 5 times a power of ten that does.
double grid_spacing(double half_extent);

}  // namespace hummingbird
