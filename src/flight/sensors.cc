// The noise's components are numbered 0..11 as in the state (o, theta, v, w); each gets its own
// Gaussian stream keyed by (seed, sample j, component).
#include "flight/sensors.h"

#include "core/seeded_random.h"

namespace hummingbird {

Sensors::Sensors(const SensorModel& model, uint64_t seed_offset) : model_(model) {
  model_.seed += seed_offset;
  past_.resize(static_cast<size_t>(model_.delay_samples) + 1);
}

State12 Sensors::noise(long j) const {
  const double std_of[4] = {model_.std_o, model_.std_theta, model_.std_v, model_.std_w};
  State12 n;
  for (int c = 0; c < 12; ++c) {
    const double sd = std_of[c / 3];
    n(c) = sd > 0 ? sd * seeded_gaussian(model_.seed, static_cast<uint64_t>(j), static_cast<uint64_t>(c)) : 0;
  }
  return n;
}

State12 Sensors::measure(long i, const State12& x) {
  if (!model_.on()) return x;
  const long k = model_.delay_samples, slots = k + 1;
  past_[static_cast<size_t>(i % slots)] = x;
  const long j = i >= k ? i - k : 0;
  return past_[static_cast<size_t>(j % slots)] + noise(j);
}

}  // namespace hummingbird
