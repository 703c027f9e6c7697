// Riccati solvers for dlqr: SLICOT SB02OD through its Fortran ABI, and structure-preserving doubling.
#include "core/dlqr.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

extern "C" {
// SLICOT 5.0 (libslicot-dev). Every argument by pointer, column-major arrays, the six CHARACTER
// lengths last (gfortran's hidden-length convention).
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo, const char* jobl,
             const char* sort, const int* n, const int* m, const int* p, const double* a, const int* lda,
             const double* b, const int* ldb, const double* q, const int* ldq, const double* r,
             const int* ldr, const double* l, const int* ldl, double* rcond, double* x, const int* ldx,
             double* alfar, double* alfai, double* beta, double* s, const int* lds, double* t, const int* ldt,
             double* u, const int* ldu, const double* tol, int* iwork, double* dwork, const int* ldwork,
             int* bwork, int* info, size_t, size_t, size_t, size_t, size_t, size_t);
}

namespace hummingbird {
namespace {

constexpr double kSymmetryTolerance = 1e-10;  // Relative, for Qd and Rd.
constexpr double kPbhRankTolerance = 1e-9;    // Relative singular value for the PBH rank test.
constexpr int kDoublingMaxIterations = 100;
constexpr double kDoublingConvergence = 1e-14;

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

void check_symmetric(const Eigen::MatrixXd& M, const char* name) {
  const double scale = std::max(1.0, M.norm());
  if ((M - M.transpose()).norm() > kSymmetryTolerance * scale)
    throw LqrError(std::string(name) + " must be symmetric");
}

}  // namespace

double dare_relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& R, const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd AtPA = A.transpose() * P * A;
  const Eigen::MatrixXd AtPB = A.transpose() * P * B;
  const Eigen::MatrixXd G = R + B.transpose() * P * B;
  const Eigen::MatrixXd res = AtPA - P - AtPB * G.ldlt().solve(AtPB.transpose()) + Q;
  return res.norm() / (AtPA.norm() + P.norm() + Q.norm());
}

bool is_stabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index n = A.rows();
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  const double scale = std::max({1.0, A.norm(), B.norm()});
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::complex<double> lambda = es.eigenvalues()(k);
    if (std::abs(lambda) < 1.0 - 1e-12) continue;
    Eigen::MatrixXcd M(n, n + B.cols());
    M.leftCols(n) = lambda * Eigen::MatrixXcd::Identity(n, n) - A.cast<std::complex<double>>();
    M.rightCols(B.cols()) = B.cast<std::complex<double>>();
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
    if (svd.singularValues()(n - 1) < kPbhRankTolerance * scale) return false;
  }
  return true;
}

Eigen::MatrixXd dare_slicot(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                            const Eigen::MatrixXd& R) {
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols()), p = n;
  const int n2m = 2 * n + m, n2 = 2 * n;
  const Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, m);
  Eigen::MatrixXd X(n, n), S(n2m, n2m), T(n2m, n2), U(n2, n2);
  std::vector<double> alfar(n2), alfai(n2), beta(n2);
  const int ldwork = std::max({7 * n2m + 16, 16 * n, n2m, 3 * m}) * 4;
  std::vector<double> dwork(ldwork);
  std::vector<int> iwork(std::max({1, m, n2})), bwork(n2);
  double rcond = 0, tol = 0;  // tol <= 0: SLICOT's default (machine epsilon based).
  int info = 0;
  sb02od_("D", "B", "N", "U", "Z", "S", &n, &m, &p, A.data(), &n, B.data(), &n, Q.data(), &n, R.data(), &m,
          L.data(), &n, &rcond, X.data(), &n, alfar.data(), alfai.data(), beta.data(), S.data(), &n2m,
          T.data(), &n2m, U.data(), &n2, &tol, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1,
          1, 1, 1, 1);
  if (info != 0) {
    std::ostringstream msg;
    msg << "SLICOT SB02OD failed (INFO = " << info << "): ";
    switch (info) {
      case 1:
        msg << "the symplectic pencil is singular";
        break;
      case 2:
        msg << "the QZ algorithm failed";
        break;
      case 3:
        msg << "reordering the eigenvalues failed";
        break;
      case 4:
        msg << "the eigenvalues changed after reordering (ill-conditioned)";
        break;
      case 5:
        msg << "the number of stable eigenvalues is not n (not stabilizable/detectable)";
        break;
      case 6:
        msg << "the Riccati solution is singular (no stabilizing solution)";
        break;
      default:
        msg << "invalid argument " << -info;
        break;
    }
    throw LqrError(msg.str());
  }
  return 0.5 * (X + X.transpose());
}

Eigen::MatrixXd dare_doubling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& R, int* iterations) {
  // Structure-preserving doubling (Chu, Fan, Lin 2005) for X = A' X (I + G X)^-1 A + H with
  // G = B R^-1 B', H = Q: A_{k+1} = A_k (I + G_k H_k)^-1 A_k, G_{k+1} = G_k + A_k (I + G_k H_k)^-1
  // G_k A_k', H_{k+1} = H_k + A_k' H_k (I + G_k H_k)^-1 A_k; H_k converges to X quadratically.
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A, Gk = B * R.ldlt().solve(B.transpose()), Hk = Q;
  for (int k = 1; k <= kDoublingMaxIterations; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
    const Eigen::MatrixXd WiA = W.solve(Ak);  // (I + G H)^-1 A
    const Eigen::MatrixXd WiG = W.solve(Gk);  // (I + G H)^-1 G
    const Eigen::MatrixXd Hn = Hk + Ak.transpose() * Hk * WiA;
    const Eigen::MatrixXd Gn = Gk + Ak * WiG * Ak.transpose();
    Ak = Ak * WiA;
    const double change = (Hn - Hk).norm() / std::max(1.0, Hn.norm());
    Hk = 0.5 * (Hn + Hn.transpose());
    Gk = 0.5 * (Gn + Gn.transpose());
    if (!Hk.allFinite()) break;
    if (change < kDoublingConvergence) {
      if (iterations) *iterations = k;
      return Hk;
    }
  }
  throw LqrError("the doubling iteration for the Riccati equation did not converge in " +
                 std::to_string(kDoublingMaxIterations) + " steps");
}

DlqrResult dlqr(const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& Bd, const Eigen::MatrixXd& Qd,
                const Eigen::MatrixXd& Rd) {
  const Eigen::Index n = Ad.rows(), m = Bd.cols();
  if (Ad.cols() != n || Bd.rows() != n)
    throw LqrError("Ad must be n x n and Bd n x m; got Ad " + dims(Ad) + ", Bd " + dims(Bd));
  if (Qd.rows() != n || Qd.cols() != n)
    throw LqrError("Qd must be " + std::to_string(n) + "x" + std::to_string(n) + ", got " + dims(Qd));
  if (Rd.rows() != m || Rd.cols() != m)
    throw LqrError("Rd must be " + std::to_string(m) + "x" + std::to_string(m) + ", got " + dims(Rd));
  if (!Ad.allFinite() || !Bd.allFinite() || !Qd.allFinite() || !Rd.allFinite())
    throw LqrError("Ad, Bd, Qd and Rd must be finite");
  check_symmetric(Qd, "Qd");
  check_symmetric(Rd, "Rd");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> qe(Qd), re(Rd);
  if (qe.eigenvalues().minCoeff() < -kSymmetryTolerance * std::max(1.0, Qd.norm()))
    throw LqrError("Qd must be positive semidefinite (smallest eigenvalue " +
                   std::to_string(qe.eigenvalues().minCoeff()) + ")");
  if (re.eigenvalues().minCoeff() <= 0)
    throw LqrError("Rd must be positive definite (smallest eigenvalue " +
                   std::to_string(re.eigenvalues().minCoeff()) + ")");
  if (!is_stabilizable(Ad, Bd))
    throw LqrError("(Ad, Bd) is not stabilizable: some mode with |lambda| >= 1 cannot be moved by u");

  DlqrResult r;
  r.P = dare_slicot(Ad, Bd, Qd, Rd);
  r.P_doubling = dare_doubling(Ad, Bd, Qd, Rd, &r.doubling_iterations);
  r.residual = dare_relative_residual(Ad, Bd, Qd, Rd, r.P);
  r.residual_doubling = dare_relative_residual(Ad, Bd, Qd, Rd, r.P_doubling);
  r.relative_difference = (r.P - r.P_doubling).norm() / std::max(r.P.norm(), 1e-300);
  if (!(r.relative_difference <= kDareAgreement)) {
    std::ostringstream msg;
    msg << "the two Riccati solvers disagree: ||P_slicot - P_doubling|| / ||P|| = " << r.relative_difference
        << " > " << kDareAgreement;
    throw LqrError(msg.str());
  }
  const Eigen::MatrixXd BtP = Bd.transpose() * r.P;
  r.Kd = (Rd + BtP * Bd).ldlt().solve(BtP * Ad);
  r.closed_loop_eigenvalues = (Ad - Bd * r.Kd).eigenvalues();
  r.spectral_radius = r.closed_loop_eigenvalues.cwiseAbs().maxCoeff();
  if (!(r.spectral_radius < 1.0))
    throw LqrError("the closed loop Ad - Bd Kd is not stable (spectral radius " +
                   std::to_string(r.spectral_radius) + ")");
  return r;
}

}  // namespace hummingbird
