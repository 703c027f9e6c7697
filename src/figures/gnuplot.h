// The room of every figure: gnuplot runs here, as a child process fed a script on a pipe, with the
// look all our plots share. figures/plots.h draws a run's six plots, figures/sweep_plots.h a sweep's
// maps; both go through run_gnuplots, which shares the pictures among as many gnuplots as cores.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "platform/child_process.h"

namespace hummingbird {

struct PlotResult {
  std::vector<std::string> warnings;
  int stop_signal = 0;  // A stop request ended gnuplot.
  std::string error;    // A picture could not be written (a full disk): the run fails.
};
// A gnuplot started before its script is known, in DIR: while a sweep's flights fly, it loads its
// libraries and fonts (about 35 ms of each gnuplot's 100 to 200, then off the sweep's serial end)
// and reads the shared look. It waits on its stdin, costing nothing, until run_gnuplots feeds it; unused,
// it is ended with its owner. Never throws: one that cannot start is simply not there, and
// run_gnuplots starts its own (saying why, as ever).
class StartedGnuplot {
 public:
  explicit StartedGnuplot(const std::string& dir);
  const std::string& dir() const { return dir_; }
  // The running gnuplot, given away once; nullptr when it did not start or was taken.
  std::unique_ptr<ChildProcess> take() { return std::move(gp_); }

 private:
  std::string dir_;
  std::unique_ptr<ChildProcess> gp_;
};

// One picture: its script (after the shared look) and the files it writes. The look every plot shares
// is pngcairo 1000x600, sans 11, key outside right, grid, x label 'time t (s)'; a script may set
// others. It names files only relative to the gnuplot's DIR ('state.csv', 'plots/position.png'), so
// no user path ever reaches gnuplot's parser.
struct GnuplotPicture {
  std::string script;
  std::vector<std::string> files;
};
// Hands out the next picture (false when none is left). Several gnuplots drawing at once share one,
// so whichever is free first takes the next: one started late, or given a costly picture, draws fewer.
using NextPicture = std::function<bool(GnuplotPicture*)>;
// How run_gnuplot_pictures feeds gnuplot: every picture at once (a gnuplot drawing alone), or each
// once gnuplot has drawn the last (it prints a marker after each: gnuplots sharing one NextPicture).
enum class Feed { kAllAtOnce, kEachWhenDrawn };
// Runs gnuplot in DIR (DIR/plots is created) for the pictures next() hands out; none is started when
// there is none to draw. what names the output in the warnings (gnuplot missing or failing: the rest
// goes on). Every file a picture names must be a whole PNG (or PDF, by its extension) afterwards: a
// cut one is removed, and is an error when the disk is full, else a warning. started: a gnuplot
// started ahead in DIR, fed the pictures alone (it has read the look); else one is started here.
PlotResult run_gnuplot_pictures(const std::string& dir, const NextPicture& next, const std::string& what,
                                Feed feed, StartedGnuplot* started = nullptr);
// The start of a picture that stands alone, drawn in any gnuplot after any other: every setting back
// to gnuplot's defaults (`reset`; variables, functions and line types stay), then the shared look.
std::string standalone_picture_start();
// How many gnuplots draw n pictures when `asked` may (0: one per core this process may use,
// platform/cores.h): at most those cores (more would only queue) and the pictures, at least 1.
int gnuplot_processes(size_t pictures, int asked);
// Draws the pictures (each standing alone) with gnuplot_processes(pictures, processes) gnuplots in
// DIR. One gnuplot is fed them all at once, in order. Several take them the costliest first (by
// script size, a PNG counting twice: cairo rasterizes it and zlib packs it), each gnuplot the next
// once it has drawn its last, so the free one takes it. Their findings are merged. A picture that a
// failed or stopped gnuplot left cut is removed, so it cannot pass for a whole one. started:
// gnuplots started ahead in DIR, the k-th drawing with the k-th.
PlotResult run_gnuplots(const std::string& dir, const std::vector<GnuplotPicture>& pictures,
                        const std::string& what, int processes,
                        std::vector<StartedGnuplot>* started = nullptr);
// `NAME << TERM`, TEXT's lines, TERM: a gnuplot datablock holding TEXT as data, whatever its lines
// say. gnuplot ends a datablock at the first line that begins with its terminator, and reads what
// follows as commands (`system(...)`), so TERM is the first of EOD, EOD1, EOD2, ... that begins no
// line of TEXT: a file read back (a sweep's results.csv) cannot end its block early.
std::string datablock(const std::string& name, const std::string& text);
// The comparator's four errors on a log scale from DIR/compare.csv into DIR/plots/compare_errors.png.
PlotResult write_compare_plot(const std::string& dir, double tolerance);

}  // namespace hummingbird
