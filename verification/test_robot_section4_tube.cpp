// The paper's Section 4 tube on the robot (issue 32 items 3 and 5; docs/ROBOT.md "The paper's
// Section 4 tube on the robot"). Without a stabiliser the IS-MPC's restriction after n samples is
// the ZMP row of sum_{i<n} A^i D W, and the ZMP row of the LIP's A is [0 0 1], so
//   tightening(n) = n |D_z| wbar   (DESIGN §4),
// zero for the Section 3 disturbance (eq. 19, D = [0, 0.01, 0]) that jvrc1_stabilised.yaml states,
// 1.33 mm per sample for Section 4.2's (eq. 18, D = [0, 1, 1] continuous, |w| <= 0.133):
// datasets/scenarios/jvrc1_section4.yaml, the same loop with that tube. On JVRC-1 in MuJoCo:
//  - under eq. 19 the restricted IS-MPC is its nominal counterpart sample for sample: no row of
//    its QP differs, its inputs equal the nominal IS-MPC's at every sample, and both fall;
//  - under eq. 18 the restricted IS-MPC walks straight_10 and stands with no infeasible QP, its
//    restriction binding, where the nominal IS-MPC (which ignores D) has infeasible QPs and diverges:
//    a robot case that tells the tube from no tube;
//  - the robot report's "Does the restriction act?" says which restriction is zero, from these
//    two runs' own binding counts, and why when D has no ZMP component.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robot_scenarios.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/restriction_binding.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/robot_report.hpp"

using namespace tubempc;
using verify::walk_of;

namespace {

int infeasible(const GaitSummary& s) { return s.infeasible_steps[0] + s.infeasible_steps[1]; }

// A push-table cell of the restricted IS-MPC holding a run's binding count (the report reads only
// the label, the restricted flag, and the bindings).
RobotPushTable one_cell_table(const RestrictionBinding& b) {
  RobotPushTable t;
  RobotPushCell c;
  c.formulation = "restricted-is-mpc";
  c.label = "restricted IS-MPC";
  c.restricted = true;
  c.walks_unpushed = true;
  c.binding = b;
  t.cells.push_back(c);
  return t;
}

const char* const kZero = "The restriction of restricted IS-MPC is zero on this scenario";
const char* const kNoZmpComponent = "this scenario's D has no ZMP component (D = [0, 0.01, 0])";

}  // namespace

TEST(RobotSection4Tube, UnderEquation19TheIsMpcRestrictionIsZeroAndItsRunIsTheNominalOnes) {
  const GaitScenario s = verify::committed_scenario("jvrc1_stabilised.yaml", "restricted-is-mpc");
  ASSERT_EQ(s.D, Eigen::Vector3d(0, 0.01, 0));
  ASSERT_FALSE(s.continuous_disturbance);
  GaitExperiment restricted = build_gait_experiment(s);
  GaitScenario n = s;
  n.formulation = "nominal-is-mpc";
  GaitExperiment nominal = build_gait_experiment(n);
  const GaitRunResult r = restricted.run();
  const GaitRunResult m = nominal.run();
  EXPECT_FALSE(is_balanced(r.summary)) << "the paper-cost IS-MPC walked under eq. 19";
  ASSERT_EQ(r.log.size(), m.log.size());
  ASSERT_GT(r.log.size(), size_t(100));
  for (size_t k = 0; k < r.log.size(); ++k)
    for (int a = 0; a < 2; ++a) ASSERT_EQ(r.log[k].u[a], m.log[k].u[a]) << "sample " << k << " axis " << a;
  const RestrictionBinding b = restriction_binding(restricted, nominal, r);
  EXPECT_EQ(b.restricted_rows, 0) << b.to_text();
  EXPECT_EQ(b.binding, 0) << b.to_text();
  // The robot report says so, and why.
  const std::string text = restriction_binding_summary(one_cell_table(b), s.D);
  EXPECT_NE(text.find(kZero), std::string::npos) << text;
  EXPECT_NE(text.find(kNoZmpComponent), std::string::npos) << text;
  EXPECT_NE(text.find("restricted IS-MPC: 0 of 1 on the robot"), std::string::npos) << text;
  // The same zero count beside a D with a ZMP component: zero, but not for that reason.
  const std::string other = restriction_binding_summary(one_cell_table(b), Eigen::Vector3d(0, 1, 1));
  EXPECT_NE(other.find(kZero), std::string::npos) << other;
  EXPECT_EQ(other.find("no ZMP component"), std::string::npos) << other;
}

TEST(RobotSection4Tube, UnderEquation18TheRestrictedIsMpcWalksWhereItsNominalCounterpartDiverges) {
  const GaitScenario s = verify::committed_scenario("jvrc1_section4.yaml", "restricted-is-mpc");
  // The loop of jvrc1_stabilised.yaml, only the tube changed.
  const GaitScenario loop = verify::committed_scenario("jvrc1_stabilised.yaml", "restricted-is-mpc");
  ASSERT_TRUE(s.robot.has_value() && loop.robot.has_value());
  EXPECT_EQ(s.robot->command_correction, loop.robot->command_correction);
  EXPECT_EQ(s.robot->zmp_admittance_gain, loop.robot->zmp_admittance_gain);
  EXPECT_EQ(s.robot->zmp_admittance_bandwidth, loop.robot->zmp_admittance_bandwidth);
  EXPECT_EQ(s.robot->start_stand, loop.robot->start_stand);
  EXPECT_EQ(s.robot->landing_from_stance, loop.robot->landing_from_stance);
  ASSERT_EQ(s.D, Eigen::Vector3d(0, 1, 1));
  ASSERT_TRUE(s.continuous_disturbance);
  ASSERT_EQ(s.axis[1].upper, 0.133);

  GaitExperiment restricted = build_gait_experiment(s);
  const GaitRunResult r = restricted.run();
  ASSERT_TRUE(r.summary.judged_by_fall);
  EXPECT_TRUE(is_balanced(r.summary)) << balance_failure(r.summary);
  EXPECT_EQ(r.summary.steps, r.summary.planned_steps);
  // With the 0.028 s estimate a few QPs are infeasible (6 samples, measured; none with the 0.1 s
  // estimate before stop 55): far fewer than the nominal counterpart's, below.
  const int restricted_infeasible = infeasible(r.summary);
  ASSERT_EQ(walk_of(restricted).landed.size(), size_t(10));
  verify::expect_feet_within(restricted, 0.015, 2.0);  // measured: 2.2 to 11.9 mm
  // The restriction acts: the nominal plan from the same state crosses the tube's bound and the
  // restricted one is held on it.
  GaitScenario n = s;
  n.formulation = "nominal-is-mpc";
  GaitExperiment nominal = build_gait_experiment(n);
  const RestrictionBinding b = restriction_binding(restricted, nominal, r);
  EXPECT_GT(b.restricted_rows, 0) << b.to_text();
  EXPECT_GT(b.binding, 0) << b.to_text();
  // The robot report counts it as binding and does not call it zero.
  const std::string text = restriction_binding_summary(one_cell_table(b), s.D);
  EXPECT_NE(text.find("restricted IS-MPC: 1 of 1 on the robot"), std::string::npos) << text;
  EXPECT_EQ(text.find("is zero on this scenario"), std::string::npos) << text;
  EXPECT_EQ(text.find("no ZMP component"), std::string::npos) << text;

  // The nominal IS-MPC on the same robot and loop (it ignores D): infeasible QPs, and it does not
  // finish the plan.
  const GaitRunResult m = nominal.run();
  EXPECT_FALSE(is_balanced(m.summary)) << "the nominal IS-MPC walked: this robot case does not tell the tube from no tube";
  std::printf("infeasible QPs: restricted %d, nominal %d\n", restricted_infeasible, infeasible(m.summary));
  EXPECT_GT(infeasible(m.summary), 10 * restricted_infeasible);
  EXPECT_LT(m.summary.steps, m.summary.planned_steps);
}
