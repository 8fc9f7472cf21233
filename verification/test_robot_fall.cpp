// A fall is a fall (gait/balance.hpp): on the robot, balance is what the robot did, judged by
// the plant's fall verdict (the pelvis below the description's height, or a body but the feet on
// the floor), through the plan and a stand of 2 s after its last step, ending at rest above the
// feet; the DCM error is reported beside the verdict, never folded into it. Every check reads
// the robot itself (its pelvis, its contacts, the logged CoM) after the run, independently of
// the summary's verdict.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "robot_scenarios.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/gait_scenario.hpp"

using namespace tubempc;
using verify::robot_of;
using verify::walk_of;

namespace {

using verify::jvrc1_open_loop_scenario;
using verify::on_hrp4_plan;

GaitScenario pushed(GaitScenario s, const std::string& direction, const std::string& phase, int step, double impulse) {
  s.robot->push = RobotPushSpec{direction, phase, step, 0.1, impulse};
  return s;
}

// The end of the plan's last swing (the last touchdown), from the scenario's own plan.
double last_touchdown(const PlanePlan& plan) {
  double t = 0.0;
  for (const PlanePhase& ph : plan.phases())
    if (ph.kind == PlanePhase::Kind::kSingleSupport) t = ph.t_start + ph.duration;
  return t;
}

// Whether the robot, as the run left it, has fallen by the description's clauses: read off the
// simulated robot directly (its pelvis, its contacts with the floor).
bool robot_has_fallen(const GaitExperiment& g) {
  const HumanoidMeasurement m = robot_of(g).robot->measure();
  return robot_of(g).robot->pelvis_height() < robot_of(g).robot->description().fall_pelvis_height || m.other_floor_contact;
}

}  // namespace

TEST(RobotFall, AWalkWithALargeDcmErrorAndNoFallIsSurvived) {
  // straight_10, a 4.4 N s forward push at the 4th single support: the lateral DCM error passes
  // the LIP's limit (twice the sole's half-width, 0.084 m on JVRC-1) and the robot walks on to
  // the end and stands: survived, the DCM error beside the verdict.
  GaitExperiment g = build_gait_experiment(pushed(jvrc1_open_loop_scenario("nominal-mpc"), "forward", "mid-single-support", 4, 4.4));
  const GaitRunResult r = g.run();
  const GaitSummary& m = r.summary;
  ASSERT_TRUE(m.judged_by_fall);
  EXPECT_GE(m.first_dcm_violation, 0) << "the case needs a DCM error above its limit: " << m.max_dcm_error;
  EXPECT_TRUE(is_balanced(m)) << balance_failure(m);
  EXPECT_EQ(m.fallen_at, -1);
  EXPECT_EQ(m.steps, m.planned_steps);
  EXPECT_FALSE(robot_has_fallen(g)) << "pelvis at " << robot_of(g).robot->pelvis_height();
  // At rest at the end, recomputed from the logged CoM velocity.
  const GaitStepLog& last = r.log.back();
  EXPECT_NEAR(std::hypot(last.x[0](1), last.x[1](1)), m.final_com_speed, 1e-12);
  EXPECT_LT(m.final_com_speed, kRestSpeed);
  EXPECT_NE(balance_remarks(m).find("above its limit from sample " + std::to_string(m.first_dcm_violation)), std::string::npos)
      << balance_remarks(m);
}

TEST(RobotFall, APushThatFellsTheRobotIsAFallWithItsTimeAndCauseAndOneFarBelowIsSurvived) {
  const GaitScenario base = jvrc1_open_loop_scenario("nominal-mpc");
  GaitExperiment hard = build_gait_experiment(pushed(base, "left", "mid-single-support", 3, 40.0));
  const GaitSummary m = hard.run().summary;
  ASSERT_GE(m.fallen_at, 0) << balance_failure(m);
  std::printf("40 N s left at the 3rd single support: %s\n", balance_failure(m).c_str());
  EXPECT_TRUE(robot_has_fallen(hard)) << "the run stopped at a sample the robot had not fallen: pelvis at " << robot_of(hard).robot->pelvis_height();
  EXPECT_FALSE(m.fall_cause.empty());
  std::ostringstream when;
  when.precision(4);
  when << "fell at " << m.fallen_at * base.delta << " s: " << m.fall_cause;
  EXPECT_EQ(balance_failure(m), when.str());
  EXPECT_GT(m.fallen_at * base.delta, robot_of(hard).walk.pushes.at(0).t_start);
  EXPECT_EQ(m.steps, m.fallen_at + 1);
  EXPECT_EQ(balance_failure(m).find("-"), std::string::npos) << "no negative time: " << balance_failure(m);

  GaitExperiment soft = build_gait_experiment(pushed(base, "left", "mid-single-support", 3, 2.0));
  const GaitSummary s = soft.run().summary;
  EXPECT_TRUE(is_balanced(s)) << balance_failure(s);
  EXPECT_FALSE(robot_has_fallen(soft));
}

// A sample with no foot on the floor has no support polygon and no measured ZMP: its margin is
// NaN, counted in no_zmp_samples and left out of the minimum, which is over the samples that
// have one (the robot had logged a margin of -1 m there, a number nothing had measured). Read
// against the robot's own contact log: the feet in the polygon at each sample.
TEST(RobotFall, ASampleWithNoFootOnTheFloorHasNoMarginAndIsCountedApart) {
  GaitExperiment g = build_gait_experiment(pushed(jvrc1_open_loop_scenario("nominal-mpc"), "left", "mid-single-support", 3, 40.0));
  const GaitRunResult r = g.run();
  const GaitSummary& m = r.summary;
  const HumanoidJointLog& joints = walk_of(g).joints;
  ASSERT_EQ(joints.polygon_feet.size(), Eigen::Index(r.log.size()));
  int airborne = 0, outside = 0;
  double min_margin = INFINITY;
  for (size_t k = 0; k < r.log.size(); ++k) {
    const double margin = r.log[k].polygon_margin;
    if (joints.polygon_feet(Eigen::Index(k)) == 0) {
      ++airborne;
      EXPECT_TRUE(std::isnan(margin)) << "sample " << k << ": no foot on the floor, margin " << margin;
    } else {
      ASSERT_TRUE(std::isfinite(margin)) << "sample " << k;
      min_margin = std::min(min_margin, margin);
      outside += margin < -1e-9;
    }
  }
  std::printf("40 N s left: %d of %zu samples with no foot on the floor; %s\n", airborne, r.log.size(), balance_remarks(m).c_str());
  ASSERT_GT(airborne, 0) << "the case needs samples with no foot on the floor: find another push";
  EXPECT_EQ(m.no_zmp_samples, airborne);
  EXPECT_EQ(m.polygon_violations, outside);
  EXPECT_EQ(m.min_polygon_margin, min_margin);
  EXPECT_GT(m.min_polygon_margin, -1.0 + 1e-6) << "the minimum is a measured margin, not the old sentinel";
  EXPECT_NE(balance_remarks(m).find(std::to_string(airborne) + " with no foot on the floor"), std::string::npos) << balance_remarks(m);
}

TEST(RobotFall, ABodyOnTheFloorIsAFallWhateverThePelvisHeight) {
  // The pelvis clause set out of reach (2 cm): only the contact clause can see this fall.
  GaitExperiment g = build_gait_experiment(pushed(jvrc1_open_loop_scenario("nominal-mpc"), "left", "mid-single-support", 3, 40.0));
  robot_of(g).walk.fall_pelvis_height = 0.02;
  const GaitSummary m = g.run().summary;
  ASSERT_GE(m.fallen_at, 0) << balance_failure(m);
  std::printf("the pelvis clause at 2 cm: %s\n", balance_failure(m).c_str());
  EXPECT_NE(m.fall_cause.find("on the floor"), std::string::npos) << m.fall_cause;
  EXPECT_EQ(m.fall_cause.find("pelvis"), std::string::npos) << m.fall_cause;
  const HumanoidMeasurement now = robot_of(g).robot->measure();
  EXPECT_TRUE(now.other_floor_contact);
  EXPECT_NE(m.fall_cause.find(robot_of(g).robot->body_name(now.other_floor_body)), std::string::npos) << m.fall_cause;
}

TEST(RobotFall, TheRobotStandsTwoSecondsAfterItsLastStepAndIsJudgedThere) {
  const GaitScenario base = jvrc1_open_loop_scenario("nominal-mpc");
  GaitExperiment g = build_gait_experiment(base);
  const GaitRunResult r = g.run();
  const GaitSummary& m = r.summary;
  ASSERT_TRUE(is_balanced(m)) << balance_failure(m);
  // From the scenario's own plan, not the experiment's: the log runs 2 s past the last touchdown
  // and past the plan's own end.
  const double touchdown = last_touchdown(base.plan);
  EXPECT_GE(r.log.back().t, touchdown + kStandAfterLastStep - 1e-9);
  EXPECT_GE(r.log.back().t, base.plan.duration() + kStandAfterLastStep - base.delta - 1e-9);
  EXPECT_NEAR(m.stand_time, r.log.back().t - touchdown, 1e-9);
  EXPECT_LT(m.final_com_speed, kRestSpeed);
  EXPECT_GE(m.final_com_margin, 0.0);

  // A walk that reaches the plan's end and falls standing: forward_25cm_steps, unpushed. Judged
  // at the plan's end it would be survived; the stand shows the fall, after the plan's duration.
  const GaitScenario f25 = on_hrp4_plan(base, "forward_25cm_steps");
  GaitExperiment h = build_gait_experiment(f25);
  const GaitSummary fell = h.run().summary;
  ASSERT_GE(fell.fallen_at, 0) << "forward_25cm_steps no longer falls in the stand: find another case. " << balance_failure(fell);
  EXPECT_GT(fell.fallen_at * base.delta, f25.plan.duration());
  EXPECT_TRUE(robot_has_fallen(h));
  EXPECT_FALSE(is_balanced(fell));
}
