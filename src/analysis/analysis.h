// The analysis room: homework problems 1, 3 and 4 worked for a scene's vehicle, as numbers. W from
// the rotors, its determinant and inverse, the bounding examples of 1d, hover with zero yaw, Ac/Bc by
// AutoDiff, Ad/Bd, and the dlqr gain Kd with its checks. `hummingbird analyze` prints it; the
// library API (api/hummingbird/api.h) returns it.
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "core/lqr_design.h"
#include "core/mixer.h"
#include "scene/scene.h"

namespace hummingbird {

struct Analysis {
  Scene scene;
  LqrSettings settings;  // From controller.config when the controller is lqr_hover, else defaults.
  HoverLqr design;
  Eigen::Matrix4d W, W_inv;
  double det_W = 0;
  std::vector<BoundedInput> bounding;  // One per scene.analysis.bounding_examples.
};

// Throws InputError naming controller.config when its LQR settings are refused or the hover LQR
// cannot be designed.
Analysis analyze_scene(const Scene& scene);

// `hummingbird analyze --json`'s object.
nlohmann::json analysis_json(const Analysis& a);

}  // namespace hummingbird
