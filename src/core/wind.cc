// The gusts' frequencies come from the inverse of the truncated spectrum's distribution function:
// F(omega) = atan(omega T) / atan(kGustMaxOmegaT), so omega = tan(u atan(kGustMaxOmegaT)) / T.
#include "core/wind.h"

#include <cmath>

#include "core/seeded_random.h"

namespace hummingbird {

WindField::WindField(const WindModel& wind) : velocity_(wind.velocity), on_(wind.on()) {
  const GustModel& g = wind.gusts;
  gusts_ = g.on();
  if (!gusts_) return;
  const double T = g.correlation_time, top = std::atan(kGustMaxOmegaT);
  for (int axis = 0; axis < 3; ++axis) {
    amplitude_(axis) = g.std(axis) * std::sqrt(2.0 / kGustModes);
    for (int k = 0; k < kGustModes; ++k) {
      omega_[axis][k] = std::tan(seeded_uniform(g.seed, 0x57494e44, axis, 2 * k) * top) / T;
      phase_[axis][k] = 2 * M_PI * seeded_uniform(g.seed, 0x57494e44, axis, 2 * k + 1);
    }
  }
}

Eigen::Vector3d WindField::gust_at(double t) const {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (!gusts_) return out;
  for (int axis = 0; axis < 3; ++axis) {
    if (amplitude_(axis) == 0) continue;
    double sum = 0;
    for (int k = 0; k < kGustModes; ++k) sum += std::cos(omega_[axis][k] * t + phase_[axis][k]);
    out(axis) = amplitude_(axis) * sum;
  }
  return out;
}

Eigen::Vector3d WindField::at(double t) const {
  if (!gusts_) return velocity_;
  if (t != last_t_) {
    last_ = velocity_ + gust_at(t);
    last_t_ = t;
  }
  return last_;
}

}  // namespace hummingbird
