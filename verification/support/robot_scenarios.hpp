// The robot scenarios the robot tests start from, under a registered formulation:
//  - committed_scenario(file, formulation): a committed file of datasets/scenarios;
//  - jvrc1_open_loop_scenario: datasets/scenarios/jvrc1_open_loop.yaml (JVRC-1 in MuJoCo,
//    straight_10, the loop before issue 32: the MPC on its own command corrected by kappa = 0.005,
//    no stabiliser), which most of them use: the verdict, push and fit machinery does not depend
//    on the loop, and their cases were measured on it. The default robot loop,
//    datasets/scenarios/jvrc1_stabilised.yaml, is loaded by name where a test is about it;
//  - on_hrp4_plan(base, plan): the base scenario on one of the 25 HRP-4 plans (datasets/plans/lwc-hrp4).
// And what a walk is checked by: expect_feet_within (every landed foot against its planned contact).
// Needs TUBEMPC_SOURCE_DIR (the test target's compile definition).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/plant/robot_plant.hpp"

namespace tubempc::verify {

inline GaitScenario committed_scenario(const std::string& file, const std::string& formulation) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/" + file);
  s.formulation = formulation;
  return s;
}

inline GaitScenario jvrc1_open_loop_scenario(const std::string& formulation) {
  return committed_scenario("jvrc1_open_loop.yaml", formulation);
}

inline GaitScenario on_hrp4_plan(const GaitScenario& base, const std::string& plan) {
  return scenario_on_plan(base, load_plan(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/plans/lwc-hrp4/" + plan + ".yaml"), plan);
}

// The robot of an experiment on it (plant/robot_plant.hpp), and what its last walk left.
inline RobotPlantModel& robot_of(const GaitExperiment& g) { return *g.plant_as<RobotPlantModel>(); }
inline const RobotPlantRun& walk_of(const GaitExperiment& g) { return *g.run_as<RobotPlantRun>(); }

// Every foot of the last walk landed within `position` m and `yaw_degrees` of its planned contact.
inline void expect_feet_within(const GaitExperiment& g, double position, double yaw_degrees) {
  for (const FootLanding& l : walk_of(g).landed) {
    EXPECT_LT(l.position_error, position) << "contact " << l.contact;
    EXPECT_LT(l.yaw_error, yaw_degrees * M_PI / 180.0) << "contact " << l.contact;
  }
}

}  // namespace tubempc::verify
