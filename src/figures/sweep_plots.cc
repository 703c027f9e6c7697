// The sweep's pictures: results.csv is read here once (counts, ranges, the scatter's two keys) into one
// set per controller (figures/sweep_sets.h), and gnuplot draws every picture from results.csv itself,
// selecting one controller's rows by their index range (index = controller * points + point), so no
// name from the sweep reaches gnuplot's parser except as a quoted title or label. Each picture is
// drawn twice from one text, as PNG and as PDF.
#include "figures/sweep_plots.h"

#include <cctype>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "figures/sweep_sets.h"

namespace hummingbird {

namespace {

// A file name part: letters, digits, '_', '-', '.'; anything else '_'.
std::string safe_name(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  if (out.empty() || out[0] == '.') out = "_" + out;
  return out;
}

// The file name part of each controller, unique (a repeated name gets _2, _3, ...).
std::vector<std::string> controller_stems(const std::vector<std::string>& controllers) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (const std::string& c : controllers) {
    std::string stem = safe_name(c);
    for (int k = 2; used.count(stem); ++k) stem = safe_name(c) + "_" + std::to_string(k);
    used.insert(stem);
    out.push_back(stem);
  }
  return out;
}

enum class Kind { kNone, kMap, kOneAxis, kScatter };
Kind kind_of(const Sweep& sweep) {
  const size_t n = sweep.axes.size();
  if (n == 1) return Kind::kOneAxis;
  if (n == 2 && !sweep.random) return Kind::kMap;
  if (n >= 2 && sweep.random) return Kind::kScatter;
  return Kind::kNone;
}

// The sweep's maps are 900 x 700 pixels (9 x 7 in).
constexpr int kMapW = 900, kMapH = 700;

// Where each picture's script begins: every one starts from a reset, so each stands alone.
constexpr const char* kPictureStart = "reset\nset datafile separator ','\n";

// The same picture as PNG and as PDF: the terminal, the output, the body.
void both(std::ostream& gp, const std::string& stem, int w, int h, const std::function<void(std::ostream&)>& body) {
  for (const bool pdf : {false, true}) {
    gp << kPictureStart << (pdf ? pdf_terminal(w, h) : png_terminal(w, h))
       << "set output '" << stem << (pdf ? ".pdf" : ".png") << "'\n";
    body(gp);
    gp << "unset output\n";
  }
}

}  // namespace

std::vector<std::string> sweep_plot_files(const Sweep& sweep, const std::vector<std::string>& controllers) {
  const Kind kind = kind_of(sweep);
  if (kind == Kind::kNone) return {};
  const std::string prefix = kind == Kind::kMap ? "roa" : kind == Kind::kOneAxis ? "sweep" : "scatter";
  std::vector<std::string> stems;
  for (const std::string& stem : controller_stems(controllers)) stems.push_back("plots/" + prefix + "_" + stem);
  // Every controller on one page (safe_name never makes an empty stem, so "roa" is no controller's).
  if (controllers.size() >= 2 && kind != Kind::kScatter) stems.push_back("plots/" + prefix);
  std::vector<std::string> files;
  for (const std::string& s : stems)
    for (const char* ext : {".png", ".pdf"}) files.push_back(s + ext);
  return files;
}

std::string sweep_plots_script(const Sweep& sweep, const std::vector<std::string>& controllers,
                               const std::string& dir) {
  const std::vector<std::string> files = sweep_plot_files(sweep, controllers);
  std::vector<SweepSet> sets;
  std::ifstream in(dir + "/results.csv");
  if (files.empty() || !read_sweep_sets(in, sweep, controllers, "'results.csv'", &sets)) return "";
  std::vector<const SweepSet*> all;
  for (const SweepSet& s : sets) all.push_back(&s);
  const ColourScale scale = shared_scale(all);  // One scale for every controller's map.
  const Kind kind = kind_of(sweep);
  std::ostringstream gp;
  for (size_t c = 0; c < sets.size(); ++c) {
    const SweepSet& s = sets[c];
    const std::string stem = files[2 * c].substr(0, files[2 * c].size() - 4);
    if (kind == Kind::kMap) {
      both(gp, stem, kMapW, kMapH, [&](std::ostream& o) { map_script(o, s, scale); });
    } else if (kind == Kind::kOneAxis) {
      int w = 0, h = 0;
      one_axis_page_size(1, &w, &h);
      both(gp, stem, w, h, [&](std::ostream& o) { one_axis_script(o, {&s}, s.title()); });
    } else {
      both(gp, stem, kMapW, kMapH, [&](std::ostream& o) { scatter_script(o, s); });
    }
  }
  if (files.size() > 2 * sets.size()) {
    const std::string stem = files.back().substr(0, files.back().size() - 4);
    const std::string title = sweep.name + ": " + std::to_string(sets.size()) + " controllers";
    int w = 0, h = 0;
    if (kind == Kind::kMap) {
      map_page_size(all.size(), &w, &h);
      both(gp, stem, w, h, [&](std::ostream& o) { maps_script(o, all, scale, title + ", one colour scale"); });
    } else {
      one_axis_page_size(all.size(), &w, &h);
      both(gp, stem, w, h, [&](std::ostream& o) { one_axis_script(o, all, title); });
    }
  }
  return gp.str();
}

namespace {

// The script cut at each picture's start; the file is the one its `set output` names.
std::vector<GnuplotPicture> pictures_of(const std::string& script) {
  std::vector<GnuplotPicture> out;
  const std::string start = kPictureStart;
  for (size_t at = script.find(start); at != std::string::npos;) {
    const size_t next = script.find(start, at + start.size());
    GnuplotPicture p{script.substr(at, next == std::string::npos ? std::string::npos : next - at), {}};
    const size_t o = p.script.find("set output '");
    if (o != std::string::npos) {
      const size_t b = o + 12;
      p.files.push_back(p.script.substr(b, p.script.find('\'', b) - b));
    }
    out.push_back(std::move(p));
    at = next;
  }
  return out;
}

}  // namespace

int sweep_plot_processes(const Sweep& sweep, const std::vector<std::string>& controllers, int processes) {
  return gnuplot_processes(sweep_plot_files(sweep, controllers).size(), processes);
}

PlotResult write_sweep_plots(const Sweep& sweep, const std::vector<std::string>& controllers,
                             const std::string& dir, int processes, std::vector<StartedGnuplot>* started) {
  if (sweep_plot_files(sweep, controllers).empty()) return {};
  const std::string script = sweep_plots_script(sweep, controllers, dir);
  if (script.empty()) {
    PlotResult result;
    result.warnings.push_back("cannot read results.csv back; no plots");
    return result;
  }
  return run_gnuplots(dir, pictures_of(script), "sweep plots", processes, started);
}

}  // namespace hummingbird
