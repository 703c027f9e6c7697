// The overlay's figures (overlay_plots.h): each flight a datablock ($flight1, ...) of the columns the
// figures draw, then each figure as a stack of panels at fixed screen margins, drawn as PNG and PDF.
// A datablock's columns: t 1, o 2-4, theta 5-7 (deg, unwrapped), v 8-10, w 11-13, u 14-17,
// sigma 18-21, o_des 22-24 (NaN without a moving reference: gnuplot skips it).
#include "figures/overlay_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "figures/plots.h"
#include "figures/sweep_sets.h"

namespace hummingbird {
namespace {

constexpr int kColO = 2, kColTheta = 5, kColV = 8, kColW = 11, kColU = 14, kColSigma = 18, kColOdes = 22;
// The page of a stacked figure in pixels: a title band, the panels, the time axis' band; every plot
// area spans kLeft..kRight, the legend sits right of the first.
constexpr int kWidth = 1000, kTitleBand = 60, kAxisBand = 60, kLeft = 110, kRight = 740;
// One colour per flight (Okabe and Ito's, colour-blind safe), then again with another dash.
const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
                                "#F0E442"};
constexpr size_t kNumColours = std::size(kColours);

std::string at(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.5f", v);
  return b;
}
std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string style(size_t k, const char* width = "2") {
  return std::string("lc rgb '") + kColours[k % kNumColours] + "' lw " + width +
         (k >= kNumColours ? " dt (4,3)" : "");
}

double wrap(double d) { return d - 2 * M_PI * std::floor((d + M_PI) / (2 * M_PI)); }

// A flight's datablock; a long flight by every k-th sample and its last.
void datablock(std::ostream& gp, const OverlayFlight& f, size_t k) {
  const long n = f.t.size();
  const long step = std::max<long>(1, (n + kMaxOverlaySamples - 1) / kMaxOverlaySamples);
  gp << "$flight" << k + 1 << " << EOD\n";
  Eigen::Vector3d unwrapped = Eigen::Vector3d::Zero();
  for (long i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j)  // Each step's change taken in (-pi, pi]: no 2 pi jump at +-pi.
      unwrapped(j) = i ? unwrapped(j) + wrap(f.x(i, 3 + j) - f.x(i - 1, 3 + j)) : f.x(i, 3 + j);
    if (i % step != 0 && i != n - 1) continue;
    gp << g(f.t(i));
    for (int j = 0; j < 3; ++j) gp << "," << g(f.x(i, j));
    for (int j = 0; j < 3; ++j) gp << "," << g(unwrapped(j) * 180 / M_PI);
    for (int j = 6; j < 12; ++j) gp << "," << g(f.x(i, j));
    for (int j = 0; j < 4; ++j) gp << "," << g(f.u(i, j));
    for (int j = 0; j < 4; ++j) gp << "," << g(f.sigma(i, j));
    for (int j = 0; j < 3; ++j) gp << "," << (f.o_des.cols() == 3 ? g(f.o_des(i, j)) : "NaN");
    gp << "\n";
  }
  gp << "EOD\n";
}

struct Panel {
  int column;
  const char* ylabel;  // Enhanced text.
};
struct Stacked {
  const char* file;
  const char* title;  // Enhanced text.
  std::vector<Panel> panels;
  bool steps;  // Held values (u, sigma): drawn as steps.
};

const std::vector<Stacked>& stacked() {
  static const std::vector<Stacked> kFigures = {
      {"position", "Position o@^0_1", {{kColO, "o_1 (m)"}, {kColO + 1, "o_2 (m)"}, {kColO + 2, "o_3 (m, z down)"}}, false},
      {"orientation",
       "Orientation: ZYX Euler angles θ, unwrapped",
       {{kColTheta, "θ_1 yaw (deg)"}, {kColTheta + 1, "θ_2 pitch (deg)"}, {kColTheta + 2, "θ_3 roll (deg)"}},
       false},
      {"velocity", "Linear velocity v@^0_{0,1}", {{kColV, "v_1 (m/s)"}, {kColV + 1, "v_2 (m/s)"}, {kColV + 2, "v_3 (m/s)"}},
       false},
      {"angular_velocity",
       "Angular velocity w@^1_{0,1}",
       {{kColW, "w_1 (rad/s)"}, {kColW + 1, "w_2 (rad/s)"}, {kColW + 2, "w_3 (rad/s)"}},
       false},
      {"input",
       "Input u (achieved, after bounding)",
       {{kColU, "u_1 (N m)"}, {kColU + 1, "u_2 (N m)"}, {kColU + 2, "u_3 (N m)"}, {kColU + 3, "u_4 thrust (N)"}},
       true},
      {"spin_rates",
       "Propeller spin rates σ",
       {{kColSigma, "σ_1 (rad/s)"}, {kColSigma + 1, "σ_2 (rad/s)"}, {kColSigma + 2, "σ_3 (rad/s)"},
        {kColSigma + 3, "σ_4 (rad/s)"}},
       true},
  };
  return kFigures;
}

int panel_height(const Stacked& f) { return f.panels.size() == 3 ? 200 : 165; }
int page_height(const Stacked& f) {
  return kTitleBand + static_cast<int>(f.panels.size()) * panel_height(f) + kAxisBand;
}

// One stacked figure: a panel per component, every flight in its colour, the legend by the first.
void stacked_figure(std::ostream& gp, const Stacked& f, const std::vector<OverlayFlight>& flights,
                    const std::string& subtitle) {
  const int h = page_height(f), ph = panel_height(f);
  double t0 = INFINITY, t1 = -INFINITY, smax = 0;
  bool desired = false;
  for (const OverlayFlight& fl : flights) {
    if (fl.t.size()) t0 = std::min(t0, fl.t(0)), t1 = std::max(t1, fl.t(fl.t.size() - 1));
    smax = std::max(smax, fl.sigma_max);
    desired |= fl.o_des.cols() == 3;
  }
  if (!(t0 < t1)) t0 = 0, t1 = 1;
  gp << "set multiplot title '" << f.title << subtitle << "' font 'sans,13'\nunset title\nset grid\nset tics out\n"
     << "set xrange [" << g(t0) << ":" << g(t1) << "]\nset key at screen " << at((kRight + 20.0) / kWidth)
     << ", screen " << at((h - kTitleBand) / double(h)) << " left top Left reverse samplen 2\n";
  for (size_t p = 0; p < f.panels.size(); ++p) {
    const double top = h - kTitleBand - double(p) * ph;
    const bool last = p + 1 == f.panels.size();
    gp << "set lmargin at screen " << at(double(kLeft) / kWidth) << "\nset rmargin at screen "
       << at(double(kRight) / kWidth) << "\nset bmargin at screen " << at((top - ph + 24) / h)
       << "\nset tmargin at screen " << at(top / h) << "\nset ylabel '" << f.panels[p].ylabel << "'\n"
       << (last ? "set format x '%g'\nset xlabel 'time t (s)'\n" : "set format x ''\nset xlabel ''\n") << "plot ";
    for (size_t k = 0; k < flights.size(); ++k) {
      gp << (k ? ", \\\n     " : "") << "$flight" << k + 1 << " using 1:" << f.panels[p].column << " with "
         << (f.steps ? "steps " : "lines ") << style(k) << " "
         << (p == 0 ? "title '" + enhanced_literal(flights[k].label) + "'" : "notitle");
      if (f.panels[p].column < kColO + 3 && std::string(f.file) == "position" && flights[k].o_des.cols() == 3)
        gp << ", \\\n     $flight" << k + 1 << " using 1:" << kColOdes + f.panels[p].column - kColO
           << " with lines " << style(k, "1.2") << " dt (8,5) notitle";
    }
    if (p == 0 && desired && std::string(f.file) == "position")
      gp << ", \\\n     keyentry with lines lc 'black' lw 1.2 dt (8,5) title 'o_{des} (dashed)'";
    if (std::string(f.file) == "spin_rates" && smax > 0)
      gp << ", \\\n     " << g(smax) << " with lines lc 'black' lw 1.2 dt 2 " << (p == 0 ? "title '{/Symbol s}_{max}'" : "notitle");
    gp << "\n";
  }
  gp << "unset multiplot\n";
}

// The path from above (o2 right, o1 up the page) and from the side (o1 right, altitude -o3 up), each
// at one scale on both axes: the extents of every flight's flown and desired path, widened along one
// axis to the plot area's shape.
void path_figure(std::ostream& gp, const std::vector<OverlayFlight>& flights, const std::string& subtitle) {
  struct View {
    double left, right;  // Fractions of the page's width.
    int cx, cy;          // Components of o (0-based) on x and y; a negative one is drawn negated.
    bool negate_y;
    const char *title, *xlabel, *ylabel;
  };
  const View views[] = {{0.10, 0.40, 1, 0, false, "from above", "o_2 (m), right", "o_1 (m), up the page"},
                        {0.49, 0.74, 0, 2, true, "from the side (from +o_2)", "o_1 (m)", "altitude -o_3 (m)"}};
  constexpr double kBottom = 0.12, kTop = 0.86;
  gp << "set multiplot title 'Path" << subtitle << "' font 'sans,13'\nset grid\nset tics out\nunset key\n";
  for (int v = 0; v < 2; ++v) {
    const View& w = views[v];
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (const OverlayFlight& f : flights)
      for (const Eigen::MatrixXd* m : {&f.x, &f.o_des}) {
        if (m->cols() < 3) continue;
        for (Eigen::Index i = 0; i < m->rows(); ++i) {
          const double x = (*m)(i, w.cx), y = w.negate_y ? -(*m)(i, w.cy) : (*m)(i, w.cy);
          if (std::isfinite(x) && std::isfinite(y))
            xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
        }
      }
    if (!(xlo <= xhi)) xlo = ylo = -1, xhi = yhi = 1;
    const double aspect = (w.right - w.left) * 1000 / ((kTop - kBottom) * 600);
    const double half = 1.1 * std::max(0.05, std::max((yhi - ylo) / 2, (xhi - xlo) / 2 / aspect));
    const double xm = (xlo + xhi) / 2, ym = (ylo + yhi) / 2;
    const std::string ycol = w.negate_y ? "(-$" + std::to_string(kColO + w.cy) + ")" : std::to_string(kColO + w.cy);
    const std::string dcol = w.negate_y ? "(-$" + std::to_string(kColOdes + w.cy) + ")" : std::to_string(kColOdes + w.cy);
    gp << "set title '" << w.title << "'\nset xlabel '" << w.xlabel << "'\nset ylabel '" << w.ylabel << "'\n"
       << "set xrange [" << g(xm - half * aspect) << ":" << g(xm + half * aspect) << "]\nset yrange [" << g(ym - half)
       << ":" << g(ym + half) << "]\nset lmargin at screen " << at(w.left) << "\nset rmargin at screen " << at(w.right)
       << "\nset bmargin at screen " << at(kBottom) << "\nset tmargin at screen " << at(kTop) << "\n";
    if (v == 1) gp << "set key at screen 0.76, screen " << at(kTop) << " left top Left reverse samplen 3\n";
    gp << "plot ";
    for (size_t k = 0; k < flights.size(); ++k) {
      const std::string block = "$flight" + std::to_string(k + 1);
      gp << (k ? ", \\\n     " : "") << block << " using " << kColO + w.cx << ":" << ycol << " with lines " << style(k)
         << " " << (v == 1 ? "title '" + enhanced_literal(flights[k].label) + "'" : "notitle");
      if (flights[k].o_des.cols() == 3)
        gp << ", \\\n     " << block << " using " << kColOdes + w.cx << ":" << dcol << " with lines " << style(k, "1.2")
           << " dt (8,5) notitle";
      gp << ", \\\n     " << block << " using " << kColO + w.cx << ":" << ycol
         << " every ::0::0 with points pt 7 ps 1.4 lc rgb '" << kColours[k % kNumColours] << "' notitle";
    }
    if (v == 1)
      gp << ", \\\n     keyentry with lines lc 'black' lw 1.2 dt (8,5) title 'desired (dashed)'"
         << ", \\\n     keyentry with points pt 7 ps 1.4 lc 'black' title 'start'";
    gp << "\n";
  }
  gp << "unset multiplot\n";
}

}  // namespace

std::vector<std::string> overlay_plot_files() {
  std::vector<std::string> files;
  std::vector<std::string> names;
  for (const Stacked& f : stacked()) names.push_back(f.file);
  names.push_back("path");
  for (const std::string& n : names)
    for (const char* ext : {".png", ".pdf"}) files.push_back("plots/" + n + ext);
  return files;
}

std::string overlay_script(const std::vector<OverlayFlight>& flights) {
  std::ostringstream gp;
  gp << "set datafile separator ','\n";
  for (size_t k = 0; k < flights.size(); ++k) datablock(gp, flights[k], k);
  const std::string subtitle = " — " + std::to_string(flights.size()) + (flights.size() == 1 ? " flight" : " flights");
  for (const Stacked& f : stacked())
    for (const bool pdf : {false, true}) {
      gp << (pdf ? pdf_terminal(kWidth, page_height(f)) : png_terminal(kWidth, page_height(f))) << "set output 'plots/"
         << f.file << (pdf ? ".pdf" : ".png") << "'\n";
      stacked_figure(gp, f, flights, subtitle);
      gp << "unset output\nreset\nset datafile separator ','\n";
    }
  for (const bool pdf : {false, true}) {
    gp << (pdf ? pdf_terminal(1000, 600) : png_terminal(1000, 600)) << "set output 'plots/path"
       << (pdf ? ".pdf" : ".png") << "'\n";
    path_figure(gp, flights, subtitle);
    gp << "unset output\nreset\nset datafile separator ','\n";
  }
  return gp.str();
}

}  // namespace hummingbird
