// IS-MPC on a plane plan, per axis (paper Sec. 4, DESIGN §4): no pre-stabiliser, the
// stability (boundedness) equality, the ZMP boxes of the sampled plan, nominal or restricted by
// the reachable sets of the open-loop LIP with the hold rule (IsMpcRestriction). The structured
// ZMP-position solver serves both (the restriction only moves the bounds).
#pragma once

#include <memory>

#include "tubempc/gait/lqr_tube_gait.hpp"
#include "tubempc/mpc/is_mpc.hpp"

namespace tubempc {

struct IsMpcGaitOptions {
  int horizon = 100;
  double input_weight = 10.0;        // Psi
  double zmp_tracking_weight = 0.0;  // beta (0: the paper's cost)
  IsMpcTail tail = IsMpcTail::kAnticipative;
  IsMpcInfeasibleRule on_infeasible = IsMpcInfeasibleRule::kPreviousPlan;
  bool restriction = true;
  bool IsValid(std::string* why) const;
};

// The axis's ZMP schedule (box and centre) of a sampled plan.
ZmpSchedule axis_schedule(const SampledPlan& plan, int axis);

class IsMpcAxis : public GaitAxisController {
 public:
  // D discrete; W = [d.lower, d.upper]; options.restriction: the reachable-set restriction with
  // the hold rule (is_mpc_restriction). Throws InvalidValueError for bad options.
  IsMpcAxis(const SampledPlan& plan, int axis, double omega, const AxisDisturbance& d, const IsMpcGaitOptions& options);
  // Any other restriction of the ZMP bounds (tightening per prediction step and hold per sample),
  // e.g. linear_is_mpc_restriction; nullopt: nominal. options.restriction is ignored.
  IsMpcAxis(const SampledPlan& plan, int axis, double omega, const IsMpcGaitOptions& options,
            std::optional<IsMpcRestriction> restriction);
  // The IS-MPC input at sample k. Rule when the QP is not OPTIMAL: options.on_infeasible
  // (IsMpcController::step), reported in the status.
  const AxisStepResult& step(int k, const Eigen::Vector3d& x) override;
  const Eigen::MatrixXd& reference_states() const override { return ref_states_; }
  double omega() const override { return omega_; }
  void horizon_bounds(int k, Eigen::VectorXd* lower, Eigen::VectorXd* upper, Eigen::VectorXd* restricted_lower,
                      Eigen::VectorXd* restricted_upper) const override;
  QpProblem condensed_qp(int k, const Eigen::Vector3d& x) const override { return qp_->dense(x, Eigen::Index(k)); }
  std::string describe_restriction(int k) const override;
  const IsMpcQp& qp() const { return *qp_; }

 private:
  double omega_;
  std::unique_ptr<IsMpcQp> qp_;  // the controller keeps a reference: a stable address
  std::unique_ptr<IsMpcController> controller_;
  Eigen::MatrixXd ref_states_;
  AxisStepResult result_;
};

// A restriction that does not come from reachable sets: each bound of prediction step n moves in
// by shrink * n / N (n = 0..N), at every sample (hold = N). Throws DegenerateSetError naming the
// first sample and step where a box is narrower than 2 shrink n / N.
IsMpcRestriction linear_is_mpc_restriction(double shrink, int horizon, const ZmpSchedule& schedule, double dt);

}  // namespace tubempc
