// pd_hover: attitude and altitude PD about hover. Roll and pitch are driven to zero, the yaw to the
// reference's yaw_des and the altitude o3 to the reference's o3 (z_des) by
//   u1 = J1 (-kp_att theta3 - kd_att w1),  u2 = J2 (-kp_att theta2 - kd_att w2),
//   u3 = J3 (-kp_yaw (theta1 - yaw_des) - kd_yaw w3),  u4 = m (g + kp_z (o3 - z_des) + kd_z v3) / (c2 c3).
// o1 and o2 are not controlled: this is the baseline a student writes before the LQR. (z_des was a
// config key before the scene's reference: section was; the scene reader moves it there.)
#include <algorithm>
#include <cmath>

#include "hummingbird/controller_plugin.hpp"

namespace {

class PdHover {
 public:
  PdHover(const hb_vehicle& v, const nlohmann::json& config, double /*dt*/, const hb_reference& /*ref0*/)
      : m_(v.mass), g_(v.gravity), J_{v.inertia[0], v.inertia[4], v.inertia[8]} {
    const hummingbird::sdk::ConfigReader cfg(
        config, {"kp_att", "kd_att", "kp_yaw", "kd_yaw", "kp_z", "kd_z"});
    kp_att_ = cfg.number("kp_att", 100);  // 1/s^2: natural frequency 10 rad/s.
    kd_att_ = cfg.number("kd_att", 14);   // 1/s: damping ratio 0.7.
    kp_yaw_ = cfg.number("kp_yaw", 25);
    kd_yaw_ = cfg.number("kd_yaw", 10);
    kp_z_ = cfg.number("kp_z", 4);    // 1/s^2: natural frequency 2 rad/s.
    kd_z_ = cfg.number("kd_z", 4);    // 1/s: critically damped.
  }
  void reset() {}
  void update(double /*t*/, const double* x, const hb_reference& ref, double* ubar) {
    const double th1 = x[3], th2 = x[4], th3 = x[5], v3 = x[8], w1 = x[9], w2 = x[10], w3 = x[11];
    ubar[0] = J_[0] * (-kp_att_ * th3 - kd_att_ * w1);
    ubar[1] = J_[1] * (-kp_att_ * th2 - kd_att_ * w2);
    ubar[2] = J_[2] * (-kp_yaw_ * std::remainder(th1 - ref.yaw, 2 * M_PI) - kd_yaw_ * w3);
    // Tilt compensation, limited so a near-90-degree tilt does not ask for unbounded thrust.
    const double tilt = std::max(std::cos(th2) * std::cos(th3), 0.2);
    ubar[3] = m_ * (g_ + kp_z_ * (x[2] - ref.o[2]) + kd_z_ * v3) / tilt;
  }

 private:
  double m_, g_, J_[3];
  double kp_att_, kd_att_, kp_yaw_, kd_yaw_, kp_z_, kd_z_;
};

}  // namespace

HUMMINGBIRD_CONTROLLER(PdHover, "pd_hover", "attitude and altitude PD about hover (o1, o2 free)")
