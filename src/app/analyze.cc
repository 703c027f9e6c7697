// `hummingbird analyze`: homework problems 1, 3 and 4 for a scene, as a readable walk-through or as
// one JSON object. It computes everything from the scene (W from the rotors, Ac/Bc by AutoDiff, Kd by
// dlqr); the LQR settings come from controller.config when the controller is lqr_hover.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "output/writers.h"
#include "app/prepare.h"
#include "analysis/analysis.h"
#include "core/lqr_design.h"
#include "flight/flight.h"
#include "flight/stop.h"
#include "scene/scene.h"
#include "scene/scene_overrides.h"

namespace hummingbird {
namespace {

// Aligned, 6 significant digits, exact zeros printed as 0.
void print_matrix(const char* name, const Eigen::MatrixXd& M, const char* unit = "") {
  std::printf("%s%s%s =\n", name, *unit ? " " : "", unit);
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    std::printf("  [");
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      const double x = std::abs(M(r, c)) < 1e-15 * std::max(1.0, M.cwiseAbs().maxCoeff()) ? 0.0 : M(r, c);
      std::printf(" %11.5g", x);
    }
    std::printf(" ]\n");
  }
}

void print_vector(const char* name, const Eigen::VectorXd& v, const char* unit = "") {
  std::printf("  %-8s = [", name);
  for (Eigen::Index i = 0; i < v.size(); ++i) std::printf(" %11.6g", v(i));
  std::printf(" ] %s\n", unit);
}

bool is_plus_layout(const Vehicle& v, double* l) {
  *l = v.rotors[0].position.norm();
  const auto expected = plus_layout(*l);
  for (int i = 0; i < 4; ++i)
    if ((v.rotors[i].position - expected[i].position).norm() > 1e-12 ||
        (v.rotors[i].axis - expected[i].axis).norm() > 1e-12 || v.rotors[i].spin != expected[i].spin)
      return false;
  return true;
}

// A stop request before anything was printed: say so, print nothing.
int stopped(const char* stage) {
  const int sig = stop_signal();
  std::cerr << "hummingbird analyze: " << stop_message(sig, std::string(stage) + "; nothing was printed")
            << "\n";
  return 128 + sig;
}

// Problems 1b to 1e: W, its determinant and inverse, the bounding examples, the force and torque.
void print_problem1(const Analysis& a) {
  const Vehicle& v = a.scene.vehicle;
  std::printf("1b. u = W s, s = sigma^2 (rows: u1 u2 u3 torque in frame 1 [N m], u4 thrust along -z1 [N])\n");
  print_matrix("W", a.W, "[N m or N per (rad/s)^2]");
  double l;
  if (is_plus_layout(v, &l))
    std::printf(
        "  plus layout with l = %g m: W = [[0, -l kF, 0, l kF], [l kF, 0, -l kF, 0],\n"
        "                                 [kM, -kM, kM, -kM], [kF, kF, kF, kF]]\n",
        l);
  std::printf("\n1c. det W = %.6g (relative to its columns' norms: %.3g)\n", a.det_W, relative_det(a.W));
  if (is_plus_layout(v, &l))
    std::printf(
        "  for the plus layout det W = 8 l^2 kF^3 kM = %.6g, non-zero since l, kF, kM > 0,\n"
        "  so W is invertible and u can be treated as the input.\n",
        8 * l * l * std::pow(v.kF, 3) * v.kM);
  print_matrix("W^-1", a.W_inv);
  std::printf("\n1d. Bounding, s in [0, sigma_max^2] = [0, %g]:\n", v.s_max());
  for (const BoundedInput& b : a.bounding) {
    print_vector("ubar", b.u_desired, "(N m, N m, N m, N)");
    print_vector("sbar", b.s_desired, "(rad/s)^2");
    print_vector("s", b.s, "(rad/s)^2");
    print_vector("sigma", b.sigma, "rad/s");
    print_vector("u = W s", b.u, "(N m, N m, N m, N)");
    std::printf("\n");
  }
  std::printf(
      "1e. f^0 = R_1^0 (0, 0, -u4) + (0, 0, m g)   [N]\n"
      "    tau^1 = (u1, u2, u3)                     [N m]\n\n");
}

// Problems 3 and 4: hover, the linearization, the discretization and dlqr.
void print_problems3_4(const Analysis& a) {
  const HoverLqr& design = a.design;
  const DlqrResult& lqr = design.lqr;
  std::printf("3a. Hover with zero yaw (theta = 0, v = w = 0): u = (0, 0, 0, m g)\n");
  print_vector("u", design.hover.u, "(N m, N m, N m, N)");
  print_vector("s", design.hover.bounded.s, "(rad/s)^2");
  print_vector("sigma", design.hover.bounded.sigma, "rad/s");
  std::printf("  feasible: %s\n\n", design.hover.feasible ? "yes" : "no");
  std::printf("3b. x = (o, theta, v, w), u = (u1..u4); linearized about hover\n");
  print_matrix("Ac", design.continuous.Ac);
  print_matrix("Bc", design.continuous.Bc);
  std::printf("\n3c. dt = %g s, discretization %s\n", a.scene.simulation.dt,
              to_string(a.settings.discretization).c_str());
  print_matrix("Ad", design.discrete.Ad);
  print_matrix("Bd", design.discrete.Bd);
  std::printf("\n4. dlqr(Ad, Bd, Qd, Rd)\n");
  print_matrix("Qd", a.settings.Qd);
  print_matrix("Rd", a.settings.Rd);
  print_matrix("Kd", lqr.Kd);
  std::printf("  closed-loop eigenvalues of Ad - Bd Kd (largest |lambda| = %.6f):\n", lqr.spectral_radius);
  for (Eigen::Index i = 0; i < lqr.closed_loop_eigenvalues.size(); ++i)
    std::printf("    %.6f %+.6fi  |lambda| = %.6f\n", lqr.closed_loop_eigenvalues(i).real(),
                lqr.closed_loop_eigenvalues(i).imag(), std::abs(lqr.closed_loop_eigenvalues(i)));
  std::printf("  Riccati relative residual: %.2e (SLICOT SB02OD), %.2e (doubling, %d iterations)\n",
              lqr.residual, lqr.residual_doubling, lqr.doubling_iterations);
  std::printf("  ||P_slicot - P_doubling|| / ||P|| = %.2e (bound %.0e)\n", lqr.relative_difference,
              kDareAgreement);
}

}  // namespace

int cmd_analyze(const AnalyzeArgs& args, const std::string& exe_dir) {
  Analysis a;
  try {
    a = analyze_scene(load_scene(find_scene(args.scene, exe_dir), parse_overrides(args.set)));
  } catch (const InputError& e) {
    if (stop_signal()) return stopped("while reading the scene");  // A read cut short is no bad input.
    std::cerr << "hummingbird analyze: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (stop_signal()) return stopped("while designing the hover LQR");
  if (args.json) {
    std::cout << analysis_json(a).dump(2) << "\n";
    return kExitOk;
  }
  const Vehicle& v = a.scene.vehicle;
  std::printf(
      "Scene %s (%s): m = %g kg, g = %g m/s^2, kF = %g N/(rad/s)^2, kM = %g N m/(rad/s)^2, "
      "sigma_max = %g rad/s\n\n",
      a.scene.name.c_str(), a.scene.path.c_str(), v.m, v.g, v.kF, v.kM, v.sigma_max);
  print_problem1(a);
  print_problems3_4(a);
  return kExitOk;
}

}  // namespace hummingbird
