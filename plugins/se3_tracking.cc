// se3_tracking: the geometric tracking controller of Lee, Leok and McClamroch ("Geometric tracking
// control of a quadrotor UAV on SE(3)", CDC 2010), whose frames are the homework's (e3 down, thrust f
// along -R e3, m o'' = m g e3 - f R e3, J w' + w x J w = tau). With e_x = o - o_d, e_v = v - v_d:
//   A   = -kx e_x - kv e_v - m g e3 + m a_d          (the force the rotors should make is -A)
//   b3d = -A / |A|,  b2d along b3d x (cos yaw_d, sin yaw_d, 0),  b1d = b2d x b3d,  R_d = [b1d b2d b3d]
//   f   = -A . R e3
//   e_R = (R_d^T R - R^T R_d)^v / 2,  e_w = w - R^T R_d w_d
//   tau = -kR e_R - kW e_w + w x J w - J (w^ R^T R_d w_d - R^T R_d w_d')
// ubar = (tau, f) then goes through the homework's mixer and bounding.
//
// w_d and w_d' are the flatness feedforward of Mellinger and Kumar (ICRA 2011): the angular velocity
// and acceleration of the reference's own attitude, exact functions of its acceleration, jerk, snap
// and yaw derivatives (core/flatness.h). Lee et al. instead differentiate the commanded R_d, which
// holds the feedback terms and so needs the derivatives of e_x and e_v: the second one takes the
// rotors' response, which a sampled controller can only estimate by finite differences of noisy
// states. On the reference both are the same; off it, the feedforward does not amplify noise, and
// the feedback terms kR, kW correct what it leaves.
//
// Gains (controller.config; each optional): kx, kv (N/m, N s/m) and kR, kW (N m/rad, N m s/rad, a
// number or one per body axis). By default they place the position loop at 4 rad/s with damping 0.9
// (kx = 16 m, kv = 7.2 m), roll and pitch at 20 rad/s with damping 0.8 (kR_i = 400 J_ii, kW_i =
// 32 J_ii, a tenth of the 100 Hz control rate) and yaw at 4 rad/s with damping 0.8 (kR_3 = 16 J_33,
// kW_3 = 6.4 J_33): the rotors' reaction torques give yaw about 2 kM sigma_max^2 = 0.2 N m, a
// twentieth of roll's, and the homework's bounding clips each s_i alone, so a yaw demand beyond it
// would take the roll and pitch torque with it.
#include <cmath>

#include "core/euler_ode.h"
#include "core/flatness.h"
#include "hummingbird/controller_plugin.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d per_axis(const hummingbird::sdk::ConfigReader& cfg, const nlohmann::json& config, const char* key,
                  const Vector3d& fallback) {
  if (!cfg.has(key)) return fallback;
  if (config.at(key).is_number()) return Vector3d::Constant(cfg.number(key, 0));
  const auto v = cfg.numbers(key, 3, {});
  return {v[0], v[1], v[2]};
}

class Se3Tracking {
 public:
  Se3Tracking(const hb_vehicle& v, const nlohmann::json& config, double /*dt*/, const hb_reference& /*ref0*/)
      : m_(v.mass), g_(v.gravity) {
    J_ = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.inertia);
    const hummingbird::sdk::ConfigReader cfg(config, {"kx", "kv", "kR", "kW"});
    kx_ = cfg.number("kx", 16 * m_);
    kv_ = cfg.number("kv", 7.2 * m_);
    kR_ = per_axis(cfg, config, "kR", Vector3d(400, 400, 16).cwiseProduct(J_.diagonal()));
    kW_ = per_axis(cfg, config, "kW", Vector3d(32, 32, 6.4).cwiseProduct(J_.diagonal()));
    for (double k : {kx_, kv_, kR_.minCoeff(), kW_.minCoeff()})
      if (!(k > 0)) throw std::invalid_argument("the gains kx, kv, kR and kW must be positive");
  }
  void reset() { last_b1_ = Vector3d::UnitX(); }
  void update(double /*t*/, const double* x, const hb_reference& ref, double* ubar) {
    const hummingbird::FlatOutputs r = flat(ref);
    const Vector3d o(x[0], x[1], x[2]), v(x[6], x[7], x[8]), w(x[9], x[10], x[11]);
    const Matrix3d R = hummingbird::R_ZYX(x[3], x[4], x[5]);
    const Vector3d e3 = Vector3d::UnitZ();
    const Vector3d A = -kx_ * (o - r.o) - kv_ * (v - r.v) - m_ * g_ * e3 + m_ * r.a;
    const Matrix3d Rd = commanded_attitude(A, r.yaw);
    const hummingbird::FlatAttitude ff = hummingbird::flat_attitude(r, g_);
    const Vector3d e_R = 0.5 * hummingbird::vee(Rd.transpose() * R - R.transpose() * Rd);
    const Vector3d wd = R.transpose() * Rd * ff.w;  // w_d in frame 1.
    const Vector3d e_w = w - wd;
    const Vector3d tau = -kR_.cwiseProduct(e_R) - kW_.cwiseProduct(e_w) + w.cross(J_ * w) -
                         J_ * (hummingbird::hat(w) * wd - R.transpose() * Rd * ff.w_dot);
    for (int i = 0; i < 3; ++i) ubar[i] = tau(i);
    ubar[3] = -A.dot(R * e3);
  }

 private:
  static hummingbird::FlatOutputs flat(const hb_reference& ref) {
    hummingbird::FlatOutputs r;
    r.o = Vector3d(ref.o[0], ref.o[1], ref.o[2]);
    r.v = Vector3d(ref.v[0], ref.v[1], ref.v[2]);
    r.a = Vector3d(ref.a[0], ref.a[1], ref.a[2]);
    r.jerk = Vector3d(ref.jerk[0], ref.jerk[1], ref.jerk[2]);
    r.snap = Vector3d(ref.snap[0], ref.snap[1], ref.snap[2]);
    r.yaw = ref.yaw;
    r.yaw_rate = ref.yaw_rate;
    r.yaw_acceleration = ref.yaw_acceleration;
    return r;
  }
  // R_d of A and the yaw: b3d = -A / |A| (e3, level, when A is zero: no thrust is asked for). When
  // A points up (asking to fall faster than gravity) b3d follows it all the same; when b3d is along
  // the heading, the last b1d is kept.
  Matrix3d commanded_attitude(const Vector3d& A, double yaw) {
    const Vector3d b3 = A.norm() > 1e-12 ? Vector3d(-A.normalized()) : Vector3d::UnitZ();
    const Vector3d heading(std::cos(yaw), std::sin(yaw), 0);
    Vector3d b2 = b3.cross(heading);
    if (b2.norm() < 1e-9) b2 = b3.cross(last_b1_);
    b2.normalize();
    const Vector3d b1 = b2.cross(b3);
    last_b1_ = b1;
    Matrix3d Rd;
    Rd << b1, b2, b3;
    return Rd;
  }

  double m_, g_;
  Matrix3d J_;
  double kx_, kv_;
  Vector3d kR_, kW_;
  Vector3d last_b1_ = Vector3d::UnitX();
};

}  // namespace

HUMMINGBIRD_CONTROLLER(Se3Tracking, "se3_tracking",
                       "geometric tracking on SE(3) (Lee, Leok, McClamroch 2010) with flatness feedforward")
