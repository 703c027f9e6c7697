// The three standard streams, made safe at start and checked at the end. A descriptor 0, 1 or 2 that
// the caller closed (`hummingbird sweep ... 1>&-`) is opened on /dev/null first, so no file the
// program opens later (a lock file, state.csv) takes its number and receives messages. What the
// program printed to stdout is flushed and checked before it exits: a write that failed (a full disk,
// /dev/full, a closed pipe) is said on stderr and the exit status is 1, never 0.
#pragma once

namespace hummingbird {

// Call first in main(), before anything opens a file. Ends the process with status 1 when
// /dev/null cannot be opened.
void open_closed_std_descriptors();

// Flushes std::cout and stdout. When every write reached its destination returns code; else prints
// "<who>: cannot write to standard output: <reason>" on stderr and returns code, or 1 when code was 0.
int checked_stdout(int code, const char* who);

}  // namespace hummingbird
