// The API's sweeps: run_sweep with the library's own plugin and data folders.
#include <filesystem>

#include "host/home.h"
#include "hummingbird/api.h"

namespace hummingbird::api {

SweepReport sweep(SweepRequest request, const SweepCallbacks& callbacks) {
  if (request.plugin_dir.empty()) request.plugin_dir = shipped_root();
  if (request.data_dir.empty())
    request.data_dir = (std::filesystem::path(home()) / ".." / "share" / "hummingbird").lexically_normal().string();
  request.supervise = false;
  return run_sweep(request, callbacks);
}

}  // namespace hummingbird::api
