// The API's analysis and comparison: thin over the analysis room and the comparator, with the
// scene's own controller.
#include <filesystem>

#include "figures/gnuplot.h"
#include "hummingbird/api.h"
#include "output/writers.h"
#include "provenance/provenance.h"
#include "reference/compare_files.h"

namespace hummingbird::api {

Analysis analyze(const Scene& scene) { return analyze_scene(scene); }

CompareResult compare(const Scene& scene, const std::string& mode, double tolerance) {
  if (mode != "replay" && mode != "closed-loop")
    throw InputError(scene.path, "mode", 0, 0, "expected replay or closed-loop, got '" + mode + "'");
  return compare_flight(scene, *scene_plugin(scene), mode, tolerance);
}

CompareResult compare(const Scene& scene, const ControllerFactory& create, const std::string& mode,
                      double tolerance) {
  if (mode != "replay" && mode != "closed-loop")
    throw InputError(scene.path, "mode", 0, 0, "expected replay or closed-loop, got '" + mode + "'");
  return compare_flight(scene, create, mode, tolerance);
}

std::vector<std::string> write_comparison(const CompareResult& c, const Scene& scene, const std::string& dir,
                                          bool plots) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create the folder '" + dir + "': " + ec.message());
  write_compare_csv(dir + "/compare.csv", c);
  std::vector<std::string> warnings;
  if (plots) {
    const PlotResult p = write_compare_plot(dir, c.tolerance);
    if (!p.error.empty()) throw OutputError(p.error);
    warnings = p.warnings;
  }
  nlohmann::json j = compare_json(c, scene, scene.controller.plugin);
  j["provenance"] = to_json(collect_provenance({}));
  ReservedFile file(dir, "compare.json");
  file.write(j);
  return warnings;
}

}  // namespace hummingbird::api
