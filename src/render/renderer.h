// Offscreen rendering with OSMesa (Mesa's software rasterizer, llvmpipe): no display, no GPU, so it
// works in CI. Draws Primitives (whatever the model carries; text primitives become screen labels),
// the ground grid of the z-down frame 0 with a world-axes triad at its origin, the vehicle's shadow
// on the ground, the target, a moving reference's path to come, the path flown so far and an overlay panel (text, gauges, a
// colour legend), lit by a key light and ambient, supersampled 2 x 2 for anti-aliasing.
// The camera's up is -z, so "up" in frame 0 looks up on screen.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/primitive.h"
#include "render/camera.h"

namespace hummingbird {

struct Grid {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // On the plane z = center.z().
  double half_extent = 2;                            // m.
  double spacing = 0.25;                             // m.
  double axes_length = 0.3;  // m: the world-axes triad at the origin of frame 0 (0: none).
};

// One bar of the overlay: value against [0, max], with marks at both limits; at a limit it is
// drawn as saturated.
struct Gauge {
  std::string label;
  double value = 0, max = 1;
  Eigen::Vector3d color{0.5, 0.5, 0.5};
};

struct FrameContent {
  std::vector<Primitive> primitives;      // The model's decorations in frame 0.
  std::vector<Eigen::Vector3d> path;      // Positions flown so far.
  std::optional<Eigen::Vector3d> target;  // The target (the desired point at t), a small marker.
  std::vector<Eigen::Vector3d> reference_ahead;  // A moving reference's path to come, dashed.
  std::vector<std::string> overlay;       // Text lines, top left, on a translucent panel.
  std::vector<Gauge> gauges;              // Bars on the panel, below the text.
  std::vector<std::pair<std::string, Eigen::Vector3d>> legend;  // Colour swatches on the panel.
  bool antialias = true;  // Supersample 2 x 2 and filter down; off: one sample per pixel.
  bool shadow = true;     // The solids' shadow on the ground plane.
};

// Draws frames offscreen. The OSMesa implementation lives in a separately loaded module
// (hummingbird_render.so, src/render/renderer.cc): linking OSMesa pulls LLVM into a process (about
// 95 ms at start-up), so only a process that draws loads it, through load_renderer(). The camera
// maths (render/camera.h) is free of GL, so both sides use the same matrices.
class Renderer {
 public:
  virtual ~Renderer() = default;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  void set_camera(const Camera& camera);
  void set_grid(const Grid& grid) { grid_ = grid; }
  virtual void draw(const FrameContent& content) = 0;
  // The last frame as RGB, rows top to bottom (GL's are bottom-up).
  virtual void read_rgb(std::vector<uint8_t>& out) const = 0;
  // The overlay panel of the last frame drawn (pixels: x, y of its top left corner, width, height);
  // everything on it is clipped to it. All zero when there was no overlay.
  Eigen::Vector4i overlay_panel() const { return panel_; }
  // Pixel coordinates (x right, y down, origin top left) of a point in frame 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_in0) const;

  int width() const { return width_; }
  int height() const { return height_; }

 protected:
  Renderer(int width, int height);
  int width_, height_;
  Grid grid_;
  Camera camera_;
  Eigen::Vector4i panel_ = Eigen::Vector4i::Zero();
};

// Loads the rendering module (once per process) and makes a width x height renderer. The module is
// looked for at render_module_paths() only, and each file is checked before dlopen() (a regular
// file, an ELF shared object for this CPU that is not cut short, its version string read from the
// file equal to this program's), so a foreign file never runs code here. Throws std::runtime_error
// naming every place tried and why, or when OSMesa cannot make a context.
std::unique_ptr<Renderer> load_renderer(int width, int height);
// Where a program in `program_dir` looks for hummingbird_render.so: a program of the build tree
// (build/, build/tests, ...) in the build folder only; any other (an installed one, wherever its
// prefix now is) in <program_dir>/../lib/hummingbird, then the configured prefix's lib/hummingbird.
std::vector<std::string> render_module_paths(const std::string& program_dir);
// Whether a process has loaded the rendering module (tests: commands that draw nothing must not).
bool renderer_loaded();

}  // namespace hummingbird
