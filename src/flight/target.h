// The target of a flight and how near the flight came to it: the one vocabulary that `run`'s
// summary, the sweeps' criterion and verdicts, the plots and the frames share.
// 1 The target is the scene's reference (trajectory/reference.h) at the sample's time: its position
//   o and its yaw (hover at the origin with yaw 0 without a reference: section). For a moving
//   reference "within 1 cm and 0.01 rad of the target" is of the reference at that time.
// 2 A sample's distance from it is |o - o_des| (m); its attitude error is the angle of the rotation
//   between R_1^0(theta) and the target's attitude (rad, in [0, pi]; no wrap-around): R_1^0(yaw, 0, 0)
//   where the reference does not accelerate, else the attitude that flies it (core/flatness.h: b3
//   along g e3 - a), so that a vehicle exactly on a circle is on target, tilted into the turn.
// 3 A flight settles at the first sample time after which every sample stays within a tolerance;
//   it has reached the target when it completed and settled within 1 cm and 0.01 rad.
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "flight/flight.h"
#include "scene/scene.h"

namespace hummingbird {

struct Target {
  Eigen::Vector3d o = Eigen::Vector3d::Zero();      // Position (m, frame 0).
  double yaw = 0;                                   // theta1 (rad).
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // R_1^0 to be at: Rz(yaw) at rest (2 above).
};
// The target a reference gives at one time (1 and 2 above), for gravity g.
Target target_at(const FlatOutputs& ref, double g);
// The scene's target at t = 0.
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

// The first sample time after which every sample of the trajectory stays within tol of its own
// target (the reference at its time); none when the last sample is outside (or there are none).
// Takes no account of how the flight ended.
std::optional<double> settle_time(const std::vector<Sample>& trajectory, const Tolerance& tol, double g);

// summary.json's target block.
struct TargetReport {
  Target target;  // The target at the last sample (at t = 0 without samples).
  std::optional<double> settle_time;  // Within kReachedTolerance; only for a completed flight.
  bool reached = false;               // settle_time is set.
  std::optional<double> final_position_error, final_attitude_error;  // None without samples.
};
// flown: the flight's own outcome (a later rendering or plotting failure does not undo a flight).
TargetReport target_report(const Scene& scene, const RunResult& flown);

// The same report taken sample by sample, for a flight that keeps no trajectory: an observer.
class TargetTracker : public RunObserver {
 public:
  explicit TargetTracker(const Scene& scene) : target_(flight_target(scene)), g_(scene.vehicle.g) {}
  void on_sample(const Sample& s) override;
  TargetReport report(const RunResult& flown) const;

 private:
  Target target_;  // The last sample's (t = 0's until one).
  double g_;
  bool any_ = false;
  State12 last_ = State12::Zero();
  std::optional<double> since_;  // The first time of the run of samples within, up to the last one.
};

}  // namespace hummingbird

namespace hummingbird {

// How closely a flight followed its reference: summary.json's tracking block, over the whole flight
// and over its second half (t >= duration / 2). Position error |o - o_des| (m); yaw error theta1 -
// yaw_des wrapped to (-pi, pi] (rad).
struct TrackingErrors {
  double rms_position_error = 0, max_position_error = 0, rms_yaw_error = 0;
  long samples = 0;
};
struct TrackingReport {
  TrackingErrors whole, second_half;
};

// The tracking errors taken sample by sample: an observer.
class TrackingTracker : public RunObserver {
 public:
  explicit TrackingTracker(double half_time) : half_time_(half_time) {}
  void on_sample(const Sample& s) override;
  TrackingReport report() const;

 private:
  struct Sums {
    double position2 = 0, max_position = 0, yaw2 = 0;
    long n = 0;
  };
  double half_time_;
  Sums whole_, second_;
};

// The yaw error theta1 - yaw_des of x, wrapped to (-pi, pi] (rad).
double yaw_error(const State12& x, const FlatOutputs& ref);

// All that summary.json says of a flight's samples: how many were flown, the last one's time and
// state (final_state), the largest held sigma_i (peak_sigma), the target and the tracking blocks.
struct SamplesReport {
  long samples = 0;
  double t_last = 0;                  // With samples > 0.
  State12 x_last = State12::Zero();   // With samples > 0.
  double peak_sigma = 0;
  TargetReport target;
  TrackingReport tracking;
};

// The same report taken sample by sample: an observer, so a flight that keeps no trajectory (`run`,
// a sweep's kept flight) has its summary with memory flat in the flight's length.
class SamplesTracker : public RunObserver {
 public:
  explicit SamplesTracker(const Scene& scene) : target_(scene), tracking_(scene.simulation.duration / 2) {}
  void on_sample(const Sample& s) override;
  // flown: the flight's own outcome (as TargetTracker::report takes it).
  SamplesReport report(const RunResult& flown) const;

 private:
  TargetTracker target_;
  TrackingTracker tracking_;
  long samples_ = 0;
  double t_last_ = 0, peak_sigma_ = 0;
  State12 x_last_ = State12::Zero();
};

// The report of a flight that kept its trajectory (FlightOptions::keep_trajectory): its samples
// replayed through a SamplesTracker.
SamplesReport samples_report(const Scene& scene, const RunResult& r);

}  // namespace hummingbird
