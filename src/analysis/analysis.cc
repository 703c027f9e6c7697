#include "analysis/analysis.h"

#include <stdexcept>

#include "output/writers.h"
#include "scene/scene_error.h"
#include "scene/scene_overrides.h"

namespace hummingbird {
namespace {

nlohmann::json rows(const Eigen::MatrixXd& M) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < M.cols(); ++c) row.push_back(M(r, c));
    j.push_back(row);
  }
  return j;
}

nlohmann::json list(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}

LqrSettings settings_of(const Scene& scene) {
  nlohmann::json config = nlohmann::json::object();
  if (scene.controller.plugin == "lqr_hover") config = nlohmann::json::parse(scene.controller.config_json);
  LqrSettings settings;
  try {
    settings = lqr_settings_from_config(config);
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.path, "controller.config", scene.controller.config_line, 0, e.what());
  }
  if (!config.contains("discretization")) settings.discretization = scene.analysis.discretization;
  return settings;
}

}  // namespace

Analysis analyze_scene(const Scene& scene) {
  Analysis a;
  a.scene = scene;
  a.settings = settings_of(scene);
  try {
    a.design = design_hover_lqr(scene.vehicle, scene.simulation.dt, a.settings);
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.path, "controller.config", scene.controller.config_line, 0,
                     std::string("the hover LQR cannot be designed: ") + e.what());
  }
  const Mixer mixer(scene.vehicle);
  a.W = mixer.W();
  a.W_inv = mixer.W_inv();
  a.det_W = mixer.W().determinant();
  for (const auto& ubar : scene.analysis.bounding_examples) a.bounding.push_back(mixer.bound(ubar));
  return a;
}

nlohmann::json analysis_json(const Analysis& a) {
  nlohmann::json j;
  j["vehicle"] = vehicle_json(a.scene.vehicle);
  j["dt"] = a.scene.simulation.dt;
  // What --set changed (only then: the JSON of a scene as filed is as before overrides existed).
  if (!a.scene.overrides.empty()) j["overrides"] = overrides_json(a.scene.overrides);
  j["discretization"] = to_string(a.settings.discretization);
  j["W"] = rows(a.W);
  j["det_W"] = a.det_W;
  j["W_inv"] = rows(a.W_inv);
  j["bounding_examples"] = nlohmann::json::array();
  for (const BoundedInput& b : a.bounding)
    j["bounding_examples"].push_back({{"u_desired", list(b.u_desired)},
                                      {"s_desired", list(b.s_desired)},
                                      {"s", list(b.s)},
                                      {"sigma", list(b.sigma)},
                                      {"u", list(b.u)}});
  const HoverLqr& d = a.design;
  j["hover"] = {{"u", list(d.hover.u)}, {"s", list(d.hover.bounded.s)}, {"sigma", list(d.hover.bounded.sigma)}};
  j["Ac"] = rows(d.continuous.Ac);
  j["Bc"] = rows(d.continuous.Bc);
  j["Ad"] = rows(d.discrete.Ad);
  j["Bd"] = rows(d.discrete.Bd);
  j["Qd"] = rows(a.settings.Qd);
  j["Rd"] = rows(a.settings.Rd);
  j["Kd"] = rows(d.lqr.Kd);
  j["dare_residual"] = d.lqr.residual;
  j["closed_loop_eigenvalues"] = nlohmann::json::array();
  for (Eigen::Index i = 0; i < d.lqr.closed_loop_eigenvalues.size(); ++i)
    j["closed_loop_eigenvalues"].push_back(
        {d.lqr.closed_loop_eigenvalues(i).real(), d.lqr.closed_loop_eigenvalues(i).imag()});
  return j;
}

}  // namespace hummingbird
