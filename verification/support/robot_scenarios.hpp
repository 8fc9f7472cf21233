// The robot scenario the robot tests start from: datasets/scenarios/jvrc1_straight_10.yaml (JVRC-1
// in MuJoCo, straight_10) under a registered formulation. Needs TUBEMPC_SOURCE_DIR (the test
// target's compile definition).
#pragma once

#include <string>

#include "tubempc/io/gait_scenario.hpp"

namespace tubempc::verify {

inline GaitScenario jvrc1_scenario(const std::string& formulation) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_straight_10.yaml");
  s.formulation = formulation;
  return s;
}

}  // namespace tubempc::verify
