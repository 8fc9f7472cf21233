// Strictly convex QP of the condensed MPC:
//   min 1/2 x'Hx + f'x   s.t.   E x = e,   l <= A x <= u   (rows may be one-sided: +-inf).
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

namespace tubempc {

struct QpProblem {
  Eigen::MatrixXd H;  // n x n, symmetric positive definite
  Eigen::VectorXd f;  // n
  Eigen::MatrixXd E;  // me x n
  Eigen::VectorXd e;  // me
  Eigen::MatrixXd A;  // mi x n
  Eigen::VectorXd l;  // mi, may hold -inf
  Eigen::VectorXd u;  // mi, may hold +inf

  Eigen::Index num_variables() const { return H.rows(); }
  Eigen::Index num_equalities() const { return E.rows(); }
  Eigen::Index num_inequalities() const { return A.rows(); }
  // Sizes, finiteness (bounds may be infinite, not NaN), l <= u, H symmetric. Does not test
  // definiteness (the solver's Cholesky does).
  bool IsValid(std::string* why) const;
  // Throws DimensionError / InvalidValueError with the message of IsValid.
  void Validate() const;
  double objective(const Eigen::VectorXd& x) const;
};

// kOptimal is reported only after the KKT conditions were checked against the tolerance policy;
// kInaccurate: the solver stopped at a point that fails that check even after one recovery
// (refactorisation from the working set); kIllConditioned: H is numerically singular (the
// reciprocal condition estimate of its Cholesky factor is below QpSettings::min_rcond);
// kUnbounded: the objective has no lower bound (only for H positive semidefinite: the exact oracle,
// and the dense method's proximal loop with the certified direction);
// kSingularHessian: H is positive semidefinite but singular (its null-space dimension is in
// the message): the problem is convex, not strictly, and a method that needs H positive
// definite cannot answer it (use the exact oracle, or regularise H + eps I);
// kNotConvex: H has a negative eigenvalue.
enum class QpStatus {
  kNotRun, kOptimal, kInfeasible, kMaxIterations, kNotConvex, kInaccurate, kIllConditioned, kUnbounded,
  kSingularHessian
};
const char* to_string(QpStatus s);

// A constraint in the working set: an equality row, or the lower/upper side of row `index`.
struct ActiveConstraint {
  enum class Kind : int { kEquality = 0, kLower = 1, kUpper = 2 };
  Kind kind = Kind::kLower;
  int index = 0;
  bool operator==(const ActiveConstraint&) const = default;
};

struct QpResult {
  QpStatus status = QpStatus::kNotRun;
  Eigen::VectorXd x;             // primal solution (the last iterate when not optimal)
  Eigen::VectorXd y_equality;    // multipliers of E x = e (KKT: Hx + f + E'y + A'z = 0)
  Eigen::VectorXd z_inequality;  // multipliers of the rows: < 0 at the lower, > 0 at the upper bound
  double objective = 0.0;
  int iterations = 0;            // constraints added plus dropped
  double primal_residual = 0.0;  // max violation of E x = e and l <= A x <= u
  double dual_residual = 0.0;    // |Hx + f + E'y + A'z|_inf
  std::vector<ActiveConstraint> active_set;
  Eigen::VectorXd unbounded_direction;  // kUnbounded (qp/proximal_qp_solver.hpp): a certified ray d, else empty
  double setup_time = 0.0;       // seconds (factorisation, workspace)
  double solve_time = 0.0;       // seconds
  std::string message;           // why the status is not kOptimal (empty otherwise)
  std::string BriefReport() const;
};

// Residuals of a candidate (x, y, z) for any solver: primal infeasibility, stationarity,
// sign and complementarity of z (relative to max(1, |bound|)). Public test utility.
struct KktResiduals {
  double primal = 0.0, stationarity = 0.0, dual_sign = 0.0, complementarity = 0.0;
  double max() const;
};
KktResiduals kkt_residuals(const QpProblem& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& y,
                           const Eigen::VectorXd& z);

}  // namespace tubempc
