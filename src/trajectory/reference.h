// The reference a flight tracks: the scene's reference: section as a function of time. At any t it
// gives the flat outputs of the quadrotor (Mellinger and Kumar, ICRA 2011): the position o and its
// derivatives v, a, jerk, snap (frame 0, z down, SI units) and the yaw theta1 with its rate and
// acceleration. Hover (today's behaviour without a reference: section), a circle, a figure-8
// (lemniscate), minimum-snap waypoints and a CSV file are the kinds. Core maths: Eigen only, no
// Simbody, so that the hand-derived reference model and the Simbody flight share it.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

namespace hummingbird {

// The reference at one time t.
struct FlatOutputs {
  Eigen::Vector3d o = Eigen::Vector3d::Zero();     // Position (m).
  Eigen::Vector3d v = Eigen::Vector3d::Zero();     // Velocity (m/s).
  Eigen::Vector3d a = Eigen::Vector3d::Zero();     // Acceleration (m/s^2).
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();  // m/s^3.
  Eigen::Vector3d snap = Eigen::Vector3d::Zero();  // m/s^4.
  double yaw = 0;                                  // theta1 (rad).
  double yaw_rate = 0;                             // rad/s.
  double yaw_acceleration = 0;                     // rad/s^2.
};

// What the scene's reference: section says, checked (scene/reference_reader.cc reads it; formulas in
// docs/references.md).
struct ReferenceSpec {
  enum class Kind { kHover, kCircle, kLemniscate, kWaypoints, kFile };
  Kind kind = Kind::kHover;
  // A reference: section was in the scene, or the deprecated controller.config keys (o_des, yaw, z_des)
  // gave it (else: hover at the origin, yaw 0).
  bool given = false;
  // hover: o; circle and lemniscate: the centre.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 1, period = 6, phase = 0;  // circle (m, s, rad).
  double size = 1;                           // lemniscate (m); period as for the circle.
  // waypoints, and a file's rows: strictly increasing times (s) and the points (m) at them.
  std::vector<double> times;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> file_yaw;  // A file's yaw column (rad), one per row, when it has one.
  std::string file;              // The CSV file's path, as resolved (for messages).
  // yaw: a number (rad) or `tangent` (facing the horizontal velocity).
  bool yaw_tangent = false;
  double yaw = 0;
  // Whether the reference moves at all (anything but hover).
  bool moving() const { return kind != Kind::kHover; }
  // Where a finite reference ends (the last time), or infinity for hover, circle and lemniscate.
  double end_time() const;
};

// A reference, ready to evaluate. at() is const and thread-safe: one reference may serve several
// flights at once.
class Reference {
 public:
  virtual ~Reference() = default;
  // The flat outputs at t (t < 0 gives those at 0; past the end of a finite reference, its last
  // point at rest).
  virtual FlatOutputs at(double t) const = 0;
};

// Builds the reference of a checked spec (the minimum-snap solve happens here). Throws
// std::invalid_argument with what was expected when the spec cannot be built.
std::shared_ptr<const Reference> make_reference(const ReferenceSpec& spec);

}  // namespace hummingbird
