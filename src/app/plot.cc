// `hummingbird plot`: the request from the command line, api::plot (src/api/plot.cc), and what it
// says printed: each picture written on stdout, warnings and errors on stderr as "hummingbird plot:
// ...". Bad input is one message and exit status 2; not every picture drawn (gnuplot missing or
// failing, a full disk) exit 1; a stop request 128 + N. The folder is left as it was unless every
// picture was drawn.
#include <cstdio>

#include "app/commands.h"
#include "flight/flight.h"
#include "hummingbird/plot.h"
#include "output/output_folder.h"
#include "scene/scene_error.h"

namespace hummingbird {

int cmd_plot(const PlotArgs& args) {
  constexpr const char* kWho = "hummingbird plot: ";
  try {
    const api::PlotReport r = api::plot({args.folders, args.out, args.labels, args.force});
    for (const std::string& w : r.warnings) std::fprintf(stderr, "%swarning: %s\n", kWho, w.c_str());
    if (r.stop_signal) {
      std::fprintf(stderr, "%s%s\n", kWho, stop_message(r.stop_signal, "while plotting; '" + r.out + "' is as before").c_str());
      return 128 + r.stop_signal;
    }
    if (!r.error.empty() || r.files.empty()) {
      std::fprintf(stderr, "%s%s; '%s' is as before\n", kWho, r.error.empty() ? "no picture was drawn" : r.error.c_str(),
                   r.out.c_str());
      return kExitRunFailed;
    }
    for (const std::string& f : r.files) std::printf("%s/%s\n", r.out.c_str(), f.c_str());
    return kExitOk;
  } catch (const StopRequested& e) {
    std::fprintf(stderr, "%s%s\n", kWho, stop_message(e.signal, "before plotting; nothing was written").c_str());
    return 128 + e.signal;
  } catch (const InputError& e) {  // One about the folders together names them in its text.
    std::fprintf(stderr, "%s%s\n", kWho, e.file().empty() ? e.expected().c_str() : e.what());
  } catch (const OutputError& e) {
    std::fprintf(stderr, "%s%s\n", kWho, e.what());
  }
  return kExitBadInput;
}

}  // namespace hummingbird
