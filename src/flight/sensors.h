// The sensor model: what the controller is handed instead of the true state. At sample i it gets
// y_i = x_j + n_j with j = max(i - k, 0) (k = sensors.delay_samples: the measurement is k control
// periods old; before k periods have passed, the first one) and n_j Gaussian noise with the
// configured standard deviations per component (o, theta, v, w), a pure function of (seed, j, the
// component), so `compare` replays the identical noise on the reference's side.
#pragma once

#include <vector>

#include "core/effects.h"
#include "core/euler_ode.h"

namespace hummingbird {

class Sensors {
 public:
  // seed_offset: added to the seed (only the comparator's mutation test uses it).
  explicit Sensors(const SensorModel& model, uint64_t seed_offset = 0);
  // y_i for the true state x_i; call for i = 0, 1, 2, ... in order.
  State12 measure(long i, const State12& x);
  // The noise n_j added to the true state of sample j.
  State12 noise(long j) const;
  bool on() const { return model_.on(); }

 private:
  SensorModel model_;
  std::vector<State12> past_;  // Ring of the last k + 1 true states, sample i at i % (k + 1).
};

}  // namespace hummingbird
