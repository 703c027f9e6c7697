// The reference kinds behind make_reference (see reference.h and docs/references.md):
// 1 hover: o constant; circle and lemniscate (Gerono's figure-8): closed forms whose n-th derivative
//   is the same sine or cosine a quarter turn on, times (angular rate)^n;
// 2 waypoints and a file's rows: the minimum-snap septic spline (septic_spline.h), a yaw column
//   splined with it (unwrapped first, so a step from pi to -pi is a small turn);
// 3 the yaw of every kind: a number, the tangent (tangent_yaw.h), or the file's column.
#include "trajectory/reference.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "trajectory/septic_spline.h"
#include "trajectory/tangent_yaw.h"

namespace hummingbird {

double ReferenceSpec::end_time() const {
  const bool finite = kind == Kind::kWaypoints || kind == Kind::kFile;
  return finite && !times.empty() ? times.back() : std::numeric_limits<double>::infinity();
}

namespace {

// Rotates (x, y) a quarter turn: cos(p + pi/2) = -sin p, sin(p + pi/2) = cos p.
Eigen::Vector2d quarter_turn(const Eigen::Vector2d& xy) { return {-xy(1), xy(0)}; }

// Sets the n-th derivative (n = 0..4: o, v, a, jerk, snap) of f.
void set_derivative(FlatOutputs* f, int n, const Eigen::Vector3d& d) {
  Eigen::Vector3d* out[] = {&f->o, &f->v, &f->a, &f->jerk, &f->snap};
  *out[n] = d;
}

class Hover final : public Reference {
 public:
  Hover(const Eigen::Vector3d& o, double yaw) { f_.o = o, f_.yaw = yaw; }
  FlatOutputs at(double) const override { return f_; }

 private:
  FlatOutputs f_;
};

// Circle and lemniscate: periodic, defined for every t >= 0.
class Periodic final : public Reference {
 public:
  explicit Periodic(const ReferenceSpec& s) : s_(s), w_(2 * M_PI / s.period) {
    if (s.yaw_tangent)
      tangent_ =
          std::make_unique<TangentYaw>([this](double t) -> Eigen::Vector2d { return path(t).v.head<2>(); },
                                       std::vector<double>{0, s.period}, 64, s.period);
  }
  FlatOutputs at(double t) const override {
    t = std::max(t, 0.0);
    FlatOutputs f = path(t);
    if (tangent_) tangent_->apply(t, &f);
    return f;
  }

 private:
  FlatOutputs path(double t) const {
    FlatOutputs f;
    f.yaw = wrap_angle(s_.yaw);
    const double phi = w_ * t + (s_.kind == ReferenceSpec::Kind::kCircle ? s_.phase : 0);
    if (s_.kind == ReferenceSpec::Kind::kCircle) {
      // o = center + r (cos phi, sin phi, 0); d^n/dt^n = r w^n (cos, sin)(phi + n pi/2).
      Eigen::Vector2d cs(std::cos(phi), std::sin(phi));
      for (int n = 0; n <= 4; ++n, cs = quarter_turn(cs))
        set_derivative(&f, n, s_.radius * std::pow(w_, n) * Eigen::Vector3d(cs(0), cs(1), 0));
    } else {
      // Gerono: o = center + size (sin phi, sin phi cos phi, 0) = center + size (sin phi, sin(2 phi) / 2, 0).
      // d^n/dt^n sin(phi) = w^n sin(phi + n pi/2): the second entry of (cos, sin) turned n times.
      Eigen::Vector2d x(std::cos(phi), std::sin(phi)), y(std::cos(2 * phi), std::sin(2 * phi));
      for (int n = 0; n <= 4; ++n, x = quarter_turn(x), y = quarter_turn(y))
        set_derivative(
            &f, n, s_.size * Eigen::Vector3d(std::pow(w_, n) * x(1), 0.5 * std::pow(2 * w_, n) * y(1), 0));
    }
    f.o += s_.center;
    return f;
  }

  ReferenceSpec s_;
  double w_;  // Angular rate 2 pi / period (rad/s).
  std::unique_ptr<TangentYaw> tangent_;
};

// A yaw column unwrapped: each step made the equivalent one in (-pi, pi].
std::vector<double> unwrapped(const std::vector<double>& yaw) {
  std::vector<double> out(yaw);
  for (size_t i = 1; i < out.size(); ++i) out[i] = out[i - 1] + wrap_angle(yaw[i] - yaw[i - 1]);
  return out;
}

Eigen::MatrixXd spline_values(const ReferenceSpec& s) {
  const bool column = !s.file_yaw.empty();
  Eigen::MatrixXd x(s.points.size(), column ? 4 : 3);
  const std::vector<double> yaw = unwrapped(s.file_yaw);
  for (size_t i = 0; i < s.points.size(); ++i) {
    x.row(i).head<3>() = s.points[i].transpose();
    if (column) x(i, 3) = yaw[i];
  }
  return x;
}

// Waypoints and a file's rows: finite, at rest at both ends.
class Spline final : public Reference {
 public:
  explicit Spline(const ReferenceSpec& s) : s_(s), spline_(s.times, spline_values(s)) {
    if (s.yaw_tangent)
      tangent_ = std::make_unique<TangentYaw>(
          [this](double t) -> Eigen::Vector2d { return spline_.derivative(t, 1).head<2>(); }, s.times, 4, 0);
  }
  FlatOutputs at(double t) const override {
    const double t0 = s_.times.front(), t_end = s_.times.back();
    FlatOutputs f;
    f.yaw = wrap_angle(s_.yaw);
    if (t >= t_end) {  // The last point at rest.
      f.o = s_.points.back();
      if (spline_.dims() == 4) f.yaw = wrap_angle(spline_.derivative(t_end, 0)(3));
      if (tangent_) f.yaw = wrap_angle(tangent_->rest_yaw(t_end));
      return f;
    }
    t = std::max(t, t0);
    for (int n = 0; n <= 4; ++n) set_derivative(&f, n, spline_.derivative(t, n).head<3>());
    if (spline_.dims() == 4) {
      f.yaw = wrap_angle(spline_.derivative(t, 0)(3));
      f.yaw_rate = spline_.derivative(t, 1)(3);
      f.yaw_acceleration = spline_.derivative(t, 2)(3);
    }
    if (tangent_) tangent_->apply(t, &f);
    return f;
  }

 private:
  ReferenceSpec s_;
  SepticSpline spline_;
  std::unique_ptr<TangentYaw> tangent_;
};

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

void check_spec(const ReferenceSpec& s) {
  using K = ReferenceSpec::Kind;
  require(s.center.allFinite(), "expected a finite centre (hover: o)");
  require(std::isfinite(s.yaw), "expected a finite yaw (rad)");
  if (s.kind == K::kCircle || s.kind == K::kLemniscate) {
    const double r = s.kind == K::kCircle ? s.radius : s.size;
    require(r > 0 && std::isfinite(r), "expected a positive finite radius (circle) or size (lemniscate) (m)");
    require(s.period > 0 && std::isfinite(s.period), "expected a positive finite period (s)");
    require(std::isfinite(s.phase), "expected a finite phase (rad)");
    // The snap of the figure-8's o2 is size (4 pi / period)^4 / 2: every output below it stays finite.
    require(std::isfinite(r * std::pow(4 * M_PI / s.period, 4)) && (s.center.array().abs() + r).allFinite(),
            "the radius or size is too large for the period: the snap overflows");
  }
  if (s.kind == K::kWaypoints || s.kind == K::kFile) {
    require(s.times.size() >= 2 && s.times.size() == s.points.size(),
            "expected at least 2 points and one time per point");
    require(s.times.front() >= 0, "expected times from 0 on");
    for (const auto& p : s.points) require(p.allFinite(), "expected finite points");
    require(s.file_yaw.empty() || s.file_yaw.size() == s.times.size(), "expected one yaw per point");
    for (double y : s.file_yaw) require(std::isfinite(y), "expected finite yaw values");
    require(s.file_yaw.empty() || !s.yaw_tangent, "expected either a yaw column or yaw: tangent, not both");
  } else {
    require(s.file_yaw.empty(), "a yaw column is for waypoints and file references only");
  }
}

}  // namespace

std::shared_ptr<const Reference> make_reference(const ReferenceSpec& spec) {
  check_spec(spec);
  switch (spec.kind) {
    case ReferenceSpec::Kind::kHover:
      return std::make_shared<Hover>(spec.center, spec.yaw_tangent ? 0.0 : wrap_angle(spec.yaw));
    case ReferenceSpec::Kind::kCircle:
    case ReferenceSpec::Kind::kLemniscate:
      return std::make_shared<Periodic>(spec);
    case ReferenceSpec::Kind::kWaypoints:
    case ReferenceSpec::Kind::kFile:
      return std::make_shared<Spline>(spec);
  }
  throw std::invalid_argument("unknown reference kind");
}

}  // namespace hummingbird
