// A scene: the data of one flight (vehicle, initial state, simulation settings, controller, outputs).
// load_scene() parses a YAML file and validates every key; any problem is an InputError naming the
// file, key and line. The Scene it returns is complete: every default is filled in.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "core/euler_ode.h"
#include "core/linearize.h"
#include "core/vehicle.h"
#include "scene/scene_error.h"

namespace hummingbird {

struct SimulationSettings {
  double duration = 10;                           // Flight time (s).
  double dt = 0.01;                               // Control period (s); the input is held over it.
  std::string integrator = "runge_kutta_merson";  // Simbody integrator, see kIntegrators.
  double accuracy = 1e-9;                         // Integrator's relative accuracy.
  long samples() const;                           // N + 1 control samples t_i = i dt, i = 0..N.
};
extern const std::vector<std::string> kIntegrators;

struct ControllerSettings {
  std::string plugin = "lqr_hover";  // Name or path of the controller plugin.
  std::string config_json = "{}";    // controller.config as JSON text, passed to the plugin.
  int config_line = 0;               // Where controller.config starts, for the plugin's messages.
  double time_limit = 1.0;           // Longest one update() may take (s) before the run stops.
};

// Bounds beyond which a run is stopped as diverged.
struct DivergenceLimits {
  double position = 1e3;       // |o| (m).
  double speed = 1e2;          // |v| (m/s).
  double angular_speed = 1e3;  // |w| (rad/s).
};

struct OutputSettings {
  double fps = 30;
  int width = 1280;
  int height = 720;
  bool camera_follow = false;
  std::optional<Eigen::Vector3d> camera_position;  // Frame 0 (m).
  std::optional<Eigen::Vector3d> camera_target;    // Frame 0 (m).
};

struct AnalysisSettings {
  Discretization discretization = Discretization::kForwardEuler;
  std::vector<Eigen::Vector4d> bounding_examples;  // Homework 1d's two ubar by default.
};

struct CompareSettings {
  double reference_accuracy = 1e-13;   // Odeint's absolute and relative tolerance.
  double simulation_accuracy = 3e-13;  // Simbody's accuracy for the compared run (tight: see README).
  double singular_cos_theta2 = 1e-3;   // Stop the comparison where |cos theta2| falls below this.
};

struct Scene {
  std::string path;  // The file it came from.
  std::string name;
  Vehicle vehicle;
  State12 x0 = State12::Zero();
  SimulationSettings simulation;
  ControllerSettings controller;
  DivergenceLimits limits;
  OutputSettings output;
  AnalysisSettings analysis;
  CompareSettings compare;
};

// Throws InputError.
Scene load_scene(const std::string& path);
// The same from YAML text (path is used in messages only). For tests and the fuzzer.
Scene parse_scene(const std::string& yaml_text, const std::string& path);

}  // namespace hummingbird
