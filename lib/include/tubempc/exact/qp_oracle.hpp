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
  // The work estimate is n (me + one-sided inequality rows). CGAL's exact simplex grew like its
  // square here (random QPs: n m = 3640 took 0.9 s, 15760 took 19 s; about 7e-8 (n m)^2 s),
  // so the default refuses (ResourceLimitError) what would take more than about a minute.
  double max_work = 30000;
  bool IsValid(std::string* why) const {
    if (!(zero_row_tolerance >= 0 && zero_row_tolerance < 1)) {
      if (why) *why = "zero_row_tolerance must lie in [0, 1)";
      return false;
    }
    if (!(max_work > 0)) {
      if (why) *why = "max_work must be > 0";
      return false;
    }
    return true;
  }
};

// The oracle's work estimate n (me + finite inequality sides) and the seconds it predicts.
double exact_qp_work(const QpProblem& qp);
double exact_qp_predicted_seconds(double work);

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

// Throws like QpProblem::Validate, and ResourceLimitError (naming the estimate, the predicted
// time and ExactQpOptions::max_work) when exact_qp_work exceeds max_work. Meant for tests.
ExactQpSolution solve_qp_exact(const QpProblem& qp, const ExactQpOptions& options = {});

}  // namespace tubempc
