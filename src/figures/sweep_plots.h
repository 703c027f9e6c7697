// The pictures of a sweep (issue 10, section 3; issue 22), drawn by gnuplot from DIR/results.csv into
// DIR/plots/, each as PNG and as PDF, with the look of the six plots of `run`. Axes are titled with
// each key's quantity, symbol and unit (scene/scene_quantities.h: "initial roll θ3 (deg)"); the
// legends say what each verdict's shade means.
// - a grid of two axes: plots/roa_<controller>.png, the region-of-attraction map: one cell per
//   flight at (first axis, second axis), coloured by settle time where the flight succeeded (by its
//   tracking RMS, m, when the sweep tracks: results.csv has tracking_rms), else in the colour of its
//   verdict (near miss, far, crashed, diverged, error) and crossed; the legend counts each verdict;
//   the base scene's own point is marked when it is known; a tracking map of at most
//   kMaxLabelledCells cells writes each completed flight's tracking RMS (cm) in its cell instead of
//   crossing the failures. Every controller's map has the same colour scale (cbrange: the measure's
//   range over all controllers' successes), and with two or more controllers plots/roa.png shows
//   them side by side on it, with one colour box and one legend;
// - one axis (grid or random): plots/sweep_<controller>.png, each flight's verdict above and the
//   successes' settle time (or tracking RMS) below, against the axis, the two panels' plot areas at
//   the same left and right edges; with two or more controllers plots/sweep.png stacks a verdict
//   strip per controller above one panel of every controller's curve;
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

// The pictures write_sweep_plots draws for this sweep, relative to DIR ("plots/roa_lqr_hover.png",
// then ".pdf"; the controllers' own first, then roa.png or sweep.png). controllers: the controllers'
// names, in the sweep's order.
std::vector<std::string> sweep_plot_files(const Sweep& sweep, const std::vector<std::string>& controllers);

// Cells of a tracking map at most that carry their tracking RMS as a number.
constexpr long kMaxLabelledCells = 200;

// The gnuplot script of the pictures from DIR/results.csv (run in DIR); "" when results.csv cannot
// be read back as this sweep's. Public for tests.
std::string sweep_plots_script(const Sweep& sweep, const std::vector<std::string>& controllers,
                               const std::string& dir);

// How many gnuplot processes write_sweep_plots draws this sweep's pictures with, asked for processes:
// at most the cores and the pictures, at least 1.
int sweep_plot_processes(const Sweep& sweep, const std::vector<std::string>& controllers, int processes);

// Reads DIR/results.csv (as run_sweep, sweep/sweep_job.h, writes it) and draws sweep_plot_files into
// DIR/plots. Never throws: a results.csv that cannot be read is a warning. With processes >= 2 (a sweep's
// --jobs times its ranks) sweep_plot_processes gnuplots draw at once (run_gnuplots: the costliest picture
// first, each to whichever gnuplot has drawn its last): the maps are the serial end of a sweep.
// started: gnuplots started ahead in DIR (StartedGnuplot).
PlotResult write_sweep_plots(const Sweep& sweep, const std::vector<std::string>& controllers,
                             const std::string& dir, int processes = 1,
                             std::vector<StartedGnuplot>* started = nullptr);

// One sweep's output folder for `hummingbird plot`: its sweep as its sweep.json resolved it (name, axes,
// random, whether it tracks; its base scene is not known), its controllers in order and results.csv's
// text.
struct SweepFolder {
  std::string label;
  Sweep sweep;
  std::vector<std::string> controllers;
  std::string results;
};
// The picture of several sweeps together: plots/sweep.png and .pdf (every sweep varies the same one
// key: a verdict strip per controller of each, their curves on one panel) or plots/roa.png and .pdf
// (2-axis grids: every map side by side on one colour scale). Empty when they are not all of one of
// these kinds.
std::vector<std::string> sweep_overlay_files(const std::vector<SweepFolder>& folders);
// Its script, the results as datablocks ("" when results.csv's text is not its sweep's).
std::string sweep_overlay_script(const std::vector<SweepFolder>& folders);

}  // namespace hummingbird
