// Discrete LQR, the same Kd as MATLAB's and Octave's dlqr(Ad, Bd, Qd, Rd) (homework problem 4).
// 1 Check the inputs: sizes, Qd symmetric PSD, Rd symmetric PD, (Ad, Bd) stabilizable (PBH test).
// 2 Solve the discrete algebraic Riccati equation with SLICOT's SB02OD (the reference routine) and,
//   independently, with a structure-preserving doubling iteration in Eigen.
// 3 Refuse unless both agree within kDareAgreement; Kd = (Rd + Bd' P Bd)^-1 Bd' P Ad.
#pragma once

#include <Eigen/Dense>
#include <stdexcept>

namespace hummingbird {

// The two Riccati solutions must agree to this relative difference, or the solve is an error.
constexpr double kDareAgreement = 1e-8;

struct LqrError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct DlqrResult {
  Eigen::MatrixXd Kd;
  Eigen::MatrixXd P;               // SLICOT's stabilizing solution.
  Eigen::MatrixXd P_doubling;      // The doubling iteration's.
  double residual = 0;             // Relative Riccati residual of P.
  double residual_doubling = 0;    // ... of P_doubling.
  double relative_difference = 0;  // ||P - P_doubling|| / ||P||.
  int doubling_iterations = 0;
  Eigen::VectorXcd closed_loop_eigenvalues;  // Of Ad - Bd Kd.
  double spectral_radius = 0;                // Largest |eigenvalue|.
};

// Throws LqrError with a message saying what is wrong.
DlqrResult dlqr(const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& Bd, const Eigen::MatrixXd& Qd,
                const Eigen::MatrixXd& Rd);

// The two independent solvers, exposed for tests. Both return P or throw LqrError.
Eigen::MatrixXd dare_slicot(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                            const Eigen::MatrixXd& R);
Eigen::MatrixXd dare_doubling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& R, int* iterations = nullptr);

// ||A'PA - P - A'PB (R + B'PB)^-1 B'PA + Q|| / (||A'PA|| + ||P|| + ||Q||), Frobenius norms.
double dare_relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& R, const Eigen::MatrixXd& P);

// PBH: rank [lambda I - A, B] = n for every eigenvalue with |lambda| >= 1.
bool is_stabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

}  // namespace hummingbird
