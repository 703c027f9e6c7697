// The progress bar the CLI draws on stderr for a long step (rendering a run's frames): 40 columns,
// redrawn with a carriage return, so the terminal shows one line that fills up.
#include "platform/progress_bar.h"

#include <cstdio>

namespace hummingbird {

void progress_bar(const char* what, int done, int total) {
  const int width = 40, filled = total ? width * done / total : width;
  std::fprintf(stderr, "\r%s [%.*s%*s] %d/%d", what, filled, "########################################",
               width - filled, "", done, total);
  if (done == total) std::fprintf(stderr, "\n");
}

}  // namespace hummingbird
