// The robot scenario the robot tests start from: datasets/scenarios/jvrc1_straight_10.yaml (JVRC-1
// in MuJoCo, straight_10) under a registered formulation. Needs TUBEMPC_SOURCE_DIR (the test
// target's compile definition).
#pragma once

#include <string>

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/plant/robot_plant.hpp"

namespace tubempc::verify {

inline GaitScenario jvrc1_scenario(const std::string& formulation) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_straight_10.yaml");
  s.formulation = formulation;
  return s;
}

// The robot of an experiment on it (plant/robot_plant.hpp), and what its last walk left.
inline RobotPlantModel& robot_of(const GaitExperiment& g) { return *g.plant_as<RobotPlantModel>(); }
inline const RobotPlantRun& walk_of(const GaitExperiment& g) { return *g.run_as<RobotPlantRun>(); }

}  // namespace tubempc::verify
