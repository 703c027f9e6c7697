// How the vehicle is drawn, shared by the model (which makes its decorations), the renderer and the
// movie's legend: colours by role (and the target's), and the rotor discs' shade by spin rate. Plain data, no Simbody and no OpenGL.
#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace hummingbird::look {

// The hub's magenta is unique in the scene (the renderer tests find it).
inline const Eigen::Vector3d kHub(0.85, 0.1, 0.85);
inline const Eigen::Vector3d kArm(0.5, 0.5, 0.55);
// The front arm, to rotor 1 on +x of frame 1: the heading reads at a glance.
inline const Eigen::Vector3d kFrontArm(1.0, 0.78, 0.0);
inline const Eigen::Vector3d kCcw(0.15, 0.45, 1.0);
inline const Eigen::Vector3d kCw(1.0, 0.5, 0.05);
inline const Eigen::Vector3d kRotorLabel(0.1, 0.1, 0.15);
// The target (the desired point) and, for a moving reference, the path to come.
inline const Eigen::Vector3d kTarget(0.1, 0.7, 0.2);
constexpr double kRotorDiscRadius = 0.1;  // m: the Hummingbird's 8-inch propellers.
// The body axes' length as a share of the longest arm: well past the hub, short of the discs.
constexpr double kBodyAxesShare = 0.8;
// A disc's shade: pale at sigma = 0 (never darker than the floor), the full spin colour at
// sigma_max; level = sigma / sigma_max.
constexpr double kSpinShadeFloor = 0.45;
inline Eigen::Vector3d spin_shade(const Eigen::Vector3d& spin_color, double level) {
  const double a = kSpinShadeFloor + (1 - kSpinShadeFloor) * std::clamp(level, 0.0, 1.0);
  return (1 - a) * Eigen::Vector3d::Ones() + a * spin_color;
}

}  // namespace hummingbird::look
