// A C++ plugin whose update() throws at t = 0.3 s: the SDK helper must turn it into an error code.
#include <stdexcept>

#include "hummingbird/controller_plugin.hpp"

class Throws {
 public:
  Throws(const hb_vehicle& v, const nlohmann::json&, double) : mg_(v.mass * v.gravity) {}
  void reset() {}
  void update(double t, const double*, double* u) {
    if (t >= 0.3) throw std::runtime_error("matrix not invertible in my observer");
    u[0] = u[1] = u[2] = 0;
    u[3] = mg_;
  }

 private:
  double mg_;
};

HUMMINGBIRD_CONTROLLER(Throws, "throws", "throws from update() at t = 0.3 s")
