// Two studies of the tubes on the multibody humanoid (robot/humanoid_gait.hpp):
//
// CoM-height mismatch. The robot walks at its CoM height h*; the MPC's model has
//   h = h* (1 + e),  so  omega* / omega = sqrt(h / h*) = sqrt(1 + e),  eps = sqrt(1 + e) - 1,
// the relative omega error DESIGN §5 bounds: w = (omega*^2 - omega^2)(x_c - x_z) on xdot_c over
// the nominal gait (omega_uncertainty_bound). Each formulation walks with the error unknown; a
// restricted one also with its tube built from that bound (tube.omega_error = |eps|).
//
// From the robot's log to a tube. A walk's measured CoM, CoM velocity and ZMP (the log format of
// `tubempc simulate-log`, fit/gait_log.hpp), fitted by fit_lip (DESIGN §6); the fitted omega
// against the robot's sqrt(g / h*), the fitted push bound against the LIP's one-step residuals
// of the same walk (gait/lip_residual.hpp); the tube of the fit (the fragment `tubempc fit`
// writes: model h, tube.omega_error, W on xdot_c) built for each restricted formulation and
// walked on plans the fit did not see.
#pragma once

#include <optional>

#include <string>
#include <utility>
#include <vector>

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/fit/gait_log.hpp"
#include "tubempc/fit/lip_fit.hpp"
#include "tubempc/plant/measured_log.hpp"
#include "tubempc/gait/lip_residual.hpp"

namespace tubempc {

struct RobotHeightCell {
  std::string formulation, label;
  bool restricted = false;
  double height_error = 0.0;  // e
  double model_height = 0.0;  // h [m]
  double omega_error = 0.0;   // eps
  bool walks = false;         // is_balanced
  int fallen_at = -1;
  std::string failure;
  // Restricted formulations: the tube of the §5 bound for |eps|.
  double bound_wbar = 0.0;    // the bound on xdot_c [m/s^2]
  bool bound_built = false;   // false: the restriction is empty
  bool bound_walks = false;
  std::string bound_failure;
};

struct RobotHeightTable {
  std::vector<RobotHeightCell> cells;
  double robot_height = 0.0;
  double seconds = 0.0;
  std::string to_markdown() const;
  std::string to_latex() const;
  CsvTable to_csv() const;  // formulation index, e, h, eps, walks, fallen_at, bound_wbar, bound_built, bound_walks
};

// Every formulation x height error, over `threads` workers (0: the cores).
RobotHeightTable robot_height_mismatch(const GaitScenario& robot_scenario, const std::vector<std::string>& formulations,
                                       const std::vector<double>& height_errors, int threads = 0,
                                       const FormulationRegistry& registry = default_formulations());


struct RobotFitWalk {
  std::string plan, formulation;
  // The tube of the fit as written (model h = the fitted h), or the fitted W and omega error on
  // the robot's own h (the fitted bound alone, the height's misfit taken out).
  bool fitted_height = true;
  bool built = false;  // false: the fitted tube's restriction is empty (why says where)
  bool walks = false;
  std::string why;
};

struct RobotFitStudy {
  std::string fit_plan, fit_formulation;
  double robot_height = 0.0, robot_omega = 0.0;  // h*, sqrt(g / h*)
  GaitLog log;
  LipFitResult fit;              // with W~ (deviation_*)
  // The free fit (omega fitted), kept where it did not converge: `fit` is then the fit with omega
  // held at the robot's robot_omega (LipFitOptions::known_omega, `tubempc fit --omega`).
  std::optional<LipFitResult> free_fit;
  LipResiduals residuals;      // of the fitted walk, at the model's omega
  std::string fragment;        // what `tubempc fit` writes (fit.to_yaml)
  std::vector<RobotFitWalk> walks;
  std::string to_markdown() const;
};

// Fits the walk of `fit_formulation` on the scenario's plan, with W~ from the same log
// (add_log_deviation over the scenario's horizon, DESIGN §9); where the free fit does not
// converge, fits again with omega held at the robot's sqrt(g / h*). Then walks every formulation of
// `formulations` with the fitted tube (a nominal one ignores it: the comparison; a compensated
// restricted one tightens by the fitted W~) on each held-out plan (name, plan), at the fitted and
// at the robot's own h (the robot's only, when omega was held at the robot's).
RobotFitStudy robot_fit_study(const GaitScenario& robot_scenario, const std::string& fit_formulation,
                              const std::vector<std::string>& formulations,
                              const std::vector<std::pair<std::string, PlanePlan>>& held_out, int threads = 0,
                              const FormulationRegistry& registry = default_formulations());

}  // namespace tubempc
