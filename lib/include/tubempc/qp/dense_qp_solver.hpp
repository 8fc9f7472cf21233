// Goldfarb-Idnani dual active-set method (Goldfarb & Idnani 1983, Math. Prog. 27) for strictly
// convex dense QPs, in the whitened variables of its least-distance form: with H = L L',
// x = x0 + L^{-T} v and x0 = -H^{-1} f the objective is 1/2 |v|^2 + const and every row reads
// m'v >= beta with m = L^{-1} a. setup() computes, once per H and rows C = [E; A], the Gram
// matrix G = C H^{-1} C' (= M'M), P = H^{-1} C' and K = [H^{-1}; C H^{-1}]. A solve is then one
// product K f (the unconstrained minimiser and every row's value there), an iteration costs
// O(q^2 + rows q) (a Cholesky factor of the working set's Gram matrix, appended per added row
// and downdated by Givens rotations per dropped one; the row values move by q + 1 columns of G),
// and x = x0 + P_W lambda at the end. A warm start makes its rows active at the cost of a
// q x q factorisation (no iteration per row; a row nearly dependent on the others, |z|^2 <=
// 1e-6 |m|^2, is left to the iteration), then drops wrong-signed multipliers.
// After setup() no solve allocates (checked under EIGEN_RUNTIME_NO_MALLOC).
//
// Tolerance policy (QpSettings): a row counts as violated when its violation exceeds
// `feasibility_tolerance * max(1, |bound|)`; a new row is linearly dependent on the active ones
// when its whitened normal's component orthogonal to them, z, has |z| <= `dependency_tolerance`
// * |m| (recomputed from M when the Gram matrix's cancellation makes it uncertain); the problem
// is reported infeasible when a violated row is dependent on the active set and no multiplier
// can decrease (t1 = t2 = inf in the paper's notation), after the Farkas combination was checked
// in the original rows: a certificate of primal infeasibility. A combination of rounded rows
// reproduces the violated row's normal only up to a residual r (|r|_1 > 0), and then proves
// only that no x with |x|_inf < gap / |r|_1 is feasible (gap: the combination's bound gap). It
// is accepted when that radius is at least `infeasibility_radius` (the message states it);
// otherwise the row is not dependent after all and is added by a primal step when the working
// set has room (the KKT check then decides), else the status is INACCURATE.
//
// Nothing is reported OPTIMAL unchecked: at the end x is formed afresh from the multipliers and
// the KKT conditions are evaluated on the original data (primal violation relative to
// max(1, |bound|) from a fresh C x, stationarity |Hx + f + E'y + A'z|_inf relative to
// max(1, |f|_inf, |Hx|_inf), multiplier signs, active rows at their bounds), each against
// `optimality_tolerance`. On a failure the solver refactorises from the final working set and
// resumes once; if the check still fails the status is INACCURATE with the failing residual in
// `message`. When H has no Cholesky factor, or the reciprocal 1-norm condition estimate of it
// is below `min_rcond`, its eigenvalues classify it (classify_hessian): NOT_CONVEX (a negative
// eigenvalue), SINGULAR_HESSIAN (positive semidefinite with a null space, its dimension in
// the message) or ILL_CONDITIONED (positive definite, too badly conditioned). setup() costs
// O(n^2 rows + n rows^2) and the workspace O(n^2 + n rows + rows^2) memory: setup() refuses
// (ResourceLimitError) more than `max_variables` variables or an estimated memory above
// `max_memory_bytes`.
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
  // INFEASIBLE means: no x with |x|_inf below this radius satisfies the rows (see above).
  double infeasibility_radius = 1e6;
  int max_variables = 1500;
  std::uint64_t max_memory_bytes = kDefaultMaxMemoryBytes;
  bool IsValid(std::string* why) const;
};

// NOT_CONVEX, SINGULAR_HESSIAN or ILL_CONDITIONED for a symmetric H, by its eigenvalues (an
// eigenvalue within 64 n eps |H|_2 of 0 counts as 0); `why` states the evidence.
QpStatus classify_hessian(const Eigen::MatrixXd& H, std::string* why);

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
  // Constraint ids: c < me equality (sign eq_sign_), me + 2i lower side of row i (a'x >= l),
  // me + 2i + 1 upper side (-a'x >= -u). Every constraint reads n'x >= b; its row in C is
  // row_of(c) and n = sign_of(c) C.row(row_of(c)).
  int row_of(int c) const { return c < me_ ? c : me_ + (c - me_) / 2; }
  double sign_of(int c) const { return c < me_ ? eq_sign_[size_t(c)] : ((c - me_) % 2 == 0 ? 1.0 : -1.0); }
  double bound(int constraint) const;
  double row_value(int constraint, const Eigen::VectorXd& x) const;
  void append_to_factor(int constraint, double diagonal);  // the new row of L is in lvec_
  void drop_from_factor(int position);
  void gram_column(int constraint);         // wvec_(j) = m_j' m_c over the working set
  void solve_factor(Eigen::Index q);        // rvec_ = G_W^{-1} wvec_ (two triangular solves)
  void multipliers_from_scratch();          // u_ = G_W^{-1} beta_W
  void row_values_from_multipliers();       // val_ = r0 + sum_j u_j sign_j G(:, row_j)
  void primal_from_multipliers();           // x_ = x0 + sum_j u_j sign_j P(:, row_j), val_ = C x_
  const QpResult& run(const std::vector<ActiveConstraint>* warm_start);
  const QpResult& iterate(const std::vector<ActiveConstraint>* warm_start);
  void finish(QpStatus status);
  // The KKT check of the current result; false with result_.message set on failure.
  bool optimality_holds();

  QpSettings settings_;
  QpProblem problem_;
  int me_ = 0, mi_ = 0, rows_ = 0;
  bool convex_ = false;
  QpStatus factor_status_ = QpStatus::kNotRun;  // kNotConvex / kIllConditioned when refused
  std::string factor_message_;
  std::vector<ActiveConstraint> recovery_set_;  // preallocated for the recovery solve
  double relative_primal_ = 0.0;                // set by finish(), read by optimality_holds()
  // Set up once per H and rows.
  Eigen::MatrixXd C_;     // rows x n: [E; A]
  Eigen::MatrixXd K_;     // (n + rows) x n: [H^{-1}; C H^{-1}]
  Eigen::MatrixXd P_;     // n x rows: H^{-1} C'
  Eigen::MatrixXd M_;     // n x rows: L^{-1} C' (the whitened normals)
  Eigen::MatrixXd G_;     // rows x rows: M'M = C H^{-1} C'
  // Workspace.
  Eigen::MatrixXd U_;     // upper Cholesky factor of the working set's Gram matrix (U'U)
  Eigen::VectorXd kf_, x0_, r0_, val_, x_, hx_, u_, wvec_, lvec_, rvec_, zvec_, tmp_, inv_scale_, inv_diag_;
  std::vector<double> eq_sign_;  // +-1: the side from which each equality is approached
  std::vector<int> active_;   // constraint ids, size q
  std::vector<char> is_active_;
  int q_ = 0;
  QpResult result_;
};

}  // namespace tubempc
