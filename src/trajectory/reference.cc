// TEMPORARY (lead's placeholder until the trajectory branch lands): hover and circle only.
#include "trajectory/reference.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hummingbird {

double ReferenceSpec::end_time() const {
  if (kind == Kind::kWaypoints || kind == Kind::kFile) return times.empty() ? 0 : times.back();
  return std::numeric_limits<double>::infinity();
}

namespace {
class Hover : public Reference {
 public:
  explicit Hover(const ReferenceSpec& s) { f_.o = s.center; f_.yaw = s.yaw; }
  FlatOutputs at(double) const override { return f_; }
 private:
  FlatOutputs f_;
};
class Circle : public Reference {
 public:
  explicit Circle(const ReferenceSpec& s) : s_(s) {}
  FlatOutputs at(double t) const override {
    const double w = 2 * M_PI / s_.period, p = w * std::max(t, 0.0) + s_.phase, r = s_.radius;
    const double c = std::cos(p), sn = std::sin(p);
    FlatOutputs f;
    f.o = s_.center + r * Eigen::Vector3d(c, sn, 0);
    f.v = r * w * Eigen::Vector3d(-sn, c, 0);
    f.a = -r * w * w * Eigen::Vector3d(c, sn, 0);
    f.jerk = r * w * w * w * Eigen::Vector3d(sn, -c, 0);
    f.snap = r * w * w * w * w * Eigen::Vector3d(c, sn, 0);
    f.yaw = s_.yaw;
    return f;
  }
 private:
  ReferenceSpec s_;
};
}  // namespace

std::shared_ptr<const Reference> make_reference(const ReferenceSpec& spec) {
  if (spec.kind == ReferenceSpec::Kind::kCircle) return std::make_shared<Circle>(spec);
  if (spec.kind == ReferenceSpec::Kind::kHover) return std::make_shared<Hover>(spec);
  throw std::invalid_argument("not yet");
}

}  // namespace hummingbird
