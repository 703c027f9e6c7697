// The homework's movie and plots: frames rendered offscreen at t = k / fps from the Simbody run,
// DIR/frames/frame_00000.png..., DIR/movie.mp4 (H.264, yuv420p, by ffmpeg when on PATH) and the six
// plots of problem 4 drawn by gnuplot from state.csv. Missing ffmpeg or gnuplot: a warning, the rest
// goes on.
#pragma once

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
  bool progress = false;   // A progress bar on stderr.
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

// Renders every recorded frame (as app/movie_view.h plans it) to DIR/frames (PNG, encoded on a worker thread) and, when ffmpeg is
// on PATH, streams them to DIR/movie.mp4 (written as movie.partial.mp4 and renamed when complete).
// Never throws for a write error or a stop: both are reported in the result.
MediaResult render_frames(const Scene& scene, const std::vector<FrameRecorder::Frame>& frames,
                          const std::string& dir, const MediaOptions& options);

struct PlotResult {
  std::vector<std::string> warnings;
  int stop_signal = 0;  // A stop request ended gnuplot.
  std::string error;    // A picture could not be written (a full disk): the run fails.
};
// Runs gnuplot in DIR with the look every plot shares (pngcairo 1000x600, sans 11, key outside right,
// grid, x label 'time t (s)'; body may set others), then body. The script must name files only
// relative to DIR ('state.csv', 'plots/position.png'), so no user path ever reaches gnuplot's
// parser; DIR/plots is created. what names the output in the warnings (gnuplot missing or failing:
// the rest goes on). Every file of files must be a whole PNG (or PDF, by its extension) afterwards:
// a cut one is removed, and is an error when the disk is full, else a warning.
PlotResult run_gnuplot(const std::string& dir, const std::string& body, const std::string& what,
                       const std::vector<std::string>& files);
// The comparator's four errors on a log scale from DIR/compare.csv into DIR/plots/compare_errors.png.
PlotResult write_compare_plot(const std::string& dir, double tolerance);
// The grid spacing (m) for a ground grid of this half extent: 0.25 m while that draws at most
// kMaxGridLines lines in each direction, else the smallest 1, 2 or 5 times a power of ten that does.
double grid_spacing(double half_extent);

// Whether an executable of this name is on PATH.
bool on_path(const std::string& program);
// Whether a PNG file is whole (signature and a final IEND chunk), and whether an MP4 file is (its
// top-level boxes tile it and one is 'moov'): gnuplot and ffmpeg do not always report a failed write.
bool png_complete(const std::string& path);
// Whether a PDF is whole: "%PDF-" first and "%%EOF" in its last bytes.
bool pdf_complete(const std::string& path);
// png_complete or pdf_complete, by the file's extension.
bool picture_complete(const std::string& path);
bool mp4_complete(const std::string& path);
// Writes RGB pixels (rows top to bottom) as a PNG, fast compression; a failed write leaves no file.
// Throws std::runtime_error naming the file and the cause.
void write_png(const std::string& path, const std::vector<uint8_t>& rgb, int width, int height);

}  // namespace hummingbird
