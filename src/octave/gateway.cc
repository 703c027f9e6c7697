// The MEX gateway: __hummingbird__(command, ...) with command 'fly', 'analyze', 'read' or 'version',
// called by the .m functions hummingbird_fly, hummingbird_analyze and hummingbird_read. Every library
// error becomes an Octave error with an identifier (hummingbird:InputError, hummingbird:PluginLoadError,
// hummingbird:OutputError, hummingbird:usage, hummingbird:error) and the library's message, raised
// only once every C++ object of the call is gone. Plain mex.h: the same file builds as a MATLAB MEX.
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.h"
#include "hummingbird/api.h"

#define HB_MEX_EXPORT __attribute__((visibility("default")))

namespace hummingbird::octave {
namespace {

struct Failure {
  std::string id, message;
};

mxArray* dispatch(int nrhs, const mxArray* prhs[], AfterCall* after) {
  const std::string command = nrhs > 0 ? string_arg(prhs[0], "command") : "";
  if (command == "fly") return fly_command(nrhs, prhs, after);
  if (command == "analyze") return analyze_command(nrhs, prhs);
  if (command == "read") return read_command(nrhs, prhs);
  if (command == "version") return mxCreateString(HB_VERSION);
  throw UsageError("__hummingbird__: expected the command 'fly', 'analyze', 'read' or 'version'; use "
                   "hummingbird_fly, hummingbird_analyze, hummingbird_read");
}

// Runs the command; on a library error fills *failure instead (the result is then null).
mxArray* run(int nrhs, const mxArray* prhs[], AfterCall* after, Failure* failure) {
  try {
    return dispatch(nrhs, prhs, after);
  } catch (const InputError& e) {
    *failure = {"hummingbird:InputError", e.what()};
  } catch (const PluginLoadError& e) {
    *failure = {"hummingbird:PluginLoadError", e.what()};
  } catch (const OutputError& e) {
    *failure = {"hummingbird:OutputError", e.what()};
  } catch (const UsageError& e) {
    *failure = {"hummingbird:usage", e.what()};
  } catch (const std::exception& e) {
    *failure = {"hummingbird:error", e.what()};
  }
  return nullptr;
}

void say(const std::string& line) {
#if defined(HB_OCTAVE)
  std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
#else
  mexPrintf("%s\n", line.c_str());
#endif
}

}  // namespace
}  // namespace hummingbird::octave

extern "C" HB_MEX_EXPORT void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  namespace o = hummingbird::octave;
  o::AfterCall after;
  o::Failure failure;
  mxArray* result = o::run(nrhs, prhs, &after, &failure);
  // Printed, not warned (a warning would consume the pending interrupt); on stderr in Octave, where
  // the interrupt would discard buffered output.
  if (!after.warning.empty()) o::say(after.warning);
  // What the interpreter threw through a controller handle (Ctrl-C, exit) goes on now that the
  // flight is over.
  if (after.pending) {
    if (result) mxDestroyArray(result);
    std::rethrow_exception(after.pending);
  }
  if (!result) {
    // mexErrMsgIdAndTxt does not return (MATLAB may longjmp): the id and message are copied into
    // buffers the MEX call owns and no std::string keeps memory across it.
    const auto copy = [](std::string& s) {
      char* text = static_cast<char*>(mxMalloc(s.size() + 1));
      std::memcpy(text, s.c_str(), s.size() + 1);
      std::string().swap(s);
      return text;
    };
    const char* id = copy(failure.id);
    const char* text = copy(failure.message);
    mexErrMsgIdAndTxt(id, "%s", text);
  }
  plhs[0] = result;
}
