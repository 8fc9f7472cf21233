// The interface of a per-axis gait controller (every formulation of formulations/), its step
// result and the disturbance bound it is built for.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

// w in [lower, upper] entering the discrete model through D (3 x 1).
struct AxisDisturbance {
  Eigen::Vector3d D = Eigen::Vector3d::Zero();
  double lower = 0.0, upper = 0.0;
};

struct AxisStepResult {
  QpStatus status = QpStatus::kNotRun;
  double input = 0.0, c0 = 0.0;
  int iterations = 0, active = 0;
  double solve_time = 0.0;  // seconds (the QP)
  bool used_previous_plan = false;  // the QP was not OPTIMAL: the rule of step() applied
  // The disturbance estimate d^ this step compensated (a compensated formulation's observer,
  // gait/compensated_axis.hpp); NaN: the controller has no observer.
  double disturbance_estimate = std::numeric_limits<double>::quiet_NaN();
  // The objective of condensed_qp(k, x) at the solution (NaN: the controller does not report it).
  double objective = std::numeric_limits<double>::quiet_NaN();
};

// What every tool needs of a per-axis gait controller (the LQR tube, the IS-MPC variants, and any
// formulation registered in formulations/registry.hpp): the closed loop steps it, `sets` and
// `compare` read its restricted bounds, `run --dump-qp` and the oracle tests read its QP. No tool
// downcasts to a concrete controller.
class GaitAxisController {
 public:
  virtual ~GaitAxisController() = default;
  virtual const AxisStepResult& step(int k, const Eigen::Vector3d& x) = 0;
  // The nominal trajectory (padded samples x 3) that the DCM check compares with.
  virtual const Eigen::MatrixXd& reference_states() const = 0;
  virtual double omega() const = 0;
  // The ZMP bounds of prediction steps j = 1..N at sample k, before and after the restriction,
  // in absolute coordinates (equal for a nominal formulation).
  virtual void horizon_bounds(int k, Eigen::VectorXd* lower, Eigen::VectorXd* upper, Eigen::VectorXd* restricted_lower,
                              Eigen::VectorXd* restricted_upper) const = 0;
  // The QP that step(k, x) solves, in condensed form (the dense solver, the exact oracle, --dump-qp).
  virtual QpProblem condensed_qp(int k, const Eigen::Vector3d& x) const = 0;
  // One line on the restriction at sample k (what it tightens, by how much), for `tubempc sets`.
  virtual std::string describe_restriction(int k) const = 0;
  // The plant's measurement of this axis at sample k (CoM, CoM velocity, ZMP), given before
  // step(k, seen) by the closed loop; seen (the state the MPC steps on) may be the plant's estimate.
  // A controller that reads only the state it steps on ignores it (every one but an observer told
  // to measure the plant, ObserverOptions::measure_plant).
  virtual void measure(int k, const Eigen::Vector3d& measured) {
    (void)k;
    (void)measured;
  }
  // What step(k, x) does to the controller's own state, without solving, for a replay of a logged
  // run (restriction_binding): `previous_input` is the input applied between k - 1 and k. A
  // controller without state (every MPC here) ignores it; an observer (CompensatedAxis) updates.
  virtual void observe(int k, const Eigen::Vector3d& x, double previous_input) {
    (void)k;
    (void)x;
    (void)previous_input;
  }
};

}  // namespace tubempc
