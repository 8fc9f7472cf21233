// The closed loop of the gait: both axis controllers on the exact discrete LIP with the plant's own
// omega* (DESIGN §5), its disturbance source per axis, the true support polygon and the DCM
// checked at every sample; a log per sample and a summary (balance: gait/balance.hpp).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "tubempc/gait/axis_controller.hpp"
#include "tubempc/gait/sampled_plan.hpp"
#include "tubempc/gait/walking_plant.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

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
  // The start: on the reference (e_0 = 0, the default) or at rest, the CoM and the ZMP at the
  // first box's centre with zero velocity (a robot standing still when the plan begins).
  bool start_at_rest = false;
};

struct GaitStepLog {
  double t = 0.0;
  Eigen::Vector3d x[2];  // true state per axis
  Eigen::Vector3d seen[2];  // the state the controllers stepped on (the plant's estimate; = x on the LIP)
  Eigen::Vector3d x_ref[2];
  double u[2] = {0, 0}, w[2] = {0, 0};
  // The observer's estimate d^ the controller compensated at this sample (in the units of w);
  // NaN for a formulation without an observer (AxisStepResult::disturbance_estimate).
  double disturbance_estimate[2] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  QpStatus status[2] = {QpStatus::kNotRun, QpStatus::kNotRun};
  int iterations[2] = {0, 0};
  double solve_us[2] = {0, 0};
  double box_lower[2] = {0, 0}, box_upper[2] = {0, 0};
  // Signed distance of the true ZMP to the true support polygon; NaN on the robot at a sample
  // with no foot on the floor (no support polygon, no measured ZMP): counted in no_zmp_samples.
  double polygon_margin = 0.0;
  double dcm_error[2] = {0, 0};
};

struct GaitSummary {
  int steps = 0;
  int infeasible_steps[2] = {0, 0};
  int polygon_violations = 0;    // samples with the ZMP outside the true polygon (margin < -1e-9)
  double min_polygon_margin = 0.0;  // over the samples with a ZMP (no_zmp_samples left out)
  int no_zmp_samples = 0;        // the robot: samples with no foot on the floor (margin NaN)
  double max_dcm_error = 0.0;    // over both axes
  double max_dcm_error_axis[2] = {0, 0};
  int planned_steps = 0;         // the plan's samples (steps < planned_steps: the run stopped)
  int first_dcm_violation = -1;  // sample index, -1: none (either axis above its dcm_limit)
  int fallen_at = -1;            // the sample where it fell (the DCM error passed fall_distance, or the
  std::string fall_cause;        // plant's verdict: the robot), and what happened; the run stopped
  double sample_time = 0.0;      // the plan's delta [s]: fallen_at * sample_time is the fall's time
  // A plant that can fall (the robot) is judged by what it did (balance.hpp), with these:
  bool judged_by_fall = false;
  double stand_time = 0.0;       // s from the last planned touchdown to the last sample
  double final_com_speed = -1.0; // |CoM velocity| in the plane at the last sample [m/s] (-1: not measured)
  double final_com_margin = 0.0; // signed distance of the CoM's ground point to the true polygon there [m] (NaN: no foot on the floor)
  int diverged_at = -1;          // the robot: the sample where the simulation diverged (run stopped
  std::string divergence;        // before it: no figure comes from the diverged part), and why
  double solve_median_us = 0.0, solve_p90_us = 0.0;  // per QP (both axes)
  double loop_ms = 0.0;          // wall time of the whole loop
  std::string to_json() const;
};

struct GaitRunResult {
  std::vector<GaitStepLog> log;
  GaitSummary summary;
  CsvTable to_csv() const;
};

// The one closed loop of every plant (gait/walking_plant.hpp has the order of a sample): the
// per-sample judgement, the log, the summary and the timings are written here and nowhere else.
GaitRunResult run_gait_loop(const SampledPlan& plan, GaitAxisController& ax, GaitAxisController& ay, WalkingPlant& plant);

// The LIP plant in that loop (gait/lip_walking_plant.hpp). Runs the plan from the reference's initial state (e_0 = 0: the nominal gait's CoM, which in
// the initial double support already moves towards the first support foot; a robot at rest
// on the initial box centre cannot catch up with it, its DCM being behind the moving box) for
// every sample of the plan. Both axes at once; the plant is simulated exactly (its own omega*).
// Whether the robot balanced is is_balanced(summary) (balance.hpp), the one definition every tool uses.
GaitRunResult simulate_gait(const SampledPlan& plan, GaitAxisController& ax, GaitAxisController& ay, const GaitPlant& plant);

// The per-sample judgement every plant's loop shares (this LIP loop and robot/humanoid_gait):
//   gait_dcm_error: |x_u - x_u,ref| with x_u = x_c + xdot_c / omega* (the plant's omega*);
//   account_gait_sample: with L's states filled, its true-polygon margin, and the summary's
//     violations, minimum margin, DCM maxima and first DCM violation (dcm_limit per axis, 0: no
//     check); returns the larger axis DCM error (what the fall check reads);
//   close_gait_summary: steps, planned steps and the solve-time median / p90 of `solve_us`.
double gait_dcm_error(const Eigen::Vector3d& x, const Eigen::Vector3d& x_ref, double omega);
double account_gait_sample(const SampledPlan& plan, int k, const double dcm_limit[2], GaitStepLog* L, GaitSummary* sum);
// The same with the true polygon's signed margin of the ZMP given (a plant whose polygon is
// not the plan's: the robot's feet where they are); a margin below -outside_tolerance counts as
// outside (the LIP's 1e-9 m; the robot states its own).
double account_gait_sample(double polygon_margin, int k, const double dcm_limit[2], GaitStepLog* L, GaitSummary* sum,
                           double outside_tolerance = 1e-9);
void close_gait_summary(int steps, int planned_steps, std::vector<double> solve_us, GaitSummary* sum);

// The ZMP bounds along the horizon at sample k on both axes, before and after the restriction:
// columns j, t, x_lower, x_upper, x_restricted_lower, x_restricted_upper, then the same for y.
CsvTable horizon_bounds_table(const GaitAxisController& ax, const GaitAxisController& ay, int k, double dt);

}  // namespace tubempc
