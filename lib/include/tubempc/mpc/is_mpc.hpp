// The IS-MPC QP of DESIGN §4 (Scianca et al.) on one axis: no pre-stabiliser, the inputs are
// the ZMP velocities u_0..u_{N-1}, the ZMP z_i = x_z + delta sum_{j<i} u_j (i = 1..N) stays in
// the sampled support-polygon bounds, and the stability (boundedness) equality
//   ((1-lambda)/omega) sum_{i<N} lambda^i u_i = x_u - x_z - ((1-lambda)/omega) sum_{i>=N} lambda^i u~_i
// holds with lambda = exp(-omega delta), x_u = x_c + xdot_c / omega.
// Cost: J = Psi sum u_i^2 + beta sum_{i=1..N} (z_i - z_ref(k+i))^2 (beta = 0: the paper's).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "tubempc/mpc/shifted_plan.hpp"
#include "tubempc/mpc/zmp_schedule.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/qp_problem.hpp"
#include "tubempc/qp/tridiagonal_qp.hpp"

namespace tubempc {

// How the inputs beyond the horizon enter the stability constraint.
enum class IsMpcTail {
  kTruncated,     // u~ = 0
  kPeriodic,      // the horizon repeats: right side (1 - lambda^N)(x_u - x_z)
  kAnticipative,  // u~ from the reference ZMP through the footsteps previewed past the horizon
};

// What a step applies when its QP is infeasible (no ZMP plan inside the bounds meets the
// stability equality from the state given).
enum class IsMpcInfeasibleRule {
  kPreviousPlan,   // the previous plan shifted by one step (mpc/shifted_plan.hpp): open loop
  kNearestBounded, // the plan inside the bounds nearest to the equality: every ZMP of the horizon on
                   // the bound the DCM runs towards (exact: the equality's coefficients in the ZMP
                   // positions are all positive)
};

struct IsMpcOptions {
  double omega = 0.0;
  double delta = 0.0;
  int horizon = 0;
  double input_weight = 10.0;        // Psi
  double zmp_tracking_weight = 0.0;  // beta
  IsMpcTail tail = IsMpcTail::kAnticipative;
  IsMpcInfeasibleRule on_infeasible = IsMpcInfeasibleRule::kPreviousPlan;
  bool IsValid(std::string* why) const;
};

// The restricted IS-MPC (paper Sec. 4, DESIGN §4): the ZMP bound of prediction step n tightened
// by h_{R_n}(+-C'), R_n = (+)_{i<n} A^i D W with the *open-loop* LIP A (no pre-stabiliser, so
// R_n grows like e^{omega n delta} and the restricted sets run empty). The paper's rule: the
// last non-empty set's restriction is held for the steps beyond it. Per sample k of the
// schedule, hold(k) = the largest h in 0..N such that every step n = 1..N of the horizon keeps
// a non-empty restricted box Y(k+n) (-) C R_{min(n, h)} (the boxes move along the gait, so the
// hold is applied to each step's own box; h is the paper's "sets exist for the first h
// predictions").
struct IsMpcRestriction {
  Eigen::VectorXd tight_upper, tight_lower;  // h_{R_n}(C'), h_{R_n}(-C'), n = 0..N
  std::vector<int> hold;                     // per schedule sample: h(k)
  int first_empty_step = -1;                 // the first n with tight_upper + tight_lower > the narrowest box (-1: none)
  int min_hold() const;
};
// D discrete (3 x 1), W = [w_lower, w_upper]. Throws InvalidValueError for bad sizes or values.
IsMpcRestriction is_mpc_restriction(double omega, double delta, int horizon, const Eigen::Vector3d& D_discrete,
                                    double w_lower, double w_upper, const ZmpSchedule& schedule);

// Immutable: the matrices of the dense QP are fixed; only the vectors depend on (x, k).
class IsMpcQp {
 public:
  // `schedule` gives the ZMP bounds and reference at t_k; indices past its end hold its last
  // sample. With `restriction` the bounds are tightened as above. Throws InvalidValueError
  // naming the option.
  IsMpcQp(IsMpcOptions options, ZmpSchedule schedule, std::optional<IsMpcRestriction> restriction = std::nullopt);
  const std::optional<IsMpcRestriction>& restriction() const { return restriction_; }
  // The (restricted) ZMP bounds of prediction step n = 1..N at sample k.
  double lower_bound(Eigen::Index k, int n) const;
  double upper_bound(Eigen::Index k, int n) const;

  const IsMpcOptions& options() const { return options_; }
  const ZmpSchedule& schedule() const { return schedule_; }
  double lambda() const { return lambda_; }

  // Dense QP in u: H, E, A from the template, vectors for state x = (x_c, xdot_c, x_z) at k.
  const QpProblem& dense_template() const { return template_; }
  void fill_dense_vectors(const Eigen::Vector3d& x, Eigen::Index k, QpProblem* qp) const;
  QpProblem dense(const Eigen::Vector3d& x, Eigen::Index k) const;

  // The same QP in the ZMP positions z_1..z_N (tridiagonal H, simple bounds, one equality).
  void fill_zmp_form(const Eigen::Vector3d& x, Eigen::Index k, TridiagonalQp* qp) const;
  TridiagonalQp zmp_form(const Eigen::Vector3d& x, Eigen::Index k) const;
  // u_i = (z_{i+1} - z_i) / delta with z_0 = x_z; the second form writes into u (sized as z: no
  // allocation).
  Eigen::VectorXd inputs_from_zmp(const Eigen::VectorXd& z, double x_z) const;
  void inputs_from_zmp(const Eigen::VectorXd& z, double x_z, Eigen::VectorXd* u) const;

  // The cost J(u) including the constant terms, identical for both forms.
  double cost(const Eigen::VectorXd& u, const Eigen::Vector3d& x, Eigen::Index k) const;
  // Right side of the stability equality (the coefficient row is ((1-lambda)/omega) lambda^i).
  double stability_rhs(const Eigen::Vector3d& x, Eigen::Index k) const;

 private:
  double bound_at(const Eigen::VectorXd& v, Eigen::Index k) const;
  IsMpcOptions options_;
  ZmpSchedule schedule_;
  std::optional<IsMpcRestriction> restriction_;
  double lambda_ = 0.0;
  QpProblem template_;
  Eigen::VectorXd tail_weights_;  // lambda^i, i = 0..N-1
};

// Receding-horizon IS-MPC: the structured (ZMP-position) solver warm-started from the previous
// bound states shifted by one step (it repairs or restarts a bad warm set itself and decides
// infeasibility exactly), with the dense Goldfarb-Idnani solver as fallback only when the
// structured iteration does not settle (MAX_ITERATIONS) or H is not positive definite. Infeasible
// steps follow options().on_infeasible: the previous plan's next input (0 if there is none), or
// the first input of the nearest bounded plan (status still kInfeasible, `nearest_bounded` set).
class IsMpcController {
 public:
  explicit IsMpcController(const IsMpcQp& qp);
  struct Step {
    double input = 0.0;       // u_0 applied
    QpStatus status = QpStatus::kNotRun;
    bool used_fallback = false;
    bool nearest_bounded = false;  // infeasible, and the nearest bounded plan's input applied
    double equality_miss = 0.0;    // that plan's E u - e (m; 0 otherwise)
    int iterations = 0;
    double solve_time = 0.0;  // seconds
    double cost = 0.0;        // J of the plan (NaN if infeasible)
  };
  Step step(const Eigen::Vector3d& x, Eigen::Index k);
  const Eigen::VectorXd& plan() const { return plan_.plan(); }  // u_0..u_{N-1}: the last feasible solve, shifted since

 private:
  const IsMpcQp& qp_;
  TridiagonalQp structured_;
  TridiagonalQpSolver structured_solver_;
  QpProblem dense_;
  DenseQpSolver dense_solver_;
  bool dense_available_ = false;  // false above the dense solver's size limit
  std::vector<signed char> warm_;
  ShiftedPlan plan_;  // the fallback (mpc/shifted_plan.hpp)
};

// Nominal closed loop of the exact LIP (lip_discrete_closed_form) under IsMpcController from x0
// for `steps` samples; returns the states x_0..x_steps and the per-step records.
struct IsMpcWalk {
  std::vector<Eigen::Vector3d> states;
  std::vector<IsMpcController::Step> steps;
  int fallbacks = 0;    // steps the dense solver had to answer
  int infeasible = 0;   // steps whose QP is infeasible (the documented rule applied)
};
IsMpcWalk simulate_is_mpc_nominal(const IsMpcQp& qp, const Eigen::Vector3d& x0, Eigen::Index steps);

}  // namespace tubempc
