// The region-of-attraction maps (sweep_sets.h): one cell per flight of a 2-axis grid, a success
// coloured by its measure on the shared scale, every other verdict in its own shade and crossed; alone
// with its legend below, or several side by side with one colour box and one legend.
#include <algorithm>
#include <cmath>
#include <ostream>
#include <sstream>

#include "figures/sweep_axes.h"
#include "figures/sweep_plots.h"
#include "figures/sweep_sets.h"

namespace hummingbird {
namespace {

// Half the width of a grid axis' cell (a one-value axis: 5 % of its value, or 0.5).
double half_cell(const SweepAxis& a) {
  if (a.count > 1) return std::fabs(a.b - a.a) / (a.count - 1) / 2;
  return a.a != 0 ? std::fabs(a.a) * 0.05 : 0.5;
}

struct Range {
  double lo = 0, hi = 0;
};
Range range_of(const SweepSet& s, size_t axis) {
  Range r{INFINITY, -INFINITY};
  for (const SweepRow& f : s.rows)
    if (std::isfinite(f.values[axis])) r.lo = std::min(r.lo, f.values[axis]), r.hi = std::max(r.hi, f.values[axis]);
  if (!(r.lo <= r.hi)) r = {0, 1};
  return r;
}

std::string joined_plot(const std::vector<std::string>& parts) {
  std::string out = "plot ";
  for (size_t k = 0; k < parts.size(); ++k) out += (k ? ", \\\n     " : "") + parts[k];
  return out + "\n";
}

// Whether a map's two axes share a unit (it is then drawn square).
bool same_unit(const SweepSet& s) {
  const std::string ux = axis_unit(s.sweep->axes[0].key), uy = axis_unit(s.sweep->axes[1].key);
  return ux == uy && !ux.empty();
}

// Whether the map writes each completed flight's tracking RMS (cm) in its cell: a small tracking map.
bool labelled(const SweepSet& s) {
  return s.sweep->tracks && static_cast<long>(s.rows.size()) <= kMaxLabelledCells;
}

// The base scene's point of a map, when known.
bool base_point(const SweepSet& s, double* bx, double* by) {
  return s.base_known && sweep_base_value(*s.sweep, s.sweep->axes[0].key, bx) &&
         sweep_base_value(*s.sweep, s.sweep->axes[1].key, by);
}

// The map's axes, ranges and scale, then its layers: the cells by verdict, the failures' crosses (or
// the tracking RMS numbers), the base scene's point. with_titles: the legend entries count each verdict.
void map_layers(std::ostream& gp, const SweepSet& s, const ColourScale& scale, bool with_titles, int panel) {
  const SweepAxis &ax = s.sweep->axes[0], &ay = s.sweep->axes[1];
  const double hx = half_cell(ax), hy = half_cell(ay);
  // The failed cells' crosses: about half a cell (0.6 for 33 cells a side).
  const std::string cross = rounded(std::clamp(20.0 / std::max(ax.count, ay.count), 0.6, 3.0));
  const Range rx = range_of(s, 0), ry = range_of(s, 1);
  gp << "set xlabel '" << axis_label(ax.key) << "'\nset ylabel '" << axis_label(ay.key) << "'\n"
     << "set xrange [" << num(rx.lo - hx) << ":" << num(rx.hi + hx) << "]\n"
     << "set yrange [" << num(ry.lo - hy) << ":" << num(ry.hi + hy) << "]\n"
     << "set cbrange [" << num(scale.lo) << ":" << num(scale.hi) << "]\n"
     << "set cblabel '" << s.measure() << " of a success'\n"
     << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
     << "set tics out\nset grid front lc rgb 'gray30' lw 0.5\n";
  const std::string cell = ":" + s.col(1) + ":(" + num(hx) + "):(" + num(hy) + ")";
  std::vector<std::string> parts;
  for (const VerdictStyle& v : verdict_styles()) {
    const long count = verdict_count(s, v.verdict);
    if (!count) continue;
    const bool success = std::string(v.verdict) == "success";
    const std::string title = " title " + quoted(std::string(v.meaning) +
                                                 (success ? ", coloured by its " + std::string(s.measure()) : "") +
                                                 " (" + std::to_string(count) + ")");
    parts.push_back(s.rows_where(s.is(v.verdict), s.col(0)) + cell + (success ? ":(" + s.M() + ")" : "") +
                    " with boxxyerror fs solid 1.0 noborder lc " +
                    (success ? std::string("palette") : "rgb '" + std::string(v.colour) + "'") +
                    (with_titles && !success ? title : " notitle"));
    // A palette layer's own key sample takes the palette's top colour: the success entry shows its
    // middle, as the side-by-side figure's legend does.
    if (with_titles && success) parts.push_back("keyentry with boxes fs solid 1.0 noborder fc palette frac 0.5" + title);
  }
  if (s.successes() < static_cast<long>(s.rows.size()) && !labelled(s))
    parts.push_back(s.rows_where("!(" + s.is("success") + ")", s.col(0)) + ":" + s.col(1) + " with points pt 2 ps " +
                    cross + " lc rgb 'black' notitle");
  if (labelled(s)) {  // The boxes take the crosses' place: a map without a success says how far each was.
    const std::string rms = std::to_string(s.sweep->axes.size() + 12);
    gp << "set style textbox opaque noborder margins 1, 1\n";
    parts.push_back(s.rows_where("strcol(" + rms + ") ne ''", s.col(0)) + ":" + s.col(1) +
                    ":(sprintf('%.1f', " + s.M() + ")) with labels boxed font ',9' tc rgb 'black' " +
                    (with_titles ? "title " + quoted("tracking RMS (cm) of each completed flight") : "notitle"));
  }
  double bx, by;
  if (base_point(s, &bx, &by)) {
    const std::string block = "$base" + std::to_string(panel);
    gp << block << " << EOD\n" << num(bx) << "," << num(by) << "\nEOD\n";  // The separator is ','.
    parts.push_back(block + " using 1:2 with points pt 6 ps 2.5 lw 3 lc rgb 'red' " +
                    (with_titles ? "title " + quoted("base scene (" + rounded(bx) + ", " + rounded(by) + ")") +
                                       " noenhanced"
                                 : "notitle"));
  }
  if (parts.empty()) parts.push_back("-1e300 notitle");
  gp << joined_plot(parts);
}

}  // namespace

void map_script(std::ostream& gp, const SweepSet& s, const ColourScale& scale) {
  const std::string title = s.title();
  gp << "set title " << quoted(title) << " noenhanced\n"
     << "set key outside below center horizontal maxcols 2 noenhanced\nset bmargin 8\n";
  if (same_unit(s))
    gp << "set size square\n";
  else
    gp << "set rmargin 14\n";  // Room for the colour box's label beside a map filling the width.
  map_layers(gp, s, scale, true, 0);
}

namespace {

// The side-by-side page: rows of square panels, a band for the page's title above, one for the
// legend below and one for the colour box on the right (pixels).
constexpr int kPanel = 560, kTitleBand = 70, kLegendBand = 130, kBoxBand = 130;
// Up to three in a row; more as near a square as whole rows allow (4: 2 x 2, 9: 3 x 3, 16: 4 x 4).
int columns(size_t sets) {
  return sets <= 3 ? static_cast<int>(sets) : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(sets))));
}
int page_rows(size_t sets) { return static_cast<int>((sets + columns(sets) - 1) / columns(sets)); }

std::string at(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.5f", v);
  return b;
}

// The side-by-side page's legend, in the band below the panels: every shade that some panel shows,
// what it means, and the marks (crosses, numbers, the base scene) that some panel draws.
void page_legend(std::ostream& gp, const std::vector<const SweepSet*>& sets, int w, int h) {
  std::vector<std::string> entries;
  bool crosses = false, numbers = false, base = false;
  for (const VerdictStyle& v : verdict_styles()) {
    long count = 0;
    for (const SweepSet* s : sets) count += verdict_count(*s, v.verdict);
    const bool success = std::string(v.verdict) == "success";
    if (count)
      entries.push_back("keyentry with boxes fs solid 1.0 noborder fc " +
                        (success ? std::string("palette frac 0.5") : "rgb '" + std::string(v.colour) + "'") +
                        " title " +
                        quoted(std::string(v.meaning) +
                               (success ? ", coloured by its " + std::string(sets[0]->measure()) : "")));
  }
  for (const SweepSet* s : sets) {
    double bx, by;
    crosses |= s->successes() < static_cast<long>(s->rows.size()) && !labelled(*s);
    numbers |= labelled(*s);
    base |= base_point(*s, &bx, &by);
  }
  if (crosses)
    entries.push_back("keyentry with points pt 2 ps 1.5 lc rgb 'black' title 'a cross: not a success'");
  if (numbers)
    entries.push_back("keyentry with points pt 0 title 'numbers: tracking RMS (cm) of a completed flight'");
  if (base) entries.push_back("keyentry with points pt 6 ps 2 lw 3 lc rgb 'red' title 'the base scene'");
  gp << "unset colorbox\nunset title\nunset border\nunset tics\nunset grid\nunset xlabel\nunset ylabel\n"
     << "set xrange [0:1]\nset yrange [0:1]\nset key at screen " << at(95.0 / w) << ", screen "
     << at((kLegendBand - 15.0) / h) << " left top vertical maxrows 3 Left reverse width 2 noenhanced\n"
     << "plot 2 notitle";
  for (const std::string& e : entries) gp << ", \\\n     " << e;
  gp << "\n";
}

}  // namespace

void map_page_size(size_t sets, int* width, int* height) {
  *width = columns(sets) * kPanel + kBoxBand;
  *height = page_rows(sets) * kPanel + kTitleBand + kLegendBand;
}

void maps_script(std::ostream& gp, const std::vector<const SweepSet*>& sets, const ColourScale& scale,
                 const std::string& title) {
  int w = 0, h = 0;
  map_page_size(sets.size(), &w, &h);
  gp << "set multiplot title " << quoted(title) << " noenhanced font 'sans,14'\nunset key\nunset colorbox\n";
  // The one colour box, in the band on the right, drawn with the first panel that uses the palette.
  size_t boxed = sets.size();
  for (size_t k = 0; k < sets.size() && boxed == sets.size(); ++k)
    if (sets[k]->successes()) boxed = k;
  for (size_t k = 0; k < sets.size(); ++k) {
    const SweepSet& s = *sets[k];
    const int col = static_cast<int>(k) % columns(sets.size()), row = static_cast<int>(k) / columns(sets.size());
    // The panel's plot area in pixels from the page's left and bottom: room for the tics and labels at
    // the left and below, for the two-line title above; square when the two axes share a unit.
    double x0 = col * kPanel + 95, x1 = (col + 1) * kPanel - 25;
    double y1 = h - kTitleBand - row * kPanel - 55, y0 = y1 - (kPanel - 55 - 70);
    if (same_unit(s) && x1 - x0 > y1 - y0) x0 += (x1 - x0) - (y1 - y0);  // A map of two units fills it.
    if (same_unit(s) && y1 - y0 > x1 - x0) y0 += (y1 - y0) - (x1 - x0);
    const std::string t = s.name + "\n" + std::to_string(s.successes()) + " of " + std::to_string(s.rows.size()) +
                          " succeed (" + percent(s.successes(), static_cast<long>(s.rows.size())) + ")";
    gp << "set lmargin at screen " << at(x0 / w) << "\nset rmargin at screen " << at(x1 / w)
       << "\nset bmargin at screen " << at(y0 / h) << "\nset tmargin at screen " << at(y1 / h) << "\n"
       << "set title " << quoted(t) << " noenhanced\nset size nosquare\n";
    if (k == boxed)
      gp << "set colorbox user origin screen " << at((w - kBoxBand + 25.0) / w) << ", screen "
         << at((kLegendBand + 40.0) / h) << " size screen " << at(22.0 / w) << ", screen "
         << at((h - kTitleBand - kLegendBand - 100.0) / h) << "\n";
    if (k == boxed + 1) gp << "unset colorbox\n";
    map_layers(gp, s, scale, false, static_cast<int>(k));
  }
  page_legend(gp, sets, w, h);
  gp << "unset multiplot\n";
}

}  // namespace hummingbird
