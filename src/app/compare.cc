// `hummingbird compare`: runs the comparator, prints the four maxima and the verdict, and writes
// DIR/compare.csv (t, both states, the four errors) and DIR/compare.json, staged and put in place
// at the end like `run`'s results.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "app/commands.h"
#include "reference/compare_files.h"
#include "reference/comparator.h"
#include "figures/gnuplot.h"
#include "output/picture_files.h"
#include "platform/child_process.h"
#include "render/media.h"
#include "output/writers.h"
#include "app/prepare.h"
#include "provenance/provenance.h"

namespace hummingbird {

int cmd_compare(const CompareArgs& args, const std::string& exe_dir) {
  Prepared prep;
  PrepareArgs pa{"compare",
                 find_scene(args.scene, exe_dir),
                 args.controller,
                 std::nullopt,
                 args.out,
                 "-compare-" + args.mode,  // Each mode its own folder: neither replaces the other.
                 args.force,
                 false,
                 {"compare.csv", "compare.json", "plots/"}};
  if (const int code = prepare(pa, exe_dir, &prep)) return code;
  const Scene& scene = prep.scene;
  OutputFolder& folder = *prep.folder;
  const std::string& shown = folder.shown();
  const std::string out = folder.staging();
  const ControllerPlugin* plugin = prep.plugin.get();
  // What the result was computed with (numeric environment, the plugin's sha256): in compare.json.
  const nlohmann::json provenance = to_json(collect_provenance({{plugin->name(), plugin->path()}}));
  std::unique_ptr<ReservedFile> json_file;
  try {
    json_file =
        std::make_unique<ReservedFile>(out, "compare.json", ReservedFile::kMinBytes + 2 * scene.path.size());
  } catch (const OutputError& e) {
    std::cerr << "hummingbird compare: output folder '" << shown << "': " << folder.display(e.what()) << "\n";
    return kExitBadInput;
  }
  // Writes compare.json and puts the folder in place; false (message printed) when it cannot.
  auto finish = [&](nlohmann::json j) {
    j["provenance"] = provenance;
    try {
      json_file->write(j);
      for (const auto& w : folder.commit())
        std::fprintf(stderr, "hummingbird compare: warning: %s\n", w.c_str());
      return true;
    } catch (const OutputError& e) {
      std::fprintf(stderr, "hummingbird compare: %s; nothing was put in place, '%s' is as before\n",
                   folder.display(e.what()).c_str(), shown.c_str());
      return false;
    }
  };

  // A controller stuck past controller.time_limit (or after a stop request) on either side.
  const CompareStuckHandler on_stuck = [&](const CompareResult& so_far) {
    std::fprintf(stderr, "hummingbird compare: %s\n", so_far.message.c_str());
    try {
      write_compare_csv(out + "/compare.csv", so_far);
    } catch (const OutputError& e) {
      std::fprintf(stderr, "hummingbird compare: %s\n", e.what());
    }
    finish(compare_json(so_far, scene, plugin->name()));
    std::_Exit(so_far.signal ? 128 + so_far.signal : kExitRunFailed);
  };
  CompareResult c = compare_flight(scene, *plugin, args.mode, args.tolerance, {}, on_stuck, [&](const Scene& s) {
    return guarded_create(*plugin, s, "compare");
  });

  bool output_failed = false;
  try {
    write_compare_csv(out + "/compare.csv", c);
  } catch (const OutputError& e) {
    std::fprintf(stderr, "hummingbird compare: %s\n", folder.display(e.what()).c_str());
    c.status = "output_error";
    c.message = e.what();
    output_failed = true;
  }
  bool plotted = false;
  if (args.plots && !output_failed && c.status != "interrupted") {
    const PlotResult p = write_compare_plot(out, c.tolerance);
    std::error_code ec;
    plotted = p.error.empty() && !p.stop_signal && std::filesystem::is_directory(out + "/plots", ec) &&
              !std::filesystem::is_empty(out + "/plots", ec);
    for (const auto& w : p.warnings) std::fprintf(stderr, "hummingbird compare: warning: %s\n", w.c_str());
    if (p.stop_signal) {
      c.status = "interrupted";
      c.signal = p.stop_signal;
      c.stage = "plotting";
      c.message = stop_message(p.stop_signal, "while plotting");
    } else if (!p.error.empty()) {
      c.status = "output_error";
      c.message = p.error;
    }
  }
  if (c.status == "interrupted" && c.rows.empty()) {
    std::fprintf(stderr, "hummingbird compare: %s; nothing was put in place\n", c.message.c_str());
    return 128 + c.signal;
  }
  if (!finish(compare_json(c, scene, plugin->name()))) return kExitRunFailed;
  if (c.status != "completed" && c.status != "output_error")  // An output error was said already.
    std::fprintf(stderr, "hummingbird compare: %s\n", folder.display(c.message).c_str());

  std::printf("compare %s (%s, %s) against the hand-derived Euler-angle ODEs, tolerance %g\n",
              scene.name.c_str(), c.mode.c_str(), plugin->name().c_str(), c.tolerance);
  std::printf("  %-18s %12s %10s %s\n", "measure", "max error", "at t (s)", "");
  for (int k = 0; k < kMeasures; ++k)
    std::printf("  %-18s %12.3e %10.2f %s %s\n", kMeasureNames[k], c.max_error[k], c.t_max_error[k],
                kMeasureUnits[k], c.max_error[k] <= c.tolerance ? "ok" : "FAIL");
  if (c.status != "completed") std::printf("  status: %s: %s\n", c.status.c_str(), c.message.c_str());
  std::printf("verdict: %s\noutputs: %s/compare.csv, %s/compare.json%s%s%s\n",
              c.passed() ? "PASSED" : "FAILED", shown.c_str(), shown.c_str(), plotted ? ", " : "",
              plotted ? shown.c_str() : "",
              plotted ? "/plots/" : "");
  if (c.status == "interrupted") return 128 + c.signal;
  return c.passed() ? kExitOk : kExitRunFailed;
}

}  // namespace hummingbird
