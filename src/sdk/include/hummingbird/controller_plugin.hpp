// C++ helper for writing a Hummingbird controller plugin: write a class, let this header make the C
// boundary. Exceptions never cross it: the wrappers catch them and return HB_ERROR with the text.
//
//   class MyController {
//    public:
//     MyController(const hb_vehicle& vehicle, const nlohmann::json& config, double dt,
//                  const hb_reference& reference0);
//     void reset();
//     // ref: the scene's reference at t (o, v, a, jerk, snap, yaw, ...). Throw to report an error.
//     void update(double t, const double x[12], const hb_reference& ref, double ubar[4]);
//   };
//   HUMMINGBIRD_CONTROLLER(MyController, "my_controller", "What it does")
//
// The plugin is built for ABI version 2. A class written for version 1 (a constructor without
// reference0, an update without ref) still compiles and makes a version-2 plugin: the wrapper leaves
// the reference out of the calls it does not take (docs/controllers.md, "ABI versions").
//
// hummingbird::sdk::ConfigReader reads the JSON config and refuses unknown keys and wrong types.
#pragma once

#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "hummingbird/controller.h"

namespace hummingbird::sdk {

// Reads a plugin's config: only declared keys, numbers finite, lists the right length.
class ConfigReader {
 public:
  ConfigReader(const nlohmann::json& config, std::set<std::string> known)
      : config_(config), known_(std::move(known)) {
    if (!config_.is_object()) throw std::invalid_argument("config must be a mapping of keys to values");
    for (const auto& item : config_.items())
      if (!known_.count(item.key())) {
        std::string list;
        for (const auto& k : known_) list += (list.empty() ? "" : ", ") + k;
        throw std::invalid_argument("unknown config key '" + item.key() + "'; known keys: " + list);
      }
  }
  bool has(const std::string& key) const { return config_.contains(key); }

  double number(const std::string& key, double fallback) const {
    if (!has(key)) return fallback;
    const auto& v = config_.at(key);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw std::invalid_argument("config key '" + key + "' must be a finite number");
    return v.get<double>();
  }
  // A list of n numbers.
  std::vector<double> numbers(const std::string& key, size_t n, std::vector<double> fallback) const {
    if (!has(key)) return fallback;
    return list(config_.at(key), key, n);
  }
  // A list of n numbers (the diagonal) or n lists of n (a full matrix), as rows, row-major.
  std::vector<double> matrix(const std::string& key, size_t n, std::vector<double> diagonal) const {
    std::vector<double> out(n * n, 0.0);
    if (!has(key)) {
      for (size_t i = 0; i < n; ++i) out[i * n + i] = diagonal.at(i);
      return out;
    }
    const auto& v = config_.at(key);
    if (v.is_array() && v.size() == n && !v.empty() && v[0].is_array()) {
      for (size_t r = 0; r < n; ++r) {
        const auto row = list(v[r], key + "[" + std::to_string(r) + "]", n);
        for (size_t c = 0; c < n; ++c) out[r * n + c] = row[c];
      }
      return out;
    }
    const auto d = list(v, key, n);
    for (size_t i = 0; i < n; ++i) out[i * n + i] = d[i];
    return out;
  }

 private:
  static std::vector<double> list(const nlohmann::json& v, const std::string& key, size_t n) {
    const std::string expected =
        "config key '" + key + "' must be a list of " + std::to_string(n) + " finite numbers";
    if (!v.is_array() || v.size() != n) throw std::invalid_argument(expected);
    std::vector<double> out;
    for (const auto& e : v) {
      if (!e.is_number() || !std::isfinite(e.get<double>())) throw std::invalid_argument(expected);
      out.push_back(e.get<double>());
    }
    return out;
  }
  const nlohmann::json& config_;
  std::set<std::string> known_;
};

namespace detail {

inline void write_error(char* error, size_t size, const char* text) {
  if (error && size > 0) std::snprintf(error, size, "%s", text);
}

// Whether the class takes the reference (ABI version 2's constructor and update), or not (version 1's).
template <class C>
constexpr bool kCreatesWithReference =
    std::is_constructible_v<C, const hb_vehicle&, const nlohmann::json&, double, const hb_reference&>;
template <class C, class = void>
struct UpdatesWithReference : std::false_type {};
template <class C>
struct UpdatesWithReference<C, std::void_t<decltype(std::declval<C&>().update(
                                   0.0, std::declval<const double*>(), std::declval<const hb_reference&>(),
                                   std::declval<double*>()))>> : std::true_type {};

template <class Controller>
void* create(const hb_vehicle* vehicle, const char* config_json, double dt, const hb_reference* reference0,
             char* error, size_t size) {
  try {
    const nlohmann::json config = nlohmann::json::parse(config_json && *config_json ? config_json : "{}");
    if constexpr (kCreatesWithReference<Controller>) {
      const hb_reference hover{};  // A host that hands no reference: hover at the origin, yaw 0.
      return new Controller(*vehicle, config, dt, reference0 ? *reference0 : hover);
    } else {
      return new Controller(*vehicle, config, dt);
    }
  } catch (const std::exception& e) {
    write_error(error, size, e.what());
  } catch (...) {
    write_error(error, size, "unknown C++ exception in the controller's constructor");
  }
  return nullptr;
}

template <class Controller>
int reset(void* self, char* error, size_t size) {
  try {
    static_cast<Controller*>(self)->reset();
    return HB_OK;
  } catch (const std::exception& e) {
    write_error(error, size, e.what());
  } catch (...) {
    write_error(error, size, "unknown C++ exception in reset()");
  }
  return HB_ERROR;
}

template <class Controller>
int update(void* self, double t, const double* x, const hb_reference* ref, double* ubar, char* error,
           size_t size) {
  try {
    if constexpr (UpdatesWithReference<Controller>::value) {
      const hb_reference hover{};
      static_cast<Controller*>(self)->update(t, x, ref ? *ref : hover, ubar);
    } else {
      static_cast<Controller*>(self)->update(t, x, ubar);
    }
    return HB_OK;
  } catch (const std::exception& e) {
    write_error(error, size, e.what());
  } catch (...) {
    write_error(error, size, "unknown C++ exception in update()");
  }
  return HB_ERROR;
}

template <class Controller>
void destroy(void* self) {
  delete static_cast<Controller*>(self);
}

}  // namespace detail

template <class Controller>
hb_controller_api make_api(const char* name, const char* description) {
  hb_controller_api api{};
  api.abi_version = HB_CONTROLLER_ABI_VERSION;
  api.struct_size = sizeof(hb_controller_api);
  api.name = name;
  api.description = description;
  api.create = &detail::create<Controller>;
  api.reset = &detail::reset<Controller>;
  api.update = &detail::update<Controller>;
  api.destroy = &detail::destroy<Controller>;
  return api;
}

}  // namespace hummingbird::sdk

// Defines the plugin's one exported entry point for the class Controller.
#define HUMMINGBIRD_CONTROLLER(Controller, name, description)                                         \
  extern "C" HB_EXPORT const hb_controller_api* hummingbird_controller(void) {                        \
    static const hb_controller_api api = ::hummingbird::sdk::make_api<Controller>(name, description); \
    return &api;                                                                                      \
  }
