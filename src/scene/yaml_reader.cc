// See yaml_reader.h.
#include "scene/yaml_reader.h"

#include <algorithm>
#include <cmath>

namespace hummingbird {

std::string shown_text(const std::string& text) {
  constexpr size_t kMax = 80;
  return text.size() <= kMax ? text
                             : text.substr(0, kMax) + "... (" + std::to_string(text.size()) + " bytes)";
}

void YamlReader::fail(const YAML::Node& at, const std::string& key, const std::string& msg) const {
  int line = 0, col = 0;
  if (at.IsDefined() && at.Mark().line >= 0) {
    line = at.Mark().line + 1;
    col = at.Mark().column + 1;
  }
  throw InputError(file_, key, line, col, msg);
}

void YamlReader::map(const YAML::Node& n, const std::string& key,
                     const std::vector<std::string>& allowed) const {
  if (!n.IsMap()) fail(n, key, "expected a mapping of keys to values");
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    std::string msg = "unknown key '" + shown_text(k) + "'";
    const std::string near = nearest(k, allowed);
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    std::string known;
    for (const auto& a : allowed) known += (known.empty() ? "" : ", ") + a;
    fail(kv.first, join(key, k), msg + "; known keys here: " + known);
  }
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a number");
  double value;
  if (!YAML::convert<double>::decode(n, value) || !std::isfinite(value))
    fail(n, key, "expected a finite number, got '" + shown_text(n.Scalar()) + "'");
  return value;
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, key, "expected a non-empty text");
  return n.Scalar();
}

}  // namespace hummingbird
