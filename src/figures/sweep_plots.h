// The pictures of a sweep (issue 10, section 3), drawn by gnuplot from DIR/results.csv into
// DIR/plots/, one per controller, with the look of the six plots of `run` (media.h):
// - a grid of two axes: plots/roa_<controller>.png, the region-of-attraction map: one cell per
//   flight at (first axis, second axis), coloured by settle time where the flight succeeded (by its
//   tracking RMS, m, when the sweep tracks: results.csv has tracking_rms), else in the colour of its
//   verdict (near miss, far, crashed, diverged, error) and crossed; the legend counts each verdict;
//   the base scene's own point is marked when it is known; a tracking map of at most
//   kMaxLabelledCells cells writes each completed flight's tracking RMS (cm) in its cell instead of
//   crossing the failures;
// - one axis (grid or random): plots/sweep_<controller>.png, each flight's verdict above and the
//   successes' settle time (or tracking RMS) below, against the axis;
// - random samples of two or more axes: plots/scatter_<controller>.png, the two keys most related to
//   success (see sweep_influence) as x and y, each flight a point in its verdict's colour.
// A grid of three or more axes gets no picture (results.csv has it all). gnuplot missing or failing
// is a warning, a picture cut short by a full disk an error (PlotResult).
#pragma once

#include <string>
#include <vector>

#include "figures/gnuplot.h"
#include "figures/sweep_axes.h"
#include "sweep/sweep.h"

namespace hummingbird {

// The pictures write_sweep_plots draws for this sweep, relative to DIR ("plots/roa_lqr_hover.png").
// controllers: the controllers' names, in the sweep's order.
std::vector<std::string> sweep_plot_files(const Sweep& sweep, const std::vector<std::string>& controllers);

// Cells of a tracking map at most that carry their tracking RMS as a number.
constexpr long kMaxLabelledCells = 200;

// The gnuplot script of the pictures from DIR/results.csv (run in DIR); "" when results.csv cannot
// be read back as this sweep's. Public for tests.
std::string sweep_plots_script(const Sweep& sweep, const std::vector<std::string>& controllers,
                               const std::string& dir);

// Reads DIR/results.csv (as run_sweep, sweep/sweep_job.h, writes it) and draws sweep_plot_files into DIR/plots.
// Never throws: a results.csv that cannot be read is a warning.
PlotResult write_sweep_plots(const Sweep& sweep, const std::vector<std::string>& controllers,
                             const std::string& dir);

}  // namespace hummingbird
