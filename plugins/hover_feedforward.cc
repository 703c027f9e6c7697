// hover_feedforward: the open-loop baseline. Always asks for ubar = (0, 0, 0, m g), the hover input of
// homework 3a; with the vehicle level and at rest it hovers, from anywhere else it drifts.
// config.ubar replaces it with any constant (u1, u2, u3, u4), e.g. a yaw torque for a tumbling test.
#include "hummingbird/controller_plugin.hpp"

namespace {

class HoverFeedforward {
 public:
  HoverFeedforward(const hb_vehicle& vehicle, const nlohmann::json& config, double /*dt*/) {
    const hummingbird::sdk::ConfigReader cfg(config, {"ubar"});
    const auto u = cfg.numbers("ubar", 4, {0, 0, 0, vehicle.mass * vehicle.gravity});
    for (int i = 0; i < 4; ++i) ubar_[i] = u[i];
  }
  void reset() {}
  void update(double /*t*/, const double* /*x*/, double* ubar) {
    for (int i = 0; i < 4; ++i) ubar[i] = ubar_[i];
  }

 private:
  double ubar_[4];  // (N m, N m, N m, N).
};

}  // namespace

HUMMINGBIRD_CONTROLLER(HoverFeedforward, "hover_feedforward",
                       "open loop: constant ubar, by default (0, 0, 0, m g)")
