// Frame rendering runs on the calling thread while a worker thread encodes PNGs and a pipe feeds
// ffmpeg, so the two cores of a small machine are both busy.
#include "render/media.h"

#include <pthread.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

#include "flight/stop.h"
#include "flight/target.h"
#include "output/picture_files.h"
#include "platform/child_process.h"
#include "render/movie_view.h"

namespace hummingbird {
namespace fs = std::filesystem;

// PNG frames waiting for the encoder at most; rendering waits beyond this (bounded memory).
constexpr size_t kMaxQueuedFrames = 8;

std::vector<double> FrameRecorder::frame_times(double duration, double fps) {
  std::vector<double> t;
  const long n = static_cast<long>(std::floor(duration * fps + 1e-9));
  for (long k = 0; k <= n; ++k) t.push_back(k / fps);
  return t;
}

void FrameRecorder::on_observe(double t, const State12& x, const Eigen::Vector4d& sigma,
                               const std::vector<Primitive>& decorations) {
  frames_.push_back({t, x, sigma, decorations});
}

Eigen::Vector3d scene_target(const Scene& scene) { return flight_target(scene).o; }

namespace {

// One worker that writes queued frames as PNG files, in order. Its thread does not take SIGINT,
// SIGTERM or SIGHUP (they go to the thread that polls for them). The first write error is kept; frames after
// it are dropped.
class PngWriter {
 public:
  PngWriter(int width, int height) : width_(width), height_(height) {
    sigset_t block, old;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigaddset(&block, SIGTERM);
    sigaddset(&block, SIGHUP);
    pthread_sigmask(SIG_BLOCK, &block, &old);
    thread_ = std::thread([this] { run(); });
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
  }
  ~PngWriter() { finish(); }
  // False once a write has failed (error() says why).
  bool push(std::string path, std::vector<uint8_t> rgb) {
    std::unique_lock<std::mutex> lock(mutex_);
    space_.wait(lock, [&] { return queue_.size() < kMaxQueuedFrames || !error_.empty(); });
    if (!error_.empty()) return false;
    queue_.emplace_back(std::move(path), std::move(rgb));
    ready_.notify_one();
    return true;
  }
  // Waits for every queued frame; returns the first error, or "".
  std::string finish() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
      ready_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
    return error_;
  }
  int written() const { return written_; }

 private:
  void run() {
    for (;;) {
      std::pair<std::string, std::vector<uint8_t>> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [&] { return done_ || !queue_.empty(); });
        if (queue_.empty()) return;
        job = std::move(queue_.front());
        queue_.pop_front();
        space_.notify_one();
      }
      std::string failed;
      try {
        write_png(job.first, job.second, width_, height_);
      } catch (const std::exception& e) {
        failed = e.what();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      if (failed.empty()) {
        ++written_;
      } else if (error_.empty()) {
        error_ = failed;
        queue_.clear();
        space_.notify_all();
      }
    }
  }
  int width_, height_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  std::deque<std::pair<std::string, std::vector<uint8_t>>> queue_;
  bool done_ = false;
  std::string error_;
  int written_ = 0;
  std::thread thread_;
};

}  // namespace

double grid_spacing(double half_extent) {
  const double wanted = 2 * half_extent / kMaxGridLines;
  if (wanted <= 0.25) return 0.25;  // The homework's flights: a quarter-metre grid.
  double decade = std::pow(10.0, std::floor(std::log10(wanted)));
  for (;;) {
    for (double m : {1.0, 2.0, 5.0})
      if (m * decade >= wanted * (1 - 1e-12)) return m * decade;
    decade *= 10;
  }
}

namespace {

// ffmpeg writes this in DIR, renamed to movie.mp4 when complete.
constexpr const char* kPartialMovie = "movie.partial.mp4";

// No movie.mp4: the partial one removed; a full disk (checked before the removal frees the space) is
// a write failure of the run, like a frame that cannot be written; anything else is ffmpeg's, the
// warning given.
void no_movie(const std::string& dir, const std::string& warning, MediaResult* result) {
  std::error_code ec;
  const std::string full = disk_full_cause(dir + "/movie.mp4");
  fs::remove(fs::path(dir) / kPartialMovie, ec);
  if (!full.empty()) {
    result->error = "cannot write '" + dir + "/movie.mp4': " + full;
    result->stage = "encoding";
  } else {
    result->warnings.push_back(warning);
  }
}

// ffmpeg stopped working (what: how): it is ended and waited for, and no_movie says why.
void ffmpeg_failed(std::unique_ptr<ChildProcess>& ffmpeg, const std::string& what, const std::string& dir,
                   MediaResult* result) {
  std::string msg = "ffmpeg " + what;
  if (ffmpeg) {
    ffmpeg->finish();
    msg += " (" + ffmpeg->how_it_ended() + ")";
    if (!ffmpeg->output().empty()) msg += ": " + ffmpeg->output();
    ffmpeg.reset();
  }
  no_movie(dir, msg + "; no movie.mp4 (the rest of the run goes on)", result);
}

// ffmpeg, reading raw RGB frames on its standard input; none (and a warning) when it is not on PATH
// or cannot start. It gets argv directly (no shell) and runs in dir, so the output name is a plain
// relative one that it cannot take for an option.
std::unique_ptr<ChildProcess> start_ffmpeg(const Scene& scene, const std::string& dir, MediaResult* result) {
  if (!on_path("ffmpeg")) {
    result->warnings.push_back("ffmpeg is not on PATH; no movie.mp4 (the frames are there)");
    return nullptr;
  }
  const int W = scene.output.width, H = scene.output.height;
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.17g", scene.output.fps);
  try {
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{
            "ffmpeg",   "-nostdin", "-hide_banner", "-loglevel",
            "error",    "-y",       "-f",           "rawvideo",
            "-pix_fmt", "rgb24",    "-s",           std::to_string(W) + "x" + std::to_string(H),
            "-r",       fps,        "-i",           "pipe:0",
            "-c:v",     "libx264",  "-preset",      "veryfast",
            "-crf",     "20",       "-pix_fmt",     "yuv420p",
            "-f",       "mp4",      kPartialMovie},
        dir);
  } catch (const std::exception& e) {
    result->warnings.push_back(std::string("could not start ffmpeg: ") + e.what() +
                               "; no movie.mp4 (the frames are there)");
    return nullptr;
  }
}

// Where each drawn frame goes: ffmpeg's pipe, the PNG writer (either may be absent).
struct FrameSinks {
  std::unique_ptr<ChildProcess> ffmpeg;
  std::unique_ptr<PngWriter> png;
  std::string frames_dir;
};

// Draws every frame and hands it to the sinks, until the last, a stop request or a write failure.
void draw_frames(const Scene& scene, const std::vector<FrameRecorder::Frame>& frames, const std::string& dir,
                 const MediaOptions& options, Renderer& renderer, FrameSinks& sinks, MediaResult* result) {
  const Eigen::Vector3d target = scene_target(scene);
  const MovieView view = plan_movie(scene, frames, target);
  renderer.set_grid(view.grid);
  std::vector<uint8_t> rgb;
  char name[64];
  for (size_t k = 0; k < frames.size(); ++k) {
    if (const int sig = stop_signal()) {
      result->stop_signal = sig;
      result->stage = "rendering";
      break;
    }
    const FrameContent content = frame_content(scene, options.controller, view, frames, k, target);
    renderer.set_camera(view.cameras[k]);
    renderer.draw(content);
    renderer.read_rgb(rgb);
    if (sinks.ffmpeg) {
      const ChildProcess::Result w = sinks.ffmpeg->write(rgb.data(), rgb.size());
      if (w == ChildProcess::Result::kStopped) {
        result->stop_signal = stop_signal();
        result->stage = "encoding";
        break;
      }
      if (w == ChildProcess::Result::kFailed) {
        ffmpeg_failed(sinks.ffmpeg, "stopped reading frames", dir, result);
        if (!result->error.empty()) break;
      }
    }
    if (sinks.png) {
      std::snprintf(name, sizeof name, "/frame_%05zu.png", k);
      if (!sinks.png->push(sinks.frames_dir + name, rgb)) break;
    }
    if (options.progress)
      options.progress("rendering", static_cast<int>(k + 1), static_cast<int>(frames.size()));
  }
}

// After the last frame: ffmpeg finishes the movie, which is renamed into place when it is complete;
// after a stop or a failure it is ended and its partial movie removed.
void finish_movie(std::unique_ptr<ChildProcess>& ffmpeg, const std::string& dir, MediaResult* result) {
  std::error_code ec;
  if (result->stop_signal || !result->error.empty()) {
    ffmpeg.reset();  // Ends it and waits for it.
    fs::remove(fs::path(dir) / kPartialMovie, ec);
    return;
  }
  const ChildProcess::Result done = ffmpeg->finish();
  if (done == ChildProcess::Result::kStopped) {
    result->stop_signal = stop_signal();
    result->stage = "encoding";
    fs::remove(fs::path(dir) / kPartialMovie, ec);
  } else if (done == ChildProcess::Result::kFailed) {
    ffmpeg_failed(ffmpeg, "failed", dir, result);
  } else if (!mp4_complete(dir + "/" + kPartialMovie)) {
    // ffmpeg said it finished, yet the file is cut short.
    no_movie(dir, "ffmpeg wrote an incomplete movie (no 'moov' box); no movie.mp4", result);
  } else {
    fs::rename(fs::path(dir) / kPartialMovie, fs::path(dir) / "movie.mp4", ec);
    result->movie_written = !ec;
    if (ec) result->warnings.push_back("cannot rename the movie into place: " + ec.message());
  }
}

}  // namespace

MediaResult render_frames(const Scene& scene, const std::vector<FrameRecorder::Frame>& frames,
                          const std::string& dir, const MediaOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MediaResult result;
  // The module first: a run whose module is refused makes no frames/ and starts no ffmpeg.
  const std::unique_ptr<Renderer> renderer = load_renderer(scene.output.width, scene.output.height);
  FrameSinks sinks;
  sinks.frames_dir = dir + "/frames";
  std::error_code ec;
  if (options.frames && (!fs::create_directories(sinks.frames_dir, ec) && ec)) {
    result.error = "cannot create '" + sinks.frames_dir + "': " + ec.message();
    result.stage = "rendering";
    return result;
  }
  if (options.movie) sinks.ffmpeg = start_ffmpeg(scene, dir, &result);
  if (options.frames) sinks.png = std::make_unique<PngWriter>(scene.output.width, scene.output.height);
  draw_frames(scene, frames, dir, options, *renderer, sinks, &result);
  if (sinks.png) {
    const std::string png_error = sinks.png->finish();
    result.frames_written = sinks.png->written();
    if (result.error.empty() && !png_error.empty()) {
      result.error = png_error;
      result.stage = "rendering";
    }
  }
  if (sinks.ffmpeg) finish_movie(sinks.ffmpeg, dir, &result);
  if (!options.frames) fs::remove_all(sinks.frames_dir, ec);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace hummingbird
