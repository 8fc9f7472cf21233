// Discrete algebraic Riccati equation and the LQR pre-stabiliser of DESIGN §2:
//   P = A'PA - A'PB (R + B'PB)^{-1} B'PA + Q,  F = -(R + B'PB)^{-1} B'PA,
//   Phi = A + B F,  Psi = R + B'PB.
#pragma once

#include <Eigen/Core>
#include <string>

namespace tubempc {

struct DareOptions {
  int max_iterations = 100;          // doubling steps (each squares the convergence factor)
  double relative_tolerance = 1e-12; // on ||P_{k+1} - P_k|| / ||P_{k+1}||
  double residual_tolerance = 1e-9;  // accepted relative Riccati residual, checked at the end
  bool IsValid(std::string* why) const;
};

struct LqrSolution {
  Eigen::MatrixXd P;    // stabilising solution of the DARE
  Eigen::MatrixXd F;    // u = F x
  Eigen::MatrixXd Phi;  // A + B F
  Eigen::MatrixXd Psi;  // R + B' P B
  double spectral_radius = 0.0;    // of Phi
  double relative_residual = 0.0;  // ||Riccati(P) - P|| / max(1, ||P||)
  int iterations = 0;
};

// Relative residual ||A'PA - A'PB(R+B'PB)^{-1}B'PA + Q - P||_F / max(1, ||P||_F).
double dare_relative_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                              const Eigen::MatrixXd& P);

// Solves the DARE by the structured doubling algorithm (quadratic convergence), then checks
// the residual and that Phi is Schur. Throws DimensionError, InvalidValueError (R not positive
// definite, Q not symmetric positive semidefinite), NotStabilizableError (an uncontrollable
// mode with |lambda| >= 1, or no stabilising solution), ConvergenceError.
LqrSolution solve_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                      const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                      const DareOptions& options = {});

// Closed-loop quantities for a given gain F (scenario `feedback: {F: ...}`): Phi = A + B F and,
// when R is given, Psi = R + B' P B with P the closed-loop Lyapunov solution of
// P = Phi' P Phi + Q + F' R F. Throws NotSchurError if Phi is not Schur.
LqrSolution closed_loop_from_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& F, const Eigen::MatrixXd& Q,
                                  const Eigen::MatrixXd& R);

}  // namespace tubempc
