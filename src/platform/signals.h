// The command line's signal handlers: SIGINT, SIGTERM and SIGHUP record a stop request
// (flight/stop.h) and nothing else; SIGPIPE is ignored, so a child process that stops reading
// (ffmpeg, gnuplot) shows up as a write error, never as a kill. A stop signal the process inherited as
// ignored (`nohup`, a shell script's `cmd &` for SIGINT) stays ignored, as the one who started us
// asked. The library never installs these: a front end that wants them calls this.
#pragma once

namespace hummingbird {

// Installs the handlers; call once at the start of a command, before any thread is started.
void install_stop_handlers();

}  // namespace hummingbird
