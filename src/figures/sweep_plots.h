// The pictures of a sweep (issue 10, section 3), drawn by gnuplot from DIR/results.csv into
// DIR/plots/, one per controller, with the look of the six plots of `run` (media.h):
// - a grid of two axes: plots/roa_<controller>.png, the region-of-attraction map: one cell per
//   flight at (first axis, second axis), coloured by settle time where the flight succeeded, else in
//   the colour of its verdict (near miss, far, crashed, diverged, error) and crossed; the legend
//   counts each verdict; the base scene's own point is marked when it is known;
// - one axis (grid or random): plots/sweep_<controller>.png, each flight's verdict above and the
//   successes' settle time below, against the axis;
// - random samples of two or more axes: plots/scatter_<controller>.png, the two keys most related to
//   success (see sweep_influence) as x and y, each flight a point in its verdict's colour.
// A grid of three or more axes gets no picture (results.csv has it all). gnuplot missing or failing
// is a warning, a picture cut short by a full disk an error (PlotResult).
#pragma once

#include <string>
#include <vector>

#include "figures/gnuplot.h"
#include "sweep/sweep.h"

namespace hummingbird {

// The pictures write_sweep_plots draws for this sweep, relative to DIR ("plots/roa_lqr_hover.png").
// controllers: the controllers' names, in the sweep's order.
std::vector<std::string> sweep_plot_files(const Sweep& sweep, const std::vector<std::string>& controllers);

// Reads DIR/results.csv (as run_sweep, sweep/sweep_job.h, writes it) and draws sweep_plot_files into DIR/plots.
// Never throws: a results.csv that cannot be read is a warning.
PlotResult write_sweep_plots(const Sweep& sweep, const std::vector<std::string>& controllers,
                             const std::string& dir);

// An axis label: the key and, when known from its last name, its unit ("initial_state.theta_deg[2]
// (deg)", "plant.vehicle.mass (kg)", "plant.vehicle.kF_scale (x nominal)"; unknown keys get none).
std::string sweep_axis_label(const std::string& key);

// How strongly success (0/1) depends on the values x of one axis: the larger of |r(x, success)| and
// |r(|x - mean x|, success)| (Pearson r), so an axis whose both ends fail (a symmetric region, as
// for an initial angle) counts as well as a one-sided one. 0 when either does not vary.
double sweep_influence(const std::vector<double>& x, const std::vector<bool>& success);

// The fields of one results.csv row (no quoting: results.csv holds none), a trailing empty one kept.
std::vector<std::string> split_csv_row(const std::string& line);

}  // namespace hummingbird
