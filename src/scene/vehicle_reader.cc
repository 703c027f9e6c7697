// The scene's vehicle: section, read key by key (mass, gravity, kF, kM, sigma_max, the inertia as a
// diagonal or a symmetric 3x3, four rotors or the plus layout of arm_length) and then checked as a
// whole: a positive-definite inertia that a rigid body can have, a finite W^-1 and a hover input
// inside the rotors' range [0, sigma_max^2].
#include <Eigen/Eigenvalues>
#include <sstream>
#include <stdexcept>

#include "core/linearize.h"
#include "core/mixer.h"
#include "scene/scene_schema.h"
#include "scene/scene_sections.h"

namespace hummingbird {
namespace {

// The inertia's principal moments: positive, not so small that J^-1 overflows, and a rigid body's.
void check_principal_moments(const SceneReader& r, const YAML::Node& J, const std::string& key,
                             const Eigen::Matrix3d& inertia) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia);
  const Eigen::Vector3d I = es.eigenvalues();  // Principal moments, ascending.
  if (!(I(0) > 0)) r.fail(J, key, "expected a positive-definite inertia (every eigenvalue > 0)");
  // Entries within the caps can still make a nearly singular J, whose inverse (in the dynamics)
  // would overflow.
  if (!(I(0) >= kMinVehicleMagnitude))
    r.fail(J, key,
           "expected principal moments of at least " + format_number(kMinVehicleMagnitude) +
               " kg m^2 (the smallest is " + format_number(I(0)) + ": J^-1 would overflow)");
  // A rigid body's principal moments obey the triangle inequality (Simbody refuses others).
  if (I(0) + I(1) < I(2) * (1 - 1e-12))
    r.fail(J, key,
           "expected principal moments that satisfy the triangle inequality J1 + J2 >= J3 "
           "(no rigid body has these)");
}

// vehicle.inertia: the diagonal [J1, J2, J3] or a symmetric 3x3 list of rows (kg m^2).
Eigen::Matrix3d read_inertia(const SceneReader& r, const YAML::Node& J) {
  const std::string key = "vehicle.inertia";
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  if (J.IsSequence() && J.size() == 3 && J[0].IsSequence()) {
    for (int i = 0; i < 3; ++i)
      inertia.row(i) = r.vehicle_vec3(J[i], key + "[" + std::to_string(i) + "]").transpose();
    if ((inertia - inertia.transpose()).norm() > 1e-12 * inertia.norm())
      r.fail(J, key, "expected a symmetric 3x3 matrix");
  } else if (J.IsSequence() && J.size() == 3) {
    inertia = r.vehicle_vec3(J, key).asDiagonal();
  } else {
    r.fail(J, key, "expected the diagonal [J1, J2, J3] or a 3x3 list of rows (kg m^2)");
  }
  check_principal_moments(r, J, key, inertia);
  return inertia;
}

// vehicle.rotors[i]: position, axis (a direction: normalized) and spin.
Rotor read_rotor(const SceneReader& r, const YAML::Node& rn, const std::string& rk) {
  r.map(rn, rk, scene_keys("vehicle.rotors[]"));
  for (const char* req : {"position", "axis", "spin"})
    if (!rn[req]) r.fail(rn, rk, std::string("missing key '") + req + "'");
  Rotor rot;
  rot.position = r.vehicle_vec3(rn["position"], rk + ".position");
  // A direction only: scaled by its largest entry first so that neither 1e308 nor 5e-324 entries
  // overflow or underflow the norm.
  const Eigen::Vector3d axis = r.vec3(rn["axis"], rk + ".axis");
  const double largest = axis.cwiseAbs().maxCoeff();
  if (!(largest > 0)) r.fail(rn["axis"], rk + ".axis", "expected a non-zero vector");
  rot.axis = (axis / largest).normalized();
  rot.spin = r.choice(rn["spin"], rk + ".spin", {"ccw", "cw"}) == "ccw" ? Spin::kCcw : Spin::kCw;
  return rot;
}

// vehicle.rotors (exactly four), else the plus layout of vehicle.arm_length.
void read_rotors(const SceneReader& r, const YAML::Node& n, double arm_length, Vehicle* v) {
  v->rotors = plus_layout(arm_length);
  const YAML::Node rotors = n["rotors"];
  if (!rotors) return;
  const std::string key = "vehicle.rotors";
  if (n["arm_length"]) r.fail(rotors, key, "give either rotors or arm_length, not both");
  if (!rotors.IsSequence() || rotors.size() != 4)
    r.fail(rotors, key,
           "expected a list of exactly 4 rotors (W = u/s is 4x4, as in the homework), got " +
               std::to_string(rotors.IsSequence() ? rotors.size() : 0));
  for (size_t i = 0; i < 4; ++i) v->rotors[i] = read_rotor(r, rotors[i], key + "[" + std::to_string(i) + "]");
}

// The vehicle as a whole: W must be invertible and hover reachable.
void check_hover(const SceneReader& r, const YAML::Node& n, const Vehicle& v) {
  const std::string k = "vehicle";
  const YAML::Node at = n["rotors"] ? n["rotors"] : n;
  const std::string at_key = n["rotors"] ? "vehicle.rotors" : k;
  try {
    const Mixer mixer(v);
    const HoverPoint h = hover_point(v, mixer);
    // Inside the magnitude caps these are always finite; checked so that no later step sees inf or NaN.
    if (!mixer.W_inv().allFinite() || !std::isfinite(mixer.s_max()) || !(mixer.s_max() > 0) ||
        !h.bounded.s_desired.allFinite())
      r.fail(at, at_key,
             "W^-1, sigma_max^2 or the hover input W^-1 (0, 0, 0, m g) is not finite in double precision; "
             "bring the vehicle's numbers closer to 1 in SI units");
    if (!h.feasible) {
      std::ostringstream msg;
      msg << "this vehicle cannot hover: W^-1 (0, 0, 0, m g) = (" << h.bounded.s_desired.transpose()
          << ") has an entry outside [0, sigma_max^2] = [0, " << v.s_max()
          << "]; raise sigma_max or kF, or lower mass";
      r.fail(n, k, msg.str());
    }
  } catch (const std::invalid_argument& e) {
    r.fail(at, at_key, e.what());
  }
}

}  // namespace

Vehicle read_vehicle(const SceneReader& r, const YAML::Node& n) {
  const std::string k = "vehicle";
  r.map(n, k, scene_keys(k));
  Vehicle v;
  // A positive vehicle number, within the vehicle magnitude caps.
  const auto positive = [&](const char* name, double* out) {
    if (const YAML::Node x = n[name])
      *out = r.vehicle_magnitude(x, k + "." + name, r.positive(x, k + "." + name), false);
  };
  positive("mass", &v.m);
  if (const YAML::Node g = n["gravity"])
    v.g = r.vehicle_magnitude(g, "vehicle.gravity", r.non_negative(g, "vehicle.gravity"), true);
  positive("kF", &v.kF);
  positive("kM", &v.kM);
  positive("sigma_max", &v.sigma_max);

  v.J = Eigen::Vector3d(3.65e-3, 3.68e-3, 7.03e-3).asDiagonal();
  if (const YAML::Node J = n["inertia"]) v.J = read_inertia(r, J);

  double arm_length = 0.5;  // l of homework 1d.
  positive("arm_length", &arm_length);
  read_rotors(r, n, arm_length, &v);
  check_hover(r, n, v);
  return v;
}

}  // namespace hummingbird
