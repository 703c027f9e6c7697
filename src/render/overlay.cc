// Rectangles blended into the RGB image; text through stb_easy_font's quads (each an axis-aligned
// rectangle); the panel laid out top to bottom: text lines, gauges, the legend row.
#include "render/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#define STB_EASY_FONT_IMPLEMENTATION
#include <stb_easy_font.h>

namespace hummingbird {
namespace {

constexpr int kTextScale = 2;                    // stb_easy_font units to pixels.
constexpr int kLineHeight = 12 * kTextScale;     // Pixels per text line.
constexpr int kGlyphHeight = 7 * kTextScale;     // Height of a capital letter.
constexpr int kPanelMargin = 8, kPanelPad = 8;   // Pixels around and inside the panel.
constexpr double kPanelMaxWidth = 0.5;           // Of the frame's width.
constexpr double kPanelAlpha = 0.8;              // The panel's white over the scene.
constexpr int kGaugeWidth = 140, kGaugeHeight = 14, kGaugeRow = kGaugeHeight + 8;
const Eigen::Vector3d kTextColor(0.12, 0.12, 0.16);
const Eigen::Vector3d kSaturatedColor(0.85, 0.05, 0.05);
const Eigen::Vector3d kTrackColor(0.85, 0.85, 0.85);

bool at_limit(const Gauge& g) { return g.value >= g.max * (1 - 1e-9) || g.value <= 0; }

std::string gauge_value(const Gauge& g) {
  char b[48];
  std::snprintf(b, sizeof b, "%.0f%s", g.value, at_limit(g) ? " SAT" : "");
  return b;
}

}  // namespace

void Canvas::fill(double x0, double y0, double x1, double y1, const Eigen::Vector3d& color, double alpha) {
  const int ix0 = std::max<int>(clip_(0), static_cast<int>(std::ceil(x0 - 0.5)));
  const int iy0 = std::max<int>(clip_(1), static_cast<int>(std::ceil(y0 - 0.5)));
  const int ix1 = std::min<int>(clip_(0) + clip_(2), static_cast<int>(std::ceil(x1 - 0.5)));
  const int iy1 = std::min<int>(clip_(1) + clip_(3), static_cast<int>(std::ceil(y1 - 0.5)));
  const int ixe = std::min(ix1, w_), iye = std::min(iy1, h_);
  const double c[3] = {color.x() * 255, color.y() * 255, color.z() * 255};
  for (int y = std::max(iy0, 0); y < iye; ++y) {
    uint8_t* row = rgb_ + static_cast<size_t>(y) * w_ * 3;
    for (int x = std::max(ix0, 0); x < ixe; ++x)
      for (int k = 0; k < 3; ++k)
        row[3 * x + k] = static_cast<uint8_t>(std::lround(row[3 * x + k] * (1 - alpha) + c[k] * alpha));
  }
}

double Canvas::text_width(const std::string& s, int scale) {
  return stb_easy_font_width(const_cast<char*>(s.c_str())) * scale;
}

void Canvas::text(const std::string& s, double x, double y, int scale, const Eigen::Vector3d& color) {
  static thread_local char buffer[99999];
  const int quads = stb_easy_font_print(0, 0, const_cast<char*>(s.c_str()), nullptr, buffer, sizeof buffer);
  // Whole pixels, so every glyph rectangle lands exactly on pixels.
  const double ox = std::round(x), oy = std::round(y);
  for (int q = 0; q < quads; ++q) {
    float v0[2], v2[2];
    std::memcpy(v0, buffer + (4 * q) * 16, sizeof v0);
    std::memcpy(v2, buffer + (4 * q + 2) * 16, sizeof v2);
    fill(ox + scale * std::min(v0[0], v2[0]), oy + scale * std::min(v0[1], v2[1]),
         ox + scale * std::max(v0[0], v2[0]), oy + scale * std::max(v0[1], v2[1]), color);
  }
}

void draw_labels(Canvas& canvas, const std::vector<Label>& labels) {
  for (const Label& l : labels) {
    if (!l.at.allFinite()) continue;
    const double w = Canvas::text_width(l.text, kTextScale), h = kGlyphHeight;
    const double x = std::round(l.at.x() - w / 2), y = std::round(l.at.y() - h / 2);
    canvas.fill(x - 3, y - 3, x + w + 3, y + h + 3, Eigen::Vector3d::Ones(), 0.7);
    canvas.text(l.text, x, y, kTextScale, l.color);
  }
}

namespace {

// The widest gauge label (the bars start after it), and the panel's text width: the widest line, gauge
// row or legend row.
double gauge_label_width(const FrameContent& content) {
  double label_w = 0;
  for (const Gauge& g : content.gauges) label_w = std::max(label_w, Canvas::text_width(g.label, kTextScale));
  return label_w;
}

double panel_text_width(const FrameContent& content) {
  double w = 0;
  for (const std::string& line : content.overlay) w = std::max(w, Canvas::text_width(line, kTextScale));
  if (!content.gauges.empty())
    w = std::max(
        w, gauge_label_width(content) + 8 + kGaugeWidth + 8 + Canvas::text_width("1000 SAT", kTextScale));
  double legend_w = 0;
  for (const auto& [name, c] : content.legend) legend_w += 22 + Canvas::text_width(name, kTextScale) + 14;
  return std::max(w, legend_w);
}

// One gauge row at (x, y): its label, the bar from 0 to max, and its value.
void draw_gauge(Canvas& canvas, const Gauge& g, double x, double y, double label_w) {
  canvas.text(g.label, x, y + 1, kTextScale, kTextColor);
  const double bx = std::round(x + label_w + 8);
  const double share = g.max > 0 ? std::clamp(g.value / g.max, 0.0, 1.0) : 0;
  canvas.fill(bx, y, bx + kGaugeWidth, y + kGaugeHeight, kTrackColor);
  canvas.fill(bx, y, bx + share * kGaugeWidth, y + kGaugeHeight, g.color);
  // The limits 0 and max as ticks; red, wider at the limit reached, and "SAT" while held at one.
  const bool held = at_limit(g);
  canvas.fill(bx - 2, y - 3, bx, y + kGaugeHeight + 3, held && share < 0.5 ? kSaturatedColor : kTextColor);
  canvas.fill(bx + kGaugeWidth, y - 3, bx + kGaugeWidth + 2, y + kGaugeHeight + 3,
              held && share >= 0.5 ? kSaturatedColor : kTextColor);
  if (held) {
    const double edge = share >= 0.5 ? bx + kGaugeWidth : bx;
    canvas.fill(edge - 3, y - 3, edge + 3, y + kGaugeHeight + 3, kSaturatedColor);
  }
  canvas.text(gauge_value(g), bx + kGaugeWidth + 8, y + 1, kTextScale, held ? kSaturatedColor : kTextColor);
}

}  // namespace

Eigen::Vector4i draw_panel(Canvas& canvas, const FrameContent& content, int frame_width, int frame_height) {
  if (content.overlay.empty() && content.gauges.empty() && content.legend.empty())
    return Eigen::Vector4i::Zero();
  const int x0 = kPanelMargin, y0 = kPanelMargin;
  const int pw = static_cast<int>(
      std::ceil(std::min(panel_text_width(content) + 2 * kPanelPad, kPanelMaxWidth * frame_width)));
  const double ph = 2 * kPanelPad + content.overlay.size() * kLineHeight +
                    (content.gauges.empty() ? 0 : 4 + content.gauges.size() * kGaugeRow) +
                    (content.legend.empty() ? 0 : 4 + kLineHeight);
  const int phi = static_cast<int>(std::ceil(std::min(ph, double(frame_height - 2 * kPanelMargin))));
  const Eigen::Vector4i panel(x0, y0, pw, phi);
  canvas.clip(panel);
  canvas.fill(x0, y0, x0 + pw, y0 + phi, Eigen::Vector3d::Ones(), kPanelAlpha);
  const double x = x0 + kPanelPad;
  double y = y0 + kPanelPad;
  for (const std::string& line : content.overlay) {
    canvas.text(line, x, y, kTextScale, kTextColor);
    y += kLineHeight;
  }
  if (!content.gauges.empty()) y += 4;
  const double label_w = gauge_label_width(content);
  for (const Gauge& g : content.gauges) {
    draw_gauge(canvas, g, x, y, label_w);
    y += kGaugeRow;
  }
  if (!content.legend.empty()) {
    y += 4;
    double lx = x;
    for (const auto& [name, c] : content.legend) {
      canvas.fill(lx, y + 1, lx + 16, y + 15, c);
      canvas.text(name, lx + 22, y + 2, kTextScale, kTextColor);
      lx += 22 + Canvas::text_width(name, kTextScale) + 14;
    }
  }
  canvas.clip_all();
  return panel;
}

}  // namespace hummingbird
