// The CLI's progress bar on stderr: "what [#####     ] done/total", redrawn in place on one line
// and ended with a newline at the last step. For a library's progress callback (MediaOptions).
#pragma once

namespace hummingbird {

void progress_bar(const char* what, int done, int total);

}  // namespace hummingbird
