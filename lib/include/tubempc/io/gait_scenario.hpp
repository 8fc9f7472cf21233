// Gait scenario files (YAML, `kind: gait`; documented in datasets/README.md): the model (CoM
// height, g), sampling (delta, N), a plan (a file, one of the standard plans, or a generator),
// the formulation and its weights, the disturbance on each axis, the plant's omega* and the
// tube's bound. Errors are ScenarioErrors naming the key path.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "tubempc/gait/is_mpc_gait.hpp"
#include "tubempc/gait/lqr_tube_gait.hpp"
#include "tubempc/observer/disturbance_observer.hpp"
#include "tubempc/sim/disturbance_source.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

struct GaitAxisDisturbance {
  double lower = 0.0, upper = 0.0;
  DisturbanceOptions generator;  // kind, seed, vertex (bit 0: upper)
};

// `plant: {kind: mujoco, robot: PATH, com_height: H, command_correction: K}`: the closed loop runs
// on the multibody humanoid (robot/humanoid_gait.hpp) instead of the LIP; PATH is a robot
// description (robot/robot_description.hpp, e.g. datasets/robots/g1/robot.yaml), relative to the
// scenario's folder; com_height (the height the robot walks at) defaults to the description's.
// `plant.push: {direction: forward | backward | left | right, phase: mid-single-support |
// start-double-support, step: S, duration: T, impulse: I}`: a force I / T [N] on the pelvis for
// T s from the middle of single support S (counted from 1) or the start of the double support
// after it (robot/humanoid_gait.hpp, PelvisPush).
// `plant.stabiliser: {zmp_gain: K, bandwidth: W}`: the whole-body controller's ZMP admittance
// (HumanoidWalkOptions::zmp_admittance_gain, _bandwidth; off unless stated). `plant.start_stand: S`:
// the plan's initial double support lengthened to at least S s on the robot.
// `plant.correction_ramp: true`: the CoM target takes the estimate's correction over the sample
// instead of at it (HumanoidWalkOptions::ramp_correction; off unless stated).
// `plant.landing_from_stance: true`: each swing's goal corrected by the stance foot's measured
// position error (HumanoidWalkOptions::landing_from_stance; off unless stated).
struct RobotPushSpec {
  std::string direction = "forward", phase = "mid-single-support";
  int step = 3;
  double duration = 0.1;  // s
  double impulse = 0.0;   // N s
};

struct RobotPlantSpec {
  std::string robot;                  // the robot description's path
  double com_height = 0.0;           // 0: the description's com_height
  double command_correction = 0.005;  // HumanoidWalkOptions::command_correction
  std::optional<RobotPushSpec> push;
  double zmp_admittance_gain = 0.0;       // HumanoidWalkOptions::zmp_admittance_gain (plant.stabiliser.zmp_gain)
  double zmp_admittance_bandwidth = 2.0;  // HumanoidWalkOptions::zmp_admittance_bandwidth (plant.stabiliser.bandwidth)
  // plant.start_stand: S [s]: the plan's initial double support lengthened to at least S on the
  // robot (0: the plan's own), so that a walk whose LIP reference starts moving at once starts
  // from rest (docs/ROBOT.md, the stabiliser).
  double start_stand = 0.0;
  bool correction_ramp = false;  // HumanoidWalkOptions::ramp_correction (plant.correction_ramp)
  bool landing_from_stance = false;  // HumanoidWalkOptions::landing_from_stance (plant.landing_from_stance)
};

struct GaitScenario {
  std::string name;
  PlanePlan plan;
  std::string plan_source;         // "file PATH", "standard NAME" or "generator ..."
  double com_height = 0.0;         // the model's h (default: the plan's)
  bool com_height_from_plan = true;  // false: model.com_height was stated
  double gravity = 9.81;
  double delta = 0.01;
  int horizon = 100;
  double zmp_box_y_weight = 1.0;  // sampling.zmp_box_y_weight: the box inside a turned sole maximises hx hy^k
  // A key of the formulation registry (formulations/formulation.hpp), checked when the experiment
  // is built. The older spelling `formulation: lqr-tube | is-mpc` with `restriction: BOOL` is
  // read as nominal-mpc / lqr-tube / nominal-is-mpc / restricted-is-mpc.
  std::string formulation = "lqr-tube";
  LqrTubeOptions lqr;              // weights (the formulation sets horizon and restriction)
  IsMpcGaitOptions is_mpc;         // Psi, beta, tail (likewise)
  Eigen::Vector3d D = Eigen::Vector3d(0, 0.01, 0);  // as given
  bool continuous_disturbance = false;               // D in continuous time (eqs. 17-18)
  GaitAxisDisturbance axis[2];
  double plant_omega_scale = 1.0;  // omega* = omega * scale (plant.omega_scale or plant.com_height)
  // tube.deviation: W~, the bound on w - d^ for the compensated formulations (DESIGN §9), per axis;
  // nullopt: derived from the observer (GaitExperiment::tube_deviation).
  std::optional<std::pair<double, double>> tube_deviation[2];
  ObserverOptions observer;        // `observer:` (DESIGN §9)
  std::optional<double> tube_omega_error;  // the tube's W from omega (1 +- e) (DESIGN §5) instead
  double dcm_limit[2] = {0.0, 0.0};  // per axis; 0: default_dcm_limit (gait/balance.hpp)
  double fall_distance = 1.0;
  bool start_at_rest = false;      // simulation.start: reference (default) | rest (GaitPlant)
  // plant.kind: a key of the plant kinds' registry (plant/plant_kind.hpp), checked when the
  // experiment is built. The built-in kinds' keys are parsed here: lip's into plant_omega_scale,
  // mujoco's into `robot`; another kind reads its own from plant_yaml (the `plant:` block as YAML
  // text; plant_base_dir resolves its relative paths).
  std::string plant_kind = "lip";
  std::string plant_yaml;
  std::string plant_base_dir = ".";
  std::optional<RobotPlantSpec> robot;  // plant.kind = mujoco
  // The YAML this scenario was parsed from, with its included fragment's text appended: an
  // identity (the sweep's) that hashes it changes with any edit of either file, including fields
  // that a field-by-field identity would have to list one by one (observer:, tube.deviation).
  std::string source_text;
  double omega() const;
};


// `base_dir` resolves a relative plan.file. Throws ScenarioError naming the key.
GaitScenario parse_gait_scenario(const std::string& yaml_text, const std::filesystem::path& base_dir = ".");
GaitScenario load_gait_scenario(const std::filesystem::path& path, std::uintmax_t max_input_bytes = kDefaultMaxInputBytes);
// The scenario with another plan (sweep grids, compare --plans): one rule for every command —
// the model's CoM height is the scenario's model.com_height when it states one, else the new
// plan's own; the caller reports a plan whose stated height is not the one used.
GaitScenario scenario_on_plan(const GaitScenario& base, const PlanePlan& plan, const std::string& source);

// The plan the robot of a scenario on it walks (the mujoco kind's make, plant/robot_plant.hpp):
// the scenario's, its initial double support lengthened to plant.start_stand. A push on the robot
// (plant.push, the push table) is timed on this plan. A scenario not on the robot: its plan.
PlanePlan robot_walk_plan(const GaitScenario& s);
// True when the file's top level has `kind: gait` (the other scenarios are LTI ones).
bool is_gait_scenario_text(const std::string& yaml_text);

}  // namespace tubempc
