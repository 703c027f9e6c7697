// The target of a flight and how near the flight came to it: the one vocabulary that `run`'s
// summary, the sweeps' criterion and verdicts, the plots and the frames share.
// 1 The target is where the flight should end up: today controller.config's o_des and yaw (z_des
//   for pd_hover's o3), else the origin with yaw 0.
// 2 A sample's distance from it is |o - o_des| (m); its attitude error is the angle of the rotation
//   between R_1^0(theta) and the target's R_1^0(yaw, 0, 0) (rad, in [0, pi]; no wrap-around).
// 3 A flight settles at the first sample time after which every sample stays within a tolerance;
//   it has reached the target when it completed and settled within 1 cm and 0.01 rad.
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "flight/flight.h"
#include "scene/scene.h"

namespace hummingbird {

struct Target {
  Eigen::Vector3d o = Eigen::Vector3d::Zero();  // Position (m, frame 0).
  double yaw = 0;                               // theta1 (rad); roll and pitch are 0.
};
// The scene's target (1 above). A config key that is not a number (a plugin would refuse it) counts
// as not given.
Target flight_target(const Scene& scene);

// |o - target.o| (m) of state x.
double position_error(const State12& x, const Target& target);
// The angle of the rotation between the attitude of x and the target's (rad, in [0, pi]); NaN when
// theta is not finite.
double attitude_error(const State12& x, const Target& target);

struct Tolerance {
  double position;  // m.
  double angle;     // rad, on attitude_error.
};
// What "reached the target" asks: within 1 cm and 0.01 rad.
constexpr Tolerance kReachedTolerance{0.01, 0.01};

// Whether x is within tol of the target (a non-finite state is not).
bool within(const State12& x, const Target& target, const Tolerance& tol);

// The first sample time after which every sample of the trajectory stays within tol; none when the
// last sample is outside (or there are none). Takes no account of how the flight ended.
std::optional<double> settle_time(const std::vector<Sample>& trajectory, const Target& target,
                                  const Tolerance& tol);

// summary.json's target block.
struct TargetReport {
  Target target;
  std::optional<double> settle_time;  // Within kReachedTolerance; only for a completed flight.
  bool reached = false;               // settle_time is set.
  std::optional<double> final_position_error, final_attitude_error;  // None without samples.
};
// flown: the flight's own outcome (a later rendering or plotting failure does not undo a flight).
TargetReport target_report(const Scene& scene, const RunResult& flown);

// The same report taken sample by sample, for a flight that keeps no trajectory: an observer.
class TargetTracker : public RunObserver {
 public:
  explicit TargetTracker(const Scene& scene) : target_(flight_target(scene)) {}
  void on_sample(const Sample& s) override;
  TargetReport report(const RunResult& flown) const;

 private:
  Target target_;
  bool any_ = false;
  State12 last_ = State12::Zero();
  std::optional<double> since_;  // The first time of the run of samples within, up to the last one.
};

}  // namespace hummingbird
