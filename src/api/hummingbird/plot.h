// `hummingbird plot`: several output folders drawn together. Run folders (state.csv and summary.json,
// as `hummingbird run`, write_flight or a sweep's flights/<index>/ leave them) are overlaid on the six
// figures of homework problem 4 and the path, one colour per flight; sweep folders (sweep.json and
// results.csv) have their one-axis curves overlaid, or their maps drawn side by side on one colour
// scale. Everything is written as PNG and PDF into an output folder of its own, kept like every
// command's (output/output_folder.h): plots/, plot.json (the folders and labels) and plot.gp (the
// gnuplot script, with the numbers in it: edit it and run `gnuplot plot.gp` there to draw again).
#pragma once

#include <string>
#include <vector>

namespace hummingbird::api {

struct PlotRequest {
  std::vector<std::string> folders;  // At least one; all runs, or all sweeps.
  std::string out;                   // Default output/plot.
  // One legend entry per folder; empty: each folder's name (its path as given when two names are
  // the same).
  std::vector<std::string> labels;
  bool force = false;  // Write beside files the plot command did not write (left untouched).
};

struct PlotReport {
  std::string out;                    // The output folder, as given or the default.
  std::string kind;                   // "flights" or "sweeps".
  std::vector<std::string> files;     // The pictures written, relative to out.
  std::vector<std::string> warnings;  // gnuplot missing or failing, a sweep that did not finish.
  int stop_signal = 0;                // A stop request ended gnuplot; nothing was put in place.
  std::string error;                  // Not every picture was drawn (gnuplot failed), or they could not
                                      // be written or put in place (a full disk).
};

// Reads the folders, draws them and puts the pictures in place. Throws InputError (bad input, nothing
// written): a folder Hummingbird did not write (naming the file and what was expected), a run folder
// without state.csv, run and sweep folders mixed, sweeps that cannot share a picture (other keys, a
// grid of three axes, random samples of two or more, tracking beside settling), a label count other
// than the folders'. Throws OutputError when the output folder is refused (it holds files the plot
// command did not write, it is locked, it cannot be made) and StopRequested when a stop request came
// while it was examined. A failure after that (a full disk, a picture gnuplot did not draw) is
// PlotReport::error; then, as after a stop request or without gnuplot (no pictures), the output folder
// is left as it was.
PlotReport plot(const PlotRequest& request);

}  // namespace hummingbird::api
