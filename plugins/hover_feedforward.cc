// hover_feedforward: the open-loop baseline. Always asks for ubar = (0, 0, 0, m g), the hover input of
// homework 3a; with the vehicle level and at rest it hovers, from anywhere else it drifts.
#include "hummingbird/controller_plugin.hpp"

namespace {

class HoverFeedforward {
 public:
  HoverFeedforward(const hb_vehicle& vehicle, const nlohmann::json& config, double /*dt*/)
      : thrust_(vehicle.mass * vehicle.gravity) {
    hummingbird::sdk::ConfigReader(config, {});  // Takes no settings; refuses any.
  }
  void reset() {}
  void update(double /*t*/, const double* /*x*/, double* ubar) {
    ubar[0] = ubar[1] = ubar[2] = 0;
    ubar[3] = thrust_;
  }

 private:
  double thrust_;  // m g (N).
};

}  // namespace

HUMMINGBIRD_CONTROLLER(HoverFeedforward, "hover_feedforward",
                       "open loop: constant ubar = (0, 0, 0, m g)")
