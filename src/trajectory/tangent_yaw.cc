// The tangent yaw and its hold at rest (see tangent_yaw.h): the analytic yaw, rate and acceleration
// of atan2(v2, v1), the grid of cells over the path's time, the entries into rest found by
// bisection at construction, and the look-up of the yaw held at a time at rest.
#include "trajectory/tangent_yaw.h"

#include <algorithm>
#include <cmath>

namespace hummingbird {

double wrap_angle(double x) {
  const double y = std::remainder(x, 2 * M_PI);  // In [-pi, pi].
  return y <= -M_PI ? y + 2 * M_PI : y;
}

TangentYaw::TangentYaw(Path path, std::vector<double> knots, int cells, double period)
    : path_(std::move(path)), knots_(std::move(knots)), cells_(cells), period_(period) {
  const long n = static_cast<long>(knots_.size() - 1) * cells_;
  bool was_moving = moving(grid(0));
  for (long i = 0; i < n; ++i) {
    const bool now_moving = moving(grid(i + 1));
    if (was_moving && !now_moving) {
      entry_t_.push_back(entry(grid(i), grid(i + 1)));
      entry_yaw_.push_back(yaw_at(entry_t_.back()));
    }
    was_moving = now_moving;
  }
}

bool TangentYaw::moving(double t) const { return path_(t).norm() >= kRestSpeed; }

double TangentYaw::grid(long i) const {
  const long k = std::min(i / cells_, static_cast<long>(knots_.size()) - 2);
  const long j = i - k * cells_;
  return knots_[k] + (knots_[k + 1] - knots_[k]) * static_cast<double>(j) / cells_;
}

long TangentYaw::cell_of(double t) const {
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  const long k =
      std::clamp(static_cast<long>(it - knots_.begin()) - 1, 0L, static_cast<long>(knots_.size()) - 2);
  const double frac = (t - knots_[k]) / (knots_[k + 1] - knots_[k]);
  long i = k * cells_ +
           std::clamp(static_cast<long>(std::floor(frac * cells_)), 0L, static_cast<long>(cells_) - 1);
  while (i > 0 && grid(i) > t) --i;  // Rounding: the cell must start at or before t.
  return i;
}

double TangentYaw::yaw_at(double t) const {
  const Eigen::Vector2d v = path_(t);
  return std::atan2(v(1), v(0));
}

double TangentYaw::entry(double lo, double hi) const {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (moving(mid) ? lo : hi) = mid;
  }
  return lo;
}

double TangentYaw::rest_yaw(double t) const {
  t = std::max(t, 0.0);
  if (period_ > 0) t = std::fmod(t, period_);
  t = std::clamp(t, knots_.front(), knots_.back());
  if (moving(t)) return yaw_at(t);
  const double g = grid(cell_of(t));
  if (moving(g)) return yaw_at(entry(g, t));
  const auto it = std::upper_bound(entry_t_.begin(), entry_t_.end(), g);
  return it == entry_t_.begin() ? 0 : entry_yaw_[static_cast<size_t>(it - entry_t_.begin()) - 1];
}

void TangentYaw::apply(double t, FlatOutputs* f) const {
  const double v1 = f->v(0), v2 = f->v(1);
  if (std::hypot(v1, v2) < kRestSpeed) {
    f->yaw = wrap_angle(rest_yaw(t));
    f->yaw_rate = f->yaw_acceleration = 0;
    return;
  }
  // yaw = atan2(v2, v1): yaw_rate = N / D with N = v1 a2 - v2 a1, D = v1^2 + v2^2; its derivative
  // (N' D - N D') / D^2 with N' = v1 j2 - v2 j1 (the a1 a2 terms cancel) and D' = 2 (v1 a1 + v2 a2).
  const double a1 = f->a(0), a2 = f->a(1);
  const double D = v1 * v1 + v2 * v2, N = v1 * a2 - v2 * a1;
  const double dN = v1 * f->jerk(1) - v2 * f->jerk(0), dD = 2 * (v1 * a1 + v2 * a2);
  f->yaw = wrap_angle(std::atan2(v2, v1));
  f->yaw_rate = N / D;
  f->yaw_acceleration = (dN * D - N * dD) / (D * D);
}

}  // namespace hummingbird
