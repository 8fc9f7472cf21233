// The restricted MPC of an LTI system in stage form, solved without condensing:
//   min sum_k c_k' Psi c_k   s.t.  e_{k+1} = Phi e_k + B c_k (e_0 given),
//                                  lower_r <= a_r' e_{s(r)} + b_r' c_{s(r)} <= upper_r  for every row r,
// each row living at one stage s(r) in 0..N (b_r = 0 at s = N, where no c exists).
// Method: the dual active-set method of Goldfarb & Idnani (1983) on v = L' c (2 Psi = L L' per
// stage), where the objective is 1/2 |v|^2 and c = 0 is the unconstrained optimum (the start:
// no cold/warm distinction, no phase 1). Only the stage structure is used: a row's gradient is
// one adjoint recursion (B' (Phi')^j a), the slacks of all rows one forward simulation, the
// working set a Cholesky factor of the Gram matrix of its rows (|A| x |A|, appended in
// O(|A| N m), downdated by Givens rotations). An iteration costs O(N n (n + m) + rows (n + m) +
// |A| N m); the condensed N m x N m Hessian and the rows x N m constraint matrix never exist.
// OPTIMAL only after the KKT conditions were re-evaluated from scratch (a fresh simulation of
// the returned c); INFEASIBLE only with a checked Farkas combination (see infeasibility_radius).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

struct StageQpProblem {
  Eigen::MatrixXd Phi;   // n x n
  Eigen::MatrixXd B;     // n x m
  Eigen::MatrixXd Psi;   // m x m, symmetric positive definite
  int horizon = 0;       // N: c_0..c_{N-1}, e_0..e_N
  std::vector<int> row_stage;  // s(r) in 0..N
  Eigen::MatrixXd row_state;   // rows x n: a_r'
  Eigen::MatrixXd row_input;   // rows x m: b_r' (zero rows at stage N)
  Eigen::Index num_rows() const { return row_state.rows(); }
};

struct StageQpOptions {
  double primal_tolerance = 1e-9;     // absolute, in the rows' units (deviation coordinates)
  double dual_tolerance = 1e-9;       // stationarity, relative to max(1, |H c|, |L| sum |z_i| |a_i|)
  double dependency_tolerance = 1e-12;  // |z|^2 <= this |a_p|^2: a_p lies in the working set's span
  // INFEASIBLE means: no c with |L'c| below this radius (2 Psi = L L' per stage) satisfies the
  // rows. A combination of rounded rows leaves a residual z and excludes only |L'c| < -y'b / |z|;
  // below this radius the row is added by a primal step instead (or INACCURATE when the
  // working set is full).
  double infeasibility_radius = 1e6;
  int max_iterations = 0;             // 0: 10 (rows + N m) + 50
  // Single input (m = 1): when the last solution was a vertex (N active rows, one fixing each
  // c_k), try the previous working set shifted by one stage first: c from one forward pass,
  // the multipliers from one backward (adjoint) pass, both O(N n^2); accepted only if every row
  // holds and every multiplier has its sign (a full KKT check), otherwise the cold dual method runs.
  bool vertex_warm_start = true;
  bool IsValid(std::string* why) const;
};

class StageQpSolver {
 public:
  // Throws DimensionError (sizes named), InvalidValueError (a stage outside 0..N, an input
  // coefficient at stage N, a non-finite entry, Psi not positive definite).
  StageQpSolver(StageQpProblem problem, StageQpOptions options = {});

  // Solves for the initial deviation e0 and the row bounds (+-inf allowed, lower <= upper).
  // The result lives in a preallocated workspace (valid until the next call); it does not
  // allocate (checked under EIGEN_RUNTIME_NO_MALLOC). x = c stacked (N m); z_inequality signed
  // multipliers (> 0 upper, < 0 lower) of the KKT system H c + A' z = 0 with H = 2 Psi per stage.
  const QpResult& solve(const Eigen::VectorXd& e0, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  const QpResult& result() const { return result_; }

  // Row values a_r' e_s + b_r' c_s of a given c from e0 (one simulation; allocates).
  Eigen::VectorXd row_values(const Eigen::VectorXd& e0, const Eigen::VectorXd& c) const;
  // The gradient of row r with respect to c (N m; allocates): what the condensed matrix would hold.
  Eigen::VectorXd row_gradient(Eigen::Index r) const;
  // The condensed QP (H = 2 Psi per stage, A = the gradients), for the dense solver and the oracle.
  QpProblem condensed(const Eigen::VectorXd& e0, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const;

  const StageQpProblem& problem() const { return p_; }
  const StageQpOptions& options() const { return options_; }
  int active_capacity() const { return cap_; }
  int vertex_warm_starts() const { return vertex_hits_; }  // solves answered by the vertex warm start

 private:
  void gradient_v(Eigen::Index r, double sign, double* out) const;  // sign * L^{-1} blocks of row r's gradient
  void simulate_rows(const double* e0, const double* c, double* values) const;
  void v_to_c(const double* v, double* c) const;
  double dot_active(int i, const double* a, int len) const;
  void drop_active(int k);
  void cholesky_solve(Eigen::VectorXd* x) const;  // S x = x on the working set
  void polish(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const double* reference_values);
  bool check_and_finish(const Eigen::VectorXd& e0, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);
  bool try_vertex(const Eigen::VectorXd& e0, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  StageQpProblem p_;
  StageQpOptions options_;
  Eigen::Index n_ = 0, m_ = 0, rows_ = 0, nv_ = 0;
  int N_ = 0, cap_ = 0, max_iterations_ = 0;
  Eigen::MatrixXd Linv_;             // L^{-1}, 2 Psi = L L'
  Eigen::MatrixXd L_;                // L
  std::vector<int> order_;           // rows sorted by stage
  std::vector<int> stage_begin_;     // order_[stage_begin_[k] .. stage_begin_[k+1]) at stage k
  Eigen::VectorXd grad_norm_;        // |L^{-1} gradient| per row (0: the row does not depend on c)
  Eigen::VectorXi grad_len_;         // entries of the gradient that can be nonzero
  // Vertex warm start (m = 1): the c_k a row fixes (-1: none) and its coefficient on c_k; the
  // same row one stage earlier (-1: none).
  std::vector<int> fixes_, prev_row_;
  Eigen::VectorXd fix_coef_;
  std::vector<ActiveConstraint> warm_;
  std::vector<int> vertex_row_;
  std::vector<signed char> vertex_sign_;
  Eigen::VectorXd vertex_c_, vertex_z_, lam_a_, lam_b_;
  int vertex_hits_ = 0;
  // Workspace.
  Eigen::MatrixXd act_;              // nv x cap: the working set's rows (v-space, signed)
  Eigen::MatrixXd chol_;             // cap x cap: lower Cholesky factor of their Gram matrix
  Eigen::VectorXd mu_, rvec_, wvec_;
  std::vector<int> act_row_, act_len_;
  std::vector<signed char> act_sign_;
  std::vector<signed char> is_active_;  // per one-sided constraint 2 r + (upper ? 0 : 1)
  int nact_ = 0;
  Eigen::VectorXd v_, z_, ap_, values_, dvalues_, hc_, free_;
  mutable Eigen::VectorXd dc_, traj_, lam_, lam2_;  // scratch of the const recursions
  QpResult result_;
};

}  // namespace tubempc
