// The robot scenario most robot tests start from: datasets/scenarios/jvrc1_open_loop.yaml (JVRC-1
// in MuJoCo, straight_10, the loop before issue 32: the MPC on its own command corrected by
// kappa = 0.005, no stabiliser; the verdict, push and fit machinery does not depend on the loop, and
// these tests' cases were measured on it) under a registered formulation. The default robot loop,
// datasets/scenarios/jvrc1_stabilised.yaml, is loaded by name where a test is
// about it. Needs TUBEMPC_SOURCE_DIR (the test
// target's compile definition).
#pragma once

#include <string>

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/plant/robot_plant.hpp"

namespace tubempc::verify {

inline GaitScenario jvrc1_open_loop_scenario(const std::string& formulation) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_open_loop.yaml");
  s.formulation = formulation;
  return s;
}

// The robot of an experiment on it (plant/robot_plant.hpp), and what its last walk left.
inline RobotPlantModel& robot_of(const GaitExperiment& g) { return *g.plant_as<RobotPlantModel>(); }
inline const RobotPlantRun& walk_of(const GaitExperiment& g) { return *g.run_as<RobotPlantRun>(); }

}  // namespace tubempc::verify
