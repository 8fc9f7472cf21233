// The LQR-pre-stabilised tube gait (paper Sec. 3, DESIGN §3.1, §5, §7) on every plan: the 25
// HRP-4 plans of the LIPM walking controller (their own sole, CoM height and timing) and the
// four generated ones.
//  - the restricted ZMP bounds equal Y (-) C R_j computed independently (vertex enumeration of
//    W through explicit powers of Phi, not the library's support-function recursion);
//  - the tube keeps the true ZMP inside the true support polygon and the divergent component
//    (the plant's omega*) within the sole's half-size on each axis, for every generator and vertex, for the
//    paper's eq. 19 disturbance and for the continuous eqs. 17 and 18, on both axes at once;
//  - with the bound of the omega uncertainty (DESIGN §5) the tube keeps a plant with
//    omega* = omega (1 +- 10 %) balanced wherever that bound leaves the restriction non-empty;
//    where it empties, the place is reported (and counted);
//  - the nominal MPC's balance is measured and asserted where it is lost, and under a ZMP-moving
//    adversary (eq. 18) with a soft LQR the nominal MPC falls on four plans where the tube holds;
//  - the runs that lose the DCM with the ZMP inside are asserted as a set (12 of 348);
//  - the stage QP equals the CGAL oracle on gait QPs with active rows.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "tubempc/common/errors.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/gait/lqr_tube_gait.hpp"
#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/io/plan.hpp"
#include "gait_plants.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/omega_bound.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"

using namespace tubempc;

namespace {

constexpr double kDt = 0.01;
constexpr int kN = 100;

std::vector<PlanePlan> all_plans() {
  std::vector<PlanePlan> plans = standard_plans();
  const std::filesystem::path dir = std::filesystem::path(TUBEMPC_SOURCE_DIR) / "datasets/plans/lwc-hrp4";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  int refused = 0;
  for (const auto& f : files) {
    try {
      plans.push_back(load_plan(f));
    } catch (const ScenarioError&) {
      ++refused;  // the four template_only plans (checked in test_gait_plans)
    }
  }
  EXPECT_EQ(refused, 4);
  EXPECT_EQ(plans.size(), 29u);
  return plans;
}

const std::vector<PlanePlan>& plans() {
  static const std::vector<PlanePlan> p = all_plans();
  return p;
}

struct Disturbance {
  std::string name;
  Eigen::Vector3d D_continuous;  // zero: D given in discrete time
  Eigen::Vector3d D_discrete;
  double wbar;
};

Disturbance make(const std::string& name, const Eigen::Vector3d& D, bool continuous, double wbar, double omega) {
  Disturbance d{name, continuous ? D : Eigen::Vector3d::Zero(), D, wbar};
  if (continuous) d.D_discrete = discretize_lip_disturbance(omega, kDt, D);
  return d;
}

std::vector<Disturbance> paper_disturbances(double omega) {
  return {make("eq19 D=[0;0.01;0] discrete |w|<=0.12", Eigen::Vector3d(0, 0.01, 0), false, 0.12, omega),
          make("eq17 D=[0;1;0] continuous |w|<=0.2", Eigen::Vector3d(0, 1, 0), true, 0.2, omega),
          make("eq18 D=[0;1;1] continuous |w|<=0.1", Eigen::Vector3d(0, 1, 1), true, 0.1, omega)};
}

GaitSummary run(const PlanePlan& plan, const SampledPlan& sp, const AxisDisturbance& tube_d, bool restriction,
                double plant_omega, const Eigen::Vector3d& plant_D, double wbar, DisturbanceKind kind, int vertex_x,
                int vertex_y) {
  const double omega = lip_omega(9.81, plan.com_height);
  LqrTubeOptions o;
  o.horizon = kN;
  o.restriction = restriction;
  LqrTubeAxis ax(sp, 0, omega, tube_d, o), ay(sp, 1, omega, tube_d, o);
  GaitPlant p = verify::gait_plant(plant_omega, plant_D, wbar, kind, vertex_x, vertex_y, 0.0);
  // DESIGN §7's limits: each axis's own half-size (here the sole's, not doubled: stricter).
  p.dcm_limit[0] = plan.sole.half_length;
  p.dcm_limit[1] = plan.sole.half_width;
  return simulate_gait(sp, ax, ay, p).summary;
}

}  // namespace

TEST(GaitTube, RestrictedBoundsEqualAnIndependentPontryaginDifference) {
  const PlanePlan& plan = plans()[0];
  const SampledPlan sp = sample_plan(plan, kDt, kN);
  const double omega = lip_omega(9.81, plan.com_height);
  for (const Disturbance& d : paper_disturbances(omega)) {
    for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{-d.wbar, d.wbar}, {-0.3 * d.wbar, d.wbar}}) {
      AxisDisturbance ad{d.D_discrete, lo, hi};
      LqrTubeOptions o;
      o.horizon = kN;
      const LqrTubeAxis axis(sp, 1, omega, ad, o);
      // h_j(+-C') = sum_{i<j} max over the two vertices w of +-C Phi^i D w, by explicit powers.
      const Eigen::Matrix3d Phi = axis.lqr().Phi;
      Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
      double up = 0.0, down = 0.0;
      for (int j = 1; j <= kN; ++j) {
        const double g = (P * d.D_discrete)(2);
        up += std::max(g * lo, g * hi);
        down += std::max(-g * lo, -g * hi);
        P = Phi * P;
        ASSERT_NEAR(axis.tightening_upper()(j), up, 1e-12 * std::max(1.0, up)) << d.name << " j " << j;
        ASSERT_NEAR(axis.tightening_lower()(j), down, 1e-12 * std::max(1.0, down)) << d.name << " j " << j;
      }
      // The QP's bounds at some samples are the box minus the reference, tightened.
      for (int k : {0, 150, 400}) {
        Eigen::VectorXd l, u, rl, ru;
        axis.horizon_bounds(k, &l, &u, &rl, &ru);
        for (int j = 1; j <= kN; ++j) {
          const int s = std::min(k + j, sp.padded() - 1);
          ASSERT_EQ(l(j - 1), sp.box_lower(s, 1));
          ASSERT_NEAR(ru(j - 1), sp.box_upper(s, 1) - axis.tightening_upper()(j), 1e-15);
          ASSERT_NEAR(rl(j - 1), sp.box_lower(s, 1) + axis.tightening_lower()(j), 1e-15);
        }
      }
    }
  }
}

// The QP the closed loop solves (the bounds step() hands its solver, LqrTubeAxis::solved_*) has
// the restricted rows box(k + j) - z_ref(k + j) -+ h_j(+-C'), h_j by explicit powers of Phi here,
// at every sample of a closed loop under the eq. 19 push; one computation serves the step, the
// condensed QP and horizon_bounds (issue 34 item 1), so a slip in it is seen here.
TEST(GaitTube, TheQpTheLoopSolvesHasTheRestrictedBounds) {
  // Every standard plan: on some the box's offset from the reference ZMP changes along the plan
  // (a sample slip in the box shows only there; on straight_10 the offset is constant).
  int offset_changes = 0;
  for (const PlanePlan& plan : plans()) {
  const SampledPlan sp = sample_plan(plan, kDt, kN);
  const double omega = lip_omega(9.81, plan.com_height);
  const Eigen::Vector3d D(0, 0.01, 0);
  LqrTubeOptions o;
  o.horizon = kN;
  for (int a = 0; a < 2; ++a) {
    for (int s = 1; s < sp.padded(); ++s)
      offset_changes += std::abs((sp.box_lower(s, a) - sp.zmp_reference(s, a)) - (sp.box_lower(s - 1, a) - sp.zmp_reference(s - 1, a))) > 1e-9;
    LqrTubeAxis axis(sp, a, omega, AxisDisturbance{D, -0.12, 0.12}, o);
    const Eigen::Matrix3d Phi = axis.lqr().Phi;
    std::vector<double> h(size_t(kN + 1), 0.0);
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
    for (int j = 1; j <= kN; ++j) {
      h[size_t(j)] = h[size_t(j - 1)] + 0.12 * std::abs((P * D)(2));
      P = Phi * P;
    }
    const Eigen::Matrix3d A = axis.model().A();
    const Eigen::Vector3d B = axis.model().B();
    Eigen::Vector3d x = axis.reference_states().row(0).transpose();
    double worst = 0.0;
    for (int k = 0; k < sp.samples; ++k) {
      const double u = axis.step(k, x).input;
      for (int j = 1; j <= kN; ++j) {
        const int s = std::min(k + j, sp.padded() - 1);
        const double lo = sp.box_lower(s, a) - sp.zmp_reference(s, a) + h[size_t(j)];
        const double hi = sp.box_upper(s, a) - sp.zmp_reference(s, a) - h[size_t(j)];
        worst = std::max({worst, std::abs(axis.solved_lower()(j - 1) - lo), std::abs(axis.solved_upper()(j - 1) - hi)});
      }
      x = A * x + B * u + D * 0.12;
    }
    EXPECT_LT(worst, 1e-12) << plan.name << " axis " << a;
  }
  }
  EXPECT_GT(offset_changes, 0) << "no plan whose box offset changes: a sample slip would be invisible";
}

TEST(GaitTube, ReferenceIsAnExactTrajectoryOfTheModel) {
  for (const PlanePlan& plan : plans()) {
    const SampledPlan sp = sample_plan(plan, kDt, kN);
    const double omega = lip_omega(9.81, plan.com_height);
    LqrTubeOptions o;
    o.horizon = kN;
    const LqrTubeAxis axis(sp, 0, omega, AxisDisturbance{}, o);
    const Eigen::MatrixXd& X = axis.reference_states();
    for (int k = 0; k + 1 < X.rows(); ++k) {
      const Eigen::Vector3d next = axis.model().A() * X.row(k).transpose() + axis.model().B() * axis.reference_inputs()(k);
      ASSERT_LE((X.row(k + 1).transpose() - next).cwiseAbs().maxCoeff(), 1e-12) << plan.name << " k " << k;
      ASSERT_NEAR(X(k, 2), sp.zmp_reference(k, 0), 1e-12) << plan.name;  // the ZMP follows the box centre
    }
  }
}

TEST(GaitTube, KeepsTheZmpInTheTruePolygonOnEveryPlanGeneratorAndVertex) {
  const std::vector<std::pair<DisturbanceKind, std::pair<int, int>>> generators = {
      {DisturbanceKind::kConstantVertex, {0, 0}}, {DisturbanceKind::kConstantVertex, {1, 1}},
      {DisturbanceKind::kConstantVertex, {0, 1}}, {DisturbanceKind::kFlip, {0, 1}},
      {DisturbanceKind::kRandom, {0, 0}},         {DisturbanceKind::kAdversarial, {0, 0}}};
  int runs = 0;
  double worst_margin = 1.0;
  std::vector<std::string> falls;
  for (const PlanePlan& plan : plans()) {
    const SampledPlan sp = sample_plan(plan, kDt, kN);
    const double omega = lip_omega(9.81, plan.com_height);
    for (const Disturbance& d : paper_disturbances(omega)) {
      const AxisDisturbance ad{d.D_discrete, -d.wbar, d.wbar};
      for (const auto& [kind, v] : generators) {
        const GaitSummary s = run(plan, sp, ad, true, omega, d.D_discrete, d.wbar, kind, v.first, v.second);
        const std::string where = plan.name + ", " + d.name + ", " + to_string(kind) + " " + std::to_string(v.first) +
                                  "/" + std::to_string(v.second);
        ++runs;
        worst_margin = std::min(worst_margin, s.min_polygon_margin);
        // The tube's guarantee: the ZMP inside the true polygon, every QP feasible (until a
        // fall stops the run, for the disturbances where the DCM is not held: see below).
        EXPECT_EQ(s.polygon_violations, 0) << where << ": min margin " << s.min_polygon_margin;
        EXPECT_EQ(s.infeasible_steps[0] + s.infeasible_steps[1], 0) << where;
        if (d.name.rfind("eq19", 0) == 0) {
          // The paper's disturbance: the whole plan, the DCM (the plant's omega*) within the
          // sole's half-size on each axis.
          EXPECT_EQ(s.steps, sp.samples) << where;
          EXPECT_LE(s.max_dcm_error_axis[0], plan.sole.half_length) << where;
          EXPECT_LE(s.max_dcm_error_axis[1], plan.sole.half_width) << where;
          EXPECT_TRUE(is_balanced(s)) << where;
        } else if (!is_balanced(s)) {
          falls.push_back(where + ": DCM error " + std::to_string(s.max_dcm_error) + " m, fallen at sample " +
                          std::to_string(s.fallen_at) + ", ZMP margin still " + std::to_string(s.min_polygon_margin));
        }
      }
    }
  }
  EXPECT_EQ(runs, 29 * 3 * 6);
  RecordProperty("worst_polygon_margin_m", std::to_string(worst_margin));
  // DESIGN §7: with u = xdot_z some input always meets the ZMP rows, so the LQR tube (no
  // terminal condition) can fall with its ZMP inside the polygon. Measured and listed here.
  // Asserted, not only printed: exactly the eq17 push on the three curved plans, under the four
  // generators that hold one vertex on the lateral axis for long (constant and adversarial),
  // 12 of 348 runs; every other eq17/eq18 run is balanced.
  std::string list;
  for (const auto& f : falls) list += f + "\n";
  std::cout << falls.size() << " of " << 29 * 2 * 6 << " eq17/eq18 runs lose the DCM with the ZMP inside:\n" << list;
  RecordProperty("falls_with_zmp_inside", list);
  EXPECT_EQ(falls.size(), 12u) << list;
  for (const std::string& f : falls) {
    const bool curved = f.rfind("turning_12, ", 0) == 0 || f.rfind("curved_15cm_steps, ", 0) == 0 || f.rfind("curved_20cm_steps, ", 0) == 0;
    EXPECT_TRUE(curved && f.find(", eq17 ") != std::string::npos &&
                (f.find(", constant ") != std::string::npos || f.find(", adversarial ") != std::string::npos))
        << "an unexpected fall: " << f;
  }
}

// A tube test that fails when the tube is broken (issue 18): a disturbance that moves the ZMP
// (eq. 18, D_z != 0), the adversary, an off-centre W (so that the two sides of the tightening
// differ) and a soft pre-stabiliser (R = 100: the LQR alone lets the ZMP error grow, so the MPC's
// bounds are active). The nominal MPC measurably fails on every plan (ZMP outside the polygon,
// the robot falls); the tube holds, with its ZMP strictly inside and its final DCM within limits.
TEST(GaitTube, HoldsUnderAZmpMovingAdversaryWhereTheNominalMpcFalls) {
  struct Case {
    const char* plan;
    double lower, upper;
  };
  // turning_12 (rotated soles) empties the tube at the larger W: a smaller one there.
  const Case cases[] = {{"straight_10", -0.25, 0.12}, {"side_step_8", -0.25, 0.12}, {"stop_and_go_10", -0.25, 0.12},
                        {"turning_12", -0.1, 0.1}};
  for (const Case& c : cases) {
    PlanePlan plan;
    for (const PlanePlan& p : standard_plans())
      if (p.name == c.plan) plan = p;
    ASSERT_EQ(plan.name, c.plan);
    const SampledPlan sp = sample_plan(plan, kDt, kN);
    const double omega = lip_omega(9.81, plan.com_height);
    const Eigen::Vector3d D = discretize_lip_disturbance(omega, kDt, Eigen::Vector3d(0, 1, 1));
    GaitSummary result[2];
    for (int restricted = 0; restricted < 2; ++restricted) {
      LqrTubeOptions o;
      o.horizon = kN;
      o.input_weight = 100;
      o.restriction = restricted == 1;
      const AxisDisturbance ad{D, c.lower, c.upper};
      LqrTubeAxis ax(sp, 0, omega, ad, o), ay(sp, 1, omega, ad, o);
      GaitPlant p = verify::gait_plant(omega, D, 0.0, DisturbanceKind::kAdversarial, 0, 0, 0.0);
      for (int a = 0; a < 2; ++a) {
        p.w_lower[a] = c.lower;
        p.w_upper[a] = c.upper;
        p.dcm_limit[a] = default_dcm_limit(plan.sole, a);
      }
      const GaitRunResult r = simulate_gait(sp, ax, ay, p);
      result[restricted] = r.summary;
      if (restricted) {
        ASSERT_FALSE(r.log.empty());
        for (int a = 0; a < 2; ++a) EXPECT_LE(r.log.back().dcm_error[a], p.dcm_limit[a]) << c.plan << ": final DCM, axis " << a;
      }
    }
    EXPECT_FALSE(is_balanced(result[0])) << c.plan << ": the nominal MPC " << result[0].to_json();
    EXPECT_TRUE(result[0].polygon_violations > 0 || result[0].fallen_at >= 0) << c.plan;
    EXPECT_TRUE(is_balanced(result[1])) << c.plan << ": the tube " << balance_failure(result[1]);
    EXPECT_GT(result[1].min_polygon_margin, 0.005) << c.plan;
  }
}

TEST(GaitTube, OmegaUncertaintyTenPercentWhereTheBoundLeavesTheRestrictionNonEmpty) {
  int guaranteed = 0;
  std::vector<std::string> emptied;
  for (const PlanePlan& plan : plans()) {
    const SampledPlan sp = sample_plan(plan, kDt, kN);
    const double omega = lip_omega(9.81, plan.com_height);
    const OmegaUncertaintyBound b = omega_uncertainty_bound(sp, omega, 0.10);
    // Closed forms: h*/h = (omega/omega*)^2, and the first order 2e of dw/w = -dh/(2h).
    EXPECT_NEAR(b.height_relative_exact[0], 1 / 0.81 - 1, 1e-12);
    EXPECT_NEAR(b.height_relative_exact[1], 1 / 1.21 - 1, 1e-12);
    EXPECT_NEAR(b.wbar_exact, 0.21 * omega * omega * b.max_com_zmp_distance, 1e-12);
    const AxisDisturbance ad{discretize_lip_disturbance(omega, kDt, Eigen::Vector3d(0, 1, 0)), -b.wbar_exact, b.wbar_exact};
    LqrTubeOptions o;
    o.horizon = kN;
    bool empty = false;
    try {
      LqrTubeAxis ax(sp, 0, omega, ad, o), ay(sp, 1, omega, ad, o);
    } catch (const DegenerateSetError& e) {
      empty = true;
      emptied.push_back(plan.name + ": " + e.what());
    }
    if (empty) continue;
    for (double sign : {-1.0, 1.0}) {
      const GaitSummary s =
          run(plan, sp, ad, true, omega * (1 + sign * 0.10), Eigen::Vector3d::Zero(), 0.0, DisturbanceKind::kZero, 0, 0);
      EXPECT_TRUE(is_balanced(s)) << plan.name << " omega* = omega (1 " << (sign > 0 ? "+" : "-") << " 10 %): margin "
                              << s.min_polygon_margin << ", dcm " << s.max_dcm_error;
      EXPECT_EQ(s.polygon_violations, 0) << plan.name;
    }
    ++guaranteed;
  }
  std::string list;
  for (const auto& e : emptied) list += e + "\n";
  RecordProperty("emptied", list);
  std::cout << "omega +-10 %: tube built on " << guaranteed << " plans; restriction empty on " << emptied.size() << ":\n"
            << list;
  // Measured (the test's reference is the run above, not a constant): both sets are reported,
  // and the bound must leave most plans feasible for the claim to mean anything.
  EXPECT_EQ(guaranteed + int(emptied.size()), 29);
  EXPECT_GE(guaranteed, 20);
}

TEST(GaitTube, NominalLosesBalanceWhereMeasuredAndTheTubeIsThenEmpty) {
  // straight_10 under a constant eq-19 push of 0.6 (5x the paper's bound): the nominal MPC
  // falls (its QP goes infeasible and the DCM runs away), and the tube for that bound does not
  // exist (the restriction empties inside the horizon). At the paper's 0.12 both stay balanced
  // (asserted in the test above for the tube; here for the nominal).
  const PlanePlan& plan = plans()[0];
  ASSERT_EQ(plan.name, "straight_10");
  const SampledPlan sp = sample_plan(plan, kDt, kN);
  const double omega = lip_omega(9.81, plan.com_height);
  const Eigen::Vector3d D(0, 0.01, 0);
  const GaitSummary at_paper = run(plan, sp, {D, -0.12, 0.12}, false, omega, D, 0.12, DisturbanceKind::kConstantVertex, 1, 1);
  EXPECT_TRUE(is_balanced(at_paper)) << at_paper.to_json();
  const GaitSummary strong = run(plan, sp, {D, -0.6, 0.6}, false, omega, D, 0.6, DisturbanceKind::kConstantVertex, 1, 1);
  EXPECT_FALSE(is_balanced(strong)) << strong.to_json();
  LqrTubeOptions o;
  o.horizon = kN;
  EXPECT_THROW(LqrTubeAxis(sp, 1, omega, {D, -0.6, 0.6}, o), DegenerateSetError);
}

TEST(GaitTube, StageQpEqualsTheOracleAndTheDenseSolverOnGaitQps) {
  // A short horizon (the oracle is exact rational arithmetic) and a disturbance strong enough
  // that the ZMP rows become active; the QPs of a closed loop are re-solved independently.
  const PlanePlan& plan = plans()[0];
  const int N = 20;
  const double dt = 0.05;
  const SampledPlan sp = sample_plan(plan, dt, N);
  const double omega = lip_omega(9.81, plan.com_height);
  const Eigen::Vector3d D = discretize_lip_disturbance(omega, dt, Eigen::Vector3d(0, 1, 1));
  LqrTubeOptions o;
  o.horizon = N;
  o.restriction = false;
  LqrTubeAxis axis(sp, 1, omega, {D, -0.8, 0.8}, o);
  const LtiSystem P = lip_discrete_closed_form(omega, dt, Eigen::MatrixXd(D));
  Eigen::Vector3d x = axis.reference_states().row(0).transpose();
  int active = 0, compared = 0;
  for (int k = 0; k < sp.samples && compared < 60; ++k) {
    const AxisStepResult& r = axis.step(k, x);
    const QpProblem qp = axis.condensed_qp(k, x);
    const ExactQpSolution exact = solve_qp_exact(qp);
    ASSERT_EQ(r.status, exact.status) << "k " << k << ": " << axis.last_qp().message;
    if (exact.status == QpStatus::kOptimal) {
      EXPECT_LE(std::abs(axis.last_qp().objective - exact.objective), 1e-9 * std::max(1.0, exact.objective)) << k;
      DenseQpSolver dense;
      dense.setup(qp);
      const QpResult& d = dense.solve();
      ASSERT_EQ(d.status, QpStatus::kOptimal) << k;
      EXPECT_LE((d.x - axis.last_qp().x).cwiseAbs().maxCoeff(), 1e-8 * std::max(1.0, d.x.cwiseAbs().maxCoeff())) << k;
      active += r.active > 0;
    }
    ++compared;
    x = P.A() * x + P.B() * r.input + D * (k % 40 < 20 ? 0.8 : -0.8);
    if (k % 8 == 0) x(1) += (k % 16 == 0 ? 0.25 : -0.25);  // velocity kicks: the ZMP rows become active
  }
  EXPECT_GE(active, 10);
}

// Issue 23: the LQR tube's ZMP rows form a lower-triangular Toeplitz matrix whose inverse grows
// like e^{omega delta N} (the CoM's unstable mode is a zero of the ZMP output). At N = 600 a
// nominal MPC under a 0.4 push ran 12 000 dual iterations per sample (1.5 s each) and once read
// rounding as a Farkas certificate of a QP that is feasible by construction (each row fixes its
// own c_{s-1}); a sweep cell at that size ended in SIGSEGV in drop_active.
TEST(GaitTube, AHorizonBeyondDoublePrecisionIsRefusedByItsCondition) {
  const PlanePlan plan = standard_plans()[0];
  const double omega = std::sqrt(9.81 / 0.8);
  const AxisDisturbance d{Eigen::Vector3d(0, 0.01, 0), -0.4, 0.4};
  LqrTubeOptions o;
  o.restriction = false;
  o.horizon = 600;
  const SampledPlan long_plan = sample_plan(plan, kDt, 600);
  try {
    LqrTubeAxis ax(long_plan, 1, omega, d, o);
    FAIL() << "N = 600 was accepted";
  } catch (const IllConditionedError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("sampling.horizon = 600"), std::string::npos) << m;
    EXPECT_NE(m.find("at most 3"), std::string::npos) << m;  // the longest accepted horizon, 3xx samples
  }
  // N = 300 (cond_1 2e5, below the limit 1e6) is accepted.
  o.horizon = 300;
  EXPECT_NO_THROW(LqrTubeAxis(sample_plan(plan, kDt, 300), 1, omega, d, o));
}

TEST(GaitTube, TheHardestAcceptedHorizonSolvesTheFallenStatesWithoutFalseInfeasibility) {
  // The closed loop of the refused cell at the longest accepted horizon: nominal MPC, constant
  // push 0.4 on both axes: every QP is feasible by construction, so no sample may be reported
  // INFEASIBLE, and every OPTIMAL one was KKT-checked by the solver.
  const PlanePlan plan = standard_plans()[0];
  const double omega = std::sqrt(9.81 / 0.8);
  const AxisDisturbance d{Eigen::Vector3d(0, 0.01, 0), -0.4, 0.4};
  LqrTubeOptions o;
  o.restriction = false;
  o.horizon = 300;
  const SampledPlan sp = sample_plan(plan, kDt, o.horizon);
  LqrTubeAxis x(sp, 0, omega, d, o), y(sp, 1, omega, d, o);
  const GaitPlant plant = verify::gait_plant(omega, d.D, 0.4, DisturbanceKind::kConstantVertex, 1, 1, plan.sole.half_length);
  const GaitRunResult run = simulate_gait(sp, x, y, plant);
  int infeasible = 0, not_optimal = 0;
  for (const GaitStepLog& l : run.log)
    for (int a = 0; a < 2; ++a) {
      infeasible += l.status[a] == QpStatus::kInfeasible;
      not_optimal += l.status[a] != QpStatus::kOptimal;
    }
  std::cout << "N = 300, push 0.4: " << run.log.size() << " samples, fallen at " << run.summary.fallen_at << ", "
            << not_optimal << " QPs not optimal\n";
  EXPECT_EQ(infeasible, 0);
  EXPECT_GE(run.summary.fallen_at, 0) << "the nominal MPC was expected to fall under a 0.4 push";
}
