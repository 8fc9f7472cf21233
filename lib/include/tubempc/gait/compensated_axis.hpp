// Disturbance compensation around any per-axis gait controller (DESIGN §9): the observer's
// estimate d^ is held over the horizon and removed from the model exactly, by a state shift and
// an input offset:
//   x~ = x + s d^,   u = u_inner(x~) - alpha d^,   alpha = D_z / B_z,   (A - I) s = D - B alpha, s_z = 0,
// so that with d constant x~+ = A x~ + B u_inner: the inner MPC's nominal prediction is exact, its
// ZMP (x~_z = x_z) is the true ZMP, and its error dynamics see only w - d^ (the tube's W~ bounds
// that deviation: a restricted inner controller is built for W~, not W). For a push on xdot_c in
// continuous time s = (1/omega^2, 0, 0): the CoM leans against the push while the ZMP keeps its box.
//
// The observer runs in step(): at k = 0, or whenever k is not the previous call's k + 1 (a search
// over states, compare's feasibility grid), it restarts at x with its initial estimate.
#pragma once

#include <memory>

#include "tubempc/gait/axis_controller.hpp"
#include "tubempc/observer/disturbance_observer.hpp"

namespace tubempc {

class CompensatedAxis : public GaitAxisController {
 public:
  // A, B, D: the model's discrete LIP of this axis (D the observed disturbance's direction).
  CompensatedAxis(std::unique_ptr<GaitAxisController> inner, const Eigen::Matrix3d& A, const Eigen::Vector3d& B,
                  const Eigen::Vector3d& D, double sample_time, const ObserverOptions& options);

  const AxisStepResult& step(int k, const Eigen::Vector3d& x) override;
  const Eigen::MatrixXd& reference_states() const override { return inner_->reference_states(); }
  double omega() const override { return inner_->omega(); }
  void horizon_bounds(int k, Eigen::VectorXd* lower, Eigen::VectorXd* upper, Eigen::VectorXd* restricted_lower,
                      Eigen::VectorXd* restricted_upper) const override {
    inner_->horizon_bounds(k, lower, upper, restricted_lower, restricted_upper);
  }
  // The inner QP at the shifted state x + s d^, d^ the estimate of the last step() (the initial
  // estimate before any).
  QpProblem condensed_qp(int k, const Eigen::Vector3d& x) const override;
  std::string describe_restriction(int k) const override;
  // The observer's part of step(k, x): restart (k = 0 or out of sequence) or update.
  void observe(int k, const Eigen::Vector3d& x, double previous_input) override;
  // Kept for the next step(k, x) when the observer measures the plant (options.measure_plant).
  void measure(int k, const Eigen::Vector3d& measured) override {
    measured_ = measured;
    measured_k_ = k;
  }

  const GaitAxisController& inner() const { return *inner_; }
  const DisturbanceObserverModel& observer_model() const { return model_; }
  double estimate() const { return estimate_; }
  const Eigen::Vector3d& state_shift() const { return shift_; }
  double input_offset() const { return alpha_; }

 private:
  std::unique_ptr<GaitAxisController> inner_;
  DisturbanceObserverModel model_;
  DisturbanceObserver observer_;
  Eigen::Vector3d shift_ = Eigen::Vector3d::Zero();
  double alpha_ = 0.0;
  int last_k_ = -2;
  double last_input_ = 0.0, estimate_ = 0.0;
  Eigen::Vector3d shifted_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d measured_ = Eigen::Vector3d::Zero();
  int measured_k_ = -1;
  AxisStepResult result_;
};

}  // namespace tubempc
