// The multibody humanoid plant (JVRC-1 in MuJoCo, datasets/robots/jvrc1): the facts its README
// states, checked on the model as committed; the whole-body controller following a plan's
// nominal CoM open loop; and the MPC closed loop on the measured robot.
#include <gtest/gtest.h>
#include <unistd.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "robot_scenarios.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/robot/humanoid_gait.hpp"

using namespace tubempc;
using verify::robot_of;
using verify::walk_of;

// Every heap allocation of this program, C and C++ (Eigen's and MuJoCo's go through malloc):
// glibc lets a program interpose malloc and forward to __libc_malloc. Not under AddressSanitizer,
// whose runtime interposes malloc itself (the allocation test is then skipped).
#if defined(__SANITIZE_ADDRESS__)
#define TUBEMPC_COUNT_ALLOCATIONS 0
#else
#define TUBEMPC_COUNT_ALLOCATIONS 1
#endif
namespace {
std::atomic<long> heap_allocations{0};
}
#if TUBEMPC_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}
extern "C" void* malloc(std::size_t n) {
  heap_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  heap_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  heap_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
#endif

namespace {

constexpr double kTwoDegrees = 2.0 * M_PI / 180.0;  // the landing tolerance in yaw [rad]

std::string robot_file(const std::string& name) { return std::string(TUBEMPC_SOURCE_DIR) + "/datasets/robots/" + name + "/robot.yaml"; }

HumanoidOptions robot_options(const std::string& name) {
  HumanoidOptions o;
  o.robot = load_robot_description(robot_file(name));
  return o;
}
HumanoidOptions jvrc1() { return robot_options("jvrc1"); }

// The Section 3 scenario on straight_10 with the robot's own sole, no injected disturbance.
GaitScenario robot_scenario(const Humanoid& robot, const std::string& formulation) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/section3_lqr_tube.yaml");
  s.formulation = formulation;
  s.plan.sole.half_length = robot.sole_half_size().x();
  s.plan.sole.half_width = robot.sole_half_size().y();
  for (auto& a : s.axis) a = GaitAxisDisturbance{};
  return s;
}

// JVRC-1 as a scenario's plant (plant.kind: mujoco), the model's h, kappa = 0.005, no push.
RobotPlantSpec jvrc1_plant() { return RobotPlantSpec{robot_file("jvrc1"), 0.0, 0.005, std::nullopt}; }

// robot_scenario on an HRP-4 plan of datasets/plans/lwc-hrp4, with JVRC-1 as the plant.
GaitScenario robot_scenario_on_hrp4_plan(const Humanoid& robot, const std::string& formulation, const std::string& plan) {
  GaitScenario s = scenario_on_plan(robot_scenario(robot, formulation),
                                    load_plan(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/plans/lwc-hrp4/" + plan + ".yaml"), plan);
  s.plant_kind = "mujoco";
  s.robot = jvrc1_plant();
  return s;
}

}  // namespace

TEST(Humanoid, TheModelStandsAtItsStatedFigures) {
  Humanoid robot(jvrc1());
  EXPECT_NEAR(robot.mass(), 62.4, 0.05);  // README: 62.4 kg
  EXPECT_DOUBLE_EQ(robot.timestep(), 0.001);
  // The sole, the flat bottom face of the ankle's collision mesh: 0.199 m x 0.084 m, centred 38 mm
  // ahead of the ankle (the mesh's bounding box, 0.252 m x 0.100 m, includes the chamfered heel
  // and toe; TheContactForcesZmpReachesTheSolesEdgeAndNoFurther checks the face by physics).
  EXPECT_NEAR(robot.sole_half_size().x(), 0.0994, 0.0005);
  EXPECT_NEAR(robot.sole_half_size().y(), 0.042, 0.0005);
  EXPECT_NEAR(robot.sole_offset().x(), 0.038, 0.0005);
  // README: the half-sitting CoM at 0.863 m (measured standing, with the joints' sag).
  EXPECT_NEAR(robot.half_sitting_com_height(), 0.863, 0.003);
  const FootPose left{Eigen::Vector3d(0, 0.09, 0), 0.0}, right{Eigen::Vector3d(0, -0.09, 0), 0.0};
  robot.reset(left, right, Eigen::Vector3d(0, 0, 0.80), 0.5);
  // It stands for 10 s (the figure), judged over the last 9 s.
  double force = 0.0, worst_height = 0.0, worst_zmp = 0.0;
  int samples = 0;
  for (int k = 0; k < 10000; ++k) {
    robot.step(HumanoidTargets{Eigen::Vector3d(0, 0, 0.80), left, right});
    if (k >= 1000 && k % 10 == 0) {
      const HumanoidMeasurement m = robot.measure();
      force += m.normal_force;
      ++samples;
      worst_height = std::max(worst_height, std::abs(m.com.z() - 0.80));
      ASSERT_TRUE(m.zmp_valid);
      worst_zmp = std::max(worst_zmp, m.zmp.cwiseAbs().maxCoeff());
    }
  }
  const double mg = robot.mass() * robot.gravity();
  EXPECT_NEAR(force / samples, mg, 0.015 * mg);  // README: the normal forces sum to m g within 1.5 %
  EXPECT_LE(worst_height, 0.005);
  EXPECT_LE(worst_zmp, 0.05);  // near the CoM's ground projection (the origin)
}

// The Unitree G1 from its description file alone (datasets/robots/g1/robot.yaml): the model's
// figures (its README: 35.1 kg, 2 ms step; the sole the quadrilateral of four 5 mm spheres at
// (-0.05, +-0.025) and (0.12, +-0.03), 0.035 m below the ankle-roll body, so the rectangle
// centred in it is 0.17 m x 0.05 m, 35 mm ahead), then 10 s standing under the whole-body
// controller with the CoM at the description's com_height and the contact forces at m g.
TEST(Humanoid, TheG1StandsTenSecondsFromItsDescriptionAlone) {
  Humanoid robot(robot_options("g1"));
  EXPECT_EQ(robot.description().name, "Unitree G1");
  EXPECT_NEAR(robot.mass(), 35.1, 0.05);
  EXPECT_DOUBLE_EQ(robot.timestep(), 0.002);
  EXPECT_EQ(robot.steps_per_sample(), 5);
  EXPECT_NEAR(robot.sole_half_size().x(), 0.085, 1e-9);
  EXPECT_NEAR(robot.sole_half_size().y(), 0.025, 1e-9);
  EXPECT_NEAR(robot.sole_offset().x(), 0.035, 1e-9);
  EXPECT_NEAR(robot.sole_offset().y(), 0.0, 1e-9);
  const double h = robot.description().com_height;
  const FootPose left{Eigen::Vector3d(0, 0.12, 0), 0.0}, right{Eigen::Vector3d(0, -0.12, 0), 0.0};
  const Eigen::Vector3d com(0.035, 0, h);  // over the soles' centres
  robot.reset(left, right, com, 0.5);
  const int steps = int(std::lround(10.0 / robot.timestep()));
  double force = 0.0, worst_height = 0.0, worst_zmp = 0.0, worst_force = 0.0;
  int samples = 0;
  const double mg = robot.mass() * robot.gravity();
  for (int k = 0; k < steps; ++k) {
    robot.step(HumanoidTargets{com, left, right});
    if (k % 5 == 0) {
      const HumanoidMeasurement m = robot.measure();
      ASSERT_TRUE(robot.divergence().empty()) << robot.divergence();
      ASSERT_FALSE(m.other_floor_contact) << "a body but the feet touches the floor at t = " << m.t;
      ASSERT_TRUE(m.zmp_valid) << "no contact at t = " << m.t;
      force += m.normal_force;
      ++samples;
      worst_force = std::max(worst_force, std::abs(m.normal_force - mg));
      worst_height = std::max(worst_height, std::abs(m.com.z() - h));
      worst_zmp = std::max(worst_zmp, (m.zmp - com.head<2>()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_NEAR(force / samples, mg, 0.02 * mg);  // the issue: forces = m g within 2 %
  EXPECT_LE(worst_force, 0.1 * mg) << "the largest excursion of the contact forces from m g";
  EXPECT_LE(worst_height, 0.005) << "the CoM against the description's com_height " << h << " m";
  EXPECT_LE(worst_zmp, 0.02) << "the ZMP against the CoM's ground projection";
  std::cout << "G1 standing 10 s: mean force " << force / samples << " N (m g " << mg << " N), worst |f - m g| " << worst_force
            << " N, worst |CoM z - h| " << worst_height << " m, worst ZMP offset " << worst_zmp << " m\n";
}

// The description's com_feedback (robot/robot_description.hpp): on its soft legs (2000 N m/rad)
// the G1 reset at a CoM target over one sole (the plans' start: lateral -0.062 m, the feet
// 0.15 m apart, the sole's outer edge at -0.1 m) settles beyond it and tips over the outer edge;
// with the whole-body controller's CoM target corrected by the measured CoM (datasets/robots/g1:
// position 5, velocity 0.3 s) it stands there, within 2 cm of the target.
TEST(Humanoid, TheG1sCoMFeedbackHoldsItOverOneSoleWhereWithoutItItTips) {
  const HumanoidOptions with = robot_options("g1");
  ASSERT_GT(with.robot.com_position_feedback, 0.0);
  ASSERT_GT(with.robot.com_velocity_feedback, 0.0);
  HumanoidOptions without = with;
  without.robot.com_position_feedback = without.robot.com_velocity_feedback = 0.0;
  const FootPose left{Eigen::Vector3d(0, 0.075, 0), 0.0}, right{Eigen::Vector3d(0, -0.075, 0), 0.0};
  const Eigen::Vector3d com(0.035, -0.062, with.robot.com_height);
  struct Stand {
    double lowest_pelvis = 1e9, worst_lateral = 0.0;
  };
  auto stand = [&](const HumanoidOptions& o) {
    Humanoid robot(o);
    robot.reset(left, right, com, 0.5);
    Stand s;
    for (int k = 0; k < int(std::lround(4.0 / robot.timestep())); ++k) {
      robot.step(HumanoidTargets{com, left, right});
      if (k % 5) continue;
      s.lowest_pelvis = std::min(s.lowest_pelvis, robot.pelvis_height());
      s.worst_lateral = std::max(s.worst_lateral, std::abs(robot.measure().com.y() - com.y()));
    }
    return s;
  };
  const Stand held = stand(with), tipped = stand(without);
  EXPECT_GT(held.lowest_pelvis, with.robot.fall_pelvis_height);
  EXPECT_LT(held.worst_lateral, 0.02) << "the CoM against its target over the right sole";
  EXPECT_LT(tipped.lowest_pelvis, without.robot.fall_pelvis_height) << "without the feedback the G1 stood (the test's premise)";
  std::cout << "G1 over one sole: with com_feedback the pelvis >= " << held.lowest_pelvis << " m, CoM within " << held.worst_lateral
            << " m; without, the pelvis down to " << tipped.lowest_pelvis << " m\n";
}

// The sole by physics, independently of the mesh reading: pushed sideways, the standing robot
// rolls onto the outer edge of its right foot, and the ZMP of the contact forces goes to that
// edge (foot centre - half_width) and no further. With the mesh's bounding box as the sole
// (half-width 0.050 m instead of 0.042 m) the ZMP would stop 8 mm short of the edge.
TEST(Humanoid, TheContactForcesZmpReachesTheSolesEdgeAndNoFurther) {
  Humanoid robot(jvrc1());
  const FootPose left{Eigen::Vector3d(0, 0.09, 0), 0.0}, right{Eigen::Vector3d(0, -0.09, 0), 0.0};
  robot.reset(left, right, Eigen::Vector3d(0, 0, 0.80), 0.5);
  // The distance of the ZMP inside the right sole's outer edge (the lowest corner: the foot
  // slides and tilts under the push), and how far the same ZMP is from the bounding box's edge.
  double closest = INFINITY, closest_box = INFINITY;
  robot.set_pelvis_force(Eigen::Vector3d(0, -200, 0));  // m g * 0.13 / 0.8 = 100 N holds the ZMP at the edge
  for (int k = 0; k < 400; ++k) {
    robot.step(HumanoidTargets{Eigen::Vector3d(0, 0, 0.80), left, right});
    const HumanoidMeasurement m = robot.measure();
    if (!m.zmp_valid || m.other_floor_contact) continue;
    double edge = INFINITY;
    for (const Eigen::Vector2d& c : m.sole_corners[1]) edge = std::min(edge, c.y());
    closest = std::min(closest, m.zmp.y() - edge);
    closest_box = std::min(closest_box, m.zmp.y() - (edge - (0.050 - robot.sole_half_size().y())));
  }
  std::printf("pushed sideways: the ZMP comes within %.3g m of the sole's outer edge (%.4f m of the bounding box's)\n", closest,
              closest_box);
  EXPECT_GE(closest, -1e-6);   // no further than the edge
  EXPECT_LE(closest, 0.001);   // and to it (within 1 mm)
  EXPECT_GT(closest_box, 0.007);  // the bounding box is not the sole: 8 mm short
}

// The whole-body controller on its own: the plan's nominal CoM (the reference of the LQR
// formulations) and the plan's feet, open loop. JVRC-1 walks straight_10 to its end.
TEST(Humanoid, TheWholeBodyControllerWalksTheNominalPlanOpenLoop) {
  Humanoid robot(jvrc1());
  const GaitScenario s = robot_scenario(robot, "lqr-tube");
  GaitExperiment g = build_gait_experiment(s);
  const Eigen::MatrixXd& rx = g.x->reference_states();
  const Eigen::MatrixXd& ry = g.y->reference_states();
  FootPose left, right;
  plan_feet_at(s.plan, 0.0, 0.05, &left, &right);
  robot.reset(left, right, Eigen::Vector3d(rx(0, 0), ry(0, 0), s.com_height), 0.5);
  const int ticks = int(std::lround(g.plan.dt / robot.timestep()));
  double worst = 0.0;
  for (int k = 0; k < g.plan.samples; ++k) {
    for (int i = 0; i < ticks; ++i) {
      const double f = double(i + 1) / ticks;
      HumanoidTargets t;
      t.com = Eigen::Vector3d((1 - f) * rx(k, 0) + f * rx(k + 1, 0), (1 - f) * ry(k, 0) + f * ry(k + 1, 0), s.com_height);
      plan_feet_at(s.plan, k * g.plan.dt + (i + 1) * robot.timestep(), 0.05, &t.left, &t.right);
      robot.step(t);
    }
    ASSERT_GT(robot.pelvis_height(), 0.6) << "fell at sample " << k;
    const HumanoidMeasurement m = robot.measure();
    worst = std::max(worst, std::hypot(m.com.x() - rx(k + 1, 0), m.com.y() - ry(k + 1, 0)));
  }
  std::printf("open loop on straight_10: the CoM stays within %.3f m of the nominal CoM\n", worst);
  EXPECT_LE(worst, 0.08);
}

// The MPC on the measured robot: the LQR formulations walk straight_10 to its end under the
// state estimate of humanoid_gait.hpp; fed the raw measurement, the same controller falls.
TEST(Humanoid, TheLqrMpcWalksTheRobotOnItsEstimateAndFallsOnTheRawMeasurement) {
  Humanoid robot(jvrc1());
  GaitScenario s = robot_scenario(robot, "lqr-tube");
  s.plant_kind = "mujoco";
  s.robot = jvrc1_plant();  // the experiment's plan then holds the stand after the plan (balance.hpp)
  HumanoidWalkOptions w;
  w.com_height = s.com_height;
  w.dcm_limit[0] = 2 * s.plan.sole.half_length;
  w.dcm_limit[1] = 2 * s.plan.sole.half_width;
  GaitExperiment g = build_gait_experiment(s);
  std::vector<FootLanding> landings;
  HumanoidWalkStats stats;
  const GaitRunResult r = simulate_gait_on_humanoid(s.plan, g.plan, *g.x, *g.y, s.omega(), robot, w, &landings, nullptr, &stats);
  const GaitSummary& m = r.summary;
  double worst_position = 0.0, worst_yaw = 0.0, mean_position = 0.0;
  for (const FootLanding& l : landings) {
    worst_position = std::max(worst_position, l.position_error);
    worst_yaw = std::max(worst_yaw, l.yaw_error);
    mean_position += l.position_error / double(landings.size());
  }
  std::printf("landings: %zu, position error mean %.4f max %.4f m, yaw error max %.4f rad\n", landings.size(), mean_position,
              worst_position, worst_yaw);
  EXPECT_EQ(landings.size(), s.plan.contacts.size() - 2);  // every step of the plan landed
  // The 1 cm / 2 degrees: every foot lands within them (measured: 3.0 mm mean, 4.0 mm and
  // 0.13 degrees at worst).
  EXPECT_LE(worst_position, 0.01);
  EXPECT_LE(worst_yaw, kTwoDegrees);
  std::printf("lqr-tube on JVRC-1, straight_10: %d of %d samples, min ZMP margin %.4f m, %d outside, max DCM error %.3f / %.3f m\n",
              m.steps, m.planned_steps, m.min_polygon_margin, m.polygon_violations, m.max_dcm_error_axis[0],
              m.max_dcm_error_axis[1]);
  EXPECT_EQ(m.fallen_at, -1) << balance_failure(m);
  EXPECT_EQ(m.steps, m.planned_steps);
  EXPECT_EQ(m.infeasible_steps[0] + m.infeasible_steps[1], 0);
  EXPECT_EQ(m.first_dcm_violation, -1) << balance_failure(m);
  // Balanced by the one definition, judged against the true polygon (the soles in contact,
  // where they are): the measured ZMP stays in it at every sample. Against the PLAN's polygon it
  // leaves (by up to 0.086 m, 108 samples), because the feet land where the servo put them, not
  // where the plan did: judged against the plan, no walk would balance. Recorded both ways.
  EXPECT_TRUE(is_balanced(m)) << balance_failure(m);
  EXPECT_EQ(m.polygon_violations, 0);
  EXPECT_GT(m.min_polygon_margin, 0.0);
  std::printf("against the plan's polygon: %d samples outside, min margin %.4f m\n", stats.planned_polygon_violations,
              stats.min_planned_polygon_margin);
  EXPECT_GT(stats.planned_polygon_violations, 0);
  EXPECT_LT(stats.min_planned_polygon_margin, -0.02);
  // Both recounted from the log: the logged (measured) ZMP against the plan's polygon of its
  // sample, outside beyond 1e-9 m.
  int planned_outside = 0;
  double planned_min = INFINITY;
  for (size_t k = 0; k < r.log.size(); ++k) {
    const double d = g.plan.polygon(int(k)).signed_distance(Eigen::Vector2d(r.log[k].x[0](2), r.log[k].x[1](2)));
    planned_outside += d < -1e-9;
    planned_min = std::min(planned_min, d);
  }
  EXPECT_EQ(stats.planned_polygon_violations, planned_outside);
  EXPECT_EQ(stats.min_planned_polygon_margin, planned_min);
  // A rerun (the same robot object, reset) gives the same walk, bit for bit.
  GaitExperiment again = build_gait_experiment(s);
  const GaitRunResult r2 = simulate_gait_on_humanoid(s.plan, again.plan, *again.x, *again.y, s.omega(), robot, w);
  ASSERT_EQ(r2.log.size(), r.log.size());
  for (size_t k = 0; k < r.log.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      ASSERT_EQ(r2.log[k].x[a], r.log[k].x[a]) << "sample " << k << " axis " << a;
      ASSERT_EQ(r2.log[k].u[a], r.log[k].u[a]) << "sample " << k << " axis " << a;
    }
  // The feet's yaw held by the plan alone (not anchored to the robot): the loaded feet's yaw creep
  // accumulates in the reference, and the landings leave 1 cm (measured: 4.5 cm after 10 steps).
  HumanoidWalkOptions plan_only = w;
  plan_only.stance_yaw_from_measurement = false;
  GaitExperiment g3 = build_gait_experiment(s);
  std::vector<FootLanding> drifting;
  simulate_gait_on_humanoid(s.plan, g3.plan, *g3.x, *g3.y, s.omega(), robot, plan_only, &drifting);
  double worst_drifting = 0.0;
  for (const FootLanding& l : drifting) worst_drifting = std::max(worst_drifting, l.position_error);
  std::printf("the feet's yaw from the plan alone: worst landing %.4f m\n", worst_drifting);
  EXPECT_GT(worst_drifting, 0.02);
  HumanoidWalkOptions raw = w;
  raw.mpc_state = HumanoidMpcState::kMeasured;
  GaitExperiment g2 = build_gait_experiment(s);
  const GaitSummary m2 = simulate_gait_on_humanoid(s.plan, g2.plan, *g2.x, *g2.y, s.omega(), robot, raw).summary;
  // Unstable: the commanded CoM runs away and the robot falls, or the simulation diverges first.
  std::printf("on the raw measurement: %d samples, %s\n", m2.steps, balance_failure(m2).c_str());
  EXPECT_TRUE(m2.fallen_at >= 0 || m2.diverged_at >= 0) << "the raw measurement no longer destabilises the loop: update humanoid_gait.hpp";
  EXPECT_FALSE(is_balanced(m2));
  EXPECT_LT(m2.steps, 200);
}

// The joint and contact-force log of a walk: one row per logged sample, the 34 actuated joints of
// the README, and forces that obey Newton's law for the whole body: over the walk the floor's
// vertical force averages m g (the CoM height is held; its vertical momentum changes by m dvz).
TEST(Humanoid, TheJointAndContactLogOfAWalkHoldsTheRobotsWeight) {
  Humanoid robot(jvrc1());
  const GaitScenario s = robot_scenario(robot, "lqr-tube");
  HumanoidWalkOptions w;
  w.com_height = s.com_height;
  GaitExperiment g = build_gait_experiment(s);
  HumanoidJointLog joints;
  const GaitRunResult r = simulate_gait_on_humanoid(s.plan, g.plan, *g.x, *g.y, s.omega(), robot, w, nullptr, nullptr, nullptr, &joints);
  ASSERT_EQ(r.summary.fallen_at, -1);
  const Eigen::Index n = Eigen::Index(r.log.size());
  ASSERT_EQ(joints.joints.size(), 34u);
  ASSERT_EQ(joints.t.size(), n);
  ASSERT_EQ(joints.q.rows(), n);
  ASSERT_EQ(joints.tau.cols(), 34);
  ASSERT_EQ(joints.contact_force.rows(), n);
  for (Eigen::Index k = 0; k < n; ++k) ASSERT_EQ(joints.t(k), r.log[size_t(k)].t);
  // Impulse of the floor's vertical force over the walk against m g T + m (vz_end - vz_start): the
  // samples are 10 ms apart, so the sum is a rectangle rule over a force that jumps at each impact.
  double impulse = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) impulse += (joints.contact_force(k, 2) + joints.contact_force(k, 5)) * s.delta;
  const double T = double(n) * s.delta;
  const double weight = robot.mass() * robot.gravity() * T;
  std::printf("floor impulse %.1f N s over %.2f s against m g T = %.1f N s (%.2f %%)\n", impulse, T, weight, 100 * (impulse / weight - 1));
  EXPECT_NEAR(impulse / weight, 1.0, 0.02);
  // A swing foot carries nothing; a support foot in single support carries about the whole weight.
  int single = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double fl = joints.contact_force(k, 2), fr = joints.contact_force(k, 5);
    if (fl == 0.0 || fr == 0.0) {
      ++single;
      EXPECT_GT(fl + fr, 0.5 * robot.mass() * robot.gravity()) << "sample " << k;
    }
  }
  EXPECT_GT(single, n / 3) << "single support is most of a walk";
  // The true polygon is the soles of the feet that carry force (issue 34 item 5), against this
  // test's own reading of the logged floor contacts and its own hull: at every sample the feet in
  // the polygon are exactly those with a contact of positive normal force (a swing foot counted as
  // loaded widens the polygon: a planted "> -1" turns this red), the measured ZMP lies in the hull
  // of the force-carrying contacts (physics: it is their force-weighted mean), and that hull lies
  // in the logged polygon (its margin is at least the contacts' hull's).
  ASSERT_EQ(joints.floor_contacts.rows(), n);
  ASSERT_EQ(joints.polygon_feet.size(), n);
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  auto hull = [&](std::vector<Eigen::Vector2d> p) {  // Andrew's monotone chain, counter-clockwise
    std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    std::vector<Eigen::Vector2d> h(2 * p.size());
    size_t m = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      while (m >= 2 && cross(h[m - 2], h[m - 1], p[i]) <= 0) --m;
      h[m++] = p[i];
    }
    for (size_t i = p.size() - 1, t = m + 1; i-- > 0;) {
      while (m >= t && cross(h[m - 2], h[m - 1], p[i]) <= 0) --m;
      h[m++] = p[i];
    }
    h.resize(m > 1 ? m - 1 : m);
    return h;
  };
  // Signed distance to a counter-clockwise hull: positive inside (distance to the nearest edge),
  // negative outside; a hull of one or two points is a point or a segment (inside: 0 at most).
  auto signed_distance = [&](const std::vector<Eigen::Vector2d>& h, const Eigen::Vector2d& z) {
    double inside = INFINITY, outside = 0.0;
    bool in = h.size() >= 3;
    for (size_t i = 0; i < h.size(); ++i) {
      const Eigen::Vector2d a = h[i], b = h[(i + 1) % h.size()];
      const Eigen::Vector2d e = b - a;
      const double len = e.norm();
      const double c = len > 0 ? cross(a, b, z) / len : 0.0;
      if (h.size() >= 3) {
        if (c < 0) in = false;
        inside = std::min(inside, c);
      }
      const double s = len > 0 ? std::clamp((z - a).dot(e) / (len * len), 0.0, 1.0) : 0.0;
      const double d = (a + s * e - z).norm();
      outside = i == 0 ? d : std::min(outside, d);
    }
    return in ? inside : -outside;
  };
  int transitions = 0;
  double most_optimistic = 0.0;  // the logged margin minus the contacts' hull's, at the transitions
  for (Eigen::Index k = 0; k < n; ++k) {
    std::vector<Eigen::Vector2d> points;
    int feet = 0;
    for (int c = 0; c < HumanoidMeasurement::kMaxFloorContacts; ++c) {
      const double x = joints.floor_contacts(k, 4 * c), y = joints.floor_contacts(k, 4 * c + 1), fn = joints.floor_contacts(k, 4 * c + 2);
      if (std::isnan(x)) break;
      const int foot = int(joints.floor_contacts(k, 4 * c + 3));
      if (!(fn > 0)) continue;
      ASSERT_GE(foot, 0) << "sample " << k << ": a body other than the feet carries force";
      feet |= 1 << foot;
      points.emplace_back(x, y);
    }
    ASSERT_EQ(joints.polygon_feet(k), feet) << "sample " << k << ": the polygon's feet are not the loaded ones";
    if (points.empty()) continue;
    const Eigen::Vector2d zmp(r.log[size_t(k)].x[0](2), r.log[size_t(k)].x[1](2));
    const double d = signed_distance(hull(points), zmp);
    EXPECT_GE(d, -1e-7) << "sample " << k << ": the ZMP outside its contacts' hull";
    EXPECT_GE(r.log[size_t(k)].polygon_margin, d - 1e-7) << "sample " << k << ": the contacts' hull leaves the polygon";
    const bool transition = k > 0 && joints.polygon_feet(k) != joints.polygon_feet(k - 1);
    if (transition || (k + 1 < n && joints.polygon_feet(k + 1) != joints.polygon_feet(k))) {
      ++transitions;
      most_optimistic = std::max(most_optimistic, r.log[size_t(k)].polygon_margin - d);
    }
  }
  EXPECT_GT(transitions, 20) << "touchdowns and lift-offs";
  std::printf("true polygon: %d touchdown/lift-off samples; there the soles' hull's margin exceeds the force-carrying "
              "contacts' hull's by up to %.4f m\n", transitions, most_optimistic);
  RecordProperty("polygon_optimism_at_transitions_m", std::to_string(most_optimistic));
  // The knees hold the body: the servo's torque there is far from zero through the walk.
  for (const char* knee : {"R_KNEE", "L_KNEE"}) {
    const auto at = std::find(joints.joints.begin(), joints.joints.end(), knee);
    ASSERT_NE(at, joints.joints.end()) << knee;
    const Eigen::Index j = at - joints.joints.begin();
    EXPECT_GT(joints.tau.col(j).cwiseAbs().mean(), 10.0) << knee;
    // Bent forward, more than at half-sitting (0.72 rad): the robot walks with its CoM at 0.80 m,
    // below half-sitting's 0.863 m (measured: 1.26 rad on average).
    EXPECT_GT(joints.q.col(j).mean(), 0.72) << knee;
    EXPECT_LT(joints.q.col(j).maxCoeff(), 2.0) << knee;
  }
}

// The loop does not allocate per sample once set up (issue 19 item 6): the heap allocations of
// two walks of different lengths differ by less than one per 50 samples (setup grows with the
// plan only through a few vectors' doublings). Every part of a sample is counted: the MPC
// steps, the measurement, the judgement, and the 10 whole-body controller and MuJoCo steps.
TEST(Humanoid, TheClosedLoopDoesNotAllocatePerSample) {
  if (!TUBEMPC_COUNT_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer interposes malloc: allocations are not counted";
  Humanoid robot(jvrc1());
  HumanoidWalkOptions w;
  auto allocations_of_a_walk = [&](const PlanePlan& plan, int* samples) {
    GaitScenario s = robot_scenario(robot, "lqr-tube");
    s = scenario_on_plan(s, plan, "test");
    s.plan.sole.half_length = robot.sole_half_size().x();
    s.plan.sole.half_width = robot.sole_half_size().y();
    w.com_height = s.com_height;
    GaitExperiment g = build_gait_experiment(s);
    const long before = heap_allocations.load();
    const GaitRunResult r = simulate_gait_on_humanoid(s.plan, g.plan, *g.x, *g.y, s.omega(), robot, w);
    const long count = heap_allocations.load() - before;
    EXPECT_EQ(r.summary.fallen_at, -1);
    *samples = int(r.log.size());
    return count;
  };
  // The default controller, then the stabiliser with the MPC on the raw measurement (the walk from
  // rest that loop needs: a 1.5 s initial double support) and the landing correction.
  for (const bool stabilised : {false, true}) {
    PlanTiming timing;
    if (stabilised) {
      timing.initial_double_support = 1.5;
      w.command_correction = 1.0;
      w.zmp_admittance_gain = 50.0;
      w.landing_from_stance = true;
    }
    int n_short = 0, n_long = 0;
    const long a_short = allocations_of_a_walk(straight_plan(4, 0.2, 0.18, timing), &n_short);
    const long a_long = allocations_of_a_walk(straight_plan(10, 0.2, 0.18, timing), &n_long);
    std::printf("heap allocations of a walk%s: %ld for %d samples, %ld for %d samples (%.3f per extra sample)\n",
                stabilised ? " (stabiliser, kappa 1, landing correction)" : "", a_short, n_short, a_long, n_long, double(a_long - a_short) / (n_long - n_short));
    ASSERT_GT(n_long, n_short + 500);
    EXPECT_LT(double(a_long - a_short) / (n_long - n_short), 0.02);
  }
}

// The same on the G1 with its walking feedback (datasets/scenarios/g1_stabilised.yaml): the MPC on
// the 0.1 s estimate with the ramped correction (five 2 ms steps a sample), the stabiliser and
// the description's com_feedback.
TEST(Humanoid, TheG1sClosedLoopDoesNotAllocatePerSample) {
  if (!TUBEMPC_COUNT_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer interposes malloc: allocations are not counted";
  const GaitScenario g1 = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/g1_stabilised.yaml");
  auto allocations_of_a_walk = [&](int steps, int* samples) -> long {
    GaitScenario s = scenario_on_plan(g1, straight_plan(steps, 0.15, 0.15, g1.plan.timing), "test");
    GaitExperiment g = build_gait_experiment(s);
    RobotPlantModel& m = verify::robot_of(g);
    EXPECT_TRUE(m.walk.ramp_correction);
    const long before = heap_allocations.load();
    const GaitRunResult r = simulate_gait_on_humanoid(g.plane_plan, g.plan, *g.x, *g.y, s.omega(), *m.robot, m.walk);
    const long count = heap_allocations.load() - before;
    EXPECT_EQ(r.summary.fallen_at, -1);
    *samples = int(r.log.size());
    return count;
  };
  int n_short = 0, n_long = 0;
  const long a_short = allocations_of_a_walk(4, &n_short);
  const long a_long = allocations_of_a_walk(10, &n_long);
  std::printf("heap allocations of a G1 walk: %ld for %d samples, %ld for %d samples (%.3f per extra sample)\n", a_short, n_short,
              a_long, n_long, double(a_long - a_short) / (n_long - n_short));
  ASSERT_GT(n_long, n_short + 400);
  EXPECT_LT(double(a_long - a_short) / (n_long - n_short), 0.02);
}

// Six HRP-4 plans of different kinds under the LQR tube and the restricted tracking IS-MPC,
// walked to their end without a fall, every foot landing within 1 cm and 2 degrees of its planned
// contact. One exception, a finding recorded both ways (docs/ROBOT.md): under the LQR tube the
// feet of forward_25cm_steps land up to 1.4 cm off (the stance feet's position creep adds up
// over the steps), and the robot, having walked the whole plan, falls in the stand after it.
TEST(Humanoid, TwoFormulationsWalkHrp4PlansOfEveryKindAndTheFeetLandWherePlanned) {
  Humanoid probe(jvrc1());
  for (const std::string key : {"lqr-tube", "restricted-tracking-is-mpc"}) {
    for (const std::string plan : {"forward_25cm_steps", "backward_20cm_steps", "curved_20cm_steps", "ashibumi_fast",
                                   "walk_forward_100cm", "lateral_left_10cm_steps"}) {
      const GaitScenario r = robot_scenario_on_hrp4_plan(probe, key, plan);
      GaitExperiment g = build_gait_experiment(r);
      const GaitSummary m = g.run().summary;
      double worst_position = 0.0, worst_yaw = 0.0;
      for (const FootLanding& l : walk_of(g).landed) {
        worst_position = std::max(worst_position, l.position_error);
        worst_yaw = std::max(worst_yaw, l.yaw_error);
      }
      std::printf("%s, %s: %d of %d samples, fell at %d, %d outside the true polygon, max DCM error %.4f / %.4f m, %zu landings, "
                  "worst %.4f m / %.4f rad\n",
                  key.c_str(), plan.c_str(), m.steps, m.planned_steps, m.fallen_at, m.polygon_violations, m.max_dcm_error_axis[0],
                  m.max_dcm_error_axis[1], walk_of(g).landed.size(), worst_position, worst_yaw);
      const std::string what = key + ", " + plan;
      EXPECT_EQ(m.infeasible_steps[0] + m.infeasible_steps[1], 0) << what;
      EXPECT_EQ(walk_of(g).landed.size(), r.plan.contacts.size() - 2) << what;
      EXPECT_LE(worst_yaw, kTwoDegrees) << what;
      if (key == "lqr-tube" && plan == "forward_25cm_steps") {
        EXPECT_GT(worst_position, 0.01) << what << " now lands within 1 cm: update docs/ROBOT.md and this test";
        EXPECT_LE(worst_position, 0.02) << what;
        EXPECT_FALSE(is_balanced(m)) << what << " is now balanced: update docs/ROBOT.md and this test";
        EXPECT_GT(m.fallen_at * r.delta, r.plan.duration()) << what << ": the fall is in the stand, after the plan";
      } else {
        EXPECT_EQ(m.fallen_at, -1) << what << ": " << balance_failure(m);
        EXPECT_EQ(m.steps, m.planned_steps) << what;
        EXPECT_EQ(m.polygon_violations, 0) << what;
        EXPECT_LE(worst_position, 0.01) << what;
        EXPECT_TRUE(is_balanced(m)) << what << ": " << balance_failure(m);
      }
    }
  }
}

// `tubempc compare` on the robot reports each walk's fall and landings: the row equals the
// same walk run directly (its landings' count and worst distance and yaw), and its Markdown
// and CSV carry them.
TEST(Humanoid, CompareOnTheRobotReportsTheLandingsOfEachWalk) {
  Humanoid probe(jvrc1());
  const GaitScenario s = robot_scenario_on_hrp4_plan(probe, "lqr-tube", "warmup");
  FormulationRegistry only;
  only.add(default_formulations().at("lqr-tube"));
  CompareOptions co;
  co.feasible_grid = 2;
  const ComparisonReport rep = compare_formulations(s, co, only);
  ASSERT_EQ(rep.rows.size(), 1u);
  const ComparisonRow& row = rep.rows[0];
  GaitExperiment g = build_gait_experiment(s, only);
  const GaitSummary m = g.run().summary;
  double worst = 0.0, worst_yaw = 0.0;
  for (const FootLanding& l : walk_of(g).landed) worst = std::max(worst, l.position_error), worst_yaw = std::max(worst_yaw, l.yaw_error);
  EXPECT_TRUE(row.robot);
  EXPECT_EQ(row.run.fallen_at, m.fallen_at);
  EXPECT_EQ(row.landings, int(walk_of(g).landed.size()));
  EXPECT_EQ(row.planned_landings, int(s.plan.contacts.size()) - 2);
  EXPECT_EQ(row.worst_landing, worst);
  EXPECT_EQ(row.worst_landing_yaw, worst_yaw);
  const std::string md = rep.to_markdown();
  EXPECT_NE(md.find("feet landed / planned"), std::string::npos) << md;
  EXPECT_NE(md.find(std::to_string(row.landings) + " / " + std::to_string(row.planned_landings)), std::string::npos) << md;
  const CsvTable csv = comparison_csv({rep});
  ASSERT_EQ(csv.header.size(), csv.rows[0].size());
  ASSERT_EQ(csv.header[csv.header.size() - 2], "worst_landing_yaw");
  EXPECT_EQ(csv.rows[0][csv.header.size() - 2], worst_yaw);
  ASSERT_EQ(csv.header.back(), "no_zmp_samples");
  EXPECT_EQ(csv.rows[0].back(), double(m.no_zmp_samples));
  EXPECT_EQ(row.run.no_zmp_samples, m.no_zmp_samples);
  // A walk with samples that had no foot on the floor (the same row, its count set): the
  // Markdown's "ZMP outside" cell and the LaTeX row state them beside the samples outside, and
  // the CSV's column carries the count.
  ComparisonReport airborne = rep;
  airborne.rows[0].run.polygon_violations = 3;
  airborne.rows[0].run.no_zmp_samples = 13;
  EXPECT_NE(airborne.to_markdown().find("| 3 (13 with no foot on the floor) |"), std::string::npos) << airborne.to_markdown();
  EXPECT_NE(airborne.to_latex().find("3 (13 with no foot on the floor) &"), std::string::npos) << airborne.to_latex();
  EXPECT_EQ(comparison_csv({airborne}).rows[0].back(), 13.0);
}

// A restricted IS-MPC on the robot: with the ZMP-tracking cost it walks straight_10 without an
// infeasible QP; with the paper's cost it falls (as on the LIP, reports/compare/standard_plans).
TEST(Humanoid, TheRestrictedTrackingIsMpcWalksTheRobotAndThePaperCostFalls) {
  Humanoid probe(jvrc1());
  for (const std::string key : {"restricted-tracking-is-mpc", "restricted-is-mpc"}) {
    GaitScenario s = robot_scenario(probe, key);
    s.plant_kind = "mujoco";
  s.robot = jvrc1_plant();
    GaitExperiment g = build_gait_experiment(s);
    const GaitSummary m = g.run().summary;
    std::printf("%s on JVRC-1, straight_10: %d of %d samples, fell at %d, %d infeasible QPs\n", key.c_str(), m.steps,
                m.planned_steps, m.fallen_at, m.infeasible_steps[0] + m.infeasible_steps[1]);
    if (key == "restricted-tracking-is-mpc") {
      EXPECT_EQ(m.fallen_at, -1) << balance_failure(m);
      EXPECT_EQ(m.steps, m.planned_steps);
      EXPECT_EQ(m.infeasible_steps[0] + m.infeasible_steps[1], 0);
      EXPECT_EQ(m.first_dcm_violation, -1) << balance_failure(m);
    } else {
      EXPECT_GE(m.fallen_at, 0) << key << " no longer falls on the robot: update docs/ROBOT.md";
      EXPECT_GT(m.infeasible_steps[0] + m.infeasible_steps[1], 0);
    }
  }
}

// A diverged simulation is reported as such, with no physical figure from the diverged part
// (issue 35 item 6): plant.command_correction 1 (the MPC restarted from the raw measurement every
// sample) drives the robot unstable; before, the run read as an ordinary fall with a CoM velocity
// of -26 566 m/s and a DCM error of 7 595 m, and MuJoCo wrote MUJOCO_LOG.TXT into the working
// directory. Now the run stops before the sample where MuJoCo (or the CoM's speed) says it
// diverged, and its log, its DCM error and its LIP residuals come from the samples before.
TEST(Humanoid, ADivergedSimulationIsReportedAsSuchWithNoFigureFromItsDivergedPart) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  const std::filesystem::path scratch = std::filesystem::temp_directory_path() / ("tubempc_diverge_" + std::to_string(::getpid()));
  std::filesystem::create_directories(scratch);
  std::filesystem::current_path(scratch);
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_open_loop.yaml");
  s.robot->command_correction = 1.0;
  s.formulation = "lqr-tube";
  GaitExperiment g = build_gait_experiment(s);
  const GaitRunResult r = g.run();
  const GaitSummary& m = r.summary;
  std::printf("kappa 1: %d samples logged, fallen_at %d, diverged_at %d: %s\n", m.steps, m.fallen_at, m.diverged_at,
              balance_failure(m).c_str());
  std::filesystem::current_path(cwd);
  EXPECT_FALSE(std::filesystem::exists(scratch / "MUJOCO_LOG.TXT")) << "MuJoCo wrote its log into the working directory";
  std::filesystem::remove_all(scratch);
  ASSERT_GE(m.diverged_at, 0) << "the kappa = 1 walk no longer diverges: " << balance_failure(m);
  EXPECT_FALSE(is_balanced(m));
  EXPECT_NE(balance_failure(m).find("the simulation diverged at t = "), std::string::npos) << balance_failure(m);
  EXPECT_EQ(m.steps, m.diverged_at);
  EXPECT_EQ(int(r.log.size()), m.diverged_at);
  // Every logged sample is physical: the CoM moves below 20 m/s and stays near the plan.
  for (const GaitStepLog& l : r.log)
    for (int a = 0; a < 2; ++a) {
      ASSERT_LE(std::abs(l.x[a](1)), 20.0) << "t = " << l.t;
      ASSERT_LE(std::abs(l.x[a](0)), 5.0) << "t = " << l.t;
    }
  EXPECT_LT(m.max_dcm_error, 5.0);
  EXPECT_NE(m.to_json().find("\"diverged_at\": " + std::to_string(m.diverged_at)), std::string::npos);
}

// The state the MPC steps on, every sample, is the stated estimator's (robot/humanoid_gait.hpp):
// the commanded LIP propagated over the sample with the MPC's input, then moved kappa of the way
// to the measured CoM and CoM velocity; its ZMP the commanded one. Recomputed here from the logged
// measurement and inputs with the continuous LIP's matrix exponential (not the library's
// discretisation), for two kappas on the open loop and for the default robot loop
// (jvrc1_stabilised.yaml: its own kappa, 0.3, with the stabiliser and the landing correction).
TEST(Humanoid, TheMpcStepsOnTheStatedEstimateOfTheLoggedMeasurementEverySample) {
  for (const double stated : {0.005, 0.02, -1.0}) {  // -1: the default loop's own kappa
    GaitScenario s = verify::committed_scenario(stated < 0 ? "jvrc1_stabilised.yaml" : "jvrc1_open_loop.yaml", "lqr-tube");
    if (stated > 0) {
      s.robot->command_correction = stated;
    } else {
      EXPECT_EQ(s.robot->command_correction, 0.3) << "the default robot loop's estimator";
    }
    const double kappa = s.robot->command_correction;
    GaitExperiment g = build_gait_experiment(s);
    const GaitRunResult r = g.run();
    ASSERT_TRUE(is_balanced(r.summary)) << balance_failure(r.summary);
    const double om = s.omega();
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();  // (c, cdot, p, u): the LIP with the ZMP velocity input held
    M(0, 1) = 1;
    M(1, 0) = om * om;
    M(1, 2) = -om * om;
    M(2, 3) = 1;
    const Eigen::Matrix4d Phi = (M * s.delta).exp();
    double worst = 0.0;
    for (size_t k = 0; k < r.log.size(); ++k)
      for (int a = 0; a < 2; ++a) {
        Eigen::Vector3d expected;
        if (k == 0) {
          expected = g.axis(a).reference_states().row(0).transpose();
        } else {
          Eigen::Vector4d z;
          z << r.log[k - 1].seen[a], r.log[k - 1].u[a];
          const Eigen::Vector3d predicted = (Phi * z).head<3>();
          expected = predicted;
          expected.head<2>() += kappa * (r.log[k].x[a].head<2>() - predicted.head<2>());
        }
        worst = std::max(worst, (r.log[k].seen[a] - expected).cwiseAbs().maxCoeff());
      }
    std::printf("kappa %.3f: the MPC's state against the estimate recomputed from the log: worst %.3g\n", kappa, worst);
    EXPECT_LT(worst, 1e-9) << "kappa " << kappa;
  }
}

// What a walk leaves (plant/robot_plant.hpp, RobotPlantRun) stays readable after the experiment
// that ran it is moved (a Python Experiment, a vector of experiments): its landings against the
// plan and its files are the run's own (under the sanitizers a dangling plan would be a
// use-after-free here).
TEST(Humanoid, WhatAWalkLeftSurvivesAMoveOfItsExperiment) {
  GaitExperiment g = build_gait_experiment(verify::jvrc1_open_loop_scenario("lqr-tube"));
  const GaitRunResult r = g.run();
  const PlantLandings before = g.last_run->landings();
  const std::string summary = run_summary_json(r.summary, g);
  std::vector<GaitExperiment> moved;
  moved.push_back(std::move(g));
  moved.emplace_back(build_gait_experiment(verify::jvrc1_open_loop_scenario("nominal-mpc")));
  const PlantLandings after = moved.front().last_run->landings();
  EXPECT_EQ(after.landed, before.landed);
  EXPECT_EQ(after.planned, before.planned);
  EXPECT_GT(after.planned, 0);
  EXPECT_EQ(after.worst_position, before.worst_position);
  EXPECT_EQ(run_summary_json(r.summary, moved.front()), summary);
}

// The DCM error on the robot uses the robot's omega* = sqrt(g / h*) of the height it walks at, not
// the model's: a walk at h* = 0.76 m with the MPC's model at h = 0.80 m, every logged DCM error
// recomputed from the logged CoM state and reference with the robot's omega*, and shown to differ
// from the model's omega's.
TEST(Humanoid, TheRobotsDcmErrorUsesTheOmegaOfTheHeightItWalksAt) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_open_loop.yaml");
  s.formulation = "tracking-is-mpc";
  s.robot->com_height = 0.76;
  GaitExperiment g = build_gait_experiment(s);
  const GaitRunResult r = g.run();
  const double omega_robot = std::sqrt(robot_of(g).robot->gravity() / 0.76), omega_model = s.omega();
  ASSERT_GT(std::abs(omega_robot / omega_model - 1), 0.02);
  double worst = 0.0, apart = 0.0;
  for (const GaitStepLog& L : r.log)
    for (int a = 0; a < 2; ++a) {
      auto dcm = [&](double om) { return std::abs((L.x[a](0) + L.x[a](1) / om) - (L.x_ref[a](0) + L.x_ref[a](1) / om)); };
      worst = std::max(worst, std::abs(L.dcm_error[a] - dcm(omega_robot)));
      apart = std::max(apart, std::abs(dcm(omega_robot) - dcm(omega_model)));
    }
  std::printf("h* 0.76 m, model 0.80 m: logged DCM error against the robot's omega*: worst %.3g; robot's vs model's omega: up to %.3g m\n",
              worst, apart);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(apart, 1e-4);  // 0.9 mm: eight orders above the recomputation's agreement
}

// The height of foot f's target at t (plan_feet_at's z).
double plan_feet_at_height(const PlanePlan& plan, const std::vector<PlanePhase>& phases, double t, double apex, int f) {
  FootPose p[2];
  plan_feet_at(plan, phases, t, apex, &p[0], &p[1]);
  return p[f].position.z();
}

// docs/ROBOT.md's swing foot (plan_feet_at, what the whole-body controller tracks): from lift-off
// to the next contact the horizontal pose moves by h(s) = 10 s^3 - 15 s^4 + 6 s^5 of the way
// (yaw too), the height is 16 a s^2 (1 - s)^2 (apex a at mid-swing), zero velocity at both ends;
// the stance foot stays on its contact; the lift-off weight is 1 - h(s) in a swing and -1 on the
// floor. Checked against the polynomials evaluated here, on a turning plan (the yaw moves), at
// every swing of it.
TEST(Humanoid, TheSwingFootFollowsTheStatedQuinticAndItsApex) {
  const PlanePlan plan = turning_plan(6, 1.0, 0.15);
  const std::vector<PlanePhase> phases = plan.phases();
  const double apex = 0.05;
  int swings = 0;
  for (const PlanePhase& ph : phases) {
    if (ph.kind != PlanePhase::Kind::kSingleSupport || ph.swing_to < 0 || ph.swing_from < 0) continue;
    const Contact& from = plan.contacts[size_t(ph.swing_from)];
    const Contact& to = plan.contacts[size_t(ph.swing_to)];
    const Contact& stance = plan.contacts[size_t(ph.support_first)];
    const int f = to.foot == Foot::kLeft ? 0 : 1;
    for (double s : {0.0, 0.1, 0.25, 0.5, 0.7, 0.9, 1.0}) {
      const double t = ph.t_start + s * ph.duration;
      FootPose pose[2];
      double weight[2];
      plan_feet_at(plan, phases, t, apex, &pose[0], &pose[1], weight);
      const double h = s * s * s * (10 - 15 * s + 6 * s * s);
      const FootPose& sw = pose[f];
      const FootPose& st = pose[1 - f];
      if (s < 1.0) {
        EXPECT_NEAR(sw.position.x(), from.x + h * (to.x - from.x), 1e-12) << "swing " << swings << " s " << s;
        EXPECT_NEAR(sw.position.y(), from.y + h * (to.y - from.y), 1e-12) << "swing " << swings << " s " << s;
        EXPECT_NEAR(sw.position.z(), 16 * apex * s * s * (1 - s) * (1 - s), 1e-12) << "swing " << swings << " s " << s;
        EXPECT_NEAR(std::remainder(sw.yaw - (from.yaw + h * std::remainder(to.yaw - from.yaw, 2 * M_PI)), 2 * M_PI), 0.0, 1e-12);
        if (s > 0) {
          EXPECT_NEAR(weight[f], 1 - h, 1e-12);
        }
      } else {
        EXPECT_NEAR(sw.position.x(), to.x, 1e-12);
        EXPECT_NEAR(sw.position.y(), to.y, 1e-12);
        EXPECT_EQ(sw.position.z(), 0.0);
      }
      EXPECT_EQ(weight[1 - f], -1.0);
      EXPECT_NEAR(st.position.x(), stance.x, 1e-12);
      EXPECT_NEAR(st.position.y(), stance.y, 1e-12);
      EXPECT_EQ(st.position.z(), 0.0);
    }
    EXPECT_NEAR(plan_feet_at_height(plan, phases, ph.t_start + 0.5 * ph.duration, apex, f), apex, 1e-12);
    // Zero velocity at lift-off and touch-down: one-sided differences over 1e-6 of the swing
    // shrink like the square of the step (the first derivative is zero, the second is not).
    for (double edge : {0.0, 1.0}) {
      const double ds = 1e-6, s = edge == 0.0 ? ds : 1.0 - ds;
      FootPose a[2], b[2];
      plan_feet_at(plan, phases, ph.t_start + edge * ph.duration + (edge == 0.0 ? 1e-12 : -1e-12), apex, &a[0], &a[1]);
      plan_feet_at(plan, phases, ph.t_start + s * ph.duration, apex, &b[0], &b[1]);
      const double speed = (b[f].position - a[f].position).norm() / (ds * ph.duration);
      EXPECT_LT(speed, 1e-4) << "swing " << swings << " at s = " << edge << ": " << speed << " m/s";
    }
    ++swings;
  }
  EXPECT_EQ(swings, 6);
}
