// lqr_hover: the discrete LQR of homework problem 4. At creation it linearizes the hand-derived ODE
// about hover at the reference's position and yaw at t = 0, discretizes with the control period dt,
// and solves dlqr once for Kd; every sample it asks for ubar = u_hover - Kd (x - x_des(t)), with
// x_des(t) the reference at t: o_des, theta = (yaw_des, 0, 0), v_des, w = (0, 0, yaw_rate). On hover
// x_des is constant and this is homework 4's controller. It uses only the SDK (Hummingbird::core and
// the plugin header), as a user's plugin would.
#include "core/lqr_design.h"
#include "hummingbird/controller_plugin.hpp"

namespace {

class LqrHover {
 public:
  LqrHover(const hb_vehicle& vehicle, const nlohmann::json& config, double dt, const hb_reference& ref0) {
    const hummingbird::Vehicle v = hummingbird::from_abi(vehicle);
    hummingbird::LqrSettings settings = hummingbird::lqr_settings_from_config(config);
    settings.o_des = Eigen::Vector3d(ref0.o[0], ref0.o[1], ref0.o[2]);
    settings.yaw = ref0.yaw;
    const hummingbird::HoverLqr design = hummingbird::design_hover_lqr(v, dt, settings);
    u_hover_ = design.hover.u;
    Kd_ = design.lqr.Kd;
  }
  void reset() {}
  void update(double /*t*/, const double* x, const hb_reference& ref, double* ubar) {
    hummingbird::State12 x_des = hummingbird::State12::Zero();
    for (int i = 0; i < 3; ++i) {
      x_des(hummingbird::kO + i) = ref.o[i];
      x_des(hummingbird::kV + i) = ref.v[i];
    }
    x_des(hummingbird::kTheta) = ref.yaw;
    x_des(hummingbird::kW + 2) = ref.yaw_rate;
    const hummingbird::State12 e = hummingbird::hover_error(Eigen::Map<const hummingbird::State12>(x), x_des);
    const Eigen::Vector4d u = u_hover_ - Kd_ * e;
    for (int i = 0; i < 4; ++i) ubar[i] = u(i);
  }

 private:
  Eigen::Vector4d u_hover_;
  Eigen::Matrix<double, 4, 12> Kd_;
};

}  // namespace

HUMMINGBIRD_CONTROLLER(LqrHover, "lqr_hover",
                       "discrete LQR about hover (homework 4): ubar = u_hover - Kd (x - x_des(t))")
