// The one-axis figure and the random samples' scatter (sweep_sets.h). The one-axis figure is a stack
// of panels at fixed screen margins, so every panel's x axis lies at the same place: a strip per set
// with its flights' verdicts (one row per verdict, counted in the row's label), then one panel of the
// successes' settle time (or tracking RMS), a curve per set.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "figures/plots.h"
#include "figures/sweep_axes.h"
#include "figures/sweep_sets.h"

namespace hummingbird {
namespace {

// The page in pixels: a title band, a strip per set, the measure panel, the x axis' band; the plot
// areas span kLeft..kRight, the legends sit right of them.
constexpr int kWidth = 1200, kTitleBand = 80, kStrip = 200, kMeasure = 320, kAxisBand = 70;
constexpr int kLeft = 190, kRight = 740, kGap = 12;
// One colour per set (Okabe and Ito's, colour-blind safe); the first set alone is drawn red.
const char* const kSetColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
                                   "#F0E442"};

std::string at(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.5f", v);
  return b;
}

// The plot area from y0 to y1 pixels above the page's bottom.
std::string margins(int height, double y0, double y1) {
  return "set lmargin at screen " + at(double(kLeft) / kWidth) + "\nset rmargin at screen " +
         at(double(kRight) / kWidth) + "\nset bmargin at screen " + at(y0 / height) + "\nset tmargin at screen " +
         at(y1 / height) + "\n";
}

std::string set_colour(const std::vector<const SweepSet*>& sets, size_t k) {
  return sets.size() == 1 ? "#d62728" : kSetColours[k % std::size(kSetColours)];
}

// The x range of every set (a grid axis: half a cell beyond the ends; random: 2 %).
std::string x_range(const std::vector<const SweepSet*>& sets) {
  double lo = INFINITY, hi = -INFINITY, half = 0;
  for (const SweepSet* s : sets) {
    for (const SweepRow& r : s->rows)
      if (std::isfinite(r.values[0])) lo = std::min(lo, r.values[0]), hi = std::max(hi, r.values[0]);
    const SweepAxis& a = s->sweep->axes[0];
    if (!s->sweep->random && a.count > 1) half = std::max(half, std::fabs(a.b - a.a) / (a.count - 1) / 2);
  }
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (half == 0) half = lo == hi ? (lo != 0 ? std::fabs(lo) * 0.05 : 0.5) : (hi - lo) * 0.02;
  return "set xrange [" + num(lo - half) + ":" + num(hi + half) + "]\n";
}

// One set's strip: a row per verdict (success on top), each flight a point in its verdict's colour.
void verdict_strip(std::ostream& gp, const SweepSet& s, bool single, bool legend) {
  const auto& styles = verdict_styles();
  const int levels = static_cast<int>(styles.size());
  std::string tics;
  for (int k = 0; k < levels; ++k)
    tics += std::string(k ? ", " : "") + quoted(std::string(styles[k].label) + " (" +
                                                std::to_string(verdict_count(s, styles[k].verdict)) + ")") +
            " " + std::to_string(levels - 1 - k);
  gp << "set ylabel '" << (single ? std::string("verdict") : enhanced_literal(s.name)) << "'\n"
     << "set yrange [-0.5:" << levels - 0.5 << "]\nset ytics (" << tics << ") noenhanced\nset grid ytics\n";
  std::string plot = "plot -10 notitle";  // Below the rows: draws nothing, and the plot is never empty.
  for (int k = 0; k < levels; ++k) {
    const VerdictStyle& v = styles[k];
    const std::string style = std::string(k ? "pt 2 ps 1 lw 1.5" : "pt 7 ps 0.8") + " lc rgb '" + v.colour + "'";
    if (verdict_count(s, v.verdict))
      plot += ", \\\n     " + s.rows_where(s.is(v.verdict), s.col(0)) + ":(" + std::to_string(levels - 1 - k) +
              ") with points " + style + " notitle";
    if (legend) plot += ", \\\n     keyentry with points " + style + " title " + quoted(v.meaning);
  }
  gp << plot << "\n";
}

}  // namespace

void one_axis_page_size(size_t sets, int* width, int* height) {
  *width = kWidth;
  *height = kTitleBand + static_cast<int>(sets) * kStrip + kMeasure + kAxisBand;
}

void one_axis_script(std::ostream& gp, const std::vector<const SweepSet*>& sets, const std::string& title) {
  int w = 0, h = 0;
  one_axis_page_size(sets.size(), &w, &h);
  const SweepSet& first = *sets.front();
  gp << "set multiplot title " << quoted(title) << " noenhanced font 'sans,13'\nunset title\n"
     << x_range(sets) << "set xlabel ''\nset format x ''\nset tics out\nset grid xtics\n"
     << "set key at screen " << at((kRight + 20.0) / w) << ", screen " << at((h - kTitleBand - 5.0) / h)
     << " left top Left reverse samplen 1 noenhanced\n";
  for (size_t k = 0; k < sets.size(); ++k) {
    const double top = h - kTitleBand - double(k) * kStrip;
    gp << margins(h, top - kStrip + kGap, top);
    verdict_strip(gp, *sets[k], sets.size() == 1, k == 0);
  }
  // The measure panel: the successes' settle time (or tracking RMS), one curve per set.
  long ok = 0;
  for (const SweepSet* s : sets) ok += s->successes();
  gp << margins(h, kAxisBand, kAxisBand + kMeasure - kGap) << "set format x '%g'\nset xlabel '"
     << axis_label(first.sweep->axes[0].key) << "'\nset ylabel '" << first.measure() << " of a success'\n"
     << "set ytics autofreq\nset grid ytics\nset key at screen " << at((kRight + 20.0) / w) << ", screen "
     << at((kAxisBand + kMeasure - kGap) / double(h)) << " left top Left reverse noenhanced\n";
  if (!ok) {
    gp << "set yrange [0:1]\nset label 1 'no flight succeeded' at graph 0.5, 0.5 center\nplot -1 notitle\n"
          "unset label 1\nunset multiplot\n";
    return;
  }
  gp << "set yrange [0:*]\nplot -1 notitle";
  for (size_t k = 0; k < sets.size(); ++k) {
    const SweepSet& s = *sets[k];
    gp << ", \\\n     " << s.rows_where(s.S() + " == 1", s.col(0)) << ":(" << s.M() << ") with "
       << (s.sweep->random ? "points pt 7 ps 0.5" : "linespoints pt 7 ps 0.8 lw 2") << " lc rgb '"
       << set_colour(sets, k) << "' " << (sets.size() == 1 ? "notitle" : "title " + quoted(s.name + (s.successes() ? "" : " (no success)")));
  }
  gp << "\nunset multiplot\n";
}

void scatter_script(std::ostream& gp, const SweepSet& s) {
  const size_t n = s.sweep->axes.size();
  std::vector<bool> success;
  for (const SweepRow& r : s.rows) success.push_back(r.success);
  std::vector<std::pair<double, size_t>> influence;
  for (size_t i = 0; i < n; ++i) {
    std::vector<double> x;
    for (const SweepRow& r : s.rows) x.push_back(r.values[i]);
    influence.emplace_back(sweep_influence(x, success), i);
  }
  std::stable_sort(influence.begin(), influence.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  size_t ix = influence[0].second, iy = influence[1].second;
  double fx = influence[0].first, fy = influence[1].first;
  if (ix > iy) std::swap(ix, iy), std::swap(fx, fy);  // The sweep file's order on the axes.
  char sub[160];
  std::snprintf(sub, sizeof sub, "\nx, y: the 2 of %zu varied keys most related to success (influence %.2f, %.2f)", n,
                fx, fy);
  const auto range = [&](size_t axis) {
    double lo = INFINITY, hi = -INFINITY;
    for (const SweepRow& r : s.rows)
      if (std::isfinite(r.values[axis])) lo = std::min(lo, r.values[axis]), hi = std::max(hi, r.values[axis]);
    if (!(lo <= hi)) lo = 0, hi = 1;
    const double m = (hi - lo) * 0.02 + 1e-12;
    return "[" + num(lo - m) + ":" + num(hi + m) + "]";
  };
  const std::string &kx = s.sweep->axes[ix].key, &ky = s.sweep->axes[iy].key;
  const std::string title = s.title() + sub;
  gp << "set title " << quoted(title) << " noenhanced\n"
     << "set xlabel '" << axis_label(kx) << "'\nset ylabel '" << axis_label(ky) << "'\n"
     << "set xrange " << range(ix) << "\nset yrange " << range(iy) << "\n"
     << "set key outside below center horizontal maxcols 2 noenhanced\nset grid\n";
  if (axis_unit(kx) == axis_unit(ky) && !axis_unit(kx).empty()) gp << "set size square\n";
  std::string plot = "plot -1e300 notitle";
  for (const VerdictStyle& v : verdict_styles()) {
    const long count = verdict_count(s, v.verdict);
    const bool ok = std::string(v.verdict) == "success";
    if (count)
      plot += ", \\\n     " + s.rows_where(s.is(v.verdict), s.col(ix)) + ":" + s.col(iy) + " with points " +
              (ok ? "pt 7 ps 0.8" : "pt 2 ps 0.8 lw 1.5") + " lc rgb '" + v.colour + "' title " +
              quoted(std::string(v.meaning) + " (" + std::to_string(count) + ")");
  }
  gp << plot << "\n";
}

}  // namespace hummingbird
