// Simbody side of the simulation: system construction, the rotor force element and hand-stepping.
// 1 build the MultibodySystem (free body, gravity, four RotorForce elements, a held-sigma variable)
// 2 initialize(): fit q and u to the homework's (o, theta, v, w)
// 3 hold(): write sigma into the state and reinitialize the integrator at Stage::Dynamics
// 4 advance_to(): stepTo the next sample with the command held
#include "model/simbody_model.h"

#include <Simbody.h>

#include <stdexcept>

namespace hummingbird {
namespace {

using SimTK::Vec3;
using SimTK::Vec4;

Vec3 to_simtk(const Eigen::Vector3d& v) { return Vec3(v.x(), v.y(), v.z()); }
Eigen::Vector3d to_eigen(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// One rotor: thrust kF sigma^2 a at p, reaction torque (-1 CCW / +1 CW) kM sigma^2 a, both given in
// frame 1 and applied to the body in ground (frame 0) coordinates.
class RotorForce : public SimTK::Force::Custom::Implementation {
 public:
  RotorForce(const SimTK::MobilizedBody& body, const SimTK::Measure_<Vec4>::Variable& sigma, int index,
             const Rotor& rotor, double kF, double kM)
      : body_(body),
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
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  SimTK::MobilizedBody body_;
  SimTK::Measure_<Vec4>::Variable sigma_;
  int index_;
  Vec3 p_in1_;
  Vec3 thrust_per_s_in1_;
  Vec3 torque_per_s_in1_;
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
  SimTK::Measure_<Vec4>::Variable sigma;
  std::unique_ptr<SimTK::Integrator> integ;
  std::string integrator_name;
  double accuracy;
  long steps_at_init = 0;

  const SimTK::State& realized(SimTK::Stage stage) const {
    const SimTK::State& s = integ->getState();
    system.realize(s, stage);
    return s;
  }
};

SimbodyModel::SimbodyModel(const Vehicle& v, const std::string& integrator, double accuracy)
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
  for (int i = 0; i < 4; ++i)
    SimTK::Force::Custom(m.forces, new RotorForce(m.body, m.sigma, i, v.rotors[i], v.kF, v.kM));
  m.system.realizeTopology();
  m.integ = make_integrator(integrator, m.system);
}

SimbodyModel::~SimbodyModel() = default;

void SimbodyModel::initialize(const State12& x0) {
  Impl& m = *impl_;
  SimTK::State state = m.system.getDefaultState();
  const SimTK::Rotation R(SimTK::BodyRotationSequence, x0(kTheta), SimTK::ZAxis, x0(kTheta + 1),
                          SimTK::YAxis, x0(kTheta + 2), SimTK::XAxis);
  m.body.setQToFitTransform(state, SimTK::Transform(R, to_simtk(x0.segment<3>(kO))));
  // The Free mobilizer's u is (w, v) in the parent (ground) frame.
  m.body.setUToFitVelocity(state, SimTK::SpatialVec(R * to_simtk(x0.segment<3>(kW)),
                                                    to_simtk(x0.segment<3>(kV))));
  m.sigma.setValue(state, Vec4(0));
  m.integ->setAccuracy(m.accuracy);
  m.integ->setAllowInterpolation(false);  // stepTo lands on each sample; no interpolated states.
  m.integ->setProjectEveryStep(false);
  m.integ->initialize(state);
  m.steps_at_init = m.integ->getNumStepsTaken();
}

void SimbodyModel::hold(const Eigen::Vector4d& s) {
  Impl& m = *impl_;
  m.sigma.setValue(m.integ->updAdvancedState(), Vec4(s(0), s(1), s(2), s(3)));
  m.integ->reinitialize(SimTK::Stage::Dynamics, false);
}

void SimbodyModel::advance_to(double t) {
  Impl& m = *impl_;
  // t is both the report time and a scheduled event time, so the last step ends exactly on it.
  // After (re)initialization the first call only reports StartOfContinuousInterval, so loop.
  while (m.integ->getTime() < t) {
    const SimTK::Integrator::SuccessfulStepStatus status = m.integ->stepTo(t, t);
    if (status == SimTK::Integrator::EndOfSimulation)
      throw std::runtime_error("Simbody's integrator ended the simulation at t = " +
                               std::to_string(m.integ->getTime()) + " s");
  }
}

double SimbodyModel::time() const { return impl_->integ->getTime(); }

State12 SimbodyModel::state() const {
  const Impl& m = *impl_;
  const SimTK::State& s = m.realized(SimTK::Stage::Velocity);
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

long SimbodyModel::steps_taken() const { return impl_->integ->getNumStepsTaken() - impl_->steps_at_init; }

}  // namespace hummingbird
