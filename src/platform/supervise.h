// A command's work in a child process that the command watches, so that a controller plugin that
// ends the process in a way no handler sees (SIGKILL, _exit()) still gets a message, a result and a
// non-zero exit status. The command forks where no other thread runs; the child goes on with the
// command and, when it reaches one of the command's ends, says so (DoneNote); the parent waits.
#pragma once

#include <sys/types.h>

#include <string>

namespace hummingbird {

// How the child ended.
struct ChildEnd {
  bool done = false;  // It said so: it ran to one of the command's ends (any exit status).
  int code = 0;       // Its exit status, or 128 + the signal that killed it.
  int signal = 0;     // The signal that killed it, if one did.
  std::string said;   // What it wrote on the pipe after its first byte ('d' done, 'f' a fault).
  // "signal 9, Killed" or "exit status 0 before it finished".
  std::string how() const;
};

// The child's side: says "done" once, when it goes (or explicitly before a _Exit).
struct DoneNote {
  int fd = -1;
  ~DoneNote() { send(); }
  void send();
  // Tells the parent about a plugin that ended the process (async-signal-safe), instead of "done".
  void fault(const std::string& message);
};

// Forks. In the child: returns true with note set. In the parent: waits for the child (passing a
// stop request on to it) and returns false with end filled. Returns true with note unset, in the
// only process, when no child can be made (the caller then works unwatched).
bool fork_watched(DoneNote* note, ChildEnd* end);

}  // namespace hummingbird
