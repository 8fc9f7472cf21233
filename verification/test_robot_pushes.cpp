// The tubes on the multibody humanoid (report/robot_pushes.hpp, report/robot_studies.hpp): the
// push margin found by the search against independent closed loops well below and well above it,
// the LIP counterpart's pulse, the fit of a robot log against an independent regression and the
// robot's true omega, and the fitted tube on a plan the fit did not see.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "robot_scenarios.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/gait/push_timing.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/report/robot_pushes.hpp"
#include "tubempc/report/robot_studies.hpp"
#include "tubempc/report/sweep.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/model/lti_system.hpp"

using namespace tubempc;

namespace {

using verify::jvrc1_open_loop_scenario;

// An independent closed loop: the scenario with its push, built and run as `tubempc run` does.
GaitSummary pushed_walk(GaitScenario s, const std::string& direction, double impulse) {
  s.robot->push = RobotPushSpec{direction, "mid-single-support", 4, 0.1, impulse};
  GaitExperiment g = build_gait_experiment(s);
  return g.run().summary;
}

}  // namespace

// For each formulation that walks the robot: the search's margin, then a push of half of it is
// survived and one of twice it is not, in closed loops the search did not run.
TEST(RobotPushes, APushWellBelowTheMarginIsSurvivedAndOneWellAboveIsNot) {
  for (const std::string f : {"lqr-tube", "tracking-is-mpc", "restricted-tracking-is-mpc"}) {
    const GaitScenario s = jvrc1_open_loop_scenario(f);
    RobotPushOptions o;
    o.relative_precision = 0.1;
    o.lip_counterpart = false;
    const RobotPushCell c = robot_push_cell(s, "forward", "mid-single-support", o);
    std::printf("%s: margin %.3f N s (first failure %.3f N s, %d runs)\n", f.c_str(), c.margin, c.failing_impulse, c.runs);
    ASSERT_TRUE(c.walks_unpushed) << f << ": " << c.unpushed_failure;
    ASSERT_FALSE(c.unbounded) << f << ": no push up to " << o.max_impulse << " N s fells the robot";
    ASSERT_GT(c.margin, 0.0) << f;
    const GaitSummary below = pushed_walk(s, "forward", 0.5 * c.margin);
    EXPECT_TRUE(is_balanced(below)) << f << " at " << 0.5 * c.margin << " N s: " << balance_failure(below);
    const GaitSummary above = pushed_walk(s, "forward", 2.0 * c.margin);
    EXPECT_FALSE(is_balanced(above)) << f << " survives " << 2.0 * c.margin << " N s";
  }
}

// The LIP counterpart: the pulse w = I / (m T) acts on exactly the push's samples: the pushed and
// the unpushed LIP runs agree up to the push's first sample and differ from the next; and over the
// pulse the CoM velocity's deviation e_v between them obeys the LIP, e_v' = omega^2 (e_c - e_z) + w,
// so e_v(t0 + T) = I / m + the integral of omega^2 (e_c - e_z), the integral summed from the logs
// (trapezoid: the rule's error is second order in delta).
// The push table's time column is when the robot is pushed: on a scenario with a start stand
// (plant.start_stand 2.5 s against straight_10's 0.6 s) the robot's plant.push lands 1.9 s later
// than on the scenario's own plan, and robot_push_time says so (it read the scenario's plan
// before, so the stabilised report's t column, now reports/robot's, was 0.9 s early).
TEST(RobotPushes, ThePushTimeIsWhenTheRobotIsPushedOnItsLengthenedPlan) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_stabilised.yaml");
  ASSERT_EQ(s.robot->start_stand, 2.5);
  for (const char* phase : {"mid-single-support", "start-double-support"}) {
    s.robot->push = RobotPushSpec{"forward", phase, 4, 0.1, 1.0};
    const GaitExperiment g = build_gait_experiment(s);
    const std::vector<PelvisPush>& pushes = verify::robot_of(g).walk.pushes;
    ASSERT_EQ(pushes.size(), 1u);
    EXPECT_NEAR(robot_push_time(s, phase, 4), pushes[0].t_start, 1e-12) << phase;
    EXPECT_NEAR(robot_push_time(s, phase, 4) - push_time(s.plan, parse_push_phase(phase, "phase"), 4), 2.5 - 0.6, 1e-9) << phase;
  }
}

TEST(RobotPushes, TheLipPulseActsOnThePushsSamplesWithTheImpulseOverTheMass) {
  const GaitScenario s = jvrc1_open_loop_scenario("lqr-tube");
  const RobotBody body = robot_body(s);
  EXPECT_NEAR(body.mass, 62.4, 0.05);
  RobotPushOptions o;
  const double impulse = 10.0;
  GaitExperiment g0 = lip_push_experiment(s, "forward", "mid-single-support", 0.0, body, o);
  GaitExperiment g1 = lip_push_experiment(s, "forward", "mid-single-support", impulse, body, o);
  const GaitRunResult r0 = g0.run(), r1 = g1.run();
  const int first = int(std::lround(push_time(s.plan, PushPhase::kMidSingleSupport, 4) / s.delta));
  const int samples = int(std::lround(o.duration / s.delta));
  ASSERT_GT(int(r1.log.size()), first + samples + 1);
  for (int k = 0; k <= first; ++k) ASSERT_EQ(r0.log[size_t(k)].x[0], r1.log[size_t(k)].x[0]) << "sample " << k;
  EXPECT_NE(r0.log[size_t(first + 1)].x[0](1), r1.log[size_t(first + 1)].x[0](1));
  const double om2 = g1.plant.omega * g1.plant.omega;
  double integral = 0.0;
  auto e = [&](int k) {
    const Eigen::Vector3d d = r1.log[size_t(k)].x[0] - r0.log[size_t(k)].x[0];
    return om2 * (d(0) - d(2));
  };
  for (int k = first; k < first + samples; ++k) integral += 0.5 * (e(k) + e(k + 1)) * s.delta;
  const double ev = r1.log[size_t(first + samples)].x[0](1) - r0.log[size_t(first + samples)].x[0](1);
  std::printf("e_v after the pulse %.6f m/s, I / m %.6f, integral %.6f\n", ev, impulse / body.mass, integral);
  EXPECT_NEAR(ev, impulse / body.mass + integral, 0.01 * impulse / body.mass);
  // The y axis is not pushed.
  for (size_t k = 0; k < r1.log.size() && k < r0.log.size(); ++k) ASSERT_EQ(r0.log[k].x[1], r1.log[k].x[1]) << "sample " << k;
}

// A robot log fitted (DESIGN §6): the fitted omega against an independent estimate from the same
// log (least squares of the CoM acceleration, central differences of the logged velocity, on
// x_c - x_z, both axes pooled) and against the robot's own sqrt(g / h*). Finding: the
// multibody robot's effective omega is 10-15 % below sqrt(g / h*) (the LIP ignores the angular
// momentum of the swing leg and the upper body, and the servo's lag), so the tolerance pinned
// against the robot's omega is that finding, not the fit's precision.
// W~ is the fit's only where it was computed (LipFitResult::deviation_horizon > 0): a fit that did
// not converge (the G1's walk log, reports/robot_g1/fit.md) reports it as not computed, not as a
// box of zeros.
TEST(RobotFit, TheReportsDeviationRowSaysNotComputedWhenTheFitComputedNone) {
  RobotFitStudy st;
  st.residuals.delta = 0.01;
  st.fit.status = LipFitResult::Status::kNoConvergence;
  st.fit.message = "the test's fit";
  const std::string none = st.to_markdown();
  EXPECT_NE(none.find("| W̃ x / y [m/s²] (w − d̂; DESIGN §9) | not computed (the status below) | - |"), std::string::npos) << none;
  EXPECT_EQ(none.find("held over 0 samples"), std::string::npos) << none;
  st.fit.status = LipFitResult::Status::kConverged;
  st.fit.deviation_horizon = 100;
  st.fit.deviation_lower = Eigen::Vector2d(-1.25, -0.5);
  st.fit.deviation_upper = Eigen::Vector2d(1.0, 0.75);
  const std::string some = st.to_markdown();
  EXPECT_NE(some.find("held over 100 samples; DESIGN §9) | [-1.250, 1.000] / [-0.500, 0.750] |"), std::string::npos) << some;
}

TEST(RobotFit, TheFittedOmegaOfARobotLogMatchesAnIndependentRegressionAndSitsBelowTheRobotsOmega) {
  const GaitScenario s = jvrc1_open_loop_scenario("lqr-tube");
  const RobotFitStudy st = robot_fit_study(s, "lqr-tube", {}, {});
  ASSERT_EQ(st.fit.status, LipFitResult::Status::kConverged) << st.fit.message;
  const GaitLog& l = st.log;
  double sxy = 0, sxx = 0, mx = 0, my = 0;
  int n = 0;
  std::vector<std::pair<double, double>> xy;
  for (int a = 0; a < 2; ++a)
    for (Eigen::Index k = 1; k + 1 < l.size(); ++k) {
      const double acc = (l.com_velocity(k + 1, a) - l.com_velocity(k - 1, a)) / (l.t(k + 1) - l.t(k - 1));
      xy.push_back({l.com(k, a) - l.zmp(k, a), acc});
    }
  for (auto [x, y] : xy) mx += x, my += y, ++n;
  mx /= n;
  my /= n;
  for (auto [x, y] : xy) sxy += (x - mx) * (y - my), sxx += (x - mx) * (x - mx);
  const double omega_regression = std::sqrt(sxy / sxx);
  std::printf("fit omega %.4f [%.4f, %.4f], regression %.4f, the robot's sqrt(g/h*) %.4f; w_max %.3f / %.3f m/s^2\n", st.fit.omega,
              st.fit.omega_lower, st.fit.omega_upper, omega_regression, st.robot_omega, st.fit.w_max(0), st.fit.w_max(1));
  EXPECT_NEAR(st.fit.omega, omega_regression, 0.05 * omega_regression);
  EXPECT_GT(st.fit.omega, 0.80 * st.robot_omega);
  EXPECT_LT(st.fit.omega, 0.95 * st.robot_omega) << "the robot's effective omega is now close to sqrt(g / h*): update docs/ROBOT.md";
  // The fitted push bound against the log's one-step pushes at the FITTED omega, recomputed here
  // by the closed-form LIP (the ZMP linear between samples; the push w on xdot_c that explains
  // the velocity residual, w = r_v / D_d(1), the offset folded in as the fragment does): the
  // bound, from one-interval windows, covers every one of them up to the fit's own estimate
  // (the window estimate is not this recomputation: 5 % is allowed). It does not cover the
  // residual at the MODEL's omega (the LIP's misfit there includes the omega error).
  const LtiSystem lip = lip_discrete_closed_form(st.fit.omega, s.delta, Eigen::Vector3d::Zero());
  const Eigen::Vector3d Dd = discretize_lip_disturbance(st.fit.omega, s.delta, Eigen::Vector3d(0, 1, 0));
  for (int a = 0; a < 2; ++a) {
    std::vector<double> pushes;
    for (Eigen::Index k = 0; k + 1 < l.size(); ++k) {
      const Eigen::Vector3d x(l.com(k, a), l.com_velocity(k, a), l.zmp(k, a));
      const double u = (l.zmp(k + 1, a) - l.zmp(k, a)) / (l.t(k + 1) - l.t(k));
      const Eigen::Vector3d next = lip.A() * x + lip.B() * u;
      pushes.push_back(std::abs(l.com_velocity(k + 1, a) - next(1)) / Dd(1));
    }
    std::sort(pushes.begin(), pushes.end());
    const double p90 = pushes[size_t(0.9 * double(pushes.size()))], largest = pushes.back();
    std::printf("axis %d: w_max %.4f, one-step pushes at the fitted omega p90 %.4f max %.4f, at the model's omega p90 %.4f m/s^2\n", a,
                st.fit.w_max(a), p90, largest, st.residuals.stats[a].p90(1) / st.residuals.delta);
    EXPECT_GT(st.fit.w_max(a), p90) << "axis " << a;
    EXPECT_GT(st.fit.w_max(a), 0.95 * largest) << "axis " << a;
  }
}

// The fitted tube on a plan the fit did not see: the restricted tracking IS-MPC walks it on the
// robot's own h with the fitted W and omega error; with the fitted h as the model's (the
// fragment as written) it falls; the LQR tube's restriction is empty for the fitted W. Finding:
// the nominal tracking IS-MPC walks the same plan too, at the same heights (identical runs): on the
// robot no case was found where the fitted tube walks and the nominal does not.
TEST(RobotFit, TheFittedTubeWalksAHeldOutPlanAtTheRobotsHeight) {
  const GaitScenario s = jvrc1_open_loop_scenario("lqr-tube");
  PlanePlan plan = load_plan(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/plans/lwc-hrp4/forward_25cm_steps.yaml");
  const RobotFitStudy st = robot_fit_study(s, "lqr-tube", {"lqr-tube", "restricted-tracking-is-mpc", "tracking-is-mpc"},
                                           {{"forward_25cm_steps", plan}});
  ASSERT_EQ(st.walks.size(), 6u);  // three formulations at two heights
  for (const RobotFitWalk& w : st.walks) {
    std::printf("%s, h %s: built %d walks %d %s\n", w.formulation.c_str(), w.fitted_height ? "fitted" : "robot's", w.built, w.walks,
                w.why.substr(0, 160).c_str());
    if (w.formulation == "tracking-is-mpc") {
      continue;  // the comparison, printed: the nominal ignores the tube
    } else if (w.formulation == "lqr-tube") {
      EXPECT_FALSE(w.built) << "the LQR tube's restriction is no longer empty for the fitted W: update docs/ROBOT.md";
    } else if (w.fitted_height) {
      EXPECT_FALSE(w.walks) << "the fitted height no longer fells the robot: update docs/ROBOT.md";
    } else {
      EXPECT_TRUE(w.built);
      EXPECT_TRUE(w.walks) << w.why;
    }
  }
}

// The push-margin table as a sweep grid (measure: robot-push-margin): run as two shards and
// merged, every cell's row holds the numbers robot_push_cell gives for that cell directly.
TEST(RobotPushes, TheShardedSweepGridEqualsTheDirectCells) {
  const std::string text =
      "kind: sweep\nscenario: jvrc1_open_loop.yaml\nmeasure: robot-push-margin\n"
      "push: {precision: 0.2, lip_counterpart: false}\n"
      "grid:\n  formulation: [lqr-tube, nominal-is-mpc]\n  push_direction: [forward]\n  push_phase: [mid-single-support]\n";
  const SweepGrid g = parse_sweep_grid(text, std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios");
  ASSERT_EQ(g.size(), 2u);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("tubempc_push_sweep_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  for (int shard = 0; shard < 2; ++shard) {
    SweepOptions o;
    o.shard = shard;
    o.shards = 2;
    o.threads = 1;
    const SweepRun r = run_sweep(g, dir / ("shard" + std::to_string(shard)), o);
    EXPECT_EQ(r.cells_run, 1u);
  }
  merge_sweeps({dir / "shard0", dir / "shard1"}, dir / "merged");
  const std::string table = read_file(dir / "merged" / "sweep.csv", 1 << 20);
  std::filesystem::remove_all(dir);
  std::printf("%s", table.c_str());
  std::vector<std::string> lines;
  std::string line;
  for (char ch : table) {
    if (ch == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line += ch;
    }
  }
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("index,plan,formulation,push_direction,push_phase,", 0), 0u);
  RobotPushOptions o;
  o.relative_precision = 0.2;
  o.lip_counterpart = false;
  for (size_t i = 0; i < 2; ++i) {
    GaitScenario s = jvrc1_open_loop_scenario(i == 0 ? "lqr-tube" : "nominal-is-mpc");
    const RobotPushCell c = robot_push_cell(s, "forward", "mid-single-support", o);
    std::ostringstream want;
    want.precision(17);
    want << int(c.walks_unpushed) << "," << c.margin << "," << int(c.unbounded) << "," << c.grid_failure << "," << c.failing_impulse << ","
         << c.runs << "," << c.lip_margin << "," << int(c.lip_unbounded) << "," << c.lip_runs;
    const std::string& row = lines[i + 1];
    EXPECT_EQ(row.substr(row.size() - want.str().size()), want.str()) << "cell " << i << ": " << row;
  }
}

// The delivered impulse equals the requested one on the robot (issue 35 item 2): the force of
// every physics tick (the function the walk applies) integrated over the ticks, for pushes
// shorter than a tick, starting or ending inside one, and aligned to the ticks. Before, a push
// acted with its full force on every whole tick that started inside the window: 5 N s over
// 0.5 ms delivered 10 N s, 10 N s over 1e-9 s nothing.
TEST(RobotPushes, TheDeliveredImpulseIsTheRequestedOneForAnyDuration) {
  const double dt = 0.001;
  struct Case { double t_start, duration, impulse; };
  for (const Case c : {Case{1.55, 0.1, 10.0}, Case{1.55, 0.0005, 5.0}, Case{1.55, 1e-9, 10.0}, Case{1.5503, 0.1234, 7.0},
                       Case{1.5503, 0.0004, 3.0}, Case{0.0, 0.0023, 2.0}}) {
    const std::vector<PelvisPush> pushes{PelvisPush{c.t_start, c.duration, Eigen::Vector2d(c.impulse, -0.5 * c.impulse)}};
    Eigen::Vector2d delivered = Eigen::Vector2d::Zero();
    int acting = 0;
    for (long n = 0; n < 4000; ++n) {
      const Eigen::Vector2d f = pelvis_push_force(pushes, n, dt);
      delivered += f * dt;
      acting += f.x() != 0.0;
      // Nothing outside the ticks that overlap the window.
      if (f.x() != 0.0) {
        EXPECT_GT((n + 1) * dt, c.t_start - 1e-12);
        EXPECT_LT(n * dt, c.t_start + c.duration + 1e-12);
      }
    }
    EXPECT_NEAR(delivered.x(), c.impulse, 1e-9 * c.impulse) << c.duration << " s from " << c.t_start << " s";
    EXPECT_NEAR(delivered.y(), -0.5 * c.impulse, 1e-9 * c.impulse);
    EXPECT_LE(acting, int(std::ceil(c.duration / dt)) + 1);
  }
  // A push on the ticks: the same force on each of its ticks (I / T), none beside.
  const std::vector<PelvisPush> aligned{PelvisPush{1.55, 0.1, Eigen::Vector2d(10.0, 0.0)}};
  EXPECT_EQ(pelvis_push_force(aligned, 1549, dt).x(), 0.0);
  EXPECT_EQ(pelvis_push_force(aligned, 1550, dt).x(), 100.0);
  EXPECT_EQ(pelvis_push_force(aligned, 1649, dt).x(), 100.0);
  EXPECT_EQ(pelvis_push_force(aligned, 1650, dt).x(), 0.0);
}

// The LIP counterpart of a push shorter than delta receives the impulse too: the pulse spreads
// over the samples the window overlaps (one, here), and the CoM velocity's deviation after it is
// I / m plus the LIP's own term (as in the test above). Before, a 0.5 ms push touched no sample
// and the LIP column read "unbounded".
TEST(RobotPushes, TheLipCounterpartOfAPushShorterThanDeltaReceivesTheImpulse) {
  const GaitScenario s = jvrc1_open_loop_scenario("lqr-tube");
  const RobotBody body = robot_body(s);
  const double t0 = push_time(s.plan, PushPhase::kMidSingleSupport, 4);
  EXPECT_EQ(lip_pulse_samples(t0, 0.1, s.delta), std::make_pair(int(std::lround(t0 / s.delta)), 10));
  EXPECT_EQ(lip_pulse_samples(t0, 0.0005, s.delta).second, 1);
  EXPECT_EQ(lip_pulse_samples(t0 + 0.0095, 0.001, s.delta).second, 2);  // straddles a sample boundary
  for (const double duration : {0.0005, 1e-9}) {
    RobotPushOptions o;
    o.duration = duration;
    const double impulse = 10.0;
    GaitExperiment g0 = lip_push_experiment(s, "forward", "mid-single-support", 0.0, body, o);
    GaitExperiment g1 = lip_push_experiment(s, "forward", "mid-single-support", impulse, body, o);
    const auto [first, samples] = lip_pulse_samples(t0, duration, s.delta);
    ASSERT_EQ(samples, 1);
    // The pulse's integral: w delta m over its samples.
    EXPECT_NEAR(g1.plant.w_upper[0] * samples * s.delta * body.mass, impulse, 1e-9 * impulse);
    const GaitRunResult r0 = g0.run(), r1 = g1.run();
    ASSERT_GT(int(r1.log.size()), first + samples + 1);
    const double om2 = g1.plant.omega * g1.plant.omega;
    auto e = [&](int k) {
      const Eigen::Vector3d d = r1.log[size_t(k)].x[0] - r0.log[size_t(k)].x[0];
      return om2 * (d(0) - d(2));
    };
    double integral = 0.0;
    for (int k = first; k < first + samples; ++k) integral += 0.5 * (e(k) + e(k + 1)) * s.delta;
    const double ev = r1.log[size_t(first + samples)].x[0](1) - r0.log[size_t(first + samples)].x[0](1);
    EXPECT_NEAR(ev, impulse / body.mass + integral, 0.01 * impulse / body.mass) << duration << " s";
  }
}

// A push-margin cell's numbers are ordered, in every direction and phase of the table (the LQR
// tube on straight_10): margin < the smallest failing impulse <= (1 + precision) margin, and closed
// loops the search did not run confirm both ends: survived at the margin, not at the failing
// impulse, each verdict read off the robot itself.
TEST(RobotPushes, EveryDirectionAndPhaseHasAnOrderedMarginConfirmedByDirectRuns) {
  const GaitScenario s = jvrc1_open_loop_scenario("lqr-tube");
  RobotPushOptions o;
  o.relative_precision = 0.1;
  o.lip_counterpart = false;
  for (const std::string direction : {"forward", "left"})
    for (const std::string phase : {"mid-single-support", "start-double-support"}) {
      const RobotPushCell c = robot_push_cell(s, direction, phase, o);
      const std::string what = direction + ", " + phase;
      std::printf("%s: margin %.4g N s, first failure %.4g N s (%s)\n", what.c_str(), c.margin, c.failing_impulse, c.first_failure.c_str());
      ASSERT_TRUE(c.walks_unpushed) << what;
      ASSERT_FALSE(c.unbounded) << what;
      ASSERT_GT(c.failing_impulse, 0.0) << what;
      EXPECT_LT(c.margin, c.failing_impulse) << what;
      EXPECT_LE(c.failing_impulse, (1 + o.relative_precision) * c.margin * (1 + 1e-12)) << what;
      auto walk = [&](double impulse) {
        GaitScenario p = s;
        p.robot->push = RobotPushSpec{direction, phase, o.step, o.duration, impulse};
        GaitExperiment g = build_gait_experiment(p);
        return g.run().summary;
      };
      EXPECT_TRUE(is_balanced(walk(c.margin))) << what << " at the margin";
      const GaitSummary failed = walk(c.failing_impulse);
      EXPECT_FALSE(is_balanced(failed)) << what << " at the failing impulse";
    }
}
