// The exact QP oracle: CGAL's solve_quadratic_program over exact rationals (Gmpq), every double
// input converted exactly. An independent reference for the active-set solvers.
//
// Before CGAL is called (its QP solver assumes a positive semidefinite H and does not check):
// H is checked positive semidefinite exactly (rational LDL' with diagonal pivoting); an
// indefinite H gives NOT_CONVEX with the pivot that shows it. Rows of E and A whose
// coefficients are all exactly zero are removed when 0 satisfies them exactly (or within
// `zero_row_tolerance` * max(1, |bound|) when that option is > 0, the solvers' rule), and
// otherwise make the QP INFEASIBLE with the row and its margin in `message`.
#pragma once

#include <Eigen/Core>
#include <string>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

struct ExactQpOptions {
  double zero_row_tolerance = 0.0;  // 0: exact; the dense solver's rule is 1e-10
  bool IsValid(std::string* why) const {
    if (zero_row_tolerance >= 0 && zero_row_tolerance < 1) return true;
    if (why) *why = "zero_row_tolerance must lie in [0, 1)";
    return false;
  }
};

struct ExactQpSolution {
  QpStatus status = QpStatus::kNotRun;  // kOptimal, kInfeasible, kUnbounded or kNotConvex
  double objective = 0.0;               // the exact optimum rounded to double
  Eigen::VectorXd x;                    // the exact minimiser rounded to double
  std::string objective_exact;          // "p/q"
  std::string message;                  // why the status is not kOptimal; dropped zero rows
  int dropped_zero_rows = 0;
};

// Exact positive semidefiniteness of a symmetric matrix (every entry converted exactly).
// On false, `why` names the evidence (a negative pivot, or a zero pivot with a non-zero row).
bool is_positive_semidefinite_exact(const Eigen::MatrixXd& H, std::string* why = nullptr);

// Throws like QpProblem::Validate. Slow for large problems (exact arithmetic): meant for tests.
ExactQpSolution solve_qp_exact(const QpProblem& qp, const ExactQpOptions& options = {});

}  // namespace tubempc
