// Frame rendering runs on the calling thread while a worker thread encodes PNGs and a pipe feeds
// ffmpeg, so the two cores of a small machine are both busy. Plots are a gnuplot script on a pipe.
#include "app/media.h"

#include <png.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "app/child_process.h"
#include "app/movie_view.h"
#include "app/outputs.h"
#include "flight/stop.h"
#include "flight/target.h"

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

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  return false;
}

namespace {
// libpng reports errors through this instead of printing them: the caller names the file.
extern "C" void png_quiet_error(png_structp png, png_const_charp) { png_longjmp(png, 1); }
extern "C" void png_quiet_warning(png_structp, png_const_charp) {}

// The statvfs view of why a write may have failed: "No space left on device" when the disk is full.
std::string disk_full_cause(const std::string& path) {
  struct statvfs v;
  const std::string dir = fs::path(path).parent_path().string();
  if (::statvfs(dir.empty() ? "." : dir.c_str(), &v) == 0 && v.f_bavail * v.f_frsize < 64 * 1024)
    return std::strerror(ENOSPC);
  return "";
}
}  // namespace

void write_png(const std::string& path, const std::vector<uint8_t>& rgb, int width, int height) {
  FILE* f = std::fopen(path.c_str(), "wbe");
  if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_quiet_error, png_quiet_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  auto fail = [&](int err) {
    std::fclose(f);
    std::remove(path.c_str());  // No half-written frame is left behind.
    const std::string full = disk_full_cause(path);
    throw std::runtime_error("cannot write '" + path + "': " +
                             (err             ? std::strerror(err)
                              : !full.empty() ? full
                                              : "libpng failed"));
  };
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    const int err = errno;
    png_destroy_write_struct(&png, &info);
    fail(err);
  }
  errno = 0;
  png_init_io(png, f);
  png_set_compression_level(png, 1);  // Speed over size: frames are intermediate output.
  // No filter: for these flat-coloured frames both the fastest and the smallest (frame 15 of the
  // hover flight: 8.2 ms and 74 KB, against 11.4 ms and 78 KB with the Sub filter).
  png_set_filter(png, 0, PNG_FILTER_NONE);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<size_t>(y) * width * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  errno = 0;
  const bool flushed = std::fflush(f) == 0 && !std::ferror(f);
  const int err = errno;
  if (!flushed) fail(err);
  if (std::fclose(f) != 0) {
    const int e = errno;
    std::remove(path.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(e));
  }
}

bool png_complete(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  char head[8], tail[12];
  if (!in.read(head, 8) || std::memcmp(head, kSignature, 8) != 0) return false;
  in.seekg(-12, std::ios::end);
  // The last chunk is IEND: length 0, type "IEND", its CRC.
  return in.read(tail, 12) && std::memcmp(tail, "\0\0\0\0IEND", 8) == 0;
}

bool pdf_complete(const std::string& path) {
  // A PDF starts with "%PDF-" and its trailer ends with "%%EOF" (and maybe an end of line): a file
  // cut short by a full disk has no trailer.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  if (size < 16) return false;
  char head[5], tail[8];
  in.seekg(0);
  if (!in.read(head, 5) || std::memcmp(head, "%PDF-", 5) != 0) return false;
  in.seekg(size - 8);
  if (!in.read(tail, 8)) return false;
  const std::string t(tail, 8);
  return t.find("%%EOF") != std::string::npos;
}

bool picture_complete(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".pdf" ? pdf_complete(path) : png_complete(path);
}

bool mp4_complete(const std::string& path) {
  // Top-level boxes (32-bit big-endian size, 4-character type) must tile the file exactly, and one
  // of them is the movie header 'moov' (written last by ffmpeg, so a cut file has none).
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  std::streamoff at = 0;
  bool moov = false;
  for (int boxes = 0; at < size && boxes < 10000; ++boxes) {
    unsigned char h[16];
    in.seekg(at);
    if (!in.read(reinterpret_cast<char*>(h), 8)) return false;
    uint64_t box = (uint64_t(h[0]) << 24) | (uint64_t(h[1]) << 16) | (uint64_t(h[2]) << 8) | h[3];
    if (box == 1) {  // A 64-bit size follows the type.
      if (!in.read(reinterpret_cast<char*>(h + 8), 8)) return false;
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    } else if (box == 0) {
      box = static_cast<uint64_t>(size - at);  // To the end of the file.
    }
    if (box < 8 || box > static_cast<uint64_t>(size - at)) return false;
    if (std::memcmp(h + 4, "moov", 4) == 0) moov = true;
    at += static_cast<std::streamoff>(box);
  }
  return moov && at == size;
}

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

void progress_bar(const char* what, int done, int total) {
  const int width = 40, filled = total ? width * done / total : width;
  std::fprintf(stderr, "\r%s [%.*s%*s] %d/%d", what, filled, "########################################",
               width - filled, "", done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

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

MediaResult render_frames(const Scene& scene, const std::vector<FrameRecorder::Frame>& frames,
                          const std::string& dir, const MediaOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MediaResult result;
  const int W = scene.output.width, H = scene.output.height;
  // The module first: a run whose module is refused makes no frames/ and starts no ffmpeg.
  const std::unique_ptr<Renderer> renderer_ptr = load_renderer(W, H);
  const std::string frames_dir = dir + "/frames";
  std::error_code ec;
  if (options.frames && (!fs::create_directories(frames_dir, ec) && ec)) {
    result.error = "cannot create '" + frames_dir + "': " + ec.message();
    result.stage = "rendering";
    return result;
  }

  // ffmpeg gets argv directly (no shell) and runs in dir, so the output name is a plain relative
  // one that it cannot take for an option. It writes movie.partial.mp4, renamed when complete.
  const char* kPartialMovie = "movie.partial.mp4";
  std::unique_ptr<ChildProcess> ffmpeg;
  auto ffmpeg_failed = [&](const std::string& what) {
    std::string msg = "ffmpeg " + what;
    if (ffmpeg) {
      ffmpeg->finish();
      msg += " (" + ffmpeg->how_it_ended() + ")";
      if (!ffmpeg->output().empty()) msg += ": " + ffmpeg->output();
      ffmpeg.reset();
    }
    // ffmpeg failing on a full disk (it says so only in its own words) is a write failure of the
    // run, like a frame that cannot be written; anything else is ffmpeg's (a warning). Checked
    // before the partial movie is removed, which frees the space.
    const std::string full = disk_full_cause(dir + "/movie.mp4");
    fs::remove(fs::path(dir) / kPartialMovie, ec);
    if (!full.empty()) {
      result.error = "cannot write '" + dir + "/movie.mp4': " + full;
      result.stage = "encoding";
    } else {
      result.warnings.push_back(msg + "; no movie.mp4 (the rest of the run goes on)");
    }
  };
  if (options.movie) {
    if (on_path("ffmpeg")) {
      char fps[32];
      std::snprintf(fps, sizeof fps, "%.17g", scene.output.fps);
      try {
        ffmpeg = std::make_unique<ChildProcess>(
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
        result.warnings.push_back(std::string("could not start ffmpeg: ") + e.what() +
                                  "; no movie.mp4 (the frames are there)");
      }
    } else {
      result.warnings.push_back("ffmpeg is not on PATH; no movie.mp4 (the frames are there)");
    }
  }

  Renderer& renderer = *renderer_ptr;
  const Eigen::Vector3d target = scene_target(scene);
  const MovieView view = plan_movie(scene, frames, target);
  renderer.set_grid(view.grid);

  std::unique_ptr<PngWriter> png;
  if (options.frames) png = std::make_unique<PngWriter>(W, H);
  std::vector<uint8_t> rgb;
  char name[64];
  for (size_t k = 0; k < frames.size(); ++k) {
    if (const int sig = stop_signal()) {
      result.stop_signal = sig;
      result.stage = "rendering";
      break;
    }
    const FrameContent content = frame_content(scene, options.controller, view, frames, k, target);
    renderer.set_camera(view.cameras[k]);
    renderer.draw(content);
    renderer.read_rgb(rgb);
    if (ffmpeg) {
      const ChildProcess::Result w = ffmpeg->write(rgb.data(), rgb.size());
      if (w == ChildProcess::Result::kStopped) {
        result.stop_signal = stop_signal();
        result.stage = "encoding";
        break;
      }
      if (w == ChildProcess::Result::kFailed) {
        ffmpeg_failed("stopped reading frames");
        if (!result.error.empty()) break;
      }
    }
    if (png) {
      std::snprintf(name, sizeof name, "/frame_%05zu.png", k);
      if (!png->push(frames_dir + name, rgb)) break;
    }
    if (options.progress) progress_bar("rendering", static_cast<int>(k + 1), static_cast<int>(frames.size()));
  }
  if (png) {
    const std::string png_error = png->finish();
    result.frames_written = png->written();
    if (result.error.empty() && !png_error.empty()) {
      result.error = png_error;
      result.stage = "rendering";
    }
  }
  if (ffmpeg) {
    if (result.stop_signal || !result.error.empty()) {
      ffmpeg.reset();  // Ends it and waits for it.
      fs::remove(fs::path(dir) / kPartialMovie, ec);
    } else {
      const ChildProcess::Result done = ffmpeg->finish();
      if (done == ChildProcess::Result::kStopped) {
        result.stop_signal = stop_signal();
        result.stage = "encoding";
        fs::remove(fs::path(dir) / kPartialMovie, ec);
      } else if (done == ChildProcess::Result::kFailed) {
        ffmpeg_failed("failed");
      } else if (!mp4_complete(dir + "/" + kPartialMovie)) {
        // ffmpeg said it finished, yet the file is cut short: a full disk is a write failure of the
        // run; anything else is ffmpeg's (a warning).
        const std::string full = disk_full_cause(dir + "/movie.mp4");
        fs::remove(fs::path(dir) / kPartialMovie, ec);
        if (!full.empty()) {
          result.error = "cannot write '" + dir + "/movie.mp4': " + full;
          result.stage = "encoding";
        } else {
          result.warnings.push_back("ffmpeg wrote an incomplete movie (no 'moov' box); no movie.mp4");
        }
      } else {
        fs::rename(fs::path(dir) / kPartialMovie, fs::path(dir) / "movie.mp4", ec);
        result.movie_written = !ec;
        if (ec) result.warnings.push_back("cannot rename the movie into place: " + ec.message());
      }
    }
  }
  if (!options.frames) fs::remove_all(frames_dir, ec);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PlotResult run_gnuplot(const std::string& dir, const std::string& body, const std::string& what,
                       const std::vector<std::string>& files) {
  PlotResult r;
  if (!on_path("gnuplot")) {
    r.warnings.push_back("gnuplot is not on PATH; no " + what);
    return r;
  }
  std::error_code ec;
  fs::create_directories(dir + "/plots", ec);
  const std::string script =
      "set terminal pngcairo size 1000,600 enhanced font 'sans,11'\n"
      "set datafile separator ','\nset key outside right top\nset grid\nset xlabel 'time t (s)'\n" +
      body;
  try {
    ChildProcess gp({"gnuplot"}, dir);
    ChildProcess::Result res = gp.write(script.data(), script.size());
    if (res == ChildProcess::Result::kOk) res = gp.finish();
    if (res == ChildProcess::Result::kStopped) {
      r.stop_signal = stop_signal();
    } else if (res == ChildProcess::Result::kFailed) {
      gp.finish();
      r.warnings.push_back("gnuplot failed (" + gp.how_it_ended() + ")" +
                           (gp.output().empty() ? "" : ": " + gp.output()) + "; the " + what +
                           " may be incomplete");
    }
  } catch (const std::exception& e) {
    r.warnings.push_back(std::string("could not start gnuplot: ") + e.what() + "; no " + what);
    return r;
  }
  // gnuplot does not report a failed write: check every picture is whole.
  if (r.stop_signal || !r.warnings.empty()) return r;
  for (const std::string& f : files) {
    const std::string path = dir + "/" + f;
    if (picture_complete(path)) continue;
    const std::string full = disk_full_cause(path);
    std::remove(path.c_str());  // Every cut picture goes; the first one names the failure.
    if (!full.empty()) {
      if (r.error.empty()) r.error = "cannot write '" + path + "': " + full;
    } else {
      r.warnings.push_back("gnuplot left '" + path + "' incomplete; removed it");
    }
  }
  return r;
}

PlotResult write_compare_plot(const std::string& dir, double tolerance) {
  // compare.csv: t, 12 simulated and 12 reference state columns, then the four errors.
  constexpr int kFirstErrorColumn = 1 + 2 * 12 + 1;
  std::ostringstream gp;
  gp << "set logscale y\nset format y '10^{%L}'\nset ylabel 'error (m, rad, m/s, rad/s)'\n"
     << "set title 'Simbody against the hand-derived Euler-angle ODEs'\n"
     << "f(x) = x > 0 ? x : 1/0\n";
  std::ostringstream plot;
  plot << "plot ";
  const char* names[] = {"|{/Symbol D}o| (m)", "attitude angle (rad)", "|{/Symbol D}v| (m/s)",
                         "|{/Symbol D}w| (rad/s)"};
  for (int k = 0; k < 4; ++k)
    plot << (k ? ", " : "") << "'compare.csv' using 1:(f($" << kFirstErrorColumn + k
         << ")) skip 1 with lines lw 2 title '" << names[k] << "'";
  plot << ", " << tolerance << " with lines dt 2 lc 'black' title 'tolerance'\n";
  // The same plot as PNG and as PDF.
  gp << "set output 'plots/compare_errors.png'\n"
     << plot.str() << "set terminal pdfcairo size 10in,6in enhanced font 'sans,11'\n"
     << "set output 'plots/compare_errors.pdf'\n"
     << plot.str() << "unset output\n";
  return run_gnuplot(dir, gp.str(), "error plot", {"plots/compare_errors.png", "plots/compare_errors.pdf"});
}

}  // namespace hummingbird
