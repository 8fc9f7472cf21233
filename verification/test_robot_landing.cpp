// Where the feet land on the robot (issue 32 item 3: "the feet land within 1 cm and 2 degrees";
// robot/humanoid_gait.hpp, HumanoidWalkOptions::landing_from_stance). The joint servo reproduces
// the reference configuration's joint angles, so a swing foot lands where the reference's does
// relative to the real stance foot:
//   p_swing = p_stance + (r_goal - r_stance).
// A stance foot that creeps on its soft contacts (e_s = measured - planned) therefore carries
// e_s into the next landing, and the errors add up along a walk. With landing_from_stance the
// reference's goal is the plan's + o_s - e_s, so the foot lands at the plan's goal. Checked on
// the robot against the plan's contacts (the reference is the plan itself, not the controller's
// offsets): turning_12, whose turned steps make the stance error grow fastest.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "robot_scenarios.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/plant/plant_kind.hpp"

using namespace tubempc;
using verify::walk_of;

namespace {

GaitScenario on_turning_12(bool landing_from_stance) {
  GaitScenario s = verify::committed_scenario("jvrc1_stabilised.yaml", "nominal-mpc");
  EXPECT_TRUE(s.robot->landing_from_stance) << "the committed loop corrects the swing's goal";
  s.robot->landing_from_stance = landing_from_stance;
  return scenario_on_plan(s, load_plan(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/plans/turning_12.yaml"), "turning_12");
}

// The walk's own worst landing (what compare's worst_landing column reports).
double worst_landing(const GaitExperiment& g) { return g.last_run->landings().worst_position; }

}  // namespace

TEST(RobotLanding, TheSwingGoalCorrectedByTheStanceFootLandsEveryFootOfTheTurningPlanWithinTwoMillimetres) {
  GaitExperiment with = build_gait_experiment(on_turning_12(true));
  const GaitRunResult r = with.run();
  ASSERT_TRUE(is_balanced(r.summary)) << balance_failure(r.summary);
  ASSERT_EQ(walk_of(with).landed.size(), size_t(12));
  verify::expect_feet_within(with, 0.002, 2.0);
  // Without the correction the same walk's stance errors add up: its last landings are more
  // than 1 cm off (measured 1.15 cm at the 11th, growing from 0.3 cm at the first).
  GaitExperiment without = build_gait_experiment(on_turning_12(false));
  const GaitRunResult w = without.run();
  ASSERT_TRUE(is_balanced(w.summary)) << balance_failure(w.summary);
  std::printf("worst landing: %.4f m with the correction, %.4f m without\n", worst_landing(with), worst_landing(without));
  EXPECT_GT(worst_landing(without), 0.01);
  EXPECT_GT(walk_of(without).landed.back().position_error, 3 * walk_of(without).landed.front().position_error)
      << "the errors without the correction did not grow along the walk";
}
