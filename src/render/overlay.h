// The screen-space part of a frame, composited in software onto the finished RGB image at its own
// resolution: labels at projected points (rotor numbers, world-axes names) and the overlay panel
// (translucent, top left) with its text lines, gauges and legend. stb_easy_font's glyphs are
// axis-aligned rectangles on whole pixels at an integer scale, so they are exact without
// anti-aliasing, and nothing drawn for the panel ever leaves it (every fill is clipped to it).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "render/renderer.h"

namespace hummingbird {

// An RGB image (rows top to bottom) to draw on, with a clip rectangle.
class Canvas {
 public:
  Canvas(uint8_t* rgb, int width, int height) : rgb_(rgb), w_(width), h_(height), clip_(0, 0, width, height) {}
  // Fills the pixels whose centres lie in [x0, x1) x [y0, y1), blended with alpha, inside the clip.
  void fill(double x0, double y0, double x1, double y1, const Eigen::Vector3d& color, double alpha = 1);
  // stb_easy_font text with its top left at (x, y), scaled by a whole number.
  void text(const std::string& s, double x, double y, int scale, const Eigen::Vector3d& color);
  static double text_width(const std::string& s, int scale);
  // Clip to x, y, width, height (pixels); clip_all() restores the whole image.
  void clip(const Eigen::Vector4i& r) { clip_ = r; }
  void clip_all() { clip_ = Eigen::Vector4i(0, 0, w_, h_); }

 private:
  uint8_t* rgb_;
  int w_, h_;
  Eigen::Vector4i clip_;
};

struct Label {
  std::string text;
  Eigen::Vector2d at;  // Pixels: the label is centred here.
  Eigen::Vector3d color;
};
void draw_labels(Canvas& canvas, const std::vector<Label>& labels);

// Draws the panel of content (overlay lines, gauges, legend) and returns its rectangle (x, y, width,
// height; all zero when there is nothing to show).
Eigen::Vector4i draw_panel(Canvas& canvas, const FrameContent& content, int frame_width, int frame_height);

}  // namespace hummingbird
