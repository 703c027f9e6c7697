// `hummingbird plugins`: every controller plugin on the search path with its ABI version (abi 1: built
// before the reference was handed over, flown without it; abi 2), and with --skipped the .so files
// that are not plugins, with the reason.
#include <cstdio>

#include "app/commands.h"
#include "flight/flight.h"
#include "flight/stop.h"
#include "host/plugin_host.h"

namespace hummingbird {

int cmd_plugins(const std::string& exe_dir, bool show_skipped) {
  std::vector<SkippedPlugin> skipped;
  const auto found = list_plugins(exe_dir, &skipped);
  if (const int sig = stop_signal()) {
    std::fprintf(stderr, "hummingbird plugins: %s\n",
                 stop_message(sig, "while looking for plugins; nothing was listed").c_str());
    return 128 + sig;
  }
  if (found.empty()) {
    std::printf("no controller plugins found; searched:\n");
    for (const auto& d : plugin_search_path(exe_dir)) std::printf("  %s\n", d.c_str());
  }
  for (const auto& p : found)
    std::printf("%-20s abi %u  %s\n%-20s   %s\n", p.name.c_str(), p.abi_version, p.path.c_str(), "",
                p.description.c_str());
  if (show_skipped) {
    std::printf("skipped (%zu):\n", skipped.size());
    for (const auto& s : skipped) std::printf("  %s: %s\n", s.path.c_str(), s.reason.c_str());
  } else if (!skipped.empty()) {
    std::printf("(%zu other .so files on the search path were skipped: see --skipped)\n", skipped.size());
  }
  return kExitOk;
}

}  // namespace hummingbird
