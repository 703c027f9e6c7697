// See yaml_reader.h.
#include "scene/yaml_reader.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>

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

namespace {

// A decimal number's parts: [sign] digits [. digits] [(e|E) [sign] digits]; nullopt for other text.
struct Decimal {
  bool negative = false;
  std::string digits;  // Integer and fraction digits, in order.
  long exponent = 0;   // The value is digits x 10^exponent.
};
std::optional<Decimal> decimal_parts(const std::string& t) {
  Decimal d;
  size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) d.negative = t[i++] == '-';
  const auto digits = [&](std::string* out) {
    const size_t start = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') out->push_back(t[i++]);
    return i - start;
  };
  size_t mantissa = digits(&d.digits);
  if (i < t.size() && t[i] == '.') {
    ++i;
    const size_t frac = digits(&d.digits);
    mantissa += frac;
    d.exponent = -static_cast<long>(frac);
  }
  if (mantissa == 0) return std::nullopt;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    bool neg = false;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) neg = t[i++] == '-';
    std::string e;
    if (digits(&e) == 0) return std::nullopt;
    if (e.size() > 9) e = "999999999";  // Far beyond any double either way.
    d.exponent += neg ? -std::stol(e) : std::stol(e);
  }
  if (i != t.size()) return std::nullopt;
  return d;
}

// The exact whole number a decimal denotes, when it is one that fits a long long.
std::optional<long long> exact_whole(const Decimal& d) {
  std::string digits = d.digits;
  digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size()));
  if (digits.empty()) return 0;
  long e = d.exponent;
  while (e < 0 && digits.back() == '0') {
    digits.pop_back();
    ++e;
  }
  if (e < 0) return std::nullopt;  // A fraction remains.
  if (static_cast<long>(digits.size()) + e > 19) return std::nullopt;
  digits.append(static_cast<size_t>(e), '0');
  if (d.negative) digits.insert(0, "-");
  long long v = 0;
  const auto res = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (res.ec != std::errc() || res.ptr != digits.data() + digits.size()) return std::nullopt;
  return v;
}

}  // namespace

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a number");
  double value;
  const std::string& text = n.Scalar();
  const bool decoded = YAML::convert<double>::decode(n, value);
  if (const auto d = decimal_parts(text)) {
    // A decimal that a double cannot hold: yaml-cpp refuses one too large, and reads one too small as 0.
    errno = 0;
    const double x = std::strtod(text.c_str(), nullptr);
    if (std::isinf(x))
      fail(n, key,
           "'" + shown_text(text) + "' is outside what a double can hold (magnitudes up to about 1.8e308)");
    const bool nonzero = d->digits.find_first_not_of('0') != std::string::npos;
    if (nonzero && x == 0)
      fail(n, key,
           "'" + shown_text(text) +
               "' is too small for a double (it would read as 0; the smallest is about 4.9e-324)");
  }
  if (!decoded || !std::isfinite(value))
    fail(n, key, "expected a finite number, got '" + shown_text(text) + "'");
  return value;
}

long long YamlReader::whole(const YAML::Node& n, const std::string& key, long long lo, long long hi) const {
  const std::string expected =
      "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '";
  if (!n.IsScalar())
    fail(n, key, "expected a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
  const std::string& text = n.Scalar();
  const auto d = decimal_parts(text);
  if (!d) fail(n, key, expected + shown_text(text) + "'");
  const std::optional<long long> v = exact_whole(*d);
  if (!v || *v < lo || *v > hi) fail(n, key, expected + shown_text(text) + "'");
  return *v;
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, key, "expected a non-empty text");
  return n.Scalar();
}

}  // namespace hummingbird
