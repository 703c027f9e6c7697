// The sweep's pictures: results.csv is read here once (counts, ranges, the scatter's two keys) into one
// set per controller (figures/sweep_sets.h), and gnuplot draws every picture from results.csv itself,
// selecting one controller's rows by their index range (index = controller * points + point), so no
// name from the sweep reaches gnuplot's parser except as a quoted title or label. Each picture is
// drawn twice from one text, as PNG and as PDF.
#include "figures/sweep_plots.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <thread>

#include "figures/sweep_sets.h"
#include "output/picture_files.h"

namespace hummingbird {
namespace fs = std::filesystem;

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

// One picture's script and the file it draws.
struct Picture {
  std::string script, file;
};

// The script cut at each picture's start; the file is the one its `set output` names.
std::vector<Picture> pictures_of(const std::string& script) {
  std::vector<Picture> out;
  const std::string start = kPictureStart;
  for (size_t at = script.find(start); at != std::string::npos;) {
    const size_t next = script.find(start, at + start.size());
    Picture p{script.substr(at, next == std::string::npos ? std::string::npos : next - at), ""};
    const size_t o = p.script.find("set output '");
    if (o != std::string::npos) {
      const size_t b = o + 12;
      p.file = p.script.substr(b, p.script.find('\'', b) - b);
    }
    out.push_back(std::move(p));
    at = next;
  }
  return out;
}

// What a picture costs gnuplot, in script bytes: a PNG twice its script (cairo rasterizes it and zlib
// packs it; measured on roa_tilt's maps, the PNGs 0.15 s, the same pictures as PDF 0.07 s).
size_t cost(const Picture& p) {
  const bool png = p.file.size() >= 4 && p.file.compare(p.file.size() - 4, 4, ".png") == 0;
  return p.script.size() * (png ? 2 : 1);
}

// The pictures, the costliest first: handed out in this order, each to the first gnuplot free.
std::vector<const Picture*> costliest_first(const std::vector<Picture>& pictures) {
  std::vector<const Picture*> order;
  for (const Picture& p : pictures) order.push_back(&p);
  std::stable_sort(order.begin(), order.end(), [](const Picture* a, const Picture* b) { return cost(*a) > cost(*b); });
  return order;
}

// b's findings after a's, once each (every process reads the same results.csv: a warning may come twice).
void merge(PlotResult& a, const PlotResult& b) {
  for (const std::string& w : b.warnings)
    if (std::find(a.warnings.begin(), a.warnings.end(), w) == a.warnings.end()) a.warnings.push_back(w);
  if (a.error.empty()) a.error = b.error;
  if (!a.stop_signal) a.stop_signal = b.stop_signal;
}

}  // namespace

int sweep_plot_processes(const Sweep& sweep, const std::vector<std::string>& controllers, int processes) {
  // No more processes than cores (more would only queue gnuplots), nor than pictures.
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int pictures = static_cast<int>(sweep_plot_files(sweep, controllers).size());
  return std::min(std::clamp(processes, 1, cores), std::max(pictures, 1));
}

PlotResult write_sweep_plots(const Sweep& sweep, const std::vector<std::string>& controllers,
                             const std::string& dir, int processes, std::vector<StartedGnuplot>* started) {
  const std::vector<std::string> files = sweep_plot_files(sweep, controllers);
  if (files.empty()) return {};
  PlotResult result;
  const std::string script = sweep_plots_script(sweep, controllers, dir);
  if (script.empty()) {
    result.warnings.push_back("cannot read results.csv back; no plots");
    return result;
  }
  const std::vector<Picture> pictures = pictures_of(script);
  const std::vector<const Picture*> order = costliest_first(pictures);
  std::atomic<size_t> taken{0};
  const NextPicture next = [&](GnuplotPicture* p) {
    const size_t k = taken++;
    if (k >= order.size()) return false;
    *p = {order[k]->script, {order[k]->file}};
    return true;
  };
  // At most one gnuplot per picture (sweep_plot_processes counts sweep_plot_files, one per picture).
  std::vector<PlotResult> results(static_cast<size_t>(sweep_plot_processes(sweep, controllers, processes)));
  // Several gnuplots: each takes the next map once it has drawn its last (the free one first).
  const Feed feed = results.size() > 1 ? Feed::kEachWhenDrawn : Feed::kAllAtOnce;
  const auto draw = [&](size_t g) {
    StartedGnuplot* ahead = started && g < started->size() ? &(*started)[g] : nullptr;
    results[g] = run_gnuplot_pictures(dir, next, "sweep plots", feed, ahead);
  };
  std::vector<std::thread> others;
  for (size_t g = 1; g < results.size(); ++g) others.emplace_back(draw, g);
  draw(0);
  for (std::thread& t : others) t.join();
  result = results[0];
  for (size_t g = 1; g < results.size(); ++g) merge(result, results[g]);
  // run_gnuplot checks the pictures only when gnuplot succeeded: a failed or stopped one may leave an
  // empty or cut picture, which must not pass for a map.
  if (!result.warnings.empty() || result.stop_signal)
    for (const std::string& f : files) {
      std::error_code ec;
      if (fs::exists(dir + "/" + f, ec) && !picture_complete(dir + "/" + f)) fs::remove(dir + "/" + f, ec);
    }
  return result;
}

}  // namespace hummingbird
