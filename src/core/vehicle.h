// The Hummingbird's parameters as data: mass, inertia, rotor coefficients and the rotor layout.
// Plain structs in SI units and the homework's frames; nothing here knows Simbody or YAML.
// Conversion to and from the plugin ABI's hb_vehicle lives here too, so every module agrees on it.
#pragma once

#include <Eigen/Dense>
#include <array>

#include "hummingbird/controller.h"

namespace hummingbird {

enum class Spin { kCcw, kCw };

struct Rotor {
  Eigen::Vector3d position;  // p_i in frame 1 (m).
  Eigen::Vector3d axis;      // Unit thrust axis a_i in frame 1.
  Spin spin = Spin::kCcw;    // CCW: reaction torque -kM s a; CW: +kM s a.
};

struct Vehicle {
  double m = 0.5;                                   // Mass (kg).
  double g = 9.81;                                  // Gravity along +z of frame 0 (m/s^2).
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();  // Inertia about the CoM in frame 1 (kg m^2).
  double kF = 1e-5;                                 // Thrust coefficient (N/(rad/s)^2).
  double kM = 1e-7;                                 // Reaction-torque coefficient (N m/(rad/s)^2).
  double sigma_max = 1000;                          // Largest spin rate (rad/s).
  std::array<Rotor, 4> rotors;

  double s_max() const { return sigma_max * sigma_max; }
};

// The plus layout of the homework's Hummingbird (Figure 1b is missing from the seed; this is the
// documented default): rotors 1 and 3 CCW on +x and -x, 2 and 4 CW on +y and -y, arm length l,
// every thrust axis along -z1.
std::array<Rotor, 4> plus_layout(double l);

// Fills the plugin ABI's description of the vehicle (including W) from ours.
hb_vehicle to_abi(const Vehicle& vehicle);
// The inverse, for plugins that want the C++ view of what the host passed.
Vehicle from_abi(const hb_vehicle& vehicle);

}  // namespace hummingbird
