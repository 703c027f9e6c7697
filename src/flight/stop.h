// Stop requests: SIGINT, SIGTERM and SIGHUP only record the signal (async-signal-safe); every long stage of
// a run (the flight loop, an integrator period, rendering, plotting, encoding, the comparator's
// reference) polls stop_signal() and ends within a fraction of a second. SIGPIPE is ignored, so a
// child process that stops reading (ffmpeg, gnuplot) shows up as a write error, never as a kill.
#pragma once

namespace hummingbird {

// Installs the handlers; call once at the start of a command, before any thread is started.
void install_stop_handlers();
// 0, or the signal (SIGINT, SIGTERM, SIGHUP) received since install_stop_handlers().
int stop_signal();
// For tests: as if the signal had arrived.
void request_stop(int signal);

}  // namespace hummingbird
