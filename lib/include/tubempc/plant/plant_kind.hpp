// A plant kind, registered like a formulation (formulations/formulation.hpp): `plant.kind: KEY`
// of a scenario names one. An entry is
//   key, description               scenario files, errors, help texts
//   identity(scenario) -> text     the plant's part of a run's identity (report/sweep.hpp writes it):
//                                  every field of the plant that can change a closed loop, and
//                                  the fingerprint of the files it reads
//   make(scenario) -> PlantSetup   the plan the controllers and the plant run (the kind may change
//                                  it: the robot walks on its own sole, from a stand), how long
//                                  its last stance is held after the plan (a plant that can fall
//                                  is judged standing, gait/balance.hpp), the balance limits per
//                                  axis, and the plant's model;
// and the model starts the plant of one closed loop,
//   PlantModel::start(plan, lip) -> PlantRun: the WalkingPlant the one loop runs
//                                  (gait/walking_plant.hpp) and what the run leaves: its part of
//                                  summary.json, its landings, its own files and console lines.
// The experiment (experiment/gait_experiment.hpp) holds the model, and every tool sees only
// PlantModel and PlantRun: no tool, binding or report branches on a kind (a study that needs one
// kind's own quantities, such as the robot's push table, asks for its model by type).
// The built-in kinds' keys are parsed with the scenario (io/gait_scenario.hpp: `lip` and
// `mujoco`); a kind added outside the library reads its own keys from GaitScenario::plant_yaml
// (the scenario's `plant:` block as YAML text) in make and identity.
//
// Adding one: copy lib/src/plant/lip_plant.cpp, change the entry, add TUBEMPC_PLANT_KIND(name) to
// lib/src/plant/builtin.def; or, without touching the library, PlantKindRegistry r =
// default_plant_kinds(); r.add(my_kind()); and pass r to build_gait_experiment, judge_run,
// compare_formulations, margin_cell / robustness_margins or parse_sweep_grid (each takes the
// registry it looks plant.kind up in, the built-in one by default).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/gait/plane_plan.hpp"
#include "tubempc/gait/walking_plant.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"

namespace tubempc {

// The feet against the plan, for a plant that has feet (compare's landing columns).
struct PlantLandings {
  int landed = 0;                   // touchdowns the walk reached
  int planned = 0;                  // the plan's steps
  double worst_position = 0.0;      // m, the worst landing's distance from its planned contact
  double worst_yaw = 0.0;           // rad
};

// The plant of one closed loop and what it leaves.
class PlantRun {
 public:
  virtual ~PlantRun() = default;
  virtual WalkingPlant& plant() = 0;  // what run_gait_loop runs
  // summary.json of the run: the summary (GaitSummary::to_json) and the plant's own fields.
  virtual std::string summary_json(const GaitSummary& summary) const { return summary.to_json(); }
  // nullopt-like: planned == 0 for a plant without feet.
  virtual PlantLandings landings() const { return {}; }
  // The plant's own files of a run (besides trajectory.csv and summary.json), written into
  // `out` (staged); `title` is the scenario's name. Returns the console lines about them.
  virtual std::string write_artifacts(OutputDirectory& out, const std::string& title, const GaitRunResult& run) const {
    (void)out, (void)title, (void)run;
    return "";
  }
};

// What make builds once per experiment.
class PlantModel {
 public:
  virtual ~PlantModel() = default;
  virtual const std::string& kind() const = 0;
  virtual bool can_fall() const = 0;
  // The omega of the model the LIP residual is taken against (the scenario's omega; the robot's
  // model omega for the robot).
  virtual double model_omega() const = 0;
  // The plant's mass [kg] (a push's impulse over it is the LIP counterpart's velocity step); 0:
  // a plant without one (the LIP).
  virtual double mass() const { return 0.0; }
  // The plant of one closed loop on `plan` (the controllers' sampled plan, which outlives the
  // run); `lip` is the scenario's LIP (GaitExperiment::plant), the LIP kind's plant itself.
  virtual std::unique_ptr<PlantRun> start(const SampledPlan& plan, const PlanePlan& plane_plan, const GaitPlant& lip) = 0;
};

struct PlantSetup {
  PlanePlan plan;             // the plan the controllers and the plant run
  double stand_after = 0.0;   // s the plan's last stance is held beyond its end (sample_plan)
  std::shared_ptr<PlantModel> model;
};

struct PlantKind {
  std::string key;          // plant.kind: lowercase letters, digits and '-'
  std::string description;  // one line
  std::function<std::string(const GaitScenario&)> identity;
  std::function<PlantSetup(const GaitScenario&)> make;
  // Empty: the plant draws the scenario's disturbance generators with the scenario's omega*
  // (the LIP); else why it does not, the text with which a tool refuses to set them (`run
  // --disturbance`, a sweep grid's generator and omega_error, Python's set_generator).
  std::string own_disturbance;
  // Optional: the sentences a report (compare's preamble) adds about this plant: how it is
  // judged when it can fall, and what its scenario does to it (a push); each opens with a space.
  std::function<std::string(const GaitScenario&)> report_text;
  bool IsValid(std::string* why) const;
};

class PlantKindRegistry {
 public:
  // Throws InvalidValueError naming the key: an invalid entry or a key already registered.
  void add(PlantKind k);
  const std::vector<PlantKind>& all() const { return entries_; }
  const PlantKind* find(const std::string& key) const;
  // Throws ScenarioError "plant.kind: 'KEY' is not one of k1, k2".
  const PlantKind& at(const std::string& key) const;
  std::string keys(const std::string& separator = ", ") const;

 private:
  std::vector<PlantKind> entries_;
};

// The built-in kinds (lib/src/plant/builtin.def): lip, mujoco (in a build without MuJoCo its
// make and identity throw ScenarioError naming plant.kind).
const PlantKindRegistry& default_plant_kinds();

// Throws InvalidValueError "<what>: not for plant.kind: KEY: <own_disturbance>" when the
// scenario's plant draws a disturbance of its own (ScenarioError for a kind `kinds` lacks).
void check_draws_scenario_disturbance(const GaitScenario& s, const std::string& what,
                                      const PlantKindRegistry& kinds = default_plant_kinds());

}  // namespace tubempc
