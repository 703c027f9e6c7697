// Simbody side of the simulation: system construction, the rotor force element and hand-stepping.
// 1 build the MultibodySystem (free body, gravity, four RotorForce elements, a held-sigma variable)
// 2 initialize(): fit q and u to the homework's (o, theta, v, w)
// 3 hold(): write sigma into the state and reinitialize the integrator at Stage::Dynamics
// 4 advance_to(): stepTo the next sample with the command held
// Effects: rotor drag inside each RotorForce, BodyDrag a fifth element, the lagged rotor speeds a
// Measure_<Vec4>::Integrate whose derivative measure is (sigma_cmd - sigma) / tau.
#include "model/simbody_model.h"

#include <Simbody.h>

#include "model/simbody_parts.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "core/vehicle_look.h"
#include "core/wind.h"
#include "model/decorations.h"

namespace hummingbird {
namespace {

using SimTK::Vec3;
using SimTK::Vec4;

Vec3 to_simtk(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d to_eigen(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// Colours of the drawn vehicle (core/vehicle_look.h).
const Vec3 kHubColor = to_simtk(look::kHub), kArmColor = to_simtk(look::kArm),
           kFrontArmColor = to_simtk(look::kFrontArm), kRotorLabelColor = to_simtk(look::kRotorLabel);
constexpr double kRotorDiscRadius = look::kRotorDiscRadius;

// A rotation taking the shape's y axis (Simbody's cylinder axis) onto direction d.
SimTK::Rotation y_onto(const Vec3& d) { return SimTK::Rotation(SimTK::UnitVec3(d), SimTK::YAxis); }

// One rotor: thrust kF sigma^2 a at p, reaction torque (-1 CCW / +1 CW) kM sigma^2 a, both given in
// frame 1 and applied to the body in ground (frame 0) coordinates. With rotor drag k_d > 0 also
// -k_d sigma (va - (a . va) a) at p, va the velocity of the point p relative to the air.
class RotorForce : public SimTK::Force::Custom::Implementation {
 public:
  RotorForce(const SimTK::MobilizedBody& body, const SimTK::Measure_<Vec4>& sigma, int index,
             const Rotor& rotor, double kF, double kM, double sigma_max, double rotor_drag,
             std::shared_ptr<const WindField> wind)
      : body_(body),
        rotor_drag_(rotor_drag),
        wind_(std::move(wind)),
        ccw_(rotor.spin == Spin::kCcw),
        sigma_max_(sigma_max),
        axis_in1_(to_simtk(rotor.axis)),
        sigma_(sigma),
        index_(index),
        p_in1_(to_simtk(rotor.position)),
        thrust_per_s_in1_(kF * to_simtk(rotor.axis)),
        torque_per_s_in1_((rotor.spin == Spin::kCcw ? -kM : kM) * to_simtk(rotor.axis)) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForcesInG,
                 SimTK::Vector_<Vec3>& /*particleForces*/, SimTK::Vector& /*mobilityForces*/) const override {
    const double sigma = sigma_.getValue(state)[index_];
    const double s = sigma * sigma;
    const SimTK::Rotation& R_GB = body_.getBodyRotation(state);
    // The moment of the thrust about the CoM comes from applying it at p_i.
    body_.applyForceToBodyPoint(state, p_in1_, R_GB * (s * thrust_per_s_in1_), bodyForcesInG);
    body_.applyBodyTorque(state, R_GB * (s * torque_per_s_in1_), bodyForcesInG);
    if (rotor_drag_ > 0) {
      // The hub's velocity in ground relative to the air, then its part in the rotor's plane.
      Vec3 va_inG = body_.findStationVelocityInGround(state, p_in1_);
      if (wind_->on()) {
        const Eigen::Vector3d wind = wind_->at(state.getTime());
        va_inG -= Vec3(wind.x(), wind.y(), wind.z());
      }
      const Vec3 axis_inG = R_GB * axis_in1_;
      const Vec3 in_plane_inG = va_inG - SimTK::dot(axis_inG, va_inG) * axis_inG;
      body_.applyForceToBodyPoint(state, p_in1_, -rotor_drag_ * sigma * in_plane_inG, bodyForcesInG);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  // The rotor's disc at p_i, normal to a_i, its colour by spin and its brightness by sigma_i/sigma_max.
  void calcDecorativeGeometryAndAppend(const SimTK::State& state, SimTK::Stage stage,
                                       SimTK::Array_<SimTK::DecorativeGeometry>& geometry) const override {
    if (stage != SimTK::Stage::Position) return;
    const double level = std::min(1.0, std::max(0.0, sigma_.getValue(state)[index_] / sigma_max_));
    const SimTK::Transform X_GD =
        body_.getBodyTransform(state) * SimTK::Transform(y_onto(axis_in1_), p_in1_ + 0.015 * axis_in1_);
    SimTK::DecorativeCylinder disc(kRotorDiscRadius, 0.006);
    disc.setTransform(X_GD);
    disc.setColor(to_simtk(look::spin_shade(ccw_ ? look::kCcw : look::kCw, level)));
    geometry.push_back(disc);
  }

 private:
  SimTK::MobilizedBody body_;
  double rotor_drag_;
  std::shared_ptr<const WindField> wind_;
  bool ccw_;
  double sigma_max_;
  Vec3 axis_in1_;
  SimTK::Measure_<Vec4> sigma_;
  int index_;
  Vec3 p_in1_;
  Vec3 thrust_per_s_in1_;
  Vec3 torque_per_s_in1_;
};

// Quadratic body drag -|va| diag(c) va at the CoM, va the body's velocity relative to the air in
// frame 1 (the body frame).
class BodyDrag : public SimTK::Force::Custom::Implementation {
 public:
  BodyDrag(const SimTK::MobilizedBody& body, const Eigen::Vector3d& c, std::shared_ptr<const WindField> wind)
      : body_(body), c_(to_simtk(c)), wind_(std::move(wind)) {}

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForcesInG,
                 SimTK::Vector_<Vec3>& /*particleForces*/, SimTK::Vector& /*mobilityForces*/) const override {
    const SimTK::Rotation& R_GB = body_.getBodyRotation(state);
    Vec3 va_inG = body_.getBodyOriginVelocity(state);
    if (wind_->on()) va_inG -= to_simtk(wind_->at(state.getTime()));
    const Vec3 va_inB = ~R_GB * va_inG;
    const Vec3 f_inB = -va_inB.norm() * Vec3(c_[0] * va_inB[0], c_[1] * va_inB[1], c_[2] * va_inB[2]);
    body_.applyForceToBodyPoint(state, Vec3(0), R_GB * f_inB, bodyForcesInG);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  SimTK::MobilizedBody body_;
  Vec3 c_;
  std::shared_ptr<const WindField> wind_;
};

std::unique_ptr<SimTK::Integrator> make_integrator(const std::string& name,
                                                   const SimTK::MultibodySystem& system) {
  if (name == "runge_kutta_merson") return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
  if (name == "runge_kutta_3") return std::make_unique<SimTK::RungeKutta3Integrator>(system);
  if (name == "runge_kutta_feldberg") return std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
  if (name == "verlet") return std::make_unique<SimTK::VerletIntegrator>(system);
  if (name == "semi_explicit_euler2") return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
  if (name == "cpodes") return std::make_unique<SimTK::CPodesIntegrator>(system);
  throw std::invalid_argument("unknown integrator '" + name + "'");
}

}  // namespace

struct SimbodyModel::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Free body;
  // The held value: the spin rates, or with motor lag the command.
  SimTK::Measure_<Vec4>::Variable sigma;
  SimTK::Measure_<Vec4>::Integrate sigma_lagged;  // With motor lag: the achieved spin rates.
  // Its initial condition: an integrator's initialize() sets the integral to this value.
  SimTK::Measure_<Vec4>::Variable sigma_initial;
  bool lag = false;
  std::unique_ptr<SimTK::Integrator> integ;
  std::string integrator_name;
  double accuracy;
  long steps_at_init = 0;

  std::unique_ptr<SimTK::Integrator> probe;  // Integrates copies for peek(), never the run itself.

  // sigma_lagged's derivative, (sigma - sigma_lagged) / tau, holds a handle to sigma_lagged itself:
  // Simbody's reference-counted measures would never be freed. Break the cycle before they go.
  ~Impl() {
    if (lag) sigma_lagged.setDerivativeMeasure(SimTK::Measure_<Vec4>::Zero(forces));
  }

  const SimTK::State& realized(SimTK::Stage stage) const { return realized(integ->getState(), stage); }
  const SimTK::State& realized(const SimTK::State& s, SimTK::Stage stage) const {
    system.realize(s, stage);
    return s;
  }
  State12 state_of(const SimTK::State& s) const;
  std::vector<Primitive> decorations_of(const SimTK::State& s) const;
};

namespace {

// With motor lag, what the rotor forces read: the spin rates integrated from the held command sigma,
// sigma' = (sigma_cmd - sigma) / tau, from *sigma_initial (the derivative measure refers to the
// integral itself, so it is set after both exist). Both measures are made here.
SimTK::Measure_<Vec4> lagged_rates(SimTK::GeneralForceSubsystem& forces, const SimTK::Measure_<Vec4>& sigma,
                                   double time_constant, SimTK::Measure_<Vec4>::Variable* sigma_initial,
                                   SimTK::Measure_<Vec4>::Integrate* sigma_lagged) {
  *sigma_initial = SimTK::Measure_<Vec4>::Variable(forces, SimTK::Stage::Dynamics, Vec4(0));
  *sigma_lagged =
      SimTK::Measure_<Vec4>::Integrate(forces, SimTK::Measure_<Vec4>::Zero(forces), *sigma_initial, Vec4(0));
  const SimTK::Measure_<Vec4>::Minus error(forces, sigma, *sigma_lagged);
  sigma_lagged->setDerivativeMeasure(SimTK::Measure_<Vec4>::Scale(forces, 1 / time_constant, error));
  return *sigma_lagged;
}

// The vehicle's look: a hub, an arm to each rotor (rotor 1's, the front, in its own colour), each
// rotor's number beside its disc, and the body axes (x red, y green, z blue) longer than the hub.
void add_vehicle_look(SimTK::SimbodyMatterSubsystem& matter, SimTK::MobilizedBody::Free& body,
                      const Vehicle& v) {
  matter.setShowDefaultGeometry(false);
  body.addBodyDecoration(SimTK::Transform(),
                         SimTK::DecorativeBrick(Vec3(0.07, 0.07, 0.025)).setColor(kHubColor));
  double arm = 0;
  for (size_t i = 0; i < v.rotors.size(); ++i) {
    const Vec3 p = to_simtk(v.rotors[i].position);
    if (p.norm() < 1e-9) continue;
    arm = std::max(arm, p.norm());
    body.addBodyDecoration(SimTK::Transform(y_onto(p), p / 2),
                           SimTK::DecorativeCylinder(i == 0 ? 0.018 : 0.012, p.norm() / 2)
                               .setColor(i == 0 ? kFrontArmColor : kArmColor));
    // The number just outside the disc, along the arm.
    const Vec3 label_at = p + (kRotorDiscRadius + 0.07) * p.normalize();
    body.addBodyDecoration(SimTK::Transform(label_at),
                           SimTK::DecorativeText(std::to_string(i + 1)).setColor(kRotorLabelColor));
  }
  body.addBodyDecoration(SimTK::Transform(),
                         SimTK::DecorativeFrame(arm > 0 ? look::kBodyAxesShare * arm : 0.25));
}

}  // namespace

SimbodyModel::SimbodyModel(const Vehicle& v, const std::string& integrator, double accuracy,
                           const Effects& effects)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.integrator_name = integrator;
  m.accuracy = accuracy;
  // Frame 0 is z down, so gravity points along +z.
  SimTK::Force::UniformGravity(m.forces, m.matter, Vec3(0, 0, v.g));
  const SimTK::Inertia J(v.J(0, 0), v.J(1, 1), v.J(2, 2), v.J(0, 1), v.J(0, 2), v.J(1, 2));
  const SimTK::Body::Rigid rigid(SimTK::MassProperties(v.m, Vec3(0), J));
  m.body = SimTK::MobilizedBody::Free(m.matter.Ground(), SimTK::Transform(), rigid, SimTK::Transform());
  // Changing sigma invalidates Dynamics: forces are recomputed, positions and velocities are not.
  m.sigma = SimTK::Measure_<Vec4>::Variable(m.forces, SimTK::Stage::Dynamics, Vec4(0));
  // What the rotor forces read: the held spin rates, or with motor lag the integrated ones.
  m.lag = effects.motors.on();
  const SimTK::Measure_<Vec4> turning =
      m.lag ? lagged_rates(m.forces, m.sigma, effects.motors.time_constant, &m.sigma_initial, &m.sigma_lagged)
            : m.sigma;
  const auto wind = std::make_shared<const WindField>(effects.wind);
  for (int i = 0; i < 4; ++i)
    SimTK::Force::Custom(m.forces, new RotorForce(m.body, turning, i, v.rotors[i], v.kF, v.kM, v.sigma_max,
                                                  effects.aero.rotor_drag, wind));
  if ((effects.aero.body_drag.array() > 0).any())
    SimTK::Force::Custom(m.forces, new BodyDrag(m.body, effects.aero.body_drag, wind));
  add_vehicle_look(m.matter, m.body, v);
  m.system.realizeTopology();
  m.integ = make_integrator(integrator, m.system);
  m.probe = make_integrator(integrator, m.system);
}

SimbodyModel::~SimbodyModel() = default;

void SimbodyModel::initialize(const State12& x0, const Eigen::Vector4d& sigma0) {
  Impl& m = *impl_;
  SimTK::State state = m.system.getDefaultState();
  const SimTK::Rotation R(SimTK::BodyRotationSequence, x0(kTheta), SimTK::ZAxis, x0(kTheta + 1), SimTK::YAxis,
                          x0(kTheta + 2), SimTK::XAxis);
  m.body.setQToFitTransform(state, SimTK::Transform(R, to_simtk(x0.segment<3>(kO))));
  // The Free mobilizer's u is (w, v) in the parent (ground) frame.
  m.body.setUToFitVelocity(state,
                           SimTK::SpatialVec(R * to_simtk(x0.segment<3>(kW)), to_simtk(x0.segment<3>(kV))));
  m.sigma.setValue(state, Vec4(0));
  if (m.lag) {
    const Vec4 sigma0_(sigma0(0), sigma0(1), sigma0(2), sigma0(3));
    m.sigma_initial.setValue(state, sigma0_);
    m.sigma_lagged.setValue(state, sigma0_);
  }
  for (SimTK::Integrator* i : {m.integ.get(), m.probe.get()}) {
    i->setAccuracy(m.accuracy);
    i->setAllowInterpolation(false);  // stepTo lands on each sample; no interpolated states.
    i->setProjectEveryStep(false);
    i->setInternalStepLimit(kStepsPerCall);  // stepTo returns after this many, so stops are seen.
  }
  m.integ->initialize(state);
  m.steps_at_init = m.integ->getNumStepsTaken();
}

void SimbodyModel::hold(const Eigen::Vector4d& s) {
  Impl& m = *impl_;
  m.sigma.setValue(m.integ->updAdvancedState(), Vec4(s(0), s(1), s(2), s(3)));
  m.integ->reinitialize(SimTK::Stage::Dynamics, false);
}

namespace {

// Steps integ to t in chunks, asking should_stop between them; false when it said stop.
bool step_to(SimTK::Integrator& integ, double t, const std::function<bool()>& should_stop) {
  const long start = integ.getNumStepsTaken();
  // t is both the report time and a scheduled event time, so the last step ends exactly on it.
  // After (re)initialization the first call only reports StartOfContinuousInterval, so loop.
  while (integ.getTime() < t) {
    if (should_stop && should_stop()) return false;
    const SimTK::Integrator::SuccessfulStepStatus status = integ.stepTo(t, t);
    if (status == SimTK::Integrator::EndOfSimulation)
      throw std::runtime_error(
          "Simbody's integrator ended the simulation at t = " + std::to_string(integ.getTime()) + " s");
    if (integ.getNumStepsTaken() - start > SimbodyModel::kMaxStepsPerPeriod)
      throw std::runtime_error("Simbody's integrator needed more than " +
                               std::to_string(SimbodyModel::kMaxStepsPerPeriod) +
                               " steps for one control period (at t = " + std::to_string(integ.getTime()) +
                               " s): simulation.accuracy is too tight for this state, or dt too long");
  }
  return true;
}

}  // namespace

bool SimbodyModel::advance_to(double t, const std::function<bool()>& should_stop) {
  return step_to(*impl_->integ, t, should_stop);
}

Eigen::Vector4d SimbodyModel::sigma() const {
  const Impl& m = *impl_;
  const SimTK::State& s = m.integ->getState();
  if (!m.lag) {
    const Vec4 held = m.sigma.getValue(s);
    return {held[0], held[1], held[2], held[3]};
  }
  const Vec4 z = m.sigma_lagged.getValue(m.realized(SimTK::Stage::Time));
  return {z[0], z[1], z[2], z[3]};
}

bool SimbodyModel::motor_lag() const { return impl_->lag; }

double SimbodyModel::time() const { return impl_->integ->getTime(); }

State12 SimbodyModel::state() const { return impl_->state_of(impl_->integ->getState()); }

State12 SimbodyModel::Impl::state_of(const SimTK::State& state) const {
  const Impl& m = *this;
  const SimTK::State& s = m.realized(state, SimTK::Stage::Velocity);
  const SimTK::Rotation& R = m.body.getBodyRotation(s);
  const Vec3 theta = R.convertThreeAxesRotationToThreeAngles(SimTK::BodyRotationSequence, SimTK::ZAxis,
                                                             SimTK::YAxis, SimTK::XAxis);
  State12 x;
  x.segment<3>(kO) = to_eigen(m.body.getBodyOriginLocation(s));
  x.segment<3>(kTheta) = to_eigen(theta);
  x.segment<3>(kV) = to_eigen(m.body.getBodyOriginVelocity(s));
  x.segment<3>(kW) = to_eigen(~R * m.body.getBodyAngularVelocity(s));
  return x;
}

Eigen::Matrix3d SimbodyModel::R_1in0() const {
  const SimTK::State& s = impl_->realized(SimTK::Stage::Position);
  const SimTK::Rotation& R = impl_->body.getBodyRotation(s);
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = R[r][c];
  return out;
}

Eigen::Vector3d SimbodyModel::vdot_in0() const {
  const SimTK::State& s = impl_->realized(SimTK::Stage::Acceleration);
  return to_eigen(impl_->body.getBodyOriginAcceleration(s));
}

Eigen::Vector3d SimbodyModel::wdot_in1() const {
  const SimTK::State& s = impl_->realized(SimTK::Stage::Acceleration);
  const SimTK::Rotation& R = impl_->body.getBodyRotation(s);
  return to_eigen(~R * impl_->body.getBodyAngularAcceleration(s));
}

std::vector<Primitive> SimbodyModel::decorations() const {
  return impl_->decorations_of(impl_->integ->getState());
}

SimbodyModel::Snapshot SimbodyModel::peek(double t, const std::function<bool()>& should_stop) const {
  const Impl& m = *impl_;
  const SimTK::State& now = m.integ->getState();
  if (t <= now.getTime()) return {m.state_of(now), m.decorations_of(now)};
  // A copy of the run's state, integrated with the same held input and settings; the run's own
  // integrator (and so every later sample) is untouched.
  if (m.lag) {
    // The copy starts from the rotors' speeds now, not from the flight's initial ones.
    SimTK::State copy = now;
    m.sigma_initial.setValue(copy, m.sigma_lagged.getValue(m.realized(now, SimTK::Stage::Time)));
    m.probe->initialize(copy);
  } else {
    m.probe->initialize(now);
  }
  step_to(*m.probe, t, should_stop);
  const SimTK::State& s = m.probe->getState();
  return {m.state_of(s), m.decorations_of(s)};
}

std::vector<Primitive> SimbodyModel::Impl::decorations_of(const SimTK::State& state) const {
  const Impl& m = *this;
  const SimTK::State& s = m.realized(state, SimTK::Stage::Position);
  SimTK::Array_<SimTK::DecorativeGeometry> geometry;
  // Body decorations are reported at Topology, state-dependent ones (the rotor discs) at Position.
  for (SimTK::Stage stage = SimTK::Stage::Topology; stage <= SimTK::Stage::Position; stage = stage.next())
    m.system.calcDecorativeGeometryAndAppend(s, stage, geometry);
  std::vector<Primitive> out;
  for (const SimTK::DecorativeGeometry& g : geometry) {
    // Body decorations are given in their body's frame; force decorations already in ground (body 0).
    const SimTK::MobilizedBody& b = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(g.getBodyId()));
    append_primitives(g, b.getBodyTransform(s), out);
  }
  return out;
}

long SimbodyModel::steps_taken() const { return impl_->integ->getNumStepsTaken() - impl_->steps_at_init; }

SimbodyParts simbody_parts(SimbodyModel& model) {
  SimbodyModel::Impl& m = *model.impl_;
  return {m.system, m.body, *m.integ, m.sigma};
}

}  // namespace hummingbird
