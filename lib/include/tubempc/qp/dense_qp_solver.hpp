// Goldfarb-Idnani dual active-set method (Goldfarb & Idnani 1983, Math. Prog. 27) for strictly
// convex dense QPs. The Cholesky factor of H is computed once in setup(); each solve keeps
// J = L^{-T} Q and the triangular R of the active normals (J' N = [R; 0]) and updates them by
// Givens rotations when a constraint enters or leaves (no refactorisation per iteration).
// After setup() no solve allocates (checked under EIGEN_RUNTIME_NO_MALLOC).
//
// Tolerance policy (QpSettings): a row counts as violated when its violation exceeds
// `feasibility_tolerance * max(1, |bound|)`; a new normal is linearly dependent on the active
// ones when |J2' n| <= `dependency_tolerance * |n|`; the problem is reported infeasible when a
// violated constraint is dependent on the active set and no multiplier can decrease
// (t1 = t2 = inf in the paper's notation): a certificate of primal infeasibility.
//
// Nothing is reported OPTIMAL unchecked: at the end the KKT conditions are evaluated
// (primal violation relative to max(1, |bound|), stationarity |Hx + f + E'y + A'z|_inf relative
// to max(1, |f|_inf, |Hx|_inf), multiplier signs, active rows at their bounds), each against
// `optimality_tolerance`. On a failure the solver refactorises (J = L^{-T}, R anew) and
// resumes from the final working set once; if the check still fails the status is INACCURATE
// with the failing residual in `message`. H is refused as numerically singular (status
// ILL_CONDITIONED) when the reciprocal 1-norm condition estimate of its Cholesky factorisation
// is below `min_rcond`. The dense method costs O(n^3) per solve and O(n^2) memory: setup()
// refuses (ResourceLimitError) more than `max_variables` variables or an estimated memory
// above `max_memory_bytes`.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tubempc/common/resources.hpp"
#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

struct QpSettings {
  double feasibility_tolerance = 1e-10;
  double dependency_tolerance = 1e-12;
  int max_iterations = 0;  // 0: 10 (n + me + mi) + 50
  double optimality_tolerance = 1e-8;
  double min_rcond = 1e-12;
  int max_variables = 1500;
  std::uint64_t max_memory_bytes = kDefaultMaxMemoryBytes;
  bool IsValid(std::string* why) const;
};

class DenseQpSolver {
 public:
  explicit DenseQpSolver(QpSettings settings = {});

  // Copies the problem, factorises H (status kNotConvex in the result of every later solve if
  // H is not positive definite) and allocates the workspace. Throws on invalid problems.
  void setup(const QpProblem& problem);
  // Replaces the vectors of a problem with the same H, E and A (the receding-horizon case):
  // no factorisation, no allocation. Throws DimensionError on size changes.
  void update_vectors(const Eigen::VectorXd& f, const Eigen::VectorXd& e, const Eigen::VectorXd& l,
                      const Eigen::VectorXd& u);

  // Cold start from the unconstrained minimiser.
  const QpResult& solve();
  // Warm start: the given working set is made active first (equalities always are), then
  // constraints with wrong-signed multipliers leave, then the dual active-set iteration goes on.
  const QpResult& solve(const std::vector<ActiveConstraint>& warm_start);

  const QpResult& result() const { return result_; }
  const QpProblem& problem() const { return problem_; }

 private:
  void reset_iterate();
  double row_value(int constraint, const Eigen::VectorXd& x) const;
  void normal(int constraint, Eigen::Ref<Eigen::VectorXd> out) const;
  double bound(int constraint) const;
  bool add_to_factor(int constraint);  // false if dependent
  void drop_from_factor(int position);
  const QpResult& run(const std::vector<ActiveConstraint>* warm_start);
  const QpResult& iterate(const std::vector<ActiveConstraint>* warm_start);
  void finish(QpStatus status);
  // The KKT check of the current result; false with result_.message set on failure.
  bool optimality_holds();

  QpSettings settings_;
  QpProblem problem_;
  bool convex_ = false;
  QpStatus factor_status_ = QpStatus::kNotRun;  // kNotConvex / kIllConditioned when refused
  std::string factor_message_;
  std::vector<ActiveConstraint> recovery_set_;  // preallocated for the recovery solve
  double relative_primal_ = 0.0;                // set by finish(), read by optimality_holds()
  Eigen::MatrixXd L_inv_t_;  // L^{-T} of H = L L'
  // Workspace. Constraint ids: 0..me-1 equalities, me + 2i lower side of row i (a'x >= l as
  // -(-a)'x...), me + 2i + 1 upper side; every constraint is written as n'x >= b.
  Eigen::MatrixXd J_, R_;
  Eigen::VectorXd x_, d_, z_, r_, u_, np_, tmp_;
  std::vector<double> eq_sign_;  // +-1: the side from which each equality is approached
  std::vector<int> active_;   // constraint ids, size q
  std::vector<char> is_active_;
  int q_ = 0;
  QpResult result_;
};

}  // namespace tubempc
