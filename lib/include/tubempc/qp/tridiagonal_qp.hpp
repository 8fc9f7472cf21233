// A structured QP:  min 1/2 z'Hz + f'z  s.t.  a'z = b (optional),  lower <= z <= upper,
// with H symmetric positive definite and tridiagonal. The IS-MPC QP of DESIGN §4 takes this
// form in the ZMP positions z_i = x_z(k+i) (the ZMP rows are prefix sums of u = dz/delta, so
// they become simple bounds and the u'u and tracking costs a tridiagonal H).
//
// Solved by a primal-dual active-set method (Hintermüller, Ito, Kunisch 2003, SIAM J. Optim.
// 13): each iteration fixes the bounded variables, solves the free tridiagonal blocks with the
// equality by two Thomas sweeps (O(n)), and updates the sets by z - g / diag(H) against the
// bounds. It stops when the sets repeat (then the KKT conditions are checked: OPTIMAL only if
// they hold to Settings::optimality_tolerance, else INACCURATE) or after max_iterations
// (status kMaxIterations: use the dense solver instead).
//
// Robustness (so that a warm start never fails where a cold start succeeds):
//  - infeasibility is decided first and exactly for this structure: a'z = b with box bounds
//    is feasible iff sum_i min(a_i l_i, a_i u_i) <= b <= sum_i max(a_i l_i, a_i u_i)
//    (tolerance feasibility_tolerance relative to the terms): status kInfeasible;
//  - a working set that leaves the equality no free variable is repaired by releasing the
//    bounded variable with the largest |a_i|;
//  - a warm start that does not settle within max_iterations is restarted cold once
//    (result.cold_restarts counts it);
//  - the problem is solved in coordinates relative to the midpoint of the first variable's
//    bounds, so the iterations and tolerances do not depend on where the robot is on the floor.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

struct TridiagonalQp {
  Eigen::VectorXd diagonal;      // n
  Eigen::VectorXd off_diagonal;  // n - 1: H(i, i+1) = H(i+1, i)
  Eigen::VectorXd f, lower, upper;
  bool has_equality = false;
  Eigen::VectorXd equality_row;  // a (n)
  double equality_rhs = 0.0;     // b
  Eigen::Index size() const { return diagonal.size(); }
  bool IsValid(std::string* why) const;
  double objective(const Eigen::VectorXd& z) const;
  // The same problem as a dense QpProblem (for the dense solver, the oracle and the tests).
  QpProblem to_dense() const;
};

struct TridiagonalQpResult {
  QpStatus status = QpStatus::kNotRun;
  Eigen::VectorXd z;
  double equality_multiplier = 0.0;  // KKT: Hz + f + mu a + nu = 0
  Eigen::VectorXd bound_multipliers; // nu: > 0 at the upper bound, < 0 at the lower bound
  std::vector<signed char> bound_state;  // -1 at lower, 0 free, +1 at upper
  double objective = 0.0;
  int iterations = 0;
  double primal_residual = 0.0, dual_residual = 0.0;
  double solve_time = 0.0;
  int cold_restarts = 0;             // warm starts abandoned for a cold start
  int repairs = 0;                   // bounds released so the equality keeps a free variable
  std::string message;               // why the status is not kOptimal (empty otherwise)
  std::string BriefReport() const;
};

class TridiagonalQpSolver {
 public:
  struct Settings {
    int max_iterations = 0;          // 0: 2 n + 20
    double feasibility_tolerance = 1e-10;
    // OPTIMAL only if the final point's primal residual (bounds, equality) and the free
    // variables' gradient are within this tolerance relative to max(1, |bounds|, |b|) and
    // max(1, |f|, |diag(H) z|); otherwise INACCURATE with the residuals in `message`.
    double optimality_tolerance = 1e-9;
    // Up to this n the reciprocal pivots of every block are kept in a table of n (n + 1) / 2
    // (filled on demand, reset when H changes): a solve then divides only where it meets a new block.
    Eigen::Index max_pivot_table_size = 512;
  };
  TridiagonalQpSolver() = default;
  explicit TridiagonalQpSolver(Settings s) : settings_(s) {}
  // Preallocates for problems of size n: solve() then does not allocate at size n, nor at a
  // smaller size once it has solved a problem of that size (the first resizes the result's vectors).
  void reserve(Eigen::Index n);
  // warm: bound states of a previous solution (e.g. shifted by one step), or empty.
  const TridiagonalQpResult& solve(const TridiagonalQp& qp, const std::vector<signed char>& warm = {});
  const TridiagonalQpResult& result() const { return result_; }

 private:
  bool solve_free(Eigen::Index n);  // fills z_, mu_ for the shifted problem
  const double* run_pivots(Eigen::Index s, Eigen::Index e);
  void prepare_pivots(const TridiagonalQp& qp);
  int iterate(Eigen::Index n, int max_iter, QpStatus* status);
  Settings settings_;
  const TridiagonalQp* qp_ = nullptr;
  double shift_ = 0.0, rhs_ = 0.0;    // z = z' + shift; a'z' = rhs_
  Eigen::VectorXd f_, lo_, hi_;       // f + H 1 shift, lower - shift, upper - shift
  Eigen::VectorXd lo_tol_, hi_tol_;   // lo_, hi_ widened by the feasibility tolerance
  Eigen::VectorXd z_, g_, w1_, w2_, cp_, d1_, d2_;
  std::vector<signed char> state_;
  std::vector<double> pivot_table_;   // row s: 1 / pivots of the blocks starting at s
  std::vector<int> pivot_rows_;       // how many of row s are filled
  Eigen::VectorXd table_diagonal_, table_off_diagonal_, scratch_pivots_;
  Eigen::Index table_n_ = -1;
  bool table_valid_ = false;
  double mu_ = 0.0;
  TridiagonalQpResult result_;
};

}  // namespace tubempc
