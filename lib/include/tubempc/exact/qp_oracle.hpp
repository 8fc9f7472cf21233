// The exact QP oracle: CGAL's solve_quadratic_program over exact rationals (Gmpq), every double
// input converted exactly. An independent reference for the active-set solvers.
#pragma once

#include <Eigen/Core>
#include <string>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

struct ExactQpSolution {
  QpStatus status = QpStatus::kNotRun;  // kOptimal or kInfeasible (a strictly convex QP is bounded)
  double objective = 0.0;               // the exact optimum rounded to double
  Eigen::VectorXd x;                    // the exact minimiser rounded to double
  std::string objective_exact;          // "p/q"
};

// Throws like QpProblem::Validate. Slow for large problems (exact arithmetic): meant for tests.
ExactQpSolution solve_qp_exact(const QpProblem& qp);

}  // namespace tubempc
