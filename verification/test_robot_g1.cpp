// The Unitree G1 walks with the MPC on its measurement (issue 32 item 4; docs/ROBOT.md "G1"):
// datasets/scenarios/g1_stabilised.yaml, the MPCs' CoM state an estimate corrected towards the
// measured CoM and velocity by kappa = 0.1 per 10 ms sample (a 0.095 s time constant),
//   x^_k = x_k^- + kappa (x_meas,k - x_k^-) on (c, cdot),   x_k^- = A_d x^_{k-1} + B_d u_{k-1},
// the whole-body controller's CoM target taking that correction over the sample's five physics
// steps (plant.correction_ramp), the ZMP admittance (K = 50 1/s^2, 2 rad/s), and the
// description's com_feedback (position 5, velocity 0.3 s). Checked on the robot: the MPC's state
// against the estimator recomputed from the logged measurement, the fall verdict, the feet
// against the plan, on the G1's four standard plans (datasets/plans/g1); and without the
// stabiliser, or with the correction applied at the sample, the same loop falls.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "robot_scenarios.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/plant/robot_plant.hpp"
#include "tubempc/report/robot_studies.hpp"

using namespace tubempc;
using verify::robot_of;
using verify::walk_of;

namespace {

GaitScenario g1_scenario() {
  return load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/g1_stabilised.yaml");
}

GaitScenario on_g1_plan(const std::string& name) {
  const std::string file = std::string(TUBEMPC_SOURCE_DIR) + "/datasets/plans/g1/" + name + ".yaml";
  return scenario_on_plan(g1_scenario(), load_plan(file), name);
}

// The LIP with the ZMP velocity as input over one sample, (c, cdot, z)+ = A_d x + B_d u, by the
// power series of exp([A_c B_c; 0 0] delta) (independent of the library's discretisation).
void lip_sample(double omega, double delta, Eigen::Matrix3d* A, Eigen::Vector3d* B) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M(0, 1) = 1.0;
  M(1, 0) = omega * omega;
  M(1, 2) = -omega * omega;
  M(2, 3) = 1.0;
  M *= delta;
  Eigen::Matrix4d term = Eigen::Matrix4d::Identity(), sum = Eigen::Matrix4d::Identity();
  for (int n = 1; n < 40; ++n) {
    term = term * M / double(n);
    sum += term;
  }
  *A = sum.topLeftCorner<3, 3>();
  *B = sum.topRightCorner<3, 1>();
}

}  // namespace

TEST(RobotG1, WalksItsStraightPlanWithTheMpcOnATenthOfASecondEstimate) {
  const GaitScenario s = g1_scenario();
  ASSERT_TRUE(s.robot.has_value());
  EXPECT_EQ(s.robot->command_correction, 0.1);
  EXPECT_TRUE(s.robot->correction_ramp);
  EXPECT_EQ(s.robot->zmp_admittance_gain, 50.0);
  GaitExperiment g = build_gait_experiment(s);
  EXPECT_EQ(robot_of(g).robot->description().name, "Unitree G1");
  const GaitRunResult r = g.run();
  ASSERT_TRUE(r.summary.judged_by_fall);
  EXPECT_TRUE(is_balanced(r.summary)) << balance_failure(r.summary);
  EXPECT_EQ(r.summary.steps, r.summary.planned_steps);
  // The MPC stepped on the estimate: its CoM position and velocity at every sample are the
  // estimator's, recomputed here from the logged measurement and inputs (the commanded ZMP kept).
  Eigen::Matrix3d A;
  Eigen::Vector3d B;
  lip_sample(s.omega(), s.delta, &A, &B);
  const double kappa = s.robot->command_correction;
  ASSERT_GT(r.log.size(), size_t(1000));
  for (size_t k = 1; k < r.log.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      const Eigen::Vector3d predicted = A * r.log[k - 1].seen[a] + B * r.log[k - 1].u[a];
      for (int i = 0; i < 2; ++i) {
        const double estimate = predicted(i) + kappa * (r.log[k].x[a](i) - predicted(i));
        ASSERT_NEAR(r.log[k].seen[a](i), estimate, 1e-9) << "sample " << k << " axis " << a << " component " << i;
      }
      ASSERT_NEAR(r.log[k].seen[a](2), predicted(2), 1e-9) << "the commanded ZMP, sample " << k << " axis " << a;
    }
  // It stands at the end, at rest, and every foot landed within 1.5 cm and 2 degrees of its plan
  // (measured: 5.6 to 12 mm, the error growing along the walk; docs/ROBOT.md).
  EXPECT_GT(robot_of(g).robot->pelvis_height(), robot_of(g).robot->description().fall_pelvis_height);
  EXPECT_LT(robot_of(g).robot->measure().com_velocity.head<2>().norm(), kRestSpeed);
  ASSERT_EQ(walk_of(g).landed.size(), size_t(10));
  verify::expect_feet_within(g, 0.015, 2.0);
}

// The three parts of the G1's feedback, each needed: without the stabiliser, or with the
// estimate's correction stepped into the CoM target at each sample, the same loop falls.
TEST(RobotG1, FallsWithoutTheStabiliserOrTheRampedCorrection) {
  GaitScenario without_stabiliser = g1_scenario();
  without_stabiliser.robot->zmp_admittance_gain = 0.0;
  GaitScenario stepped = g1_scenario();
  stepped.robot->correction_ramp = false;
  for (const GaitScenario& s : {without_stabiliser, stepped}) {
    const GaitRunResult r = build_gait_experiment(s).run();
    ASSERT_TRUE(r.summary.judged_by_fall);
    EXPECT_GE(r.summary.fallen_at, 0) << "walked: " << (s.robot->correction_ramp ? "without the stabiliser" : "without the ramp");
    EXPECT_FALSE(is_balanced(r.summary));
    std::cout << (s.robot->correction_ramp ? "without the stabiliser" : "correction at the sample") << ": " << balance_failure(r.summary)
              << "\n";
  }
}

// The G1's four standard plans (datasets/plans/g1: straight, turning, side steps, stop and go at
// its size), the nominal MPC (the LQR tube's restriction of the Section 3 W is empty on the G1's
// 5 cm sole once turning_12 has turned by 0.9 rad: compare's table): each walked to its end,
// standing at rest after it, every foot within 3 cm of its plan (the side steps land 2.6 cm off).
TEST(RobotG1, WalksItsFourStandardPlans) {
  for (const char* plan : {"straight_10", "turning_12", "side_step_8", "stop_and_go_10"}) {
    GaitScenario s = on_g1_plan(plan);
    s.formulation = "nominal-mpc";
    GaitExperiment g = build_gait_experiment(s);
    const GaitRunResult r = g.run();
    EXPECT_TRUE(is_balanced(r.summary)) << plan << ": " << balance_failure(r.summary);
    double worst = 0.0;
    for (const FootLanding& l : walk_of(g).landed) worst = std::max(worst, l.position_error);
    EXPECT_EQ(walk_of(g).landed.size(), g.plane_plan.contacts.size() - 2) << plan;
    EXPECT_LT(worst, 0.03) << plan;  // measured: 12, 15, 26 and 12 mm (docs/ROBOT.md)
    std::cout << plan << ": " << (is_balanced(r.summary) ? "walked" : balance_failure(r.summary)) << ", worst landing " << 1000 * worst
              << " mm\n";
  }
}

// The G1's walk log, fitted (issue 33 item 5: a tube from the robot's own W~). The free fit is
// refused by the lag-1 rule (its one-step residuals correlate 0.93 from sample to sample: the LIP
// misses a slow part of the G1's walk), so robot_fit_study fits again with omega held at the
// robot's sqrt(g / h*) (h* = 0.66 m, the description's), identifying the ZMP offsets, the push
// bound and W~; the held-out plan is walked at the robot's h only, and the report says why.
TEST(RobotG1, ItsLogIsFittedWithOmegaHeldAtTheRobotsWhereTheFreeFitIsRefused) {
  const GaitScenario s = g1_scenario();
  const PlanePlan held_out = load_plan(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/plans/g1/turning_12.yaml");
  const RobotFitStudy st = robot_fit_study(s, "lqr-tube", {"nominal-mpc"}, {{"turning_12", held_out}}, 1);
  ASSERT_TRUE(st.free_fit.has_value());
  EXPECT_EQ(st.free_fit->status, LipFitResult::Status::kRefused);
  EXPECT_NE(st.free_fit->message.find("lag-1 correlation"), std::string::npos) << st.free_fit->message;
  ASSERT_EQ(st.fit.status, LipFitResult::Status::kConverged) << st.fit.BriefReport();
  EXPECT_TRUE(st.fit.omega_given);
  EXPECT_NEAR(st.fit.omega, std::sqrt(9.81 / 0.66), 1e-12);
  EXPECT_EQ(st.fit.omega_relative_error, 0.0);
  EXPECT_EQ(st.fit.deviation_horizon, s.horizon);
  for (int a = 0; a < 2; ++a) EXPECT_LT(st.fit.deviation_lower(a), st.fit.deviation_upper(a)) << "axis " << a;
  ASSERT_EQ(st.walks.size(), 1u);
  EXPECT_FALSE(st.walks[0].fitted_height);
  const std::string md = st.to_markdown();
  EXPECT_NE(md.find("The free fit (omega fitted) is refused: the one-step residuals"), std::string::npos) << md;
  EXPECT_NE(md.find("| omega [1/s] | 3.8553 (given) |"), std::string::npos) << md;
  EXPECT_NE(st.fragment.find("omega_error: 0"), std::string::npos) << st.fragment;
}
