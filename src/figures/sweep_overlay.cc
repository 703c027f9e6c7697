// Several sweeps' results on one picture (sweep_plots.h): each folder's results.csv a datablock
// ($sweep1, ...), its controllers' sets named "label: controller", drawn by the sweep's own scripts
// (sweep_sets.h) on one page and, for maps, one colour scale.
#include <sstream>

#include "figures/gnuplot.h"
#include "figures/sweep_plots.h"
#include "figures/sweep_sets.h"

namespace hummingbird {

std::vector<std::string> sweep_overlay_files(const std::vector<SweepFolder>& folders) {
  bool one_axis = true, maps = true;
  for (const SweepFolder& f : folders) {
    one_axis &= f.sweep.axes.size() == 1 && f.sweep.axes[0].key == folders.front().sweep.axes[0].key;
    maps &= f.sweep.axes.size() == 2 && !f.sweep.random;
  }
  if (folders.empty() || !(one_axis || maps)) return {};
  const std::string stem = one_axis ? "plots/sweep" : "plots/roa";
  return {stem + ".png", stem + ".pdf"};
}

std::string sweep_overlay_script(const std::vector<SweepFolder>& folders) {
  const std::vector<std::string> files = sweep_overlay_files(folders);
  if (files.empty()) return "";
  std::ostringstream gp;
  std::vector<std::vector<SweepSet>> sets(folders.size());
  std::vector<const SweepSet*> all;
  std::string names;
  for (size_t k = 0; k < folders.size(); ++k) {
    const SweepFolder& f = folders[k];
    const std::string block = "$sweep" + std::to_string(k + 1);
    std::istringstream in(f.results);
    if (!read_sweep_sets(in, f.sweep, f.controllers, block, &sets[k])) return "";
    for (SweepSet& s : sets[k]) {
      s.name = f.label + ": " + s.name;
      s.base_known = false;
    }
    gp << datablock(block, f.results);
    names += (k ? ", " : "") + f.label;
  }
  for (const auto& v : sets)
    for (const SweepSet& s : v) all.push_back(&s);
  const bool maps = files.front() == "plots/roa.png";
  const std::string title = std::to_string(folders.size()) + (folders.size() == 1 ? " sweep: " : " sweeps: ") + names;
  int w = 0, h = 0;
  if (maps)
    map_page_size(all.size(), &w, &h);
  else
    one_axis_page_size(all.size(), &w, &h);
  const ColourScale scale = shared_scale(all);
  for (const bool pdf : {false, true}) {
    gp << "reset\nset datafile separator ','\n" << (pdf ? pdf_terminal(w, h) : png_terminal(w, h)) << "set output '"
       << files[pdf ? 1 : 0] << "'\n";
    if (maps)
      maps_script(gp, all, scale, title + (all.size() > 1 ? ", one colour scale" : ""));
    else
      one_axis_script(gp, all, title);
    gp << "unset output\n";
  }
  return gp.str();
}

}  // namespace hummingbird
