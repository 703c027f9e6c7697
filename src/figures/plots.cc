// 1 a Region is a part of the page (screen fractions); margins() puts the plot area at fixed
//   fractions of it, so every figure's axes sit in the same place;
// 2 one function per figure writes its settings and plot commands for a region (input: two panels);
// 3 plots_pictures() draws each figure alone as PNG and as PDF, then all of them tiled on the
//   overview, each picture standing alone so that any free gnuplot can draw it.
// state.csv's columns (src/output/writers.cc): t, o 2-4, theta 5-7, v 8-10, w 11-13, u 14-17,
// sigma 18-21, ubar 22-25, then sigma_cmd 26-29 with motor lag, then with a moving reference o_des,
// v_des and yaw_des (7 columns). A moving reference adds two figures (tracking_error, path) and
// draws the position plot's dashed target from the o_des columns; a hover scene's plots are as
// they were.
#include "figures/plots.h"

#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "flight/target.h"

namespace hummingbird {
namespace {

// Columns of state.csv (1-based, as gnuplot counts).
constexpr int kColO = 2, kColTheta = 5, kColV = 8, kColW = 11, kColU = 14, kColSigma = 18,
              kColUbar = 22, kColAfterUbar = 26, kMotorCommandColumns = 4, kYawDesOffset = 6;

// A part of the page in screen fractions (gnuplot's "screen" coordinates: y up).
struct Region {
  double x0, y0, x1, y1;
};
// The plot area inside every region, as fractions of it: the same for all six, so they tile.
constexpr double kLeft = 0.10, kRight = 0.74, kBottom = 0.12, kTop = 0.89;
// The input figure's two panels: torques above, thrust below.
constexpr double kSplitTop = 0.53, kSplitBottom = 0.49;
// Pixel size of one figure alone, and the overview's page (two columns of three).
constexpr int kFigureW = 1000, kFigureH = 600, kOverviewTitleH = 50;

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// The plot area's margins at fractions left..right, bottom..top of a region, and the legend's place
// (right of the region's standard plot area, at its top).
std::string margins_at(const Region& r, double left, double right, double bottom, double top) {
  const double w = r.x1 - r.x0, h = r.y1 - r.y0;
  return "set lmargin at screen " + num(r.x0 + left * w) + "\nset rmargin at screen " +
         num(r.x0 + right * w) + "\nset bmargin at screen " + num(r.y0 + bottom * h) +
         "\nset tmargin at screen " + num(r.y0 + top * h) + "\nset key at screen " +
         num(r.x0 + (kRight + 0.02) * w) + ", " + num(r.y0 + top * h) +
         " left top Left reverse samplen 3\n";
}
std::string margins(const Region& r, double bottom = kBottom, double top = kTop) {
  return margins_at(r, kLeft, kRight, bottom, top);
}

struct Context {
  std::string subtitle;  // " - hover, lqr_hover", escaped for enhanced text.
  std::array<std::optional<double>, 3> target;
  int col_odes = 0;  // state.csv's column of o_des1 (yaw_des at +6); 0: the reference does not move.
};

// Settings every figure starts from (a figure changes only what it needs after these).
const char* kFigureDefaults =
    "set autoscale xy\nset format x '%g'\nset format y '%g'\nset xlabel 'time t (s)'\nunset y2tics\n"
    "set ytics mirror\nset autoscale xfix\n";

std::string series(int column, const std::string& title, int lt, bool held, const std::string& style = "lw 2") {
  return "'state.csv' using 1:" + std::to_string(column) + " skip 1 with " + (held ? "steps" : "lines") +
         " lt " + std::to_string(lt) + " " + style + " title '" + title + "'";
}

void position(std::ostream& gp, const Context& c, const Region& r) {
  gp << kFigureDefaults << margins(r) << "set title 'Position o@^0_1" << c.subtitle << "'\n"
     << "set ylabel 'position (m)'\nplot "
     << series(kColO, "o_1", 1, false) << ", " << series(kColO + 1, "o_2", 2, false) << ", "
     << series(kColO + 2, "o_3 (z down)", 3, false);
  if (c.col_odes) {  // The reference at each sample's time, dashed in each component's colour.
    for (int i = 0; i < 3; ++i)
      gp << ", " << series(c.col_odes + i, i ? "" : "o_{des} (dashed)", i + 1, false, "lw 1.5 dt (8,5)");
    gp << "\n";
    return;
  }
  bool first = true;
  for (int i = 0; i < 3; ++i) {
    if (!c.target[i]) continue;
    gp << ", " << num(*c.target[i]) << " with lines lt " << i + 1 << " lw 1.5 dt (8,5) title '"
       << (first ? "target (dashed)" : "") << "'";
    first = false;
  }
  gp << "\n";
}

void orientation(std::ostream& gp, const Context& c, const Region& r) {
  // Unwrapped: each step's change is taken in (-pi, pi], so a crossing of +-pi adds no 2 pi jump;
  // drawn in degrees (the only axis). gnuplot's comma operator carries the running angle per row.
  gp << kFigureDefaults << margins(r)
     << "set title 'Orientation: ZYX Euler angles {/Symbol q}, unwrapped" << c.subtitle << "'\n"
     << "set ylabel 'angle (deg)'\nplot ";
  const char* names[] = {"{/Symbol q}_1 (yaw, about z)", "{/Symbol q}_2 (pitch, about y)",
                         "{/Symbol q}_3 (roll, about x)"};
  for (int i = 0; i < 3; ++i) {
    const std::string a = "a" + std::to_string(i + 1), p = "p" + std::to_string(i + 1),
                      col = "column(" + std::to_string(kColTheta + i) + ")";
    // first<i> marks the curve's first row (set before each figure).
    gp << (i ? ", " : "") << "'state.csv' skip 1 using 1:(" << a << " = (first" << i + 1 << " ? " << col
       << " : " << a << " + wrap(" << col << " - " << p << ")), first" << i + 1 << " = 0, " << p << " = "
       << col << ", " << a << " * 180 / pi) with lines lt " << i + 1 << " lw 2 title '" << names[i] << "'";
  }
  gp << "\n";
}

void velocity(std::ostream& gp, const Context& c, const Region& r) {
  gp << kFigureDefaults << margins(r) << "set title 'Linear velocity v@^0_{0,1}" << c.subtitle << "'\n"
     << "set ylabel 'velocity (m/s)'\nplot " << series(kColV, "v_1", 1, false) << ", "
     << series(kColV + 1, "v_2", 2, false) << ", " << series(kColV + 2, "v_3", 3, false) << "\n";
}

void angular_velocity(std::ostream& gp, const Context& c, const Region& r) {
  gp << kFigureDefaults << margins(r) << "set title 'Angular velocity w@^1_{0,1}" << c.subtitle << "'\n"
     << "set ylabel 'angular velocity (rad/s)'\nplot " << series(kColW, "w_1", 1, false) << ", "
     << series(kColW + 1, "w_2", 2, false) << ", " << series(kColW + 2, "w_3", 3, false) << "\n";
}

// u (achieved, after bounding) as broad translucent steps, ubar (asked) dashed on top in the same
// colour: where they part, the bounding algorithm clipped.
std::string achieved_and_asked(int i) {
  const std::string n = std::to_string(i + 1);
  return series(kColU + i, "u_" + n, i + 1, true, "lw 5 lc rgb ucolor" + n) + ", " +
         series(kColUbar + i, "~u{.7-}_" + n + " (asked)", i + 1, true, "lw 1.5 dt (6,4)");
}

void input(std::ostream& gp, const Context& c, const Region& r) {
  // Torques above (no x labels, the title), thrust below sharing the time axis.
  gp << kFigureDefaults << margins(r, kSplitTop, kTop) << "set format x ''\nset xlabel ''\n"
     << "set title 'Input u: achieved (solid) and asked ~u{.7-} (dashed)" << c.subtitle << "'\n"
     << "set ylabel 'torque (N m)'\nplot ";
  for (int i = 0; i < 3; ++i) gp << (i ? ", " : "") << achieved_and_asked(i);
  gp << "\n" << kFigureDefaults << margins(r, kBottom, kSplitBottom) << "unset title\n"
     << "set ylabel 'thrust (N)'\nplot " << achieved_and_asked(3) << "\n";
}

void spin_rates(std::ostream& gp, const Context& c, const Region& r) {
  // Shaded: the periods in which some sigma_i is held at a limit (0 or sigma_max) by the bounding.
  gp << kFigureDefaults << margins(r) << "set title 'Propeller spin rates {/Symbol s}" << c.subtitle
     << "'\nset ylabel 'spin rate (rad/s)'\nset yrange [-0.05*smax:1.1*smax]\nplot "
     << "'state.csv' skip 1 using ($1+dt/2):(0):($1):($1+dt):(-0.05*smax):(saturated($1) ? 1.1*smax : 1/0) "
        "with boxxyerror fs transparent solid 0.18 noborder lc rgb '#E41A1C' "
        "title 'some {/Symbol s}_i at a limit'";
  for (int i = 0; i < 4; ++i)
    gp << ", " << series(kColSigma + i, "{/Symbol s}_" + std::to_string(i + 1), i + 1, true);
  gp << ", smax with lines dt 2 lw 1.5 lc 'black' title '{/Symbol s}_{max}', 0 with lines dt 3 lw 1.5 "
        "lc 'gray40' title '0'\n";
}

// The reference's figures (a moving reference only): how far from it, and the path seen from two sides.

void tracking_error(std::ostream& gp, const Context& c, const Region& r) {
  // |o - o_des| above (no x labels, the title), the yaw error below sharing the time axis.
  const std::string d = std::to_string(c.col_odes);
  gp << kFigureDefaults << margins(r, kSplitTop, kTop) << "set format x ''\nset xlabel ''\n"
     << "set title 'Tracking error: |o - o_{des}| and {/Symbol q}_1 - yaw_{des}" << c.subtitle << "'\n"
     << "set ylabel 'position error (m)'\nset yrange [0:*]\nplot 'state.csv' skip 1 using 1:(sqrt("
     << "(column(" << kColO << ") - column(" << d << "))**2 + (column(" << kColO + 1 << ") - column("
     << c.col_odes + 1 << "))**2 + (column(" << kColO + 2 << ") - column(" << c.col_odes + 2
     << "))**2)) with lines lt 1 lw 2 title '|o - o_{des}|'\n"
     << kFigureDefaults << margins(r, kBottom, kSplitBottom) << "unset title\n"
     << "set ylabel 'yaw error (rad)'\nplot 'state.csv' skip 1 using 1:(wrap(column(" << kColTheta
     << ") - column(" << c.col_odes + kYawDesOffset << "))) with lines lt 2 lw 2 title "
     << "'{/Symbol q}_1 - yaw_{des}, wrapped', 0 with lines dt 3 lw 1.5 lc 'gray40' notitle\n";
}

// The two views' plot areas (fractions of a region), side by side within the standard one.
constexpr double kTopViewRight = 0.40, kSideViewLeft = 0.49;

// One view of the path: flown (solid) and desired (dashed) with the start marked, columns x and y of
// state.csv (as gnuplot expressions of flown and desired), at the same scale on both axes: the ranges
// are the extents of both curves (gnuplot's stats), widened along one axis to the plot area's shape.
void path_view(std::ostream& gp, const Region& r, double left, double right, const std::string& fx,
               const std::string& fy, const std::string& dx, const std::string& dy, bool legend) {
  // The plot area's width / height in pixels: every region is 1000 x 600 pixels (alone or tiled).
  const double aspect = (right - left) * kFigureW / ((kTop - kBottom) * kFigureH);
  const std::string data = "'state.csv' skip 1 using ";
  gp << "stats " << data << fx << " name 'FX' nooutput\nstats " << data << dx << " name 'DX' nooutput\n"
     << "stats " << data << fy << " name 'FY' nooutput\nstats " << data << dy << " name 'DY' nooutput\n"
     << "xlo = min(FX_min, DX_min); xhi = max(FX_max, DX_max); ylo = min(FY_min, DY_min); "
        "yhi = max(FY_max, DY_max)\n"
     << "half = 1.1 * max(0.05, max((yhi - ylo) / 2, (xhi - xlo) / 2 / " << num(aspect) << "))\n"
     << "set xrange [(xlo + xhi) / 2 - half * " << num(aspect) << ":(xlo + xhi) / 2 + half * "
     << num(aspect) << "]\nset yrange [(ylo + yhi) / 2 - half:(ylo + yhi) / 2 + half]\n"
     << margins_at(r, left, right, kBottom, kTop) << (legend ? "" : "unset key\n") << "plot " << data << fx
     << ":" << fy << " with lines lt 1 lw 2 title 'flown', " << data << dx << ":" << dy
     << " with lines lc rgb '#D55E00' lw 1.5 dt (8,5) title 'desired (dashed)', " << data << fx << ":" << fy
     << " every ::0::0 with points pt 7 ps 1.6 lc 'black' title 'start'\n";
}

void path(std::ostream& gp, const Context& c, const Region& r) {
  // Frame 0 is z down: seen from above (looking along +o3), o1 points up the page and o2 right; seen
  // from the side (from +o2, looking along -o2), o1 points right and the altitude -o3 up.
  const auto col = [](int k) { return "(column(" + std::to_string(k) + "))"; };
  const auto up = [](int k) { return "(-column(" + std::to_string(k) + "))"; };
  const int d = c.col_odes;
  gp << kFigureDefaults << "set title 'Path from above" << c.subtitle << "'\n"
     << "set xlabel 'o_2 (m), right'\nset ylabel 'o_1 (m), up the page'\n";
  path_view(gp, r, kLeft, kTopViewRight, col(kColO + 1), col(kColO), col(d + 1), col(d), false);
  gp << "set title 'from the side (from +o_2)'\nset xlabel 'o_1 (m)'\nset ylabel 'altitude -o_3 (m)'\n";
  path_view(gp, r, kSideViewLeft, kRight, col(kColO), up(kColO + 2), col(d), up(d + 2), true);
}

using Figure = std::function<void(std::ostream&, const Context&, const Region&)>;
struct Named {
  const char* file;
  Figure draw;
};
// Homework 4's six, then with a moving reference the two of the reference.
std::vector<Named> figures(bool tracking) {
  std::vector<Named> f = {{"position", position}, {"orientation", orientation},
                          {"velocity", velocity}, {"angular_velocity", angular_velocity},
                          {"input", input},       {"spin_rates", spin_rates}};
  if (tracking) f.insert(f.end(), {{"tracking_error", tracking_error}, {"path", path}});
  return f;
}

// The overview page as PNG or as PDF (ext): two columns of figures, each cell the size of one figure
// alone, a title band above.
void overview(std::ostream& out, const std::string& ext, const std::vector<Named>& figs, const Context& c,
              const std::function<std::string(const Named&, const Region&)>& one) {
  const int rows = static_cast<int>((figs.size() + 1) / 2);
  const double page_h = double(rows) * kFigureH + kOverviewTitleH, band = kOverviewTitleH / page_h;
  char pdf[96];
  std::snprintf(pdf, sizeof pdf, "set terminal pdfcairo size 20in,%.4gin enhanced font 'sans,11'\n", page_h / 100);
  const std::string png = "set terminal pngcairo size " + std::to_string(2 * kFigureW) + "," +
                          std::to_string(static_cast<int>(page_h)) + " enhanced font 'sans,11'\n";
  out << (ext == ".png" ? png : std::string(pdf)) << "set output 'plots/overview" << ext << "'\n"
      << "set multiplot title 'Homework 4" + c.subtitle + "' font 'sans,16'\n";
  for (size_t k = 0; k < figs.size(); ++k) {
    const int col = static_cast<int>(k % 2), row = static_cast<int>(k / 2);
    const double h = (1 - band) / rows;
    out << one(figs[k], {col * 0.5, (rows - 1 - row) * h, (col + 1) * 0.5, (rows - row) * h});
  }
  out << "unset multiplot\nunset output\n";
}

// state.csv's column of o_des1 for this scene; 0 when the reference does not move.
int odes_column(const Scene& scene) {
  if (!scene.reference.moving()) return 0;
  return kColAfterUbar + (scene.effects.motors.on() ? kMotorCommandColumns : 0);
}

}  // namespace

std::string enhanced_literal(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '\'') {
      out += "''";
      continue;
    }
    // A newline would end the single-quoted string and the command; any control character is shown
    // as a space.
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      out += ' ';
      continue;
    }
    if (std::string("_^@&~{}\\").find(ch) != std::string::npos) out += '\\';
    out += ch;
  }
  return out;
}

std::array<std::optional<double>, 3> plot_target(const Scene& scene, const std::string& controller) {
  // The numbers are the flight's target (flight/target.h); which of them are drawn follows what the
  // controller steers.
  // A scene that names its reference is drawn whole; else the shipped hover controllers' own
  // (pd_hover steers only o3).
  const Eigen::Vector3d o = flight_target(scene).o;
  std::array<std::optional<double>, 3> t;
  if (scene.reference.given || controller == "lqr_hover") {
    t = {o(0), o(1), o(2)};
  } else if (controller == "pd_hover") {
    t[2] = o(2);
  }
  return t;
}

std::vector<std::string> plot_files(bool tracking) {
  std::vector<std::string> files;
  for (const Named& f : figures(tracking))
    for (const char* ext : {".png", ".pdf"}) files.push_back(std::string("plots/") + f.file + ext);
  files.push_back("plots/overview.png");
  files.push_back("plots/overview.pdf");
  return files;
}

std::vector<GnuplotPicture> plots_pictures(const Scene& scene, const std::string& controller) {
  Context c;
  c.subtitle = " — " + enhanced_literal(scene.name) + ", " + enhanced_literal(controller);
  c.target = plot_target(scene, controller);
  c.col_odes = odes_column(scene);
  std::ostringstream preamble;
  preamble << standalone_picture_start() << "dt = " << num(scene.simulation.dt)
           << "\nsmax = " << num(scene.vehicle.sigma_max) << "\n"
           << "wrap(d) = d - 2*pi*floor((d + pi)/(2*pi))\n"
           << "min(a, b) = a < b ? a : b\nmax(a, b) = a > b ? a : b\n"
           << "limit(s) = (s >= smax*(1 - 1e-9) || s <= 0)\n"
           << "saturated(t) = limit(column(" << kColSigma << ")) || limit(column(" << kColSigma + 1
           << ")) || limit(column(" << kColSigma + 2 << ")) || limit(column(" << kColSigma + 3 << "))\n"
           << "first1 = 1\nfirst2 = 1\nfirst3 = 1\n"
           // A colour-blind-safe palette (Okabe and Ito), one colour per index i of o_i, u_i, sigma_i.
           << "set linetype 1 lc rgb '#0072B2'\nset linetype 2 lc rgb '#D55E00'\n"
           << "set linetype 3 lc rgb '#009E73'\nset linetype 4 lc rgb '#CC79A7'\n"
           << "ucolor1 = '#A00072B2'\nucolor2 = '#A0D55E00'\nucolor3 = '#A0009E73'\nucolor4 = '#A0CC79A7'\n"
           << "set border lw 1.2 lc 'black'\nset grid lc rgb '#D8D8D8' lw 1 dt 1\n";
  const std::string common = preamble.str();
  auto one = [&](const Named& f, const Region& r) {
    std::ostringstream s;
    s << "first1 = 1; first2 = 1; first3 = 1\n";
    f.draw(s, c, r);
    return s.str();
  };
  const std::vector<Named> figs = figures(c.col_odes != 0);
  const char* kPng = "set terminal pngcairo size 1000,600 enhanced font 'sans,11'\n";
  const char* kPdf = "set terminal pdfcairo size 10in,6in enhanced font 'sans,11'\n";
  std::vector<GnuplotPicture> pictures;
  for (const Named& f : figs)
    for (const auto& [terminal, ext] : {std::pair{kPng, ".png"}, std::pair{kPdf, ".pdf"}}) {
      const std::string file = std::string("plots/") + f.file + ext;
      pictures.push_back({common + terminal + "set output '" + file + "'\nset multiplot\n" +
                              one(f, {0, 0, 1, 1}) + "unset multiplot\nunset output\n",
                          {file}});
    }
  for (const char* ext : {".png", ".pdf"}) {
    std::ostringstream out;
    overview(out, ext, figs, c, one);
    pictures.push_back({common + out.str(), {std::string("plots/overview") + ext}});
  }
  return pictures;
}

std::string plots_script(const Scene& scene, const std::string& controller) {
  std::string script;
  for (const GnuplotPicture& p : plots_pictures(scene, controller)) script += p.script;
  return script;
}

PlotResult write_plots(const Scene& scene, const std::string& dir, const std::string& controller,
                       int processes, std::vector<StartedGnuplot>* started) {
  return run_gnuplots(dir, plots_pictures(scene, controller), "plots", processes, started);
}

}  // namespace hummingbird
