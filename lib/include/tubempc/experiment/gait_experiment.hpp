// A gait scenario made runnable, the one scenario -> experiment mapping every tool uses:
//   plan      sampled at the scenario's delta for its horizon;
//   tube W    per axis: the scenario's disturbance bound, plus, when tube.omega_error = e is
//             stated, the equivalent disturbance of an omega error (DESIGN §5,
//             omega_uncertainty_bound) on xdot_c. A restricted formulation tightens by it; a
//             nominal one is handed it and ignores it (Formulation::restricted);
//   x, y      the formulation's axis controllers, from the registry's factory;
//   plant     the exact LIP with omega* = omega * plant.omega_scale, the scenario's disturbance
//             and generators, and the balance limits (gait/balance.hpp); or, for
//             plant.kind = mujoco, the multibody humanoid (robot/humanoid_gait.hpp), the plan's
//             sole replaced by the robot's own (the polygon the ZMP is judged against).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "tubempc/formulations/formulation.hpp"
#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/gait/omega_bound.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/robot/humanoid_gait.hpp"

namespace tubempc {

struct GaitExperiment {
  const Formulation* formulation = nullptr;  // the registry's entry
  SampledPlan plan;
  AxisDisturbance tube_disturbance[2];  // what a restricted formulation tightens by
  // W~: what a compensated restricted formulation tightens by (DESIGN §9): tube.deviation when
  // stated, else [-b, b], b = min((N - 1) rbar, width W) + ebar(rbar), rbar = observer.rate_bound
  // (default: the width of W), ebar the observer's steady error bound.
  AxisDisturbance tube_deviation[2];
  std::optional<OmegaUncertaintyBound> omega_bound;
  std::unique_ptr<GaitAxisController> x, y;
  GaitPlant plant;
  // plant.kind = mujoco: the robot, the unsampled plan its feet follow, the model's omega.
  std::shared_ptr<Humanoid> robot;
  HumanoidWalkOptions walk;
  PlanePlan plane_plan;
  double model_omega = 0.0;
  double robot_mass = 0.0;            // kg
  std::vector<FootLanding> landings;  // filled by run() on the robot
  std::vector<HumanoidFrame> film;    // likewise, one frame per walk.film_period
  HumanoidWalkStats robot_stats;      // likewise
  HumanoidJointLog joint_log;         // likewise: joints and contact forces per sample
  GaitAxisController& axis(int a) const { return a == 0 ? *x : *y; }
  // Runs the closed loop on the plant (simulate_gait, or simulate_gait_on_humanoid).
  GaitRunResult run();
};

// One closed loop judged by the one definition of balance (gait/balance.hpp): `built` false when
// the experiment could not be built because the restriction is empty or the horizon is beyond
// double precision (`failure` names it: "restriction empty: ...", "ill-conditioned: ..."), else
// the run's summary and balance_failure's text ("" when balanced). Other errors propagate.
struct JudgedRun {
  bool built = false;
  GaitSummary summary;
  std::string failure;
  bool balanced() const { return built && failure.empty(); }
};
JudgedRun judge_run(const std::function<GaitExperiment()>& make);
JudgedRun judge_run(const GaitScenario& s, const FormulationRegistry& registry = default_formulations());

// summary.json of a run (`tubempc run`, Python's Run.summary): the summary (GaitSummary::to_json)
// and, for a pushed robot walk, "push": {direction: [x, y] (unit), impulse [N s], t_start [s],
// duration [s]}, so that a pushed run says so.
std::string run_summary_json(const GaitSummary& summary, const GaitExperiment& g);

// W~ of one axis (GaitExperiment::tube_deviation) for the tube's W `w` of that axis.
AxisDisturbance deviation_bound(const GaitScenario& s, double omega, const AxisDisturbance& w, int axis);

// Whether this build has the robot plant (MuJoCo).
bool robot_plant_available();

// Throws ScenarioError naming `formulation` for a key the registry lacks (and naming plant.kind
// when the build has no MuJoCo), ScenarioError naming plant.model or plant.pd_gains for robot files that do not load, DegenerateSetError
// where the restriction empties, IllConditionedError for a horizon beyond double precision.
GaitExperiment build_gait_experiment(const GaitScenario& s, const FormulationRegistry& registry = default_formulations());

}  // namespace tubempc
