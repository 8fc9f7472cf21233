// `tubempc robot-report SCENARIO -o DIR`: "the tubes on a multibody humanoid", the report of the
// robot studies on the scenario's robot (plant.kind: mujoco) with every registered formulation:
//   pushes.{md,tex,csv,json}  the push-margin table (formulation x plan x direction x phase) on
//                             the robot and the LIP counterpart (report/robot_pushes.hpp), and
//                             whether the LIP's ranking of the formulations holds on the robot;
//   height.{md,tex,csv}       the CoM-height mismatch (report/robot_studies.hpp);
//   fit.md, fit_bounds.yaml,  the log of a robot walk -> fit -> the fitted tube on held-out plans;
//   robot_log.csv
//   push_recovered_*, push_failed_*   filmstrips (side and top view: the soles, the CoM, the
//                             measured ZMP) of the largest push survived and the smallest that fails;
//   report.md                 all of it, with the setup (whole-body controller, state estimate).
// The plans: the scenario's own and the HRP-4 plans named in `plans` (files PLANS_DIR/NAME.yaml).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/robot_pushes.hpp"

namespace tubempc {

struct RobotReportOptions {
  std::filesystem::path plans_dir;          // the HRP-4 plans (datasets/plans/lwc-hrp4)
  std::vector<std::string> push_plans{"forward_25cm_steps", "backward_20cm_steps", "curved_20cm_steps"};
  std::vector<std::string> held_out_plans{"forward_25cm_steps", "backward_20cm_steps", "curved_20cm_steps"};
  std::vector<double> height_errors{-0.2, -0.15, -0.1, -0.05, 0.0, 0.05, 0.1, 0.15, 0.2};
  std::vector<std::string> formulations;    // empty: every registered one
  std::vector<std::string> directions{"forward", "left"};
  std::vector<std::string> phases{"mid-single-support", "start-double-support"};
  double relative_precision = 0.05;
  bool figures = true;
  int threads = 0;
  bool progress = false;
  // A small report (one plan, two formulations, one direction and phase, three heights) for tests.
  static RobotReportOptions Quick();
};

struct RobotReportTimes {
  int push_cells = 0, threads = 1;
  double push_seconds = 0.0, seconds = 0.0;  // the push-margin table's and the whole report's wall time
};

// The report's "Does the restriction act?" paragraph: per restricted formulation (label), the cells
// of `t` where its restriction binds on the robot and on the LIP; then the formulations whose
// restriction is zero (every cell whose binding was computed has no restricted row), and, when
// the scenario's D has no ZMP component, why an IS-MPC restriction is zero by construction
// (DESIGN §4: n |D_z| w after n samples) and what would make it act.
std::string restriction_binding_summary(const RobotPushTable& t, const Eigen::Vector3d& D);

// Writes the report into `out` (staged, swapped in on success). ScenarioError for a scenario not
// on the robot or a plan that does not load. The times are not in the report (it is regression-checked).
RobotReportTimes write_robot_report(const GaitScenario& scenario, const std::filesystem::path& out, const RobotReportOptions& options);

}  // namespace tubempc
