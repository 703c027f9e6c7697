// The yaw `tangent`: facing the horizontal velocity, theta1 = atan2(v2, v1), its rate and
// acceleration from v, a and jerk analytically. Where the horizontal speed is below kRestSpeed (at
// rest) the last defined yaw is held (0 before any), with zero rate and acceleration.
// "The last defined yaw" is derived, not stored per query: at construction a grid over the
// reference's time (each segment split in a few cells) records every cell where the speed falls
// below kRestSpeed, and the entry time is found by bisection; at() bisects within its own cell when
// the cell starts in motion. at() stays a pure, thread-safe function of t.
#pragma once

#include <functional>
#include <vector>

#include "trajectory/reference.h"

namespace hummingbird {

// Below this horizontal speed (m/s) the reference is at rest and the tangent yaw is held.
constexpr double kRestSpeed = 1e-6;

// x wrapped to (-pi, pi].
double wrap_angle(double x);

class TangentYaw {
 public:
  // The reference's horizontal velocity (v1, v2) (m/s, frame 0) as a function of t.
  using Path = std::function<Eigen::Vector2d(double)>;
  // knots: increasing times; each interval is split into `cells` cells for the rest look-up. period > 0:
  // the path repeats with this period (knots then span one period from 0), and t is reduced modulo it.
  TangentYaw(Path path, std::vector<double> knots, int cells, double period);
  TangentYaw(const TangentYaw&) = delete;
  TangentYaw& operator=(const TangentYaw&) = delete;

  // Fills f->yaw, yaw_rate, yaw_acceleration from f->v, a, jerk (the path's at t).
  void apply(double t, FlatOutputs* f) const;
  // The yaw held at rest at t: the yaw where the path last came to rest, or 0.
  double rest_yaw(double t) const;

 private:
  bool moving(double t) const;
  double grid(long i) const;  // Grid point i (cell starts).
  long cell_of(double t) const;
  double yaw_at(double t) const;             // atan2 of the path's horizontal velocity at t.
  double entry(double lo, double hi) const;  // A time in [lo, hi] where motion ends (lo moving, hi not).

  Path path_;
  std::vector<double> knots_;
  int cells_;
  double period_;
  // Where the path comes to rest (entry times, increasing) and the yaw held from each.
  std::vector<double> entry_t_, entry_yaw_;
};

}  // namespace hummingbird
