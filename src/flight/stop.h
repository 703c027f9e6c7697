// Stop requests: the command line's handlers for SIGINT, SIGTERM and SIGHUP (platform/signals.h), a
// library caller, or rank 0 telling a rank, only record the request here (async-signal-safe); every
// long stage of a run (the flight loop, an integrator period, rendering, plotting, encoding, the
// comparator's reference) polls stop_signal() and ends within a fraction of a second.
#pragma once

#include <string>

namespace hummingbird {

// 0, or the signal (SIGINT, SIGTERM, SIGHUP) received since clear_stop().
int stop_signal();
// Records signal sig from process `sender` (0: unknown). Async-signal-safe: a handler calls it.
void record_stop(int sig, int sender);
// Forgets any stop request.
void clear_stop();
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
