// The robot plant kind (`plant.kind: mujoco`, plant/plant_kind.hpp): the multibody humanoid of a
// robot description (robot/robot_description.hpp) under the whole-body controller
// (robot/humanoid_gait.hpp). make:
//   the description and its model loaded (ScenarioError naming plant.robot when they do not, with
//   the description's key and MuJoCo's own text); sampling.delta checked against the
//   description's control sample (steps_per_sample x the model's step);
//   the plan: the robot's own sole (the polygon the ZMP is judged against), the initial double
//   support lengthened to plant.start_stand, the final stance held kStandAfterLastStep (the
//   robot is judged standing still after its last step, gait/balance.hpp);
//   the walk: com_height (plant.com_height, else the description's; above the fall height),
//   command_correction, the stabiliser, plant.push timed on the plan.
// A run leaves, besides trajectory.csv and summary.json (with "push" for a pushed walk):
// lip_residuals.{csv,json}, lip_residuals_by_phase.json (the disturbance the LIP sees,
// gait/lip_residual.hpp), landings.csv, joints.csv, contact_forces.csv, robot_log.csv (the log
// `tubempc fit` reads) and the filmstrip (robot/robot_filmstrip.hpp).
// The identity: the description's path, com_height, command_correction, the stabiliser (when
// on), start_stand (when > 0), the push, and the robot's fingerprint (robot/model_fingerprint.hpp).
// A study of the robot's own quantities (its push table, its filmstrips, the tests) asks the
// experiment for these types (GaitExperiment::plant_as, run_as).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tubempc/common/errors.hpp"
#include "tubempc/plant/plant_kind.hpp"
#include "tubempc/robot/humanoid_gait.hpp"

namespace tubempc {

class RobotPlantModel;

// What one walk left.
class RobotPlantRun final : public PlantRun {
 public:
  RobotPlantRun(const RobotPlantModel& model, const SampledPlan& plan, const PlanePlan& plane_plan);
  WalkingPlant& plant() override { return *plant_; }
  std::string summary_json(const GaitSummary& summary) const override;
  PlantLandings landings() const override;
  std::string write_artifacts(OutputDirectory& out, const std::string& title, const GaitRunResult& run) const override;

  std::vector<FootLanding> landed;  // every touchdown the walk reached
  std::vector<HumanoidFrame> film;  // one frame per walk.film_period
  HumanoidWalkStats stats;
  HumanoidJointLog joints;          // joints and contact forces per sample

 private:
  const RobotPlantModel& model_;  // shared by the experiment (its address outlives a move of it)
  double dt_;
  PlanePlan plane_plan_;  // a copy: what the run left stays readable after its experiment moved
  std::unique_ptr<WalkingPlant> plant_;
};

class RobotPlantModel final : public PlantModel {
 public:
  const std::string& kind() const override { return kind_; }
  bool can_fall() const override { return true; }
  double model_omega() const override { return model_omega_; }
  double mass() const override { return mass_; }
  // walk.dcm_limit is taken from `lip` (the balance limits on the robot's sole).
  std::unique_ptr<PlantRun> start(const SampledPlan& plan, const PlanePlan& plane_plan, const GaitPlant& lip) override;

  std::shared_ptr<Humanoid> robot;
  HumanoidWalkOptions walk;  // a study may change it before a run (film_period, fall_pelvis_height)
  double model_omega_ = 0.0;
  double mass_ = 0.0;        // kg

 private:
  std::string kind_ = "mujoco";
};

PlantKind mujoco_plant_kind();

// A robot's files are the scenario's input: an IoError of loading them (robot/robot_description.hpp,
// robot/humanoid.hpp, robot/model_fingerprint.hpp) as the ScenarioError naming plant.robot, so that
// it exits 2 as bad input.
ScenarioError robot_files_error(const IoError& e);

// The robot description of a scenario on the robot (plant.robot), loaded; ScenarioError naming
// plant.robot when it does not load (robot_files_error) or the scenario has none.
RobotDescription scenario_robot_description(const GaitScenario& s);

}  // namespace tubempc
