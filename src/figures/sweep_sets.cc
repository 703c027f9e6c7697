// The sets of a sweep's results, their shared scale, the verdicts' look and the text helpers of every
// sweep script (sweep_sets.h).
#include "figures/sweep_sets.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <istream>

#include "figures/plots.h"
#include "figures/sweep_axes.h"
#include "output/writers.h"
#include "scene/scene_quantities.h"

namespace hummingbird {

long SweepSet::successes() const {
  return std::count_if(rows.begin(), rows.end(), [](const SweepRow& r) { return r.success; });
}

std::string SweepSet::title() const {
  const long n = static_cast<long>(rows.size()), ok = successes();
  return sweep->name + ": " + name + "\n" + std::to_string(ok) + " of " + std::to_string(n) +
         " flights succeed (" + percent(ok, n) + ")";
}

// ("($3)": gnuplot takes a bare "$3" in a using spec for an error.)
std::string SweepSet::col(size_t i) const { return "($" + std::to_string(3 + i) + ")"; }
std::string SweepSet::S() const { return "$" + std::to_string(sweep->axes.size() + 5); }
// The tracking RMS is results.csv's column after saturation_fraction (m, drawn in cm, the unit the
// cells' numbers are written in); the settle time follows success.
std::string SweepSet::M() const {
  if (sweep->tracks) return "100 * $" + std::to_string(sweep->axes.size() + 12);
  return "$" + std::to_string(sweep->axes.size() + 6);
}
std::string SweepSet::is(const std::string& v) const {
  return "strcol(" + std::to_string(sweep->axes.size() + 4) + ") eq '" + v + "'";
}
std::string SweepSet::rows_where(const std::string& when, const std::string& x) const {
  return source + " skip 1 using (($1 >= " + std::to_string(lo) + " && $1 < " + std::to_string(hi) +
         (when.empty() ? "" : " && " + when) + ") ? " + x + " : 1/0)";
}
const char* SweepSet::measure() const { return sweep->tracks ? "tracking RMS (cm)" : "settle time (s)"; }

ColourScale shared_scale(const std::vector<const SweepSet*>& sets) {
  double lo = INFINITY, hi = -INFINITY;
  for (const SweepSet* s : sets)
    for (const SweepRow& r : s->rows) {
      const double m = s->sweep->tracks ? 100 * r.tracking_rms : r.settle_time;  // As M() draws it.
      if (r.success && m >= 0) lo = std::min(lo, m), hi = std::max(hi, m);
    }
  if (lo > hi) return {0, 1};
  if (lo == hi) return {lo - 0.5, hi + 0.5};
  return {lo, hi};
}

bool read_sweep_sets(std::istream& in, const Sweep& sweep, const std::vector<std::string>& controllers,
                     const std::string& source, std::vector<SweepSet>* sets) {
  const size_t n = sweep.axes.size();
  const long points = sweep.points();
  const size_t fields = n + (sweep.tracks ? 13 : 12);  // A tracking sweep's tracking_rms, before integrator_steps.
  std::string line;
  if (!in || !std::getline(in, line) || split_csv_row(line).size() != fields) return false;
  sets->clear();
  for (size_t c = 0; c < controllers.size(); ++c) {
    SweepSet s;
    s.sweep = &sweep;
    s.source = source;
    s.lo = static_cast<long>(c) * points;
    s.hi = s.lo + points;
    s.name = controllers[c];
    sets->push_back(s);
  }
  while (std::getline(in, line)) {
    const auto f = split_csv_row(line);
    if (f.size() != fields) continue;
    const long index = std::strtol(f[0].c_str(), nullptr, 10);
    const long c = index / points;
    if (index < 0 || c >= static_cast<long>(sets->size())) continue;
    SweepRow r;
    for (size_t i = 0; i < n; ++i) r.values.push_back(std::strtod(f[2 + i].c_str(), nullptr));
    r.verdict = f[n + 3];
    r.success = f[n + 4] == "1";
    r.settle_time = f[n + 5].empty() ? -1 : std::strtod(f[n + 5].c_str(), nullptr);
    if (sweep.tracks && !f[n + 11].empty()) r.tracking_rms = std::strtod(f[n + 11].c_str(), nullptr);
    (*sets)[static_cast<size_t>(c)].rows.push_back(r);
  }
  return true;
}

const std::vector<VerdictStyle>& verdict_styles() {
  static const std::vector<VerdictStyle> kStyles = {
      {"success", "success", "success: met the criterion", "#1a9850"},
      {"near_miss", "near miss", "near miss: missed the criterion by < 10×", "#c8c8c8"},
      {"far", "far", "far: missed the criterion by > 10×", "#f4a582"},
      {"crashed", "crashed", "crashed: hit the ground", "#8c510a"},
      {"diverged", "diverged", "diverged: beyond the limits of |o|, |v| or |w|", "#5a5a5a"},
      {"error", "error", "error: controller failed, or values refused", "#9e0142"},
  };
  return kStyles;
}

long verdict_count(const SweepSet& s, const std::string& verdict) {
  return std::count_if(s.rows.begin(), s.rows.end(), [&](const SweepRow& r) { return r.verdict == verdict; });
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\\' || c == '"') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '`') {
      // gnuplot runs `...` inside double quotes as a shell command; \140 is a backquote, run as none.
      out += "\\140";
    } else if (static_cast<unsigned char>(c) >= 0x20) {
      out += c;
    }
  }
  return out + "\"";
}

std::string num(double x) { return format_double(x); }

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

std::string axis_label(const std::string& key) {
  const std::optional<Quantity> q = scene_quantity(key);
  if (!q) return enhanced_literal(key);
  std::string label = enhanced_literal(q->name);
  if (!q->symbol.empty())
    label += " " + enhanced_literal(q->symbol) + (q->subscript.empty() ? "" : "_{" + enhanced_literal(q->subscript) + "}");
  else if (!q->subscript.empty())
    label += " " + enhanced_literal(q->subscript);
  return q->unit.empty() ? label : label + " (" + enhanced_literal(q->unit) + ")";
}

std::string axis_unit(const std::string& key) {
  const std::optional<Quantity> q = scene_quantity(key);
  return q ? q->unit : "";
}

std::string png_terminal(int width, int height) {
  return "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
         " enhanced font 'sans,11'\n";
}

std::string pdf_terminal(int width, int height) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "set terminal pdfcairo size %.4gin,%.4gin enhanced font 'sans,11'\n", width / 100.0,
                height / 100.0);
  return buf;
}

}  // namespace hummingbird
