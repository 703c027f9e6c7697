// What the sweep's pictures say about its axes (see sweep_axes.h).
#include "figures/sweep_axes.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/euler_ode.h"

namespace hummingbird {

// The base scene's value of an axis key, when the key is one of the common ones.
bool sweep_base_value(const Sweep& s, const std::string& key, double* out) {
  const Scene& b = s.base;
  struct Vec {
    const char* name;
    int offset;
    double factor;
  };
  const double deg = 180.0 / 3.14159265358979323846;
  for (const Vec& v : {Vec{"initial_state.o", kO, 1}, Vec{"initial_state.v", kV, 1},
                       Vec{"initial_state.w", kW, 1}, Vec{"initial_state.theta", kTheta, 1},
                       Vec{"initial_state.theta_deg", kTheta, deg}}) {
    const std::string p = std::string(v.name) + "[";
    if (key.size() == p.size() + 2 && key.compare(0, p.size(), p) == 0 && key.back() == ']' &&
        key[p.size()] >= '0' && key[p.size()] <= '2') {
      *out = b.x0[v.offset + (key[p.size()] - '0')] * v.factor;
      return true;
    }
  }
  const auto vehicle = [&](const std::string& name, double* o) {
    if (name == "mass") *o = b.vehicle.m;
    else if (name == "kF") *o = b.vehicle.kF;
    else if (name == "kM") *o = b.vehicle.kM;
    else if (name == "gravity") *o = b.vehicle.g;
    else if (name == "sigma_max") *o = b.vehicle.sigma_max;
    else return false;
    return true;
  };
  if (key.rfind("vehicle.", 0) == 0) return vehicle(key.substr(8), out);
  if (key.rfind("plant.vehicle.", 0) == 0) {
    const std::string name = key.substr(14);
    for (const auto& [k, text] : s.plant_vehicle)  // The sweep's fixed plant error, if it sets this key.
      if (k == name) {
        char* end = nullptr;
        *out = std::strtod(text.c_str(), &end);
        return end && *end == '\0' && std::isfinite(*out);
      }
    if (name == "mass_scale" || name == "kF_scale" || name == "kM_scale") {
      *out = 1;
      return true;
    }
    return vehicle(name, out);
  }
  return false;
}

double sweep_influence(const std::vector<double>& x, const std::vector<bool>& success) {
  const auto r = [&](const std::vector<double>& a) {
    double n = 0, ma = 0, ms = 0;
    for (size_t i = 0; i < a.size(); ++i)
      if (std::isfinite(a[i])) {
        n += 1;
        ma += a[i];
        ms += success[i];
      }
    if (n < 2) return 0.0;
    ma /= n;
    ms /= n;
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < a.size(); ++i)
      if (std::isfinite(a[i])) {
        const double da = a[i] - ma, db = success[i] - ms;
        sab += da * db;
        saa += da * da;
        sbb += db * db;
      }
    return saa > 0 && sbb > 0 ? std::fabs(sab / std::sqrt(saa * sbb)) : 0.0;
  };
  double mean = 0, n = 0;
  for (double v : x)
    if (std::isfinite(v)) mean += v, n += 1;
  if (n) mean /= n;
  std::vector<double> folded(x.size());
  for (size_t i = 0; i < x.size(); ++i) folded[i] = std::fabs(x[i] - mean);
  return std::max(r(x), r(folded));
}

std::vector<std::string> split_csv_row(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

}  // namespace hummingbird
