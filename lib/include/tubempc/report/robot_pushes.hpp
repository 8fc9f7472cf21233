// Push margins on the multibody humanoid (robot/humanoid_gait.hpp): for a formulation, a plan, a
// push direction (forward, backward, left, right) and a phase (push_timing.hpp), the largest
// impulse I [N s] of a force I / T on the pelvis for T = `duration` s the robot survives, found
// by the amplitude search `margins` uses (experiment/amplitude_search.hpp), with the one
// definition of balance (gait/balance.hpp) on the robot: the whole plan walked without a fall,
// the measured ZMP in the true polygon (the soles in contact, where they are), no infeasible QP
// and the DCM within its limit of the reference's.
// Beside it, the LIP's margin for the equivalent disturbance: the same controllers (the same
// scenario: the same tube W), on the exact LIP plant of the model's omega, with a pulse
//   w = I / (m T) on xdot_c for the samples of the push (eq. 17, D = [0; 1; 0] continuous),
// m the robot's mass: the same change of CoM momentum. Both plants see the push once; the tube
// is the scenario's (a tube sized for the push would have to hold I / (m T) at every sample).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/restriction_binding.hpp"

namespace tubempc {

struct RobotPushOptions {
  int step = 4;                      // the single support the push refers to (1: the first)
  double duration = 0.1;             // s
  double start = 2.0;                // N s, the search's first impulse
  double max_impulse = 200.0;        // N s, the search's cap
  double relative_precision = 0.05;  // bisection stops at (hi - lo) <= this * lo
  int grid_points = 3;               // checked below the result
  bool lip_counterpart = true;       // also search the LIP's margin
  int threads = 0;                   // 0: the machine's cores
  bool progress = false;
  bool IsValid(std::string* why) const;
};

struct RobotPushCell {
  std::string formulation, label, plan, direction, phase;
  double push_time = 0.0;            // s: when the robot is pushed (on robot_walk_plan, its start stand included)
  bool walks_unpushed = false;       // balanced at I = 0 (else the margin is 0 and no search runs)
  std::string unpushed_failure;
  double margin = 0.0;               // N s, the largest impulse found to pass
  bool unbounded = false;            // passed at max_impulse
  double grid_failure = -1.0;        // the first grid impulse below `margin` that fails (-1: none)
  double failing_impulse = -1.0;     // the smallest impulse seen to fail (-1: none)
  std::string first_failure;         // why that impulse failed
  std::string at_margin;             // beside the verdict, of the run at the margin (balance_remarks)
  // A formulation with a nominal counterpart (restricted by W, or the shrinking box's fixed
  // restriction): how often its restriction binds (experiment/restriction_binding.hpp)
  // in the run at the robot's margin, and in the LIP counterpart's run at the LIP's margin.
  bool restricted = false;
  RestrictionBinding binding, lip_binding;
  int runs = 0;
  double lip_margin = -1.0;          // N s (-1: not searched)
  bool lip_unbounded = false;
  double lip_failing_impulse = -1.0;
  int lip_runs = 0;
};

struct RobotPushTable {
  std::vector<RobotPushCell> cells;
  double robot_mass = 0.0;
  RobotPushOptions options;
  double seconds = 0.0;
  int threads = 1;
  std::string to_markdown() const;
  std::string to_latex() const;  // booktabs
  CsvTable to_csv() const;       // numeric codes as in the markdown's order
  std::string to_json() const;
};

// What the LIP counterpart takes from the robot: its mass and its sole (the polygon).
struct RobotBody {
  double mass = 0.0;
  Sole sole;
};
// Loads the scenario's robot (ScenarioError when the scenario is not on the robot).
RobotBody robot_body(const GaitScenario& robot_scenario, const FormulationRegistry& registry = default_formulations());

// The LIP samples a push's window [t0, t0 + duration) overlaps at the sample time delta:
// {first, count}, count >= 1 (a push shorter than delta still acts on the sample it falls in);
// the LIP counterpart spreads the impulse over them, so that it receives the whole impulse.
std::pair<int, int> lip_pulse_samples(double t0, double duration, double delta);

// One closed loop on the robot with a push of `impulse` N s (0: none) and whether it is balanced
// (balance_failure's text in *why).
bool robot_push_run_passes(const GaitScenario& robot_scenario, const std::string& direction, const std::string& phase,
                           double impulse, const RobotPushOptions& options, std::string* why,
                           const FormulationRegistry& registry = default_formulations(), GaitSummary* summary = nullptr);
// The LIP counterpart of that run (see above): the experiment, its plant's disturbance set to the pulse.
GaitExperiment lip_push_experiment(const GaitScenario& robot_scenario, const std::string& direction, const std::string& phase,
                                   double impulse, const RobotBody& body, const RobotPushOptions& options,
                                   const FormulationRegistry& registry = default_formulations());
// Whether it balances.
bool lip_push_run_passes(const GaitScenario& robot_scenario, const std::string& direction, const std::string& phase,
                         double impulse, const RobotBody& body, const RobotPushOptions& options, std::string* why,
                         const FormulationRegistry& registry = default_formulations(), GaitSummary* summary = nullptr);

// When a push of `phase` and single support `step` reaches the robot of a scenario on it: on the
// plan the robot walks (robot_walk_plan: its start stand included), as plant.push is timed.
// ScenarioError for a step the plan lacks.
double robot_push_time(const GaitScenario& robot_scenario, const std::string& phase, int step);

// One cell (the scenario's plan and formulation). ScenarioError for a scenario that is not on the
// robot or a push step the plan lacks; InvalidValueError for bad options or names. `body`: the
// robot's (robot_body), loaded here when null.
RobotPushCell robot_push_cell(const GaitScenario& robot_scenario, const std::string& direction, const std::string& phase,
                              const RobotPushOptions& options, const FormulationRegistry& registry = default_formulations(),
                              const RobotBody* body = nullptr);

// Every formulation x plan x direction x phase, in that nesting order, over the worker pool.
// `plans` are (name, plan) pairs put on the scenario with scenario_on_plan.
RobotPushTable robot_push_margins(const GaitScenario& robot_scenario, const std::vector<std::string>& formulations,
                                  const std::vector<std::pair<std::string, PlanePlan>>& plans,
                                  const std::vector<std::string>& directions, const std::vector<std::string>& phases,
                                  const RobotPushOptions& options, const FormulationRegistry& registry = default_formulations());

}  // namespace tubempc
