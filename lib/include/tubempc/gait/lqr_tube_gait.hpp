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
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "tubempc/gait/plane_plan.hpp"
#include "tubempc/gait/support_polygon.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/mpc/shifted_plan.hpp"
#include "tubempc/qp/stage_qp.hpp"
#include "tubempc/sets/reachable_sets.hpp"
#include "tubempc/qp/qp_problem.hpp"
#include "tubempc/sim/closed_loop.hpp"

namespace tubempc {

// The plan sampled at t_k = k dt: samples = floor(duration / dt) + 1 (k = 0..samples-1), and the
// arrays padded by `horizon` + 1 samples beyond, where the final double support is held (the
// robot standing). Per axis a (0: x, 1: y): the ZMP box and its centre (the reference ZMP path).
struct SampledPlan {
  double dt = 0.0;
  int samples = 0, horizon = 0;
  Eigen::MatrixXd box_lower, box_upper, zmp_reference;  // (samples + horizon + 1) x 2
  std::vector<ConvexPolygon> phase_polygons;            // the true support polygon of each phase
  std::vector<int> sample_phase;                        // per padded sample: its phase
  int padded() const { return int(box_lower.rows()); }
  const ConvexPolygon& polygon(int k) const { return phase_polygons[size_t(sample_phase[size_t(std::min(k, padded() - 1))])]; }
};
// Throws InvalidValueError for dt <= 0 or horizon < 1; validates the plan.
SampledPlan sample_plan(const PlanePlan& plan, double dt, int horizon);
// Refused before any allocation: a plan sampled into more than kMaxPlanSamples samples
// (ResourceLimitError naming sampling.delta).
inline constexpr long kMaxPlanSamples = 2000000;
void check_plan_samples(const PlanePlan& plan, double dt, int horizon);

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

// w in [lower, upper] entering the discrete model through D (3 x 1).
struct AxisDisturbance {
  Eigen::Vector3d D = Eigen::Vector3d::Zero();
  double lower = 0.0, upper = 0.0;
};

// Where the restricted ZMP bounds are empty: the first sample k and prediction step j with
// box width(k + j) < h_{R_j}(C') + h_{R_j}(-C').
struct EmptyRestriction {
  int sample = -1, step = -1;
  double width = 0.0, tightening = 0.0;
  std::string describe(double dt) const;
};

struct AxisStepResult {
  QpStatus status = QpStatus::kNotRun;
  double input = 0.0, c0 = 0.0;
  int iterations = 0, active = 0;
  double solve_time = 0.0;  // seconds (the QP)
  bool used_previous_plan = false;  // the QP was not OPTIMAL: the rule of step() applied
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

// The plant: the exact discrete LIP with its own omega* (DESIGN §5) and disturbance input.
struct GaitPlant {
  double omega = 0.0;                          // omega* (the true CoM height)
  Eigen::Vector3d D = Eigen::Vector3d::Zero();  // discrete disturbance input (per axis)
  double w_lower[2] = {0.0, 0.0}, w_upper[2] = {0.0, 0.0};
  DisturbanceOptions disturbance[2];
  // The divergent-component check of DESIGN §7, per axis (0: x, 1: y): |x_u - x_u,ref| <= this,
  // x_u = x_c + xdot_c / omega* with the plant's omega* (the true divergent component of the
  // true state); 0: no check on that axis. build_gait_experiment's default is in balance.hpp.
  double dcm_limit[2] = {0.0, 0.0};
  // The run stops once the DCM error exceeds this (the robot has fallen; 0: never stop).
  double fall_distance = 1.0;
};

struct GaitStepLog {
  double t = 0.0;
  Eigen::Vector3d x[2];  // true state per axis
  Eigen::Vector3d x_ref[2];
  double u[2] = {0, 0}, w[2] = {0, 0};
  QpStatus status[2] = {QpStatus::kNotRun, QpStatus::kNotRun};
  int iterations[2] = {0, 0};
  double solve_us[2] = {0, 0};
  double box_lower[2] = {0, 0}, box_upper[2] = {0, 0};
  double polygon_margin = 0.0;  // signed distance of the true ZMP to the true support polygon
  double dcm_error[2] = {0, 0};
};

struct GaitSummary {
  int steps = 0;
  int infeasible_steps[2] = {0, 0};
  int polygon_violations = 0;    // samples with the ZMP outside the true polygon (margin < -1e-9)
  double min_polygon_margin = 0.0;
  double max_dcm_error = 0.0;    // over both axes
  double max_dcm_error_axis[2] = {0, 0};
  int planned_steps = 0;         // the plan's samples (steps < planned_steps: the run stopped)
  int first_dcm_violation = -1;  // sample index, -1: none (either axis above its dcm_limit)
  int fallen_at = -1;            // the sample where the DCM error passed fall_distance (run stopped)
  double solve_median_us = 0.0, solve_p90_us = 0.0;  // per QP (both axes)
  double loop_ms = 0.0;          // wall time of the whole loop
  std::string to_json() const;
};

struct GaitRunResult {
  std::vector<GaitStepLog> log;
  GaitSummary summary;
  CsvTable to_csv() const;
};

// Runs the plan from the reference's initial state (e_0 = 0: the nominal gait's CoM, which in
// the initial double support already moves towards the first support foot; a robot at rest
// on the initial box centre cannot catch up with it, its DCM being behind the moving box) for
// every sample of the plan. Both axes at once; the plant is simulated exactly (its own omega*).
// Whether the robot balanced is is_balanced(summary) (balance.hpp), the one definition every tool uses.
GaitRunResult simulate_gait(const SampledPlan& plan, GaitAxisController& ax, GaitAxisController& ay, const GaitPlant& plant);

// The ZMP bounds along the horizon at sample k on both axes, before and after the restriction:
// columns j, t, x_lower, x_upper, x_restricted_lower, x_restricted_upper, then the same for y.
CsvTable horizon_bounds_table(const GaitAxisController& ax, const GaitAxisController& ay, int k, double dt);

// The equivalent disturbance of an omega error (DESIGN §5): w = (omega*^2 - omega^2)(x_c - x_z)
// on xdot_c (D = [0;1;0] in continuous time), bounded over the nominal gait.
struct OmegaUncertaintyBound {
  double omega = 0.0, relative_error = 0.0;  // omega* = omega (1 +- relative_error)
  double max_com_zmp_distance = 0.0;         // max_t |x_c,ref - x_z,ref| over both axes
  double wbar_exact = 0.0;                   // max over both signs |omega*^2 - omega^2| * distance
  double wbar_first_order = 0.0;             // 2 omega^2 relative_error * distance
  double height_relative_exact[2] = {0, 0};  // h*/h - 1 for omega* = omega (1 - e), omega (1 + e)
  double height_relative_first_order = 0.0;  // 2 e (from dw/w = -dh / (2 h))
};
OmegaUncertaintyBound omega_uncertainty_bound(const SampledPlan& plan, double omega, double relative_error);

}  // namespace tubempc
