// The API's flights: a plugin or a caller's own controller flown on a scene, the samples handed to
// every observer in turn, and the flight as arrays.
#include <memory>

#include "host/home.h"
#include "hummingbird/api.h"
#include "output/writers.h"
#include "provenance/provenance.h"

namespace hummingbird::api {
namespace {

// Hands every sample to each observer in turn, then reports progress.
class Fanout : public RunObserver {
 public:
  Fanout(const FlyOptions& options, FrameRecorder* frames, SamplesTracker* samples, long total)
      : options_(options), frames_(frames), samples_(samples), total_(total) {}
  void on_sample(const Sample& s) override {
    samples_->on_sample(s);
    for (RunObserver* o : options_.observers) o->on_sample(s);
    ++done_;
    if (options_.progress) options_.progress(s.t, done_, total_);
  }
  void on_observe(double t, const State12& x, const Eigen::Vector4d& sigma,
                  const std::vector<Primitive>& d) override {
    for (RunObserver* o : options_.observers) o->on_observe(t, x, sigma, d);
    if (frames_) frames_->on_observe(t, x, sigma, d);
  }

 private:
  const FlyOptions& options_;
  FrameRecorder* frames_;
  SamplesTracker* samples_;
  long total_, done_ = 0;
};

template <typename Row>
Eigen::MatrixXd matrix(const std::vector<Row>& rows) {
  Eigen::MatrixXd M(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(Row().size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return M;
}

template <int N, typename V>
std::array<double, N> row_of(const V& v) {
  std::array<double, N> a;
  for (int i = 0; i < N; ++i) a[i] = v(i);
  return a;
}

}  // namespace

std::shared_ptr<ControllerPlugin> load_plugin(const std::string& name_or_path) {
  return std::make_shared<ControllerPlugin>(resolve_plugin(name_or_path, shipped_root()));
}

std::shared_ptr<ControllerPlugin> scene_plugin(const Scene& scene) {
  try {
    return load_plugin(scene.controller.plugin);
  } catch (const PluginLoadError& e) {
    throw InputError(scene.path, "controller.plugin", 0, 0, e.what());
  }
}

ControllerOf make_controller(const Scene& scene) {
  ControllerOf c;
  c.plugin = scene_plugin(scene);
  try {
    c.instance = c.plugin->create(scene.vehicle, scene.controller.config_json, scene.simulation.dt,
                                   start_reference(scene));
  } catch (const PluginLoadError& e) {
    throw InputError(scene.path, "controller.config", scene.controller.config_line, 0, e.what());
  }
  return c;
}

void FlightArrays::on_sample(const Sample& s) {
  t_.push_back(s.t);
  x_.push_back(row_of<12>(s.x));
  y_.push_back(row_of<12>(s.y));
  ubar_.push_back(row_of<4>(s.input.u_desired));
  u_.push_back(row_of<4>(s.input.u));
  s_.push_back(row_of<4>(s.input.s));
  sigma_.push_back(row_of<4>(s.sigma));
}

Eigen::VectorXd FlightArrays::t() const {
  return Eigen::Map<const Eigen::VectorXd>(t_.data(), static_cast<Eigen::Index>(t_.size()));
}
Eigen::MatrixXd FlightArrays::x() const { return matrix(x_); }
Eigen::MatrixXd FlightArrays::y() const { return matrix(y_); }
Eigen::MatrixXd FlightArrays::ubar() const { return matrix(ubar_); }
Eigen::MatrixXd FlightArrays::u() const { return matrix(u_); }
Eigen::MatrixXd FlightArrays::s() const { return matrix(s_); }
Eigen::MatrixXd FlightArrays::sigma() const { return matrix(sigma_); }

Flight fly(const Scene& scene, Controller& controller, const std::string& controller_name,
           const FlyOptions& options) {
  Flight f;
  f.scene = scene;
  f.controller = controller_name;
  FrameRecorder recorder;
  SamplesTracker samples(scene);
  Fanout fanout(options, options.frames ? &recorder : nullptr, &samples, scene.simulation.samples());
  FlightOptions flight;
  flight.observer = &fanout;
  if (options.frames) flight.observe_times = FrameRecorder::frame_times(scene.simulation.duration, scene.output.fps);
  flight.stop = options.stop;
  // The flight's thread is stuck inside the controller (or ending): the tracker is not changing.
  if (options.on_stuck)
    flight.on_stuck = [&](const RunResult& so_far) { options.on_stuck(so_far, samples.report(so_far)); };
  flight.keep_trajectory = options.keep_samples;
  f.result = simulate(scene, controller, flight);
  f.report = samples.report(f.result);
  f.frames = recorder.frames();
  return f;
}

Flight fly(const Scene& scene, const FlyOptions& options) {
  ControllerOf c = make_controller(scene);
  Flight f = fly(scene, *c.instance, c.plugin->name(), options);
  f.plugin_path = c.plugin->path();
  return f;
}

nlohmann::json Flight::summary() const {
  nlohmann::json j = summary_json(scene, controller, result, report);
  std::vector<NamedFile> plugins;
  if (!plugin_path.empty()) plugins.push_back({controller, plugin_path});
  j["provenance"] = to_json(collect_provenance(plugins));
  return j;
}

}  // namespace hummingbird::api
