// The MPC on the measured robot with the whole-body controller's stabiliser (issue 32 items 2
// and 3, in part; robot/humanoid_gait.hpp): the ZMP admittance of the CoM target,
//   dc'' = K (p_meas - p_cmd) - 2 w dc' - w^2 dc,   CoM target = c_cmd + dc,
// lets the MPCs step on the robot's measured CoM state every sample (command_correction 1: the
// raw measurement; 0.1: an estimator with a 0.1 s time constant) where without it the same
// closed loop falls. Checked on the robot itself: the MPC's state against the logged
// measurement, the fall verdict, the feet against the plan. The walk starts from rest: the plan's
// initial double support is 1.5 s (straight_10's 0.6 s starts the LIP reference at 0.118 m/s
// lateral, which the robot standing at rest does not have, and the measured-state loop falls
// at 1.4 s with and without the stabiliser: docs/ROBOT.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robot_scenarios.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/compensated_axis.hpp"
#include "tubempc/observer/disturbance_observer.hpp"
#include "tubempc/io/gait_scenario.hpp"

using namespace tubempc;
using verify::robot_of;
using verify::walk_of;

namespace {

GaitScenario from_rest(double command_correction, double zmp_gain, double start_stand = 1.5) {
  GaitScenario s = verify::jvrc1_open_loop_scenario("lqr-tube");
  s.robot->start_stand = start_stand;  // plant.start_stand
  s.robot->command_correction = command_correction;
  s.robot->zmp_admittance_gain = zmp_gain;
  return s;
}

}  // namespace

TEST(RobotStabiliser, TheMpcOnTheRawMeasurementWalksWithTheZmpAdmittanceAndFallsWithout) {
  GaitExperiment g = build_gait_experiment(from_rest(1.0, 50.0));
  // plant.start_stand lengthened the plan's initial double support (straight_10's is 0.6 s).
  ASSERT_EQ(g.plane_plan.phases().front().duration, 1.5);
  const GaitRunResult r = g.run();
  ASSERT_TRUE(r.summary.judged_by_fall);
  EXPECT_TRUE(is_balanced(r.summary)) << balance_failure(r.summary);
  EXPECT_EQ(r.summary.steps, r.summary.planned_steps);
  // The MPC stepped on the measurement: from the second sample its CoM position and velocity are
  // the logged measured ones, to the rounding of cmd + 1 (x - cmd) (its ZMP is the commanded one).
  ASSERT_GT(r.log.size(), size_t(1000));
  for (size_t k = 1; k < r.log.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      ASSERT_NEAR(r.log[k].seen[a](0), r.log[k].x[a](0), 1e-15) << "sample " << k << " axis " << a;
      ASSERT_NEAR(r.log[k].seen[a](1), r.log[k].x[a](1), 1e-15) << "sample " << k << " axis " << a;
    }
  // The robot stands at the end, at rest (read off the robot), and every foot landed within 1 cm
  // and 2 degrees of its plan.
  EXPECT_GT(robot_of(g).robot->pelvis_height(), robot_of(g).robot->description().fall_pelvis_height);
  EXPECT_FALSE(robot_of(g).robot->measure().other_floor_contact);
  EXPECT_LT(robot_of(g).robot->measure().com_velocity.head<2>().norm(), kRestSpeed);
  ASSERT_EQ(walk_of(g).landed.size(), size_t(10));
  verify::expect_feet_within(g, 0.01, 2.0);
  // The same closed loop without the stabiliser falls, or its simulation diverges.
  const GaitRunResult without = build_gait_experiment(from_rest(1.0, 0.0)).run();
  EXPECT_FALSE(is_balanced(without.summary)) << "the MPC on the raw measurement walked without the stabiliser";
  EXPECT_LT(without.summary.steps, without.summary.planned_steps) << balance_failure(without.summary);
}

TEST(RobotStabiliser, AnEstimatorWithATenthOfASecondTimeConstantWalksWithItAndFallsWithout) {
  // The committed scenario (datasets/scenarios/jvrc1_stabilised.yaml) has this stabiliser and
  // start; its estimate is faster, 0.3 (the last test of this file).
  const GaitScenario file = verify::committed_scenario("jvrc1_stabilised.yaml", "lqr-tube");
  ASSERT_TRUE(file.robot.has_value());
  EXPECT_EQ(file.robot->zmp_admittance_gain, 50.0);
  EXPECT_EQ(file.robot->zmp_admittance_bandwidth, 2.0);
  EXPECT_EQ(file.robot->start_stand, 2.5);
  // command_correction 0.1 per 10 ms sample: the estimate's time constant is
  // -0.01 s / ln(1 - 0.1) = 0.095 s.
  const GaitRunResult with = build_gait_experiment(from_rest(0.1, 50.0, 2.5)).run();
  EXPECT_TRUE(is_balanced(with.summary)) << balance_failure(with.summary);
  // From its first sample the robot stands on the floor and its ZMP stays in its true polygon:
  // a sole loaded at every sample (a margin of -1 is no contact) and no sample outside. The
  // correction's first sample moves the CoM target by 0.1 of the settled robot's offset from the
  // reference's start; at command_correction 1 the whole offset (3.8 mm) lifts the feet off the
  // floor for some 30 ms (docs/ROBOT.md "A hop at the start").
  ASSERT_GT(with.log.size(), size_t(1000));
  for (size_t k = 0; k < with.log.size(); ++k)
    ASSERT_GT(with.log[k].polygon_margin, -1e-6) << "sample " << k << ": the ZMP left the robot's true polygon or no sole was loaded";
  const GaitRunResult without = build_gait_experiment(from_rest(0.1, 0.0, 2.5)).run();
  EXPECT_FALSE(is_balanced(without.summary)) << "kappa 0.1 walked without the stabiliser";
}

// What the compensated formulations' observer measures on the robot (observer.measure): by
// default the state the MPC steps on (the estimate, its ZMP the commanded one), with `plant` the
// robot's measured CoM, CoM velocity and ZMP. Replayed from the log with a fresh observer of the
// same design: each run's logged d^ is the replay on the logged state its option names, sample for
// sample, and not the replay on the other (the two differ on the robot; on the LIP they are one).
TEST(RobotStabiliser, TheObserverMeasuresWhatItsOptionNames) {
  for (bool plant : {false, true}) {
    GaitScenario s = from_rest(0.1, 50.0, 2.5);
    s.formulation = "compensated-mpc";
    s.observer.measure_plant = plant;
    GaitExperiment g = build_gait_experiment(s);
    const auto& cx = dynamic_cast<const CompensatedAxis&>(*g.x);
    const GaitRunResult r = g.run();
    ASSERT_GT(r.log.size(), size_t(500)) << balance_failure(r.summary);
    double named = 0.0, other = 0.0;
    for (int source = 0; source < 2; ++source) {
      const bool measured = source == 1;
      DisturbanceObserver replay(cx.observer_model());
      double worst = 0.0;
      for (size_t k = 0; k < r.log.size(); ++k) {
        const Eigen::Vector3d& y = measured ? r.log[k].x[0] : r.log[k].seen[0];
        double d = 0.0;
        if (k == 0) {
          replay.reset(y, s.observer.initial_estimate);
          d = replay.disturbance();
        } else {
          d = replay.update(r.log[k - 1].u[0], y);
        }
        worst = std::max(worst, std::abs(d - r.log[k].disturbance_estimate[0]));
      }
      (measured == plant ? named : other) = worst;
    }
    EXPECT_LT(named, 1e-12) << (plant ? "plant" : "controller") << ": the logged estimate is not the replay on the named state";
    EXPECT_GT(other, 1e-3) << (plant ? "plant" : "controller") << ": the two measurements gave one estimate";
  }
}

// Where faster feedback still helps (docs/ROBOT.md "The kappa sweep on the committed loop"): the
// tracking IS-MPC on curved_15cm_steps, the plan whose turned soles leave it the narrowest
// lateral ZMP box, on the committed loop with only plant.command_correction changed. At the
// committed 0.3 (a 0.028 s time constant) the estimate follows the robot closely enough that the
// QP stays feasible and the robot walks the plan, stands and lands every foot within 1 cm and 2
// degrees; at 0.1 (0.095 s, the default before) its lateral QP becomes infeasible in single
// support and the run fails.
TEST(RobotStabiliser, TheCommittedEstimateWalksTheCurvedPlanTheTrackingIsMpcLosesAtATenthOfASecond) {
  GaitScenario s = verify::on_hrp4_plan(verify::committed_scenario("jvrc1_stabilised.yaml", "tracking-is-mpc"), "curved_15cm_steps");
  ASSERT_EQ(s.robot->command_correction, 0.3) << "the committed loop's estimator";
  GaitExperiment g = build_gait_experiment(s);
  const GaitRunResult committed = g.run();
  EXPECT_TRUE(is_balanced(committed.summary)) << balance_failure(committed.summary);
  EXPECT_EQ(committed.summary.infeasible_steps[0] + committed.summary.infeasible_steps[1], 0);
  const PlantLandings landed = g.last_run->landings();
  EXPECT_EQ(landed.landed, landed.planned);
  verify::expect_feet_within(g, 0.01, 2.0);
  // At 0.3 the first correction lightens the feet (the smallest floor force in the first 0.3 s is
  // some 230 N of the robot's 611 N: docs/ROBOT.md "A hop at the start") but does not lift them:
  // a sole is loaded and the ZMP in the true polygon at every sample.
  for (size_t k = 0; k < committed.log.size(); ++k)
    ASSERT_GT(committed.log[k].polygon_margin, -1e-6) << "sample " << k << ": the ZMP left the robot's true polygon or no sole was loaded";

  s.robot->command_correction = 0.1;
  const GaitRunResult slower = build_gait_experiment(s).run();
  std::printf("kappa 0.1: %s\n", balance_failure(slower.summary).c_str());
  EXPECT_FALSE(is_balanced(slower.summary)) << "the tracking IS-MPC walked curved_15cm_steps at kappa 0.1";
  EXPECT_GT(slower.summary.infeasible_steps[1], 0) << "the failure at kappa 0.1 is the infeasible lateral QP";
}
