// A flight one control period at a time, for a caller that is its own controller (a learning or
// reinforcement-learning loop): reset() puts the vehicle at the scene's x0, step(ubar) bounds ubar
// through the mixer, holds it over one period and integrates Simbody to the next sample. It is the
// flight loop's model and order of operations (flight/flight.cc), so stepping a controller's ubar
// gives the very samples simulate() records for that controller.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <string>

#include "core/mixer.h"
#include "flight/flight.h"
#include "flight/sensors.h"
#include "scene/scene.h"

namespace hummingbird {

class SimbodyModel;

class Stepper {
 public:
  // Throws std::invalid_argument when the scene's vehicle cannot be mixed or flown.
  explicit Stepper(const Scene& scene);
  ~Stepper();
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  // The vehicle back at x0, t = 0, and the sample there. A seed replaces the scene's gust and sensor
  // seeds (the plant's only randomness) from now on.
  const Sample& reset(std::optional<uint64_t> seed = std::nullopt);
  // ubar (u1, u2, u3 in N m, u4 in N) bounded through the mixer and held over [t, t + dt), then the
  // sample at t + dt (when Simbody gave up, the sample at t, with ended() kDiverged). held() is the
  // bounded input. Throws std::logic_error when done(), std::invalid_argument for a non-finite ubar.
  const Sample& step(const Eigen::Vector4d& ubar);
  const BoundedInput& held() const { return held_; }

  double t() const { return sample_.t; }
  long index() const { return i_; }
  // The last sample is t = duration, or the flight ended (ended() says how).
  bool done() const { return ended_ != Outcome::kCompleted || i_ >= last_; }
  Outcome ended() const { return ended_; }
  const std::string& message() const { return message_; }
  const Sample& sample() const { return sample_; }
  const Scene& scene() const { return scene_; }

 private:
  void take_sample();

  Scene scene_;
  Mixer mixer_;
  std::unique_ptr<SimbodyModel> model_;
  std::optional<Sensors> sensors_;
  std::shared_ptr<const Reference> reference_;  // The sample's ref, as the flight loop hands it over.
  Sample sample_{};
  BoundedInput held_{};
  long i_ = 0, last_ = 0;
  Outcome ended_ = Outcome::kCompleted;
  std::string message_;
};

}  // namespace hummingbird
