#include "tubempc/lqr/dare.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <complex>
#include <sstream>

#include "tubempc/common/checks.hpp"

namespace tubempc {

bool DareOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations = " + std::to_string(max_iterations) + " must be >= 1");
  if (!(relative_tolerance > 0)) return fail("relative_tolerance must be > 0");
  if (!(residual_tolerance > 0)) return fail("residual_tolerance must be > 0");
  return true;
}

namespace {
// The DARE's residual matrix A'PA - A'PB (R + B'PB)^{-1} B'PA + Q - P.
Eigen::MatrixXd dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                              const Eigen::MatrixXd& R, const Eigen::MatrixXd& P) {
  const Eigen::MatrixXd S = R + B.transpose() * P * B;
  const Eigen::MatrixXd K = S.ldlt().solve(B.transpose() * P * A);
  return A.transpose() * P * A - A.transpose() * P * B * K + Q - P;
}
}  // namespace

double dare_relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                              const Eigen::MatrixXd& P) {
  return dare_residual(A, B, Q, R, P).norm() / std::max(1.0, P.norm());
}

namespace {

void check_weights(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                   const Eigen::MatrixXd& R) {
  require_square("A", A);
  const Eigen::Index n = A.rows(), m = B.cols();
  require_size("B", B, n, -1);
  require_size("Q", Q, n, n);
  require_size("R", R, m, m);
  require_finite("A", A);
  require_finite("B", B);
  require_finite("Q", Q);
  require_finite("R", R);
  if ((Q - Q.transpose()).norm() > 1e-12 * std::max(1.0, Q.norm())) {
    throw InvalidValueError("Q is not symmetric");
  }
  if ((R - R.transpose()).norm() > 1e-12 * std::max(1.0, R.norm())) {
    throw InvalidValueError("R is not symmetric");
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> er(R);
  if (m > 0 && !(er.eigenvalues().minCoeff() > 0)) {
    std::ostringstream os;
    os << "R must be positive definite: its smallest eigenvalue is " << er.eigenvalues().minCoeff();
    throw InvalidValueError(os.str());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eq(Q);
  if (eq.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, Q.norm())) {
    std::ostringstream os;
    os << "Q must be positive semidefinite: its smallest eigenvalue is " << eq.eigenvalues().minCoeff();
    throw InvalidValueError(os.str());
  }
}

// PBH test: every eigenvalue with |lambda| >= 1 must be controllable, rank [A - lambda I, B] = n.
void check_stabilisable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index n = A.rows(), m = B.cols();
  Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(A);
  const double scale = std::max(1.0, A.norm() + B.norm());
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::complex<double> lambda = es.eigenvalues()(k);
    if (std::abs(lambda) < 1.0 - 1e-12) continue;
    Eigen::MatrixXcd M(n, n + m);
    M.leftCols(n) = A.cast<std::complex<double>>() - lambda * Eigen::MatrixXcd::Identity(n, n);
    M.rightCols(m) = B.cast<std::complex<double>>();
    Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
    const double smin = svd.singularValues()(n - 1);
    if (smin <= 1e-10 * scale) {
      std::ostringstream os;
      os << "(A, B) is not stabilisable: the mode lambda = " << lambda
         << " (|lambda| = " << std::abs(lambda) << ") is uncontrollable";
      throw NotStabilizableError(os.str());
    }
  }
}

// Solves P = Phi' P Phi + M for Schur Phi: Kronecker form for small n, Smith doubling beyond.
Eigen::MatrixXd solve_discrete_lyapunov(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& M) {
  const Eigen::Index n = Phi.rows();
  if (n <= 12) {
    // vec(P) - (Phi' kron Phi') vec(P) = vec(M)
    const Eigen::MatrixXd Pt = Phi.transpose();
    Eigen::MatrixXd K = Eigen::MatrixXd::Identity(n * n, n * n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) K.block(i * n, j * n, n, n) -= Pt(i, j) * Pt;
    const Eigen::VectorXd v = K.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(M.data(), n * n));
    const Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(v.data(), n, n);
    return 0.5 * (P + P.transpose());
  }
  Eigen::MatrixXd P = M, Pk = Phi;
  for (int k = 0; k < 80; ++k) {
    const Eigen::MatrixXd next = P + Pk.transpose() * P * Pk;
    Pk = Pk * Pk;
    const double change = (next - P).norm() / std::max(1.0, next.norm());
    P = next;
    if (change < 1e-16) break;
  }
  return 0.5 * (P + P.transpose());
}

}  // namespace

LqrSolution solve_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                      const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                      const DareOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("DareOptions: " + why);
  check_weights(A, B, Q, R);
  check_stabilisable(A, B);
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);

  // Structured doubling (Chu, Fan, Lin 2005): A_{k+1} = A_k (I + G_k H_k)^{-1} A_k,
  // G_{k+1} = G_k + A_k (I + G_k H_k)^{-1} G_k A_k', H_{k+1} = H_k + A_k' H_k (I + G_k H_k)^{-1} A_k;
  // H_k -> P.
  Eigen::MatrixXd Ak = A;
  Eigen::MatrixXd Gk = B * R.ldlt().solve(B.transpose());
  Eigen::MatrixXd Hk = Q;
  int it = 0;
  bool converged = false;
  for (; it < options.max_iterations; ++it) {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(I + Gk * Hk);
    const Eigen::MatrixXd W1 = lu.solve(Ak);       // (I + G H)^{-1} A
    const Eigen::MatrixXd W2 = lu.solve(Gk);       // (I + G H)^{-1} G
    const Eigen::MatrixXd Hn = Hk + Ak.transpose() * Hk * W1;
    Gk = Gk + Ak * W2 * Ak.transpose();
    Ak = Ak * W1;
    if (!Hn.allFinite()) break;
    const double change = (Hn - Hk).norm() / std::max(1.0, Hn.norm());
    Hk = 0.5 * (Hn + Hn.transpose());
    Gk = 0.5 * (Gk + Gk.transpose());
    if (change <= options.relative_tolerance) {
      converged = true;
      ++it;
      break;
    }
  }
  if (!Hk.allFinite()) {
    throw NotStabilizableError("solve_lqr: the doubling iteration diverged (no stabilising DARE solution)");
  }
  LqrSolution sol;
  sol.P = Hk;
  sol.iterations = it;
  sol.Psi = R + B.transpose() * sol.P * B;
  sol.F = -sol.Psi.ldlt().solve(B.transpose() * sol.P * A);
  sol.Phi = A + B * sol.F;
  sol.spectral_radius = spectral_radius(sol.Phi);
  sol.relative_residual = dare_relative_residual(A, B, Q, R, sol.P);
  // Newton refinement for ill-conditioned pairs, in defect-correction form: the step D solves
  // D = Phi' D Phi + Res(P) (the DARE's Frechet derivative at P is D -> Phi' D Phi - D), P + D.
  // Quadratic convergence from a stabilising start. The step is formed from the residual, not by
  // re-solving P = Phi' P Phi + Q + F'RF (Hewer's form): with a large P (a nearly uncontrollable
  // unstable mode, |P| ~ 1e8) that form stalled at a relative residual of 1.6e-8 where the
  // residual's floor in double precision is 2e-11 (a nightly seed of test_lqr found the system;
  // verification/test_lqr.cpp). The residual is a backward error: there the refined P is 7e-9
  // from the exact one in norm, the doubling's 5e-10 (the DARE's conditioning; SciPy's 2.5e-8).
  for (int k = 0; k < 6 && converged && sol.spectral_radius < 1.0 &&
                  sol.relative_residual > 0.01 * options.residual_tolerance; ++k) {
    Eigen::MatrixXd P = sol.P + solve_discrete_lyapunov(sol.Phi, dare_residual(A, B, Q, R, sol.P));
    P = 0.5 * (P + P.transpose()).eval();
    const double residual = dare_relative_residual(A, B, Q, R, P);
    if (!P.allFinite() || !(residual < sol.relative_residual)) break;
    sol.P = P;
    sol.Psi = R + B.transpose() * P * B;
    sol.F = -sol.Psi.ldlt().solve(B.transpose() * P * A);
    sol.Phi = A + B * sol.F;
    sol.spectral_radius = spectral_radius(sol.Phi);
    sol.relative_residual = dare_relative_residual(A, B, Q, R, sol.P);
  }
  if (!converged) {
    std::ostringstream os;
    os << "solve_lqr: no convergence after " << it << " doubling steps (relative residual "
       << sol.relative_residual << ")";
    throw ConvergenceError(os.str());
  }
  if (!(sol.spectral_radius < 1.0)) {
    std::ostringstream os;
    os << "solve_lqr: the DARE solution is not stabilising, spectral radius of A + B F = "
       << sol.spectral_radius << " (is (Q, A) detectable?)";
    throw NotStabilizableError(os.str());
  }
  if (!(sol.relative_residual <= options.residual_tolerance)) {
    std::ostringstream os;
    os << "solve_lqr: relative DARE residual " << sol.relative_residual << " exceeds "
       << options.residual_tolerance;
    throw ConvergenceError(os.str());
  }
  return sol;
}

LqrSolution closed_loop_from_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& F, const Eigen::MatrixXd& Q,
                                  const Eigen::MatrixXd& R) {
  check_weights(A, B, Q, R);
  require_size("F", F, B.cols(), A.rows());
  require_finite("F", F);
  LqrSolution sol;
  sol.F = F;
  sol.Phi = A + B * F;
  require_schur("Phi = A + B F", sol.Phi);
  sol.spectral_radius = spectral_radius(sol.Phi);
  const Eigen::MatrixXd M = Q + F.transpose() * R * F;
  const Eigen::MatrixXd P = solve_discrete_lyapunov(sol.Phi, M);
  sol.P = P;
  sol.Psi = R + B.transpose() * sol.P * B;
  sol.relative_residual = (sol.Phi.transpose() * sol.P * sol.Phi + M - sol.P).norm() /
                          std::max(1.0, sol.P.norm());
  return sol;
}

}  // namespace tubempc
