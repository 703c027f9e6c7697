// Offscreen rendering with OSMesa (Mesa's software rasterizer, llvmpipe): no display, no GPU, so it
// works in CI. Draws Primitives (whatever the model carries), the ground grid of the z-down frame 0,
// the hover target, the path flown so far and a text overlay, with lighting and depth.
// The camera's up is -z, so "up" in frame 0 looks up on screen.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/primitive.h"

namespace hummingbird {

struct Camera {
  Eigen::Vector3d eye{-2, -2, -2};  // Frame 0 (m).
  Eigen::Vector3d target{0, 0, 0};  // Frame 0 (m).
  Eigen::Vector3d up{0, 0, -1};     // Frame 0 is z down.
  double fov_y_deg = 40;
};

struct Grid {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // On the plane z = center.z().
  double half_extent = 2;                            // m.
  double spacing = 0.25;                             // m.
};

struct FrameContent {
  std::vector<Primitive> primitives;      // The model's decorations in frame 0.
  std::vector<Eigen::Vector3d> path;      // Positions flown so far.
  std::optional<Eigen::Vector3d> target;  // The hover target, drawn as a small marker.
  std::vector<std::string> overlay;       // Text lines, top left.
};

// Draws frames offscreen. The OSMesa implementation lives in a separately loaded module
// (hummingbird_render.so, src/render/renderer.cc): linking OSMesa pulls LLVM into a process (about
// 95 ms at start-up), so only a process that draws loads it, through load_renderer(). The camera
// maths (view, projection, project()) is here, free of GL, so both sides use the same matrices.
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
  // Pixel coordinates (x right, y down, origin top left) of a point in frame 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p_in0) const;

  int width() const { return width_; }
  int height() const { return height_; }

 protected:
  Renderer(int width, int height);
  int width_, height_;
  Grid grid_;
  Eigen::Matrix4d view_ = Eigen::Matrix4d::Identity(), projection_ = Eigen::Matrix4d::Identity();
};

// Loads the rendering module (once per process) and makes a width x height renderer. The module is
// looked for beside the executable, one folder up (tests), and in the install prefix's
// lib/hummingbird. Throws std::runtime_error naming every place tried and why, or when OSMesa
// cannot make a context.
std::unique_ptr<Renderer> load_renderer(int width, int height);
// Whether a process has loaded the rendering module (tests: commands that draw nothing must not).
bool renderer_loaded();

// A camera that frames every point given (the whole flight plus the vehicle's size) from above and
// to the side, looking at their centre.
Camera frame_points(const std::vector<Eigen::Vector3d>& points, double margin, double aspect);

}  // namespace hummingbird
