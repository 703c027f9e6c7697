// The `hummingbird` subcommands. Each returns the process exit status:
// 0 done, 1 the run stopped abnormally (or a comparison failed), 2 invalid input, 128+N a signal.
// Each installs the stop handlers (flight/stop.h) first.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace hummingbird {

constexpr int kExitOk = 0;
constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

struct RunArgs {
  std::string scene;
  std::string out;                 // Default output/<scene name>.
  std::string controller;          // Overrides the scene's controller.plugin.
  std::optional<double> duration;  // Overrides simulation.duration.
  bool frames = true, movie = true, plots = true;
  bool progress = true;
  bool force = false;  // Write beside files an earlier run did not write (they are left untouched).
  std::vector<std::string> set;    // --set KEY=VALUE overrides of scene values (scene/scene_overrides.h).
};
int cmd_run(const RunArgs& args, const std::string& exe_dir);

// skipped: also list the .so files on the search path that are not plugins, with the reason.
int cmd_plugins(const std::string& exe_dir, bool skipped = false);

struct AnalyzeArgs {
  std::string scene;
  bool json = false;
  std::vector<std::string> set;    // --set KEY=VALUE overrides of scene values (scene/scene_overrides.h).
};
int cmd_analyze(const AnalyzeArgs& args, const std::string& exe_dir);

struct CompareArgs {
  std::string scene;
  std::string mode = "replay";  // replay | closed-loop
  double tolerance = 1e-6;
  std::string out;
  std::string controller;
  bool plots = true;
  bool force = false;
  std::vector<std::string> set;    // --set KEY=VALUE overrides of scene values (scene/scene_overrides.h).
};
int cmd_compare(const CompareArgs& args, const std::string& exe_dir);

struct SweepArgs {
  std::string sweep;
  int jobs = 0;     // 0: the cores this process may use.
  std::string out;  // Default output/<sweep name>.
  bool resume = false;
  std::string keep = "failures";  // failures | all | none: which flights get flights/<index>/.
  bool progress = true;
  bool force = false;
  std::vector<std::string> set;  // --set overrides of the base scene.
};
int cmd_sweep(const SweepArgs& args, const std::string& exe_dir);

struct PlotArgs {
  std::vector<std::string> folders;  // Run folders, or sweep folders.
  std::string out;                   // Default output/plot.
  std::vector<std::string> labels;   // One per folder; default the folders' names.
  bool force = false;
};
// `hummingbird plot`: api::plot (api/hummingbird/plot.h) and what it says printed.
int cmd_plot(const PlotArgs& args);

}  // namespace hummingbird
