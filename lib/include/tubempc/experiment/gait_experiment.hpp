// A gait scenario made runnable, the one scenario -> experiment mapping every tool uses:
//   plan      sampled at the scenario's delta for its horizon;
//   tube W    per axis: the scenario's disturbance bound, plus, when tube.omega_error = e is
//             stated, the equivalent disturbance of an omega error (DESIGN §5,
//             omega_uncertainty_bound) on xdot_c. A restricted formulation tightens by it; a
//             nominal one is handed it and ignores it (Formulation::restricted);
//   x, y      the formulation's axis controllers, from the registry's factory;
//   plant     the scenario's LIP: omega* = omega * plant.omega_scale, the scenario's disturbance
//             and generators, and the balance limits (gait/balance.hpp) on the plan's sole; the
//             plant of plant.kind: lip, the LIP counterpart of any other;
//   plant_model  what plant.kind's registry entry made (plant/plant_kind.hpp): the LIP, or the
//             multibody robot (plant/robot_plant.hpp, whose plan has the robot's own sole).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "tubempc/formulations/formulation.hpp"
#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/gait/omega_bound.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/plant/plant_kind.hpp"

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
  PlanePlan plane_plan;  // the unsampled plan (the kind's: a robot's feet follow it)
  std::shared_ptr<PlantModel> plant_model;
  std::unique_ptr<PlantRun> last_run;  // what run() last left (summary JSON, landings, files)
  GaitAxisController& axis(int a) const { return a == 0 ? *x : *y; }
  // Runs the one closed loop (run_gait_loop) on a plant started from plant_model; last_run holds
  // it afterwards.
  GaitRunResult run();
  // A kind's own model or run by type (nullptr when the plant is of another kind): for studies of
  // one kind's quantities, such as the robot's push table.
  template <class M>
  M* plant_as() const {
    return dynamic_cast<M*>(plant_model.get());
  }
  template <class R>
  const R* run_as() const {
    return dynamic_cast<const R*>(last_run.get());
  }
  template <class R>
  R* run_as() {
    return dynamic_cast<R*>(last_run.get());
  }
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
JudgedRun judge_run(const GaitScenario& s, const FormulationRegistry& registry = default_formulations(),
                    const PlantKindRegistry& plants = default_plant_kinds());

// summary.json of the experiment's last run (`tubempc run`, Python's Run.summary): the summary
// (GaitSummary::to_json) and the plant's own fields (PlantRun::summary_json: for a pushed robot
// walk "push": {direction: [x, y] (unit), impulse [N s], t_start [s], duration [s]}).
std::string run_summary_json(const GaitSummary& summary, const GaitExperiment& g);

// W~ of one axis (GaitExperiment::tube_deviation) for the tube's W `w` of that axis.
AxisDisturbance deviation_bound(const GaitScenario& s, double omega, const AxisDisturbance& w, int axis);

// Whether this build has the robot plant (MuJoCo).
bool robot_plant_available();

// Throws ScenarioError naming `formulation` for a key the registry lacks, naming plant.kind for a
// kind `plants` lacks (or mujoco in a build without MuJoCo), the kind's own (plant.robot for robot
// files that do not load), DegenerateSetError
// where the restriction empties, IllConditionedError for a horizon beyond double precision.
GaitExperiment build_gait_experiment(const GaitScenario& s, const FormulationRegistry& registry = default_formulations(),
                                     const PlantKindRegistry& plants = default_plant_kinds());

}  // namespace tubempc
