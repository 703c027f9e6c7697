// Homework problem 4's six plots (and, with a moving reference, the tracking error and the path seen
// from above and from the side) as one gnuplot script: each figure is written once, as a function of
// the page region it fills, and drawn three ways from the same text: alone as PNG, alone as PDF, and
// in two columns (2 x 3, or 2 x 4 with the reference's two) on plots/overview.png (and .pdf). Every
// plot area sits at the same fractions of its region (fixed margins), so they line up when tiled. Titles and legends use gnuplot's enhanced
// text for the homework's notation (o^0_1, v^0_{0,1}, theta, sigma), the same in both.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "figures/gnuplot.h"
#include "scene/scene.h"

namespace hummingbird {

// The target the position plot draws dashed, per component of o (m, frame 0): o_des of the
// controller's config, else z_des for o3, else the defaults of the shipped hover controllers
// (lqr_hover: the origin; pd_hover: o3 = 0, o1 and o2 not controlled); none for other controllers.
std::array<std::optional<double>, 3> plot_target(const Scene& scene, const std::string& controller);

// The files write_plots makes, relative to the run's folder: plots/<figure>.png and .pdf for the
// six figures, then with a moving reference (tracking: the scene's reference.moving()) for
// tracking_error and path, then plots/overview.png and plots/overview.pdf.
std::vector<std::string> plot_files(bool tracking = false);

// The pictures write_plots draws, in plot_files' order, each standing alone (in the run's folder,
// reading state.csv); public for tests.
std::vector<GnuplotPicture> plots_pictures(const Scene& scene, const std::string& controller);
// Their scripts one after the other, as one gnuplot would run them; public for tests.
std::string plots_script(const Scene& scene, const std::string& controller);

// The six plots of homework problem 4 and their overview from DIR/state.csv into DIR/plots, drawn by
// up to `processes` gnuplots at once (run_gnuplots; 0: one per core). By default every core: the
// plots are all a run does then. started: gnuplots started ahead in DIR (StartedGnuplot).
PlotResult write_plots(const Scene& scene, const std::string& dir, const std::string& controller,
                       int processes = 0, std::vector<StartedGnuplot>* started = nullptr);

// Text for gnuplot's enhanced mode inside a single-quoted string: the characters it would take for
// markup (_ ^ @ & ~ { } \) are escaped and a quote is doubled, so a name is shown as written.
std::string enhanced_literal(const std::string& text);

}  // namespace hummingbird
