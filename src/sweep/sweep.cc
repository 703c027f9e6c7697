// A sweep's points and the value of each axis at each: the grid's values (the shortest decimal near
// each), or counter-based random numbers that are a pure function of (seed, point, axis), so a flight
// index gets the same numbers on any machine, thread or rank. The sweep file is read in
// sweep_file.cc, key paths set in scene/scene_keys.cc, each flight's scenes built in flight_scenes.cc.
#include "sweep/sweep.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace hummingbird {

double shortest_near(double x) {
  if (!std::isfinite(x) || x == 0) return x;
  const double a = std::abs(x), up = std::nextafter(a, INFINITY);
  const double ulp = std::isinf(up) ? a - std::nextafter(a, 0.0) : up - a;
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*e", digits - 1, x);
    const double y = std::strtod(buf, nullptr);
    if (std::isfinite(y) && std::abs(y - x) <= ulp) return y;
  }
  return x;
}

double grid_value(double from, double to, long count, long k) {
  if (count <= 1 || k <= 0) return from;
  if (k >= count - 1) return to;
  const double t = static_cast<double>(k) / static_cast<double>(count - 1);
  // to - from overflows for ends near +-1.8e308; the weighted sum of the ends cannot.
  const double x = std::isfinite(to - from) ? from + (to - from) * t : from * (1 - t) + to * t;
  return shortest_near(x);
}

namespace {

uint64_t splitmix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

double random_unit(uint64_t seed, uint64_t point, uint64_t stream) {
  const uint64_t h = splitmix64(splitmix64(splitmix64(seed) ^ point) ^ stream);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

double random_value(const SweepAxis& axis, uint64_t seed, uint64_t point, int axis_index) {
  const uint64_t stream = 2 * static_cast<uint64_t>(axis_index);
  if (axis.kind == SweepAxis::Kind::kUniform) {
    const double u = random_unit(seed, point, stream);
    // b - a overflows for ends near +-1.8e308; the weighted sum of the ends cannot.
    return std::isfinite(axis.b - axis.a) ? axis.a + (axis.b - axis.a) * u : axis.a * (1 - u) + axis.b * u;
  }
  // Box-Muller: u1 in (0, 1] so the logarithm is finite.
  const double u1 = 1.0 - random_unit(seed, point, stream), u2 = random_unit(seed, point, stream + 1);
  return axis.a + axis.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

long Sweep::points() const {
  if (random) return samples;
  long n = 1;
  for (const auto& a : axes) n *= a.count;  // Checked against the caps when read.
  return n;
}

std::vector<std::string> Sweep::axes_overriding(const std::string& name) const {
  std::vector<std::string> out;
  std::string block;
  try {
    block = canonical_key("plant.vehicle." + name);
  } catch (const std::invalid_argument&) {
    return out;
  }
  for (const auto& a : axes) {
    const std::string& c = a.canonical;
    if (c == block || (c.size() > block.size() && c.compare(0, block.size(), block) == 0 &&
                       (c[block.size()] == '[' || c[block.size()] == '.')))
      out.push_back(a.key);
  }
  return out;
}

long Sweep::flights() const { return points() * static_cast<long>(controllers.size()); }

std::vector<double> Sweep::values(long point) const {
  std::vector<double> out(axes.size());
  if (random) {
    for (size_t i = 0; i < axes.size(); ++i)
      out[i] = random_value(axes[i], seed, static_cast<uint64_t>(point), static_cast<int>(i));
    return out;
  }
  // Row-major: the last axis varies fastest.
  long rest = point;
  for (size_t j = axes.size(); j-- > 0;) {
    const long k = rest % axes[j].count;
    rest /= axes[j].count;
    out[j] = grid_value(axes[j].a, axes[j].b, axes[j].count, k);
  }
  return out;
}

}  // namespace hummingbird
