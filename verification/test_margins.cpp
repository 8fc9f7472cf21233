// Robustness margins (DESIGN §7): each reported margin is re-checked by an independent closed
// loop built here from the library's parts (not through the margin code): at the margin the
// criterion holds, a little above it (the bisection's bracket) it does not.
#include <gtest/gtest.h>

#include <cstdio>

#include "gait_plants.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/push.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/report/margins.hpp"

using namespace tubempc;

namespace {

GaitScenario short_walk() {
  GaitScenario s;
  s.plan = straight_plan(4, 0.2);
  s.com_height = s.plan.com_height;
  s.delta = 0.02;
  s.horizon = 50;
  s.lqr.horizon = 50;
  s.is_mpc.horizon = 50;
  return s;
}

// The DESIGN §7 criterion for the LQR formulations under eq. 19, both axes, constant upper vertex.
bool lqr_passes(const GaitScenario& s, bool restriction, double w) {
  const SampledPlan sp = sample_plan(s.plan, s.delta, s.horizon);
  const double omega = s.omega();
  const Eigen::Vector3d D(0, 0.01, 0);
  LqrTubeOptions o = s.lqr;
  o.restriction = restriction;
  try {
    LqrTubeAxis ax(sp, 0, omega, {D, -w, w}, o), ay(sp, 1, omega, {D, -w, w}, o);
    const GaitPlant p = verify::gait_plant(omega, D, w, DisturbanceKind::kConstantVertex, 1, 1, 0.0);
    const GaitSummary m = simulate_gait(sp, ax, ay, p).summary;
    // DESIGN §7 restated here: the true DCM (the plant's omega*, here omega) within twice the
    // sole's half-size on each axis.
    return m.steps == sp.samples && m.polygon_violations == 0 && m.infeasible_steps[0] + m.infeasible_steps[1] == 0 &&
           m.max_dcm_error_axis[0] <= 2 * s.plan.sole.half_length && m.max_dcm_error_axis[1] <= 2 * s.plan.sole.half_width;
  } catch (const DegenerateSetError&) {
    return false;  // the tube does not exist at this amplitude
  }
}

}  // namespace

TEST(Margins, EveryCellIsComputedAndTheLqrMarginsHoldIndependently) {
  const GaitScenario s = short_walk();
  MarginOptions o;
  o.relative_precision = 0.02;
  o.random_seeds = 2;
  o.threads = 2;
  const MarginTable t = robustness_margins(s, o);
  ASSERT_EQ(t.cells.size(), default_formulations().size() * (3 * 5 + 2));
  int checked = 0;
  for (const MarginCell& c : t.cells) {
    EXPECT_GE(c.margin, 0.0);
    EXPECT_GT(c.runs, 0);
    if (c.direction != "eq19" || c.generator != "constant+") continue;
    if (c.formulation != "nominal-mpc" && c.formulation != "lqr-tube") continue;
    const bool tube = c.formulation == "lqr-tube";
    ASSERT_GT(c.margin, 0.0) << c.formulation;
    EXPECT_TRUE(lqr_passes(s, tube, c.margin)) << c.formulation << " at its margin " << c.margin;
    if (!c.unbounded) {
      // The bisection's upper end failed: within (1 + precision) of the margin something fails.
      EXPECT_FALSE(lqr_passes(s, tube, c.margin * (1 + 2.5 * o.relative_precision)) && c.grid_failure < 0)
          << c.formulation << ": passes above its margin " << c.margin << " (" << c.first_failure << ")";
    }
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  // Every cell, every formulation: an independent closed loop (the cell's scenario rebuilt here,
  // balance by is_balanced) at 0.98 x the margin passes, and one at the smallest amplitude the
  // search saw fail fails. Cells whose grid check found a failure below the margin (the
  // criterion is not monotonic there) are counted, not asserted at 0.98 x.
  auto balanced_at = [&](const MarginCell& c, double w, std::uint32_t seed) {
    GaitScenario r = s;
    r.formulation = c.formulation;
    if (c.direction == "omega+" || c.direction == "omega-") {
      r.plant_omega_scale = c.direction == "omega+" ? 1 + w : 1 - w;
      for (auto& a : r.axis) a = GaitAxisDisturbance{};
      r.tube_omega_error = w;
    } else {
      r = with_push(r, c.direction, c.generator, w, seed);
    }
    try {
      return is_balanced(build_gait_experiment(r).run().summary);
    } catch (const DegenerateSetError&) {
      return false;
    }
  };
  int below = 0, above = 0, non_monotonic = 0;
  for (const MarginCell& c : t.cells) {
    const int seeds = c.generator == "random" ? o.random_seeds : 1;
    auto all_seeds = [&](double w) {
      for (int seed = 1; seed <= seeds; ++seed)
        if (!balanced_at(c, w, std::uint32_t(seed))) return false;
      return true;
    };
    const std::string what = c.formulation + " " + c.direction + " " + c.generator;
    if (c.margin > 0 && c.grid_failure < 0) {
      EXPECT_TRUE(all_seeds(0.98 * c.margin)) << what << ": fails at 0.98 x its margin " << c.margin;
      ++below;
    }
    non_monotonic += c.grid_failure >= 0;
    if (c.failing_amplitude > 0) {
      // Above the margin, unless the grid below it found the smaller failure (non-monotonic).
      if (c.grid_failure < 0) EXPECT_GT(c.failing_amplitude, c.margin) << what;
      else EXPECT_LE(c.failing_amplitude, c.grid_failure) << what;
      EXPECT_FALSE(all_seeds(c.failing_amplitude)) << what << ": passes at its failing amplitude " << c.failing_amplitude;
      ++above;
    } else {
      EXPECT_TRUE(c.unbounded) << what << ": no failing amplitude but bounded";
    }
  }
  std::printf("margins re-checked: %d cells at 0.98 x margin, %d at their failing amplitude, %d non-monotonic\n", below,
              above, non_monotonic);
  EXPECT_GE(below, 90);
  EXPECT_GE(above, 100);
  // One thread and two give the same table, byte for byte (the wall time aside).
  MarginOptions one = o;
  one.threads = 1;
  const MarginTable t1 = robustness_margins(s, one);
  EXPECT_EQ(t1.to_markdown(), t.to_markdown());
  EXPECT_EQ(t1.to_csv().rows, t.to_csv().rows);
  // Output formats carry every cell.
  EXPECT_EQ(t.to_csv().rows.size(), t.cells.size());
  EXPECT_NE(t.to_json().find("\"restricted IS-MPC\""), std::string::npos);
}

// Issue 18 item 3: the feasible-area column of `compare`. A fully feasible grid must report the
// sampled region's area, (2 * 0.3 m) (2 * 1.5 m/s) = 1.8 m^2/s; G^2 full cells reported
// 1.8 (G / (G - 1))^2 (1.891 at G = 41). The area is the trapezoidal rule on the grid points.
TEST(Compare, AFullyFeasibleGridReportsTheSampledRegionsArea) {
  GaitScenario s;
  s.plan = standard_plans()[0];
  s.com_height = s.plan.com_height;
  for (auto& a : s.axis) {
    a.lower = -0.12;
    a.upper = 0.12;
  }
  CompareOptions o;
  o.feasible_grid = 9;
  const ComparisonReport r = compare_formulations(s, o);
  int full = 0;
  for (const ComparisonRow& row : r.rows) {
    if (!row.built) continue;
    EXPECT_GE(row.feasible_area, 0.0);
    EXPECT_LE(row.feasible_area, 1.8 * (1 + 1e-12)) << row.formulation;
    if (row.area_is_grid) {
      ++full;
      EXPECT_NEAR(row.feasible_area, 1.8, 1e-12) << row.formulation;
    }
  }
  // The LQR tube's QP is feasible from every state (u = xdot_z meets every ZMP row): both of its
  // rows are full grids.
  EXPECT_GE(full, 2);
}

// with_push replaces the scenario's whole disturbance model, its tube.omega_error term included
// (experiment/push.hpp): on a base scenario that has one (section3_omega.yaml: e = 0.1), the pushed
// scenario's tube is the push alone, and at a push the tube alone admits, keeping the omega term
// would have emptied the restriction (the verdict of the run, hence the margin, would change).
TEST(WithPush, APushReplacesTheScenariosOmegaErrorTube) {
  GaitScenario base = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/section3_omega.yaml");
  base.formulation = "lqr-tube";
  ASSERT_TRUE(base.tube_omega_error.has_value());
  GaitScenario without = base;
  without.tube_omega_error.reset();
  // eq17 (on xdot_c, continuous): the direction in which a kept omega term would add to the push.
  const double wbar = 0.17;
  const GaitScenario pushed = with_push(base, "eq17", "constant+", wbar);
  EXPECT_FALSE(pushed.tube_omega_error.has_value());
  const GaitExperiment g = build_gait_experiment(pushed);
  const GaitExperiment ref = build_gait_experiment(with_push(without, "eq17", "constant+", wbar));
  for (int a = 0; a < 2; ++a) {
    EXPECT_EQ(g.tube_disturbance[a].lower, -wbar);
    EXPECT_EQ(g.tube_disturbance[a].upper, wbar);
    EXPECT_EQ(g.tube_disturbance[a].D, ref.tube_disturbance[a].D);
  }
  EXPECT_FALSE(g.omega_bound.has_value());
  const JudgedRun r = judge_run(pushed);
  EXPECT_TRUE(r.balanced()) << r.failure;
  // Kept, the omega term adds to the push and the restriction is empty: another verdict.
  GaitScenario kept = pushed;
  kept.tube_omega_error = base.tube_omega_error;
  const JudgedRun k = judge_run(kept);
  std::printf("|w| = %.2f: the push alone %s; with the omega term kept %s\n", wbar, r.failure.empty() ? "balanced" : r.failure.c_str(),
              k.failure.c_str());
  EXPECT_FALSE(k.built) << "kept, the omega term no longer empties the restriction at |w| = " << wbar << ": choose another push";
}
