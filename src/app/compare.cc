// `hummingbird compare`: runs the comparator, prints the four maxima and the verdict, and writes
// DIR/compare.csv (t, both states, the four errors) and DIR/compare.json.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "app/commands.h"
#include "app/comparator.h"
#include "app/media.h"
#include "app/outputs.h"
#include "app/prepare.h"

namespace hummingbird {

int cmd_compare(const CompareArgs& args, const std::string& exe_dir) {
  Prepared prep;
  if (!prepare({"compare", args.scene, args.controller, std::nullopt, args.out, "-compare"}, exe_dir, &prep))
    return kExitBadInput;
  const Scene& scene = prep.scene;
  const std::string& out = prep.out;
  const ControllerPlugin* plugin = prep.plugin.get();

  const CompareResult c = compare_flight(scene, *plugin, args.mode, args.tolerance);

  std::ofstream csv(out + "/compare.csv");
  csv << "t";
  for (const char* side : {"sim", "ref"})
    for (const char* q : {"o1", "o2", "o3", "theta1", "theta2", "theta3", "v1", "v2", "v3", "w1", "w2", "w3"})
      csv << "," << q << "_" << side;
  for (int k = 0; k < kMeasures; ++k) csv << "," << kMeasureNames[k] << "_error";
  csv << "\n";
  for (const CompareRow& r : c.rows) {
    csv << format_double(r.t);
    for (int i = 0; i < 12; ++i) csv << "," << format_double(r.x_sim(i));
    for (int i = 0; i < 12; ++i) csv << "," << format_double(r.x_ref(i));
    for (double e : r.error) csv << "," << format_double(e);
    csv << "\n";
  }
  csv.close();

  nlohmann::json j = {{"mode", c.mode},
                      {"tolerance", c.tolerance},
                      {"passed", c.passed()},
                      {"status", c.status},
                      {"message", c.message},
                      {"scene", scene.path},
                      {"controller", plugin->name()},
                      {"samples", c.rows.size()}};
  for (int k = 0; k < kMeasures; ++k) {
    j[std::string("max_") + kMeasureNames[k] + "_error"] = c.max_error[k];
    j[std::string("t_max_") + kMeasureNames[k] + "_error"] = c.t_max_error[k];
  }
  write_json_atomic(out + "/compare.json", j);
  if (args.plots)
    for (const auto& w : write_compare_plot(out, c.tolerance))
      std::fprintf(stderr, "hummingbird compare: warning: %s\n", w.c_str());

  std::printf("compare %s (%s, %s) against the hand-derived Euler-angle ODEs, tolerance %g\n",
              scene.name.c_str(), c.mode.c_str(), plugin->name().c_str(), c.tolerance);
  std::printf("  %-18s %12s %10s %s\n", "measure", "max error", "at t (s)", "");
  for (int k = 0; k < kMeasures; ++k)
    std::printf("  %-18s %12.3e %10.2f %s %s\n", kMeasureNames[k], c.max_error[k], c.t_max_error[k],
                kMeasureUnits[k], c.max_error[k] <= c.tolerance ? "ok" : "FAIL");
  if (c.status != "completed") std::printf("  status: %s: %s\n", c.status.c_str(), c.message.c_str());
  std::printf("verdict: %s\noutputs: %s/compare.csv, %s/compare.json\n", c.passed() ? "PASSED" : "FAILED",
              out.c_str(), out.c_str());
  return c.passed() ? kExitOk : kExitRunFailed;
}

}  // namespace hummingbird
