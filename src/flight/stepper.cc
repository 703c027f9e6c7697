// The stepping loop: the same SimbodyModel, initial sigma, mixer bound, hold and advance_to((i+1) dt)
// as FlightLoop::run, with the divergence and ground checks on every new sample.
#include "flight/stepper.h"

#include <sstream>
#include <stdexcept>

#include "model/simbody_model.h"

namespace hummingbird {

Stepper::Stepper(const Scene& scene)
    : scene_(scene), mixer_(scene.vehicle), reference_(make_reference(scene.reference)) {
  reset();
}

Stepper::~Stepper() = default;

const Sample& Stepper::reset(std::optional<uint64_t> seed) {
  if (seed) {
    scene_.effects.wind.gusts.seed = *seed;
    scene_.sensors.seed = *seed;
  }
  // A model of its own for every episode: its integrator starts as a flight's does.
  model_ = std::make_unique<SimbodyModel>(scene_.vehicle, scene_.simulation.integrator,
                                          scene_.simulation.accuracy, scene_.effects);
  model_->initialize(scene_.x0, initial_sigma(scene_));
  sensors_.emplace(scene_.sensors);
  i_ = 0;
  last_ = scene_.simulation.samples() - 1;
  ended_ = Outcome::kCompleted;
  message_.clear();
  take_sample();
  return sample_;
}

void Stepper::take_sample() {
  sample_.t = i_ * scene_.simulation.dt;
  sample_.x = model_->state();
  sample_.R_1in0 = model_->R_1in0();
  sample_.sigma = model_->sigma();
  sample_.y = sensors_->measure(i_, sample_.x);
  sample_.ref = reference_->at(sample_.t);
  if (std::string d = divergence(sample_.x, sample_.t, scene_.limits); !d.empty()) {
    ended_ = Outcome::kDiverged;
    message_ = std::move(d);
  } else if (std::string c = ground_crash(scene_, sample_.t, sample_.x, sample_.R_1in0); !c.empty()) {
    ended_ = Outcome::kCrashed;
    message_ = std::move(c);
  }
}

const Sample& Stepper::step(const Eigen::Vector4d& ubar) {
  if (done()) throw std::logic_error("step() after the flight ended (" + std::string(to_string(ended_)) +
                                     (message_.empty() ? ", t = duration" : ": " + message_) + "); reset() first");
  if (!ubar.allFinite()) {
    std::ostringstream msg;
    msg.precision(6);
    msg << "step() was given a non-finite ubar at t = " << sample_.t << " s";
    throw std::invalid_argument(msg.str());
  }
  held_ = mixer_.bound(ubar);
  sample_.input = held_;
  model_->hold(held_.sigma);
  const double t = sample_.t, t_next = (i_ + 1) * scene_.simulation.dt;
  try {
    model_->advance_to(t_next);
  } catch (const std::exception& e) {
    ended_ = Outcome::kDiverged;
    message_ = "Simbody's integrator failed between t = " + std::to_string(t) + " s and " +
               std::to_string(t_next) + " s: " + e.what();
    return sample_;
  }
  ++i_;
  take_sample();
  return sample_;
}

}  // namespace hummingbird
