// Stop requests: SIGINT, SIGTERM and SIGHUP only record the signal (async-signal-safe); every long stage of
// a run (the flight loop, an integrator period, rendering, plotting, encoding, the comparator's
// reference) polls stop_signal() and ends within a fraction of a second. SIGPIPE is ignored, so a
// child process that stops reading (ffmpeg, gnuplot) shows up as a write error, never as a kill.
// A stop signal the process inherited as ignored (`nohup`, a shell script's `cmd &` for SIGINT) stays
// ignored, as the one who started us asked.
#pragma once

#include <string>

namespace hummingbird {

// Installs the handlers; call once at the start of a command, before any thread is started.
void install_stop_handlers();
// 0, or the signal (SIGINT, SIGTERM, SIGHUP) received since install_stop_handlers().
int stop_signal();
// For tests, and for a rank told by rank 0: as if the signal had arrived.
void request_stop(int signal);
// The signal as messages name it: "signal 15 (SIGTERM)". A SIGTERM that mpirun (or its orted) sent
// to this rank says so, since mpirun sends SIGTERM to every rank whether it got SIGINT, SIGTERM or
// SIGHUP.
std::string signal_description(int signal);
// In a child that its parent supervises (app/supervise.h): a signal from that parent passes on a stop
// request, so the sender recorded stays the original one (mpirun's, when it signalled both).
void stops_forwarded_by(int parent_pid);

}  // namespace hummingbird
