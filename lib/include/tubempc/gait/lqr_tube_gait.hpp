// The LQR-pre-stabilised tube gait of paper Sec. 3 (DESIGN §3.1), per axis, on a plane plan:
//   u = F (x - x_ref) + u_ref + c,  e = x - x_ref,  e+ = Phi e + B c + D w,
//   cost sum_{j<N} Psi c_j^2,  ZMP rows  box_lower(k+j) - z_ref(k+j) + h_{R_j}(-C') <= C e_j
//                                       <= box_upper(k+j) - z_ref(k+j) - h_{R_j}(C'),  j = 1..N,
// where C = [0 0 1] (the ZMP), R_j the reachable sets of the error dynamics and (x_ref, u_ref)
// the exact discrete LIP trajectory that follows the box centres (lip_reference). The error obeys
// the same LTI dynamics wherever the robot is, so R_j, and hence the tightening, is the same at
// every sample; only the box moves. The QP is solved in stage form (StageQpSolver).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "tubempc/gait/axis_controller.hpp"
#include "tubempc/gait/sampled_plan.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/mpc/shifted_plan.hpp"
#include "tubempc/qp/stage_qp.hpp"

namespace tubempc {

struct LqrTubeOptions {
  int horizon = 100;
  double psi = 10.0;           // the cost sum Psi c^2 (paper Sec. 3.2)
  double state_weight = 1.0;   // LQR Q = state_weight I_3
  double input_weight = 0.01;  // LQR R
  bool restriction = true;     // false: the nominal MPC (bounds not tightened)
  // The ZMP rows' 1-norm condition number above which the axis is refused (IllConditionedError):
  // the rows' gradients in c form the lower-triangular Toeplitz matrix T of g_k = C Phi^k B, and
  // the CoM's unstable mode e^{omega delta} is a zero of that output, so cond(T) grows like
  // e^{omega delta N} (omega = 3.5, delta = 0.01: 1.7e2 at N = 100, 2e5 at 300, 4e7 at 450,
  // 7e9 at 600). The QP's Gram matrix has cond(T)^2: above about 1e6 the dual active set no
  // longer passes its KKT check on hard states and at N = 600 it ran 12 000 iterations per step.
  double max_row_condition = 1e6;
  bool IsValid(std::string* why) const;
};

// Where the restricted ZMP bounds are empty: the first sample k and prediction step j with
// box width(k + j) < h_{R_j}(C') + h_{R_j}(-C').
struct EmptyRestriction {
  int sample = -1, step = -1;
  double width = 0.0, tightening = 0.0;
  std::string describe(double dt) const;
};

// One axis of the gait controller. Immutable model data plus the workspace of its QP.
class LqrTubeAxis : public GaitAxisController {
 public:
  // axis 0 (x) or 1 (y) of `plan`. Throws DegenerateSetError (the message of
  // EmptyRestriction::describe) when the restricted bounds are empty somewhere along the plan.
  LqrTubeAxis(const SampledPlan& plan, int axis, double omega, const AxisDisturbance& disturbance,
              const LqrTubeOptions& options);

  // The input at sample k for the measured state x (the QP in stage form). Rule when the QP is
  // not OPTIMAL: apply the previous plan shifted by one (c = previous c_1, c_2, ..., then 0: the
  // LQR alone) and report the status. Does not allocate (tested under EIGEN_RUNTIME_NO_MALLOC).
  const AxisStepResult& step(int k, const Eigen::Vector3d& x) override;

  // The ZMP bounds along the horizon at sample k, before and after the restriction (j = 1..N),
  // in absolute coordinates (Figure 4).
  void horizon_bounds(int k, Eigen::VectorXd* lower, Eigen::VectorXd* upper, Eigen::VectorXd* restricted_lower,
                      Eigen::VectorXd* restricted_upper) const override;
  // The QP at sample k in condensed form (for the dense solver and the oracle).
  QpProblem condensed_qp(int k, const Eigen::Vector3d& x) const override;
  std::string describe_restriction(int k) const override;
  const QpResult& last_qp() const { return solver_.result(); }
  // The ZMP rows' bounds of the QP the last step() solved (j = 1..N, on C e_j: relative to the
  // reference's ZMP), as the solver was given them.
  const Eigen::VectorXd& solved_lower() const { return lo_; }
  const Eigen::VectorXd& solved_upper() const { return hi_; }

  double omega() const override { return omega_; }
  const LtiSystem& model() const { return model_; }
  const LqrSolution& lqr() const { return lqr_; }
  // h_{R_j}(C') and h_{R_j}(-C'), j = 0..N.
  const Eigen::VectorXd& tightening_upper() const { return tight_up_; }
  const Eigen::VectorXd& tightening_lower() const { return tight_lo_; }
  const Eigen::MatrixXd& reference_states() const override { return ref_states_; }  // padded x 3
  const Eigen::VectorXd& reference_inputs() const { return ref_inputs_; }  // padded - 1
  const LqrTubeOptions& options() const { return options_; }
  // The first empty restriction along the plan (nullopt: none); computed without throwing.
  static std::optional<EmptyRestriction> find_empty_restriction(const SampledPlan& plan, int axis,
                                                                const Eigen::VectorXd& tight_up,
                                                                const Eigen::VectorXd& tight_lo);

 private:
  // The restricted ZMP rows of prediction steps 1..N at sample k, relative to the reference's ZMP.
  void tightened_bounds(int k, Eigen::VectorXd& lower, Eigen::VectorXd& upper) const;
  void fill_bounds(int k);
  void check_row_condition() const;  // IllConditionedError above options_.max_row_condition
  int axis_ = 0, N_ = 0, padded_ = 0;
  double omega_ = 0.0;
  LqrTubeOptions options_;
  LtiSystem model_;
  LqrSolution lqr_;
  Eigen::VectorXd box_lower_, box_upper_, zref_;
  Eigen::VectorXd tight_up_, tight_lo_;
  Eigen::MatrixXd ref_states_;
  Eigen::VectorXd ref_inputs_;
  StageQpSolver solver_;
  // Workspace.
  Eigen::VectorXd lo_, hi_, e0_;
  ShiftedPlan previous_c_;  // the fallback of step()
  AxisStepResult result_;
};

}  // namespace tubempc
