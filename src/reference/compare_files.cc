#include "reference/compare_files.h"

#include "output/writers.h"
#include "scene/scene_overrides.h"

namespace hummingbird {

nlohmann::json compare_json(const CompareResult& c, const Scene& scene, const std::string& controller) {
  nlohmann::json j = {{"version", version()}, {"mode", c.mode},           {"tolerance", c.tolerance},
                      {"passed", c.passed()}, {"status", c.status},       {"message", c.message},
                      {"scene", scene.path},  {"controller", controller}, {"samples", c.rows.size()}};
  j["overrides"] = overrides_json(scene.overrides);  // What --set changed from the scene file.
  if (c.status == "interrupted") j["stage"] = c.stage;
  for (int k = 0; k < kMeasures; ++k) {
    j[std::string("max_") + kMeasureNames[k] + "_error"] = c.max_error[k];
    j[std::string("t_max_") + kMeasureNames[k] + "_error"] = c.t_max_error[k];
  }
  return j;
}

void write_compare_csv(const std::string& path, const CompareResult& c) {
  std::string header = "t";
  for (const char* side : {"sim", "ref"})
    for (const char* q : {"o1", "o2", "o3", "theta1", "theta2", "theta3", "v1", "v2", "v3", "w1", "w2", "w3"})
      header += std::string(",") + q + "_" + side;
  for (int k = 0; k < kMeasures; ++k) header += std::string(",") + kMeasureNames[k] + "_error";
  RowFile csv(path, header + "\n");
  std::string row;
  for (const CompareRow& r : c.rows) {
    row = format_double(r.t);
    for (int i = 0; i < 12; ++i) row += "," + format_double(r.x_sim(i));
    for (int i = 0; i < 12; ++i) row += "," + format_double(r.x_ref(i));
    for (double e : r.error) row += "," + format_double(e);
    row += "\n";
    csv.write_row(row.data(), row.size());
  }
}

}  // namespace hummingbird
