// hummingbird_read's command: api::read_flight of a flight's output folder as the flight struct
// hummingbird_fly returns (the outcome, message and controller from summary.json).
#include "commands.h"
#include "hummingbird/api.h"

namespace hummingbird::octave {

mxArray* read_command(int nrhs, const mxArray* prhs[]) {
  if (nrhs < 2) throw UsageError("hummingbird_read(folder): folder is missing");
  api::FlightFiles files = api::read_flight(string_arg(prhs[1], "folder"));
  FlightFields f;
  f.t = std::move(files.t);
  f.x = std::move(files.x);
  f.u = std::move(files.u);
  f.sigma = std::move(files.sigma);
  f.ubar = std::move(files.ubar);
  f.outcome = files.summary["status"].get<std::string>();
  f.message = files.summary["message"].get<std::string>();
  f.controller = files.summary["controller"].get<std::string>();
  f.summary_json = files.summary.dump(2);
  return flight_struct(f);
}

}  // namespace hummingbird::octave
