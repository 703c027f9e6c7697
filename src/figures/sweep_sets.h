// The figures' view of a sweep's results (internal to the figures room): each controller's rows of a
// results.csv as one SweepSet, the colour scale its maps share, how each verdict is shown, and the
// scripts drawn from sets: a region-of-attraction map (alone, or several side by side on one scale),
// the one-axis figure (one set, or several on aligned panels), the random samples' scatter. A set names
// its data as gnuplot reads it: 'results.csv' in the folder gnuplot runs in, or a datablock ($sweep1)
// holding a results.csv's text, so no path from the user ever reaches gnuplot's parser.
#pragma once

#include <cmath>
#include <iosfwd>
#include <string>
#include <vector>

#include "sweep/sweep.h"

namespace hummingbird {

// One row of results.csv, as far as the figures need it.
struct SweepRow {
  std::vector<double> values;  // Of each axis.
  bool success = false;
  std::string verdict;         // flight_verdict() (sweep.h).
  double settle_time = -1;     // < 0: not settled.
  double tracking_rms = NAN;   // m; a tracking sweep's only (NaN: none).
};

// One controller's flights of a sweep.
struct SweepSet {
  const Sweep* sweep = nullptr;  // Its axes, kind (grid, random), whether it tracks, its name.
  std::string source;            // gnuplot's data: 'results.csv' or $sweepN (with the header line).
  long lo = 0, hi = 0;           // Its rows: lo <= index < hi.
  std::vector<SweepRow> rows;
  std::string name;              // The controller ("label: controller" in an overlay).
  bool base_known = true;        // sweep->base is the base scene (its point is marked on a map).
  long successes() const;
  // The title of its picture: sweep, name, how many succeed.
  std::string title() const;
  // gnuplot's columns (1-based) as expressions: axis i, success, the colour measure (settle time in
  // s, or tracking RMS in cm when the sweep tracks), and is(v): the row's verdict is v.
  std::string col(size_t i) const;
  std::string S() const;
  std::string M() const;
  std::string is(const std::string& verdict) const;
  // gnuplot's `using` of this set's rows that pass `when`, else 1/0 (skipped).
  std::string rows_where(const std::string& when, const std::string& x) const;
  const char* measure() const;  // "settle time (s)" or "tracking RMS (cm)".
};

// The range of the successes' colour measure over every set: the one scale all their maps share.
struct ColourScale {
  double lo = 0, hi = 1;
};
ColourScale shared_scale(const std::vector<const SweepSet*>& sets);

// Reads results.csv's text into one set per controller (index / points); false when its header is not
// one of this sweep.
bool read_sweep_sets(std::istream& results, const Sweep& sweep, const std::vector<std::string>& controllers,
                     const std::string& source, std::vector<SweepSet>* sets);

// How the figures show each verdict (kVerdicts' order): its axis label, its legend text (what the shade
// means) and colour.
struct VerdictStyle {
  const char* verdict;
  const char* label;
  const char* meaning;
  const char* colour;
};
const std::vector<VerdictStyle>& verdict_styles();
long verdict_count(const SweepSet& s, const std::string& verdict);

// Text helpers of the sweep scripts: a gnuplot double-quoted string (shown with noenhanced; its
// backslashes, double quotes and backquotes escaped, so it holds any text and runs nothing), a
// number as results.csv writes it, one with 6 significant digits (legends), a percentage.
std::string quoted(const std::string& s);
std::string num(double x);
std::string rounded(double x);
std::string percent(long part, long whole);

// An axis label in gnuplot's enhanced text for a single-quoted string: the key's quantity
// (scene_quantities.h), "initial roll θ_{3} (deg)", or the key as written.
std::string axis_label(const std::string& key);
// The key's unit ("" when unknown or a pure number).
std::string axis_unit(const std::string& key);

// The region-of-attraction map of one set alone (its legend counting each verdict below, the colour
// box beside), on the scale given.
void map_script(std::ostream& gp, const SweepSet& s, const ColourScale& scale);
// Several sets' maps side by side on one page and one scale, one colour box and one legend saying what
// each shade means; title: the page's. width, height: the page's size in pixels (map_page_size).
void maps_script(std::ostream& gp, const std::vector<const SweepSet*>& sets, const ColourScale& scale,
                 const std::string& title);
void map_page_size(size_t sets, int* width, int* height);
// The one-axis figure: each set's verdicts on a strip of its own above, every set's successes' measure
// below (one colour per set when several), every panel's plot area at the same left and right edges.
void one_axis_script(std::ostream& gp, const std::vector<const SweepSet*>& sets, const std::string& title);
void one_axis_page_size(size_t sets, int* width, int* height);
// Random samples of two or more axes: the two keys most related to success, each flight a point in its
// verdict's colour.
void scatter_script(std::ostream& gp, const SweepSet& s);

// The PNG and PDF terminals of a page of width x height pixels (a PDF inch is 100 pixels).
std::string png_terminal(int width, int height);
std::string pdf_terminal(int width, int height);

}  // namespace hummingbird
