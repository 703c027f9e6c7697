// lqr_hover: the discrete LQR of homework problem 4. At creation it linearizes the hand-derived ODE
// about hover at (o_des, yaw), discretizes with the control period dt, and solves dlqr once for Kd;
// every sample it asks for ubar = u_hover - Kd (x - x_des). It uses only the SDK (Hummingbird::core
// and the plugin header), as a user's plugin would.
#include "core/lqr_design.h"
#include "hummingbird/controller_plugin.hpp"

namespace {

class LqrHover {
 public:
  LqrHover(const hb_vehicle& vehicle, const nlohmann::json& config, double dt) {
    const hummingbird::Vehicle v = hummingbird::from_abi(vehicle);
    const hummingbird::HoverLqr design =
        hummingbird::design_hover_lqr(v, dt, hummingbird::lqr_settings_from_config(config));
    x_des_ = design.hover.x;
    u_hover_ = design.hover.u;
    Kd_ = design.lqr.Kd;
  }
  void reset() {}
  void update(double /*t*/, const double* x, double* ubar) {
    const hummingbird::State12 e =
        hummingbird::hover_error(Eigen::Map<const hummingbird::State12>(x), x_des_);
    const Eigen::Vector4d u = u_hover_ - Kd_ * e;
    for (int i = 0; i < 4; ++i) ubar[i] = u(i);
  }

 private:
  hummingbird::State12 x_des_;
  Eigen::Vector4d u_hover_;
  Eigen::Matrix<double, 4, 12> Kd_;
};

}  // namespace

HUMMINGBIRD_CONTROLLER(LqrHover, "lqr_hover",
                       "discrete LQR about hover (homework 4): ubar = u_hover - Kd (x - x_des)")
