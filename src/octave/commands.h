// The commands of the gateway (gateway.cc dispatches `__hummingbird__(command, ...)` to them), and the
// flight struct that hummingbird_fly and hummingbird_read both return.
#pragma once

#include <exception>
#include <string>

#include "mx.h"

namespace hummingbird::octave {

// The fields hummingbird_fly and hummingbird_read share: t (N x 1), x (N x 12), u, ubar, sigma
// (N x 4), outcome, message, controller, and summary as JSON text (the .m wrapper decodes it).
struct FlightFields {
  Eigen::VectorXd t;
  Eigen::MatrixXd x, u, ubar, sigma;
  std::string outcome, message, controller, summary_json;
};
mxArray* flight_struct(const FlightFields& f);

// What a command leaves for the gateway to do once its C++ objects are gone: an exception Octave
// threw through a controller handle's call (Ctrl-C, exit) to rethrow, a warning to give.
struct AfterCall {
  std::exception_ptr pending;
  std::string warning;
};

// __hummingbird__('fly', scene_path, controller, duration): controller [] (the scene's), a plugin name
// or .so path, or a function handle; duration [] or seconds.
mxArray* fly_command(int nrhs, const mxArray* prhs[], AfterCall* after);
// __hummingbird__('analyze', scene_path).
mxArray* analyze_command(int nrhs, const mxArray* prhs[]);
// __hummingbird__('read', folder).
mxArray* read_command(int nrhs, const mxArray* prhs[]);

}  // namespace hummingbird::octave
