// `hummingbird plot`'s figures of several flights (issue 22): the six figures of homework problem 4
// and the path, each flight in its own colour, a legend naming them. A figure of a vector (o, theta, v,
// w, u, sigma) is a stack of panels, one per component, every panel's plot area at the same left and
// right edges so the time axes line up; the path is seen from above and from the side at one scale.
// Every figure is written as PNG and PDF. The flights' numbers reach gnuplot as datablocks in the
// script, never as file names.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace hummingbird {

// One flight as the overlay draws it (api::read_flight's arrays).
struct OverlayFlight {
  std::string label;             // Its legend entry.
  Eigen::VectorXd t;             // N (s).
  Eigen::MatrixXd x;             // N x 12: o, theta (rad), v, w.
  Eigen::MatrixXd u, sigma;      // N x 4: u held; the rotors' sigma at t.
  Eigen::MatrixXd o_des;         // N x 3 with a moving reference, else no columns.
  double sigma_max = 0;          // The vehicle's largest spin rate (rad/s); 0: unknown.
};

// Samples of a flight at most that the figures draw; a longer flight is drawn from every k-th sample
// (and its last).
constexpr long kMaxOverlaySamples = 20000;

// The files overlay_script writes, relative to the folder gnuplot runs in: plots/<figure>.png and
// .pdf for position, orientation, velocity, angular_velocity, input, spin_rates and path.
std::vector<std::string> overlay_plot_files();

// The gnuplot script of the overlay (flights: at least one).
std::string overlay_script(const std::vector<OverlayFlight>& flights);

}  // namespace hummingbird
