// The API's sweeps: run_sweep with the library's own plugin and data folders.

#include "host/home.h"
#include "hummingbird/api.h"

namespace hummingbird::api {

SweepReport sweep(SweepRequest request, const SweepCallbacks& callbacks) {
  if (request.plugin_dir.empty()) request.plugin_dir = shipped_root();
  if (request.data_dir.empty()) request.data_dir = installed_data_dir(home());
  request.supervise = false;
  return run_sweep(request, callbacks);
}

}  // namespace hummingbird::api
