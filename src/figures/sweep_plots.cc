// The sweep's pictures: results.csv is read here once (counts, ranges, the scatter's two keys), and
// gnuplot draws every picture from results.csv itself, selecting one controller's rows by their index
// range (index = controller * points + point), so no name from the sweep reaches gnuplot's parser
// except as a quoted title or label.
#include "figures/sweep_plots.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "figures/sweep_axes.h"
#include "output/picture_files.h"
#include "output/writers.h"

namespace hummingbird {
namespace fs = std::filesystem;

namespace {

// One row of results.csv, as far as the pictures need it.
struct Flight {
  std::vector<double> values;  // Of each axis.
  bool success = false;
  std::string verdict;      // flight_verdict() (sweep.h).
  double settle_time = -1;  // < 0: not settled.
  double tracking_rms = NAN;  // m; a tracking sweep's only (NaN: none).
};

// A file name part: letters, digits, '_', '-', '.'; anything else '_'.
std::string safe_name(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  if (out.empty() || out[0] == '.') out = "_" + out;
  return out;
}

// The file name part of each controller, unique (a repeated name gets _2, _3, ...).
std::vector<std::string> controller_stems(const std::vector<std::string>& controllers) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (const std::string& c : controllers) {
    std::string stem = safe_name(c);
    for (int k = 2; used.count(stem); ++k) stem = safe_name(c) + "_" + std::to_string(k);
    used.insert(stem);
    out.push_back(stem);
  }
  return out;
}

// A gnuplot double-quoted string (shown with noenhanced): '\' and '"' escaped, newlines as \n,
// other control characters dropped.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) >= 0x20) {
      out += c;
    }
  }
  return out + "\"";
}

std::string num(double x) { return format_double(x); }
// For a legend: 6 significant digits (15 rather than 14.999999999999977).
std::string rounded(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string percent(long part, long whole) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", whole ? 100.0 * part / whole : 0.0);
  return buf;
}

// How the pictures show each verdict (kVerdicts' order): its legend text and colour.
struct VerdictStyle {
  const char* verdict;
  const char* label;  // On an axis.
  const char* title;  // In the legend.
  const char* colour;
};
const VerdictStyle kVerdictStyles[] = {
    {"success", "success", "success", "#1a9850"},
    {"near_miss", "near miss", "near miss: ended within 10x the criterion", "#c8c8c8"},
    {"far", "far", "far: ended beyond 10x the criterion", "#f4a582"},
    {"crashed", "crashed", "crashed into the ground", "#8c510a"},
    {"diverged", "diverged", "diverged", "#5a5a5a"},
    {"error", "error", "error: controller error or rejected", "#9e0142"},
};

// The legend entry of a verdict: its text and how many of fl have it.
std::string verdict_title(const VerdictStyle& v, long count) {
  return quoted(std::string(v.title) + " (" + std::to_string(count) + ")");
}
long verdict_count(const std::vector<Flight>& fl, const std::string& verdict) {
  return std::count_if(fl.begin(), fl.end(), [&](const Flight& f) { return f.verdict == verdict; });
}

struct Range {
  double lo = 0, hi = 0;
};
Range range_of(const std::vector<Flight>& flights, size_t axis) {
  Range r{INFINITY, -INFINITY};
  for (const Flight& f : flights)
    if (std::isfinite(f.values[axis])) {
      r.lo = std::min(r.lo, f.values[axis]);
      r.hi = std::max(r.hi, f.values[axis]);
    }
  if (!(r.lo <= r.hi)) r = {0, 1};
  return r;
}

// Half the width of a grid axis' cell (a one-value axis: 5 % of its value, or 0.5).
double half_cell(const SweepAxis& a) {
  if (a.count > 1) return std::fabs(a.b - a.a) / (a.count - 1) / 2;
  return a.a != 0 ? std::fabs(a.a) * 0.05 : 0.5;
}

// gnuplot's selection of controller c's rows: lo <= index < hi, with more conditions.
std::string sel(long lo, long hi, const std::string& more = "") {
  return "($1 >= " + std::to_string(lo) + " && $1 < " + std::to_string(hi) + (more.empty() ? "" : " && " + more) +
         ")";
}

// The terminal of the sweep's pictures (the six plots' font; a taller picture for the maps).
const char* const kTerminal = "set terminal pngcairo size 900,700 enhanced font 'sans,11'\n";

}  // namespace

std::vector<std::string> sweep_plot_files(const Sweep& sweep, const std::vector<std::string>& controllers) {
  const size_t n = sweep.axes.size();
  std::string kind;
  if (n == 1) kind = "sweep_";
  else if (n == 2 && !sweep.random) kind = "roa_";
  else if (n >= 2 && sweep.random) kind = "scatter_";
  else return {};
  std::vector<std::string> files;
  for (const std::string& stem : controller_stems(controllers)) files.push_back("plots/" + kind + stem + ".png");
  return files;
}

namespace {

// What the script of one controller's picture needs.
struct Picture {
  const Sweep& sweep;
  const std::vector<Flight>& fl;
  long lo, hi;        // Its rows: lo <= index < hi.
  std::string title;  // Sweep, controller, how many succeed.
  long ok;            // Successes.
  double tmin, tmax;  // The range of their colour measure: settle time, or tracking RMS.
  // gnuplot's columns (1-based) as expressions ("($3)": gnuplot takes a bare "$3" in a using spec for
  // an error): axis i, success, settle time; is(v): the row's verdict is v.
  std::string col(size_t i) const { return "($" + std::to_string(3 + i) + ")"; }
  std::string S() const { return "$" + std::to_string(sweep.axes.size() + 5); }
  std::string T() const { return "$" + std::to_string(sweep.axes.size() + 6); }
  // The successes' colour measure: the tracking RMS (results.csv's column after saturation_fraction)
  // when the sweep tracks, else the settle time; its name on the colour box and axes.
  std::string M() const { return sweep.tracks ? "$" + std::to_string(sweep.axes.size() + 12) : T(); }
  const char* measure() const { return sweep.tracks ? "tracking RMS (m)" : "settle time (s)"; }
  std::string is(const std::string& v) const {
    return "strcol(" + std::to_string(sweep.axes.size() + 4) + ") eq '" + v + "'";
  }
  // gnuplot's "using" of this controller's rows that pass `when`, else 1/0 (skipped).
  std::string rows(const std::string& when, const std::string& x) const {
    return "'results.csv' skip 1 using (" + sel(lo, hi, when) + " ? " + x + " : 1/0)";
  }
};

std::string joined_plot(const std::vector<std::string>& parts) {
  std::string out = "plot ";
  for (size_t k = 0; k < parts.size(); ++k) out += (k ? ", \\\n     " : "") + parts[k];
  return out + "\n";
}

// The region-of-attraction map: one cell per flight, a success coloured by its settle time, every
// other verdict in its own colour and crossed.
void roa_script(const Picture& p, std::ostream& gp) {
  const SweepAxis &ax = p.sweep.axes[0], &ay = p.sweep.axes[1];
  const double hx = half_cell(ax), hy = half_cell(ay);
  // The failed cells' crosses: about half a cell (0.6 for 33 cells a side).
  const std::string cross = rounded(std::clamp(20.0 / std::max(ax.count, ay.count), 0.6, 3.0));
  const Range rx = range_of(p.fl, 0), ry = range_of(p.fl, 1);
  double tmin = p.tmin, tmax = p.tmax;
  if (tmin > tmax) tmin = 0, tmax = 1;
  if (tmin == tmax) tmin -= 0.5, tmax += 0.5;
  gp << "set xlabel " << quoted(sweep_axis_label(ax.key)) << " noenhanced\n"
     << "set ylabel " << quoted(sweep_axis_label(ay.key)) << " noenhanced\n"
     << "set xrange [" << num(rx.lo - hx) << ":" << num(rx.hi + hx) << "]\n"
     << "set yrange [" << num(ry.lo - hy) << ":" << num(ry.hi + hy) << "]\n"
     << "set cbrange [" << num(tmin) << ":" << num(tmax) << "]\n"
     << "set cblabel '" << p.measure() << " of a success'\n"
     << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
     << "set key outside below center horizontal maxcols 2\nset bmargin 8\nset tics out\n"
     << "set grid front lc rgb 'gray30' lw 0.5\n";
  if (sweep_axis_unit(ax.key) == sweep_axis_unit(ay.key) && !sweep_axis_unit(ax.key).empty())
    gp << "set size square\n";
  else
    gp << "set rmargin 14\n";  // Room for the colour box's label beside a map filling the width.
  const std::string cell = ":" + p.col(1) + ":(" + num(hx) + "):(" + num(hy) + ")";
  std::vector<std::string> parts;
  for (const VerdictStyle& v : kVerdictStyles) {
    const long count = verdict_count(p.fl, v.verdict);
    if (!count) continue;
    const bool success = std::string(v.verdict) == "success";
    parts.push_back(p.rows(p.is(v.verdict), p.col(0)) + cell + (success ? ":(" + p.M() + ")" : "") +
                    " with boxxyerror fs solid 1.0 noborder lc " +
                    (success ? std::string("palette") : "rgb '" + std::string(v.colour) + "'") + " title " +
                    verdict_title(v, count));
  }
  // A small tracking map writes every completed flight's tracking RMS (cm) on a white box in its
  // cell, so a map without a success says how far each flight was; the boxes take the crosses' place.
  const bool labelled = p.sweep.tracks && static_cast<long>(p.fl.size()) <= kMaxLabelledCells;
  if (p.ok < static_cast<long>(p.fl.size()) && !labelled)
    parts.push_back(p.rows("!(" + p.is("success") + ")", p.col(0)) + ":" + p.col(1) +
                    " with points pt 2 ps " + cross + " lc rgb 'black' notitle");
  if (labelled) {
    const std::string rms = std::to_string(p.sweep.axes.size() + 12);
    gp << "set style textbox opaque noborder margins 1, 1\n";
    parts.push_back(p.rows("strcol(" + rms + ") ne ''", p.col(0)) + ":" + p.col(1) + ":(sprintf('%.1f', 100 * $" +
                    rms + ")) with labels boxed font ',9' tc rgb 'black' title " +
                    quoted("tracking RMS (cm) of each completed flight"));
  }
  double bx, by;
  if (sweep_base_value(p.sweep, ax.key, &bx) && sweep_base_value(p.sweep, ay.key, &by)) {
    gp << "$base << EOD\n" << num(bx) << "," << num(by) << "\nEOD\n";  // The separator is ','.
    parts.push_back("$base using 1:2 with points pt 6 ps 2.5 lw 3 lc rgb 'red' title " +
                    quoted("base scene (" + rounded(bx) + ", " + rounded(by) + ")") + " noenhanced");
  }
  gp << joined_plot(parts);
}

// One axis: each flight's verdict above (one row of points per verdict, in its colour), the settle
// time of the successes below.
void one_axis_script(const Picture& p, std::ostream& gp) {
  const SweepAxis& ax = p.sweep.axes[0];
  const Range rx = range_of(p.fl, 0);
  const double hx = p.sweep.random ? (rx.hi - rx.lo) * 0.02 + 1e-12 : half_cell(ax);
  const int levels = static_cast<int>(std::size(kVerdictStyles));
  std::string tics;
  for (int k = 0; k < levels; ++k)
    tics +=
        std::string(k ? ", " : "") + "'" + kVerdictStyles[k].label + "' " + std::to_string(levels - 1 - k);
  gp << "set xrange [" << num(rx.lo - hx) << ":" << num(rx.hi + hx) << "]\n"
     << "set xlabel " << quoted(sweep_axis_label(ax.key)) << " noenhanced\n"
     << "set multiplot layout 2,1 title " << quoted(p.title) << " noenhanced\nunset title\n"
     << "set ylabel 'verdict'\nset yrange [-0.5:" << levels - 0.5 << "]\nset ytics (" << tics << ")\n"
     << "set key outside top center horizontal maxcols 2 noenhanced\nset grid ytics\n";
  std::vector<std::string> parts;
  for (int k = 0; k < levels; ++k) {
    const VerdictStyle& v = kVerdictStyles[k];
    const long count = verdict_count(p.fl, v.verdict);
    if (count)
      parts.push_back(p.rows(p.is(v.verdict), p.col(0)) + ":(" + std::to_string(levels - 1 - k) +
                      ") with points " + (k ? "pt 2 ps 1 lw 1.5" : "pt 7 ps 0.8") + " lc rgb '" + v.colour +
                      "' title " + verdict_title(v, count));
  }
  if (parts.empty()) parts.push_back("-10 notitle");
  gp << joined_plot(parts) << "unset key\nset ylabel '" << p.measure() << "'\nset ytics autofreq\n";
  if (p.ok) {
    gp << "set yrange [0:*]\nplot " << p.rows(p.S() + " == 1", p.col(0)) << ":(" << p.M() << ") with "
       << (p.sweep.random ? "points pt 7 ps 0.5" : "linespoints pt 7 ps 0.8 lw 2") << " lc rgb '#d62728'\n";
  } else {
    gp << "set yrange [0:1]\nset label 1 'no flight succeeded' at graph 0.5, 0.5 center\nplot -1\n"
          "unset label 1\n";
  }
  gp << "unset multiplot\n";
}

// Random samples of two or more axes: the two keys most related to success, each flight a point in
// its verdict's colour.
void scatter_script(const Picture& p, std::ostream& gp) {
  const size_t n = p.sweep.axes.size();
  std::vector<bool> success;
  for (const Flight& f : p.fl) success.push_back(f.success);
  std::vector<std::pair<double, size_t>> influence;
  for (size_t i = 0; i < n; ++i) {
    std::vector<double> x;
    for (const Flight& f : p.fl) x.push_back(f.values[i]);
    influence.emplace_back(sweep_influence(x, success), i);
  }
  std::stable_sort(influence.begin(), influence.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  size_t ix = influence[0].second, iy = influence[1].second;
  double fx = influence[0].first, fy = influence[1].first;
  if (ix > iy) std::swap(ix, iy), std::swap(fx, fy);  // The sweep file's order on the axes.
  char sub[160];
  std::snprintf(sub, sizeof sub,
                "\nx, y: the 2 of %zu varied keys most related to success (influence %.2f, %.2f)", n, fx, fy);
  const Range rx = range_of(p.fl, ix), ry = range_of(p.fl, iy);
  const double mx = (rx.hi - rx.lo) * 0.02 + 1e-12, my = (ry.hi - ry.lo) * 0.02 + 1e-12;
  const std::string &kx = p.sweep.axes[ix].key, &ky = p.sweep.axes[iy].key;
  gp << "set title " << quoted(p.title + sub) << " noenhanced\n"
     << "set xlabel " << quoted(sweep_axis_label(kx)) << " noenhanced\n"
     << "set ylabel " << quoted(sweep_axis_label(ky)) << " noenhanced\n"
     << "set xrange [" << num(rx.lo - mx) << ":" << num(rx.hi + mx) << "]\n"
     << "set yrange [" << num(ry.lo - my) << ":" << num(ry.hi + my) << "]\n"
     << "set key outside below center horizontal maxcols 2\nset grid\n";
  if (sweep_axis_unit(kx) == sweep_axis_unit(ky) && !sweep_axis_unit(kx).empty()) gp << "set size square\n";
  std::vector<std::string> parts;
  for (const VerdictStyle& v : kVerdictStyles) {
    const long count = verdict_count(p.fl, v.verdict);
    const bool success = std::string(v.verdict) == "success";
    if (count)
      parts.push_back(p.rows(p.is(v.verdict), p.col(ix)) + ":" + p.col(iy) + " with points " +
                      (success ? "pt 7 ps 0.8" : "pt 2 ps 0.8 lw 1.5") + " lc rgb '" + v.colour + "' title " +
                      verdict_title(v, count));
  }
  if (parts.empty()) parts.push_back("-1e300 notitle");
  gp << joined_plot(parts);
}

// results.csv's rows (index, controller, the axes, status, verdict, success, settle_time, ...), per
// controller; false when its header is not one of this sweep.
bool read_flights(const std::string& dir, size_t n, long points, bool tracks,
                  std::vector<std::vector<Flight>>* flights) {
  std::ifstream in(dir + "/results.csv");
  std::string line;
  const size_t fields = n + (tracks ? 13 : 12);  // A tracking sweep's tracking_rms, before integrator_steps.
  if (!in || !std::getline(in, line) || split_csv_row(line).size() != fields) return false;
  while (std::getline(in, line)) {
    const auto f = split_csv_row(line);
    if (f.size() != fields) continue;
    const long index = std::strtol(f[0].c_str(), nullptr, 10);
    const long c = index / points;
    if (index < 0 || c >= static_cast<long>(flights->size())) continue;
    Flight fl;
    for (size_t i = 0; i < n; ++i) fl.values.push_back(std::strtod(f[2 + i].c_str(), nullptr));
    fl.verdict = f[n + 3];
    fl.success = f[n + 4] == "1";
    fl.settle_time = f[n + 5].empty() ? -1 : std::strtod(f[n + 5].c_str(), nullptr);
    if (tracks && !f[n + 11].empty()) fl.tracking_rms = std::strtod(f[n + 11].c_str(), nullptr);
    (*flights)[c].push_back(fl);
  }
  return true;
}

}  // namespace

std::string sweep_plots_script(const Sweep& sweep, const std::vector<std::string>& controllers,
                               const std::string& dir) {
  const std::vector<std::string> files = sweep_plot_files(sweep, controllers);
  const size_t n = sweep.axes.size();
  const long points = sweep.points();
  std::vector<std::vector<Flight>> flights(controllers.size());
  if (files.empty() || !read_flights(dir, n, points, sweep.tracks, &flights)) return "";
  std::ostringstream gp;
  gp << kTerminal;
  for (size_t c = 0; c < controllers.size(); ++c) {
    const std::vector<Flight>& fl = flights[c];
    Picture p{sweep,    fl,       static_cast<long>(c) * points, static_cast<long>(c + 1) * points, "", 0,
              INFINITY, -INFINITY};
    for (const Flight& f : fl) {
      p.ok += f.success;
      const double m = sweep.tracks ? f.tracking_rms : f.settle_time;
      if (f.success && m >= 0) {
        p.tmin = std::min(p.tmin, m);
        p.tmax = std::max(p.tmax, m);
      }
    }
    p.title = sweep.name + ": " + controllers[c] + "\n" + std::to_string(p.ok) + " of " +
              std::to_string(fl.size()) + " flights succeed (" + percent(p.ok, static_cast<long>(fl.size())) +
              ")";
    // Through a const reference: on a non-const std::string, ADL would pick std::quoted's reading
    // overload, which keeps the newline raw.
    const std::string& title = p.title;
    gp << "reset\nset datafile separator ','\nset output '" << files[c] << "'\n"
       << "set title " << quoted(title) << " noenhanced\n";
    if (n == 2 && !sweep.random)
      roa_script(p, gp);
    else if (n == 1)
      one_axis_script(p, gp);
    else
      scatter_script(p, gp);
    gp << "unset output\n";
  }
  return gp.str();
}

PlotResult write_sweep_plots(const Sweep& sweep, const std::vector<std::string>& controllers,
                             const std::string& dir) {
  PlotResult result;
  const std::vector<std::string> files = sweep_plot_files(sweep, controllers);
  if (files.empty()) return result;
  const std::string script = sweep_plots_script(sweep, controllers, dir);
  if (script.empty()) {
    result.warnings.push_back("cannot read results.csv back; no plots");
    return result;
  }
  result = run_gnuplot(dir, script, "sweep plots", files);
  // run_gnuplot checks the pictures only when gnuplot succeeded: a failed or stopped one may leave an
  // empty or cut picture, which must not pass for a map.
  if (!result.warnings.empty() || result.stop_signal)
    for (const std::string& f : files) {
      std::error_code ec;
      if (fs::exists(dir + "/" + f, ec) && !png_complete(dir + "/" + f)) fs::remove(dir + "/" + f, ec);
    }
  return result;
}

}  // namespace hummingbird
