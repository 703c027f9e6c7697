// The scene's key and value checks (class SceneReader, see scene_reader.h): every value a scene
// section reads goes through one of these, so that each kind of value is checked, and its message
// worded, in one place. Also format_number, the number text of every scene message, and to_json.
#include "scene/scene_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "scene/scene.h"

namespace hummingbird {

std::string format_number(double x) {
  char buf[40];
  if (std::abs(x) < 1e15 && x == std::floor(x)) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  std::string out = buf;  // 1e+50 -> 1e50, 1e-05 -> 1e-5.
  const size_t e = out.find('e');
  if (e != std::string::npos) {
    std::string mantissa = out.substr(0, e), exponent = out.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent = exponent.substr(exponent[0] == '-' || exponent[0] == '+' ? 1 : 0);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    out = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return out;
}

// x, read from n, as a vehicle number: 0 or of magnitude within [kMinVehicleMagnitude,
// kMaxVehicleMagnitude], so that W, W^-1, the hover input and the dynamics stay finite.
double SceneReader::vehicle_magnitude(const YAML::Node& n, const std::string& key, double x,
                                      bool zero_allowed) const {
  const double a = std::abs(x);
  if (a > kMaxVehicleMagnitude)
    fail(n, key,
         shown_text(n.Scalar()) +
             " is too large: W, W^-1, the hover input and the dynamics multiply the "
             "vehicle's numbers together and would overflow double precision; expected a magnitude of at "
             "most " +
             format_number(kMaxVehicleMagnitude) + " (SI units)");
  if (a > 0 && a < kMinVehicleMagnitude)
    fail(n, key,
         shown_text(n.Scalar()) +
             " is too small: W, W^-1, the hover input and the dynamics multiply the "
             "vehicle's numbers together and would underflow double precision; expected " +
             std::string(zero_allowed ? "0 or " : "") + "a magnitude of at least " +
             format_number(kMinVehicleMagnitude) + " (SI units)");
  return x;
}

Eigen::Vector3d SceneReader::vehicle_vec3(const YAML::Node& n, const std::string& key) const {
  const Eigen::Vector3d v = vec3(n, key);
  for (int i = 0; i < 3; ++i) vehicle_magnitude(n[i], key + "[" + std::to_string(i) + "]", v(i), true);
  return v;
}

double SceneReader::positive(const YAML::Node& n, const std::string& key) const {
  const double x = number(n, key);
  if (!(x > 0)) fail(n, key, "expected a positive number, got " + shown_text(n.Scalar()));
  return x;
}

// A number in [lo, hi] (hi_open: [lo, hi)); `what` names the quantity and its unit for the message.
double SceneReader::in_range(const YAML::Node& n, const std::string& key, double lo, double hi, bool hi_open,
                             const std::string& what) const {
  const double x = number(n, key);
  if (!(x >= lo) || (hi_open ? !(x < hi) : !(x <= hi)))
    fail(n, key,
         "expected " + what + " from " + format_number(lo) + (hi_open ? " up to (not including) " : " to ") +
             format_number(hi) + ", got " + shown_text(n.Scalar()));
  return x;
}

// Reads map[name] into *out when the key is present, as a positive number; keeps the default otherwise.
void SceneReader::positive_if_given(const YAML::Node& map, const std::string& prefix, const char* name,
                                    double* out) const {
  if (const YAML::Node v = map[name]) *out = positive(v, join(prefix, name));
}

double SceneReader::non_negative(const YAML::Node& n, const std::string& key) const {
  const double x = number(n, key);
  if (x < 0) fail(n, key, "expected a number >= 0, got " + shown_text(n.Scalar()));
  return x;
}

int SceneReader::positive_int(const YAML::Node& n, const std::string& key, int max) const {
  return static_cast<int>(whole(n, key, 1, max));
}

std::vector<double> SceneReader::numbers(const YAML::Node& n, const std::string& key, size_t count) const {
  if (!n.IsSequence() || n.size() != count)
    fail(n, key, "expected a list of " + std::to_string(count) + " numbers");
  std::vector<double> out;
  for (size_t i = 0; i < count; ++i) out.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

Eigen::Vector3d SceneReader::vec3(const YAML::Node& n, const std::string& key) const {
  const auto v = numbers(n, key, 3);
  return {v[0], v[1], v[2]};
}

bool SceneReader::boolean(const YAML::Node& n, const std::string& key) const {
  bool b;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) fail(n, key, "expected true or false");
  return b;
}

std::string SceneReader::choice(const YAML::Node& n, const std::string& key,
                                const std::vector<std::string>& allowed) const {
  const std::string s = string(n, key);
  if (std::find(allowed.begin(), allowed.end(), s) != allowed.end()) return s;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  std::string msg = "expected one of " + list + ", got '" + shown_text(s) + "'";
  const std::string near = nearest(s, allowed);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  fail(n, key, msg);
}
nlohmann::json to_json(const YAML::Node& n) {
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : n) j[kv.first.Scalar()] = to_json(kv.second);
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : n) j.push_back(to_json(e));
    return j;
  }
  if (n.IsScalar()) {
    if (n.Tag() == "!") return n.Scalar();  // Quoted: keep as text.
    long long i;
    double d;
    bool b;
    if (YAML::convert<long long>::decode(n, i)) return i;
    if (YAML::convert<double>::decode(n, d) && std::isfinite(d)) return d;
    if (YAML::convert<bool>::decode(n, b)) return b;
    return n.Scalar();
  }
  return nullptr;
}

}  // namespace hummingbird
