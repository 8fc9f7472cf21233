// How often a restriction binds (experiment/restriction_binding.hpp), checked against an
// independent computation: the controllers' own steps. Where the count says the nominal plan
// stays inside the restricted bounds, the restricted and the nominal controller, each stepped on
// the same states with its own solver, give the same input (the nominal optimum is then feasible,
// hence optimal, for the restricted QP); where it says the restriction binds, they differ.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "tubempc/experiment/restriction_binding.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/sim/disturbance_registry.hpp"

using namespace tubempc;

namespace {

// A paper scenario (datasets/scenarios/NAME.yaml) under `formulation`, its W scaled to |w| <= w.
GaitScenario paper_scenario(const std::string& name, const std::string& formulation, double w) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/" + name + ".yaml");
  s.formulation = formulation;
  for (auto& a : s.axis) {
    a.lower = -w;
    a.upper = w;
  }
  return s;
}
GaitScenario section3(const std::string& formulation, double w) { return paper_scenario("section3_lqr_tube", formulation, w); }
GaitScenario section4(const std::string& formulation, double w) { return paper_scenario("section4_is_mpc", formulation, w); }

struct Agreement {
  int same_where_not_crossing = 0, not_crossing = 0, differ_where_binding = 0, binding = 0;
};

// The restricted run's states stepped through fresh controllers of both formulations.
Agreement agreement(const GaitScenario& restricted, const std::string& nominal_key, const GaitRunResult& run,
                    const RestrictionBinding& b) {
  GaitScenario n = restricted;
  n.formulation = nominal_key;
  GaitExperiment gr = build_gait_experiment(restricted), gn = build_gait_experiment(n);
  Agreement out;
  for (size_t k = 0; k < run.log.size(); ++k)
    for (int a = 0; a < 2; ++a) {
      const double ur = gr.axis(a).step(int(k), run.log[k].seen[a]).input;
      const double un = gn.axis(a).step(int(k), run.log[k].seen[a]).input;
      EXPECT_EQ(ur, run.log[k].u[a]) << "the fresh restricted controller repeats the run at sample " << k;
      const bool differ = std::abs(ur - un) > 1e-7 * std::max(1.0, std::abs(un));
      if (!(b.per_sample[k] & (1u << (2 + a)))) {
        ++out.not_crossing;
        out.same_where_not_crossing += !differ;
      }
      if (b.per_sample[k] & (1u << a)) {
        ++out.binding;
        out.differ_where_binding += differ;
      }
    }
  return out;
}

}  // namespace

RestrictionBinding binding_of(const GaitScenario& s, GaitRunResult* run) {
  GaitExperiment g = build_gait_experiment(s);
  GaitScenario n = s;
  n.formulation = default_formulations().nominal_of(s.formulation);
  const GaitExperiment gn = build_gait_experiment(n);
  *run = g.run();
  return restriction_binding(g, gn, *run);
}

TEST(RestrictionBinding, TheCountAgreesWithTheControllersOwnStepsOnTheLip) {
  // The restricted tracking IS-MPC of Section 4 under its constant push at |w| = 0.05: balanced,
  // where its nominal counterpart is not; the restriction binds at some samples and not others.
  const GaitScenario s = section4("restricted-tracking-is-mpc", 0.05);
  GaitRunResult r;
  const RestrictionBinding b = binding_of(s, &r);
  std::printf("restricted tracking IS-MPC, constant |w| = 0.05: %s; %d restricted rows\n", b.to_text().c_str(), b.restricted_rows);
  ASSERT_TRUE(b.not_comparable.empty()) << b.not_comparable;
  EXPECT_TRUE(is_balanced(r.summary)) << balance_failure(r.summary);
  EXPECT_EQ(b.samples, int(r.log.size()));
  EXPECT_EQ(b.unsolved, 0);
  EXPECT_GT(b.restricted_rows, 0);
  EXPECT_GT(b.binding, 100) << "the tube does not act where it keeps the LIP balanced";
  EXPECT_LT(b.binding, b.samples) << "the case needs samples where it does not bind";
  EXPECT_LE(b.binding, b.nominal_crosses);
  EXPECT_LE(b.binding, b.restricted_active);
  // Strictly convex QPs: the nominal plan crosses exactly where a restricted row is active
  // (restriction_binding.hpp), no tie on this run.
  EXPECT_EQ(b.restricted_active, b.nominal_crosses);
  EXPECT_EQ(b.binding, b.nominal_crosses);
  const Agreement ag = agreement(s, default_formulations().nominal_of(s.formulation), r, b);
  std::printf("inputs equal where the nominal plan does not cross: %d of %d; differ where it binds: %d of %d\n",
              ag.same_where_not_crossing, ag.not_crossing, ag.differ_where_binding, ag.binding);
  EXPECT_GT(ag.not_crossing, 100);
  EXPECT_EQ(ag.same_where_not_crossing, ag.not_crossing);
  EXPECT_EQ(ag.differ_where_binding, ag.binding);
}

// A finding, held by a test (docs/ROBOT.md): the LQR tube's restriction never binds on the LIP
// under the Section 3 push, even near its balance limit (|w| = 0.3 of 0.32), and its inputs equal
// the nominal MPC's at every sample: why its margins equal the nominal MPC's on the LIP and on the
// robot. (u = F x + c with the cost sum c' Psi c keeps the nominal plan centred, inside the tube.)
TEST(RestrictionBinding, TheLqrTubesRestrictionNeverBindsOnTheSection3Push) {
  const GaitScenario s = section3("lqr-tube", 0.3);
  GaitRunResult r;
  const RestrictionBinding b = binding_of(s, &r);
  std::printf("lqr-tube, constant |w| = 0.3: %s; %d restricted rows\n", b.to_text().c_str(), b.restricted_rows);
  ASSERT_TRUE(b.not_comparable.empty()) << b.not_comparable;
  EXPECT_GT(b.restricted_rows, 0);
  EXPECT_EQ(b.binding, 0) << "the LQR tube's restriction now binds: update docs/ROBOT.md";
  const Agreement ag = agreement(s, "nominal-mpc", r, b);
  EXPECT_EQ(ag.not_crossing, 2 * b.samples);
  EXPECT_EQ(ag.same_where_not_crossing, ag.not_crossing);
}

TEST(RestrictionBinding, ANominalFormulationAgainstItselfNeverBinds) {
  const GaitScenario s = section3("nominal-mpc", 0.3);
  GaitExperiment g = build_gait_experiment(s);
  const GaitExperiment same = build_gait_experiment(s);
  const GaitRunResult r = g.run();
  const RestrictionBinding b = restriction_binding(g, same, r);
  EXPECT_EQ(b.restricted_rows, 0);
  EXPECT_EQ(b.binding, 0);
  EXPECT_EQ(b.nominal_crosses, 0);
}

TEST(RestrictionBinding, TwoQpsOfDifferentShapeAreNotCompared) {
  // The LQR tube (c variables) against the IS-MPC (ZMP velocities): not one QP with two bounds.
  const GaitScenario s = section3("lqr-tube", 0.1);
  GaitExperiment g = build_gait_experiment(s);
  const GaitExperiment other = build_gait_experiment(section3("nominal-is-mpc", 0.1));
  const GaitRunResult r = g.run();
  const RestrictionBinding b = restriction_binding(g, other, r);
  EXPECT_FALSE(b.not_comparable.empty());
  EXPECT_EQ(b.binding, 0);
}
