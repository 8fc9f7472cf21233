// Convex QPs with a positive semidefinite H (DenseQpSolver's SINGULAR_HESSIAN), by the proximal
// point method (Rockafellar 1976; the outer loop DAQP uses for semidefinite problems):
//   x_{k+1} = argmin_x 1/2 x'Hx + f'x + eps/2 |x - x_k|^2   s.t.  E x = e,  l <= A x <= u,
// each step a strictly convex QP with Hessian H + eps I and linear term f - eps x_k, solved by one
// DenseQpSolver (H + eps I factorised once per eps, see below; update_vectors per step, each step cold:
// see proximal_qp_solver.cpp). With the step's multipliers (y, z) the original problem's
// stationarity residual is
//   H x_{k+1} + f + E'y + A'z = r_step - eps (x_{k+1} - x_k)        (r_step: the step's own residual),
// so a fixed point is a KKT point of the original problem; the loop stops once
// eps |x_{k+1} - x_k|_inf <= 1e-3 optimality_tolerance max(1, |f|_inf, |Hx|_inf) and the original
// KKT gate holds (a step whose own gate failed narrowly, INACCURATE, is still a step), and x is reported
// OPTIMAL only after the KKT gate on the original data (kkt_residuals: primal, stationarity,
// multiplier signs, complementarity, each <= optimality_tolerance); eps is not in that gate.
// eps falls from eps_0 = max(eps_min, 1e-2 max(1, |H|_max, |f|_max)) by 10 per step to eps_min =
// regularization max(1, max_ij |H_ij|) (a continuation: the first steps' unconstrained minimisers
// -(H + eps I)^{-1}(f - eps x_k) stay near x_k; from eps_min alone they lay |f| / eps_min away,
// about 1e7, and Goldfarb-Idnani lost the active set on the way). Once a step's working set W repeats the previous
// one, the original problem's KKT system on W,
//   [H  C_W'; C_W  0] [x; lambda] = [-f; b_W],
// is solved directly (complete orthogonal decomposition: the minimum-norm solution where a face
// of minimisers makes it singular) and taken when it passes the gate at 1e-3 optimality_tolerance:
// the proximal steps find the active set, the polish removes eps's slow tail and the steps'
// rounding (a far unconstrained start costs digits in Goldfarb-Idnani).
// Unbounded below: the steps then settle on a direction d = x_{k+1} - x_k with
//   H d = 0,  f'd < 0,  E d = 0,  a_i'd >= 0 where l_i is finite,  a_i'd <= 0 where u_i is finite,
// which certifies that x + t d stays feasible for all t >= 0 while the objective falls as t f'd.
// A step that did not shrink to half the previous one is tested: projected onto the null space of
// H, E and the rows it runs along (the step's working set, and rows with |a'd| <= 1e-6 |a|; an
// SVD), which removes the steps' rounding and the slow tail of their curved part,
// then each condition is checked on the original data for the projection r / |r|_inf (relative
// tolerance 1e-9 of the data's scale); the status is then UNBOUNDED, `unbounded_direction` = r.
// A step that fails, or ends INACCURATE with a relative KKT residual of its own problem above
// 1e-6 (Goldfarb-Idnani from a far unconstrained start can end on a wrong working set, |x| 1e9 in
// a box), is not taken: it is retried from the same centre with eps ten times larger, which is
// the continuation's floor from then on (eps_raises()). A drifting step that the projection above
// cannot certify (it keeps rows active that the ray leaves) is certified through the nearest ray
// of the recession cone: min |r - d|^2 over null(H) and null(E) with the rows' recession signs
// and f'r <= f'd / 2, a small strictly convex QP, then the same checks on the data.
// With the working set repeated and a step that does not shrink, the steps drift along a flat
// direction at |g| / eps per step; the centre then jumps to the minimiser of the objective on that
// segment within the rows (drift_jumps()), a proximal centre, not an answer.
// Measured on verification/support/random_semidefinite_qp: of seeds 1..70000 of the bounded
// n = 15..40 draws and 1..60000 of the unbounded ones, every draw is answered (before the retry,
// the cone certificate and the jump, 37 of 30000 and 33 of 20000 ended in MAX_ITERATIONS or
// ILL_CONDITIONED). MAX_ITERATIONS stays possible and is an honest status, never a wrong OPTIMAL.
#pragma once

#include <string>
#include <vector>

#include "tubempc/qp/dense_qp_solver.hpp"

namespace tubempc {

struct ProximalSettings {
  double regularization = 1e-4;  // eps relative to max(1, |H|_max)
  int max_outer_iterations = 200;
  bool IsValid(std::string* why) const;
};

class ProximalQpSolver {
 public:
  explicit ProximalQpSolver(QpSettings settings = {}, ProximalSettings proximal = {});
  // Copies the problem and sets up the step solver on H + eps I. H must be symmetric positive
  // semidefinite: a negative eigenvalue gives NOT_CONVEX in every solve's result.
  void setup(const QpProblem& problem);
  const QpResult& solve();
  const QpResult& result() const { return result_; }
  double eps() const { return eps_; }
  int outer_iterations() const { return outer_; }
  // How often the last solve raised eps after a step that failed or ended far from its own KKT
  // point (INACCURATE with a relative KKT residual above 1e-6): the step is retried from the same
  // centre with eps ten times larger, which is the continuation's floor from then on.
  int eps_raises() const { return eps_raises_; }
  // How often the last solve jumped along a drift (see above).
  int drift_jumps() const { return drift_jumps_; }

 private:
  // The cleaned ray of a step, when it certifies unboundedness (see above).
  bool unbounded_certificate(const Eigen::VectorXd& step, const std::vector<ActiveConstraint>& working,
                             Eigen::VectorXd* ray) const;
  // r (|r|_inf = 1) satisfies H r = 0, f'r < 0, E r = 0 and every row's recession sign on the
  // original data, each to a relative 1e-9.
  bool is_certified_ray(const Eigen::VectorXd& r) const;
  // An orthonormal basis of null(H) and null(E) (scaled rows, an SVD), computed on first use after
  // setup() and kept: every drifting step's cone certificate works in it.
  const Eigen::MatrixXd& recession_basis() const;
  // Along a drifting step d from x: the t > 0 that minimises the objective on x + t d within every
  // row (the first row it would cross bounds it), 0 when d is no descent direction. The point is a
  // proximal centre, not an answer: the next step restores E x = e to its own rounding.
  double drift_jump(const Eigen::VectorXd& x, const Eigen::VectorXd& d) const;
  // The working set's KKT system of the original H solved directly (see above); true and the
  // result's x, y, z set when it passes the KKT gate at 1e-3 optimality_tolerance.
  bool polish(const std::vector<ActiveConstraint>& working);
  // result_'s objective, primal and dual residuals, on the original problem, of its x, y, z (NaN for
  // an x that is not finite): every status reports the point it returns.
  void report_point();

  QpSettings settings_;
  ProximalSettings proximal_;
  void set_eps(double eps);  // the step solver set up on H + eps I
  QpProblem problem_, regularized_;
  double eps_floor_ = 0.0, eps_start_ = 0.0;
  DenseQpSolver step_;
  double eps_ = 0.0;
  int outer_ = 0;
  int eps_raises_ = 0;
  int drift_jumps_ = 0;
  QpStatus refused_ = QpStatus::kNotRun;  // kNotConvex when H has a negative eigenvalue
  std::string refused_message_;
  Eigen::VectorXd center_, shifted_f_;
  mutable Eigen::MatrixXd recession_basis_;  // recession_basis(), valid when recession_basis_ready_
  mutable bool recession_basis_ready_ = false;
  QpResult result_;
};

// The dense method's answer to any convex QP: DenseQpSolver (Goldfarb-Idnani) when H is
// positive definite, the proximal loop above when DenseQpSolver finds H singular and positive
// semidefinite (SINGULAR_HESSIAN). `tubempc qp-solve` and Python's solve_qp(p, "dense") call it.
QpResult solve_dense_qp(const QpProblem& problem, const QpSettings& settings = {},
                        const ProximalSettings& proximal = {});

}  // namespace tubempc
