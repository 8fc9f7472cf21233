// The claim maps of `tubempc reproduce` (report/claim_map.hpp): every cell's class equals the
// verdicts of two closed loops built and run here directly (the restricted formulation and its
// nominal counterpart on the scenario with the push and the sole of that cell), and the map
// distinguishes: on the Section 4 scenario under the eq. 18 push the restricted IS-MPC balances
// where the nominal does not, and the LQR tube's restriction empties on a narrow sole.
#include <gtest/gtest.h>

#include "tubempc/experiment/push.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/common/errors.hpp"

#include <cstdio>
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/claim_map.hpp"

using namespace tubempc;

namespace {

GaitScenario section4() { return load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/section4_is_mpc.yaml"); }

// -1: the restriction is empty; else whether the run balances.
int direct(const GaitScenario& base, const std::string& key, double wbar, double half_width) {
  GaitScenario s = with_push(base, "eq18", "constant+", wbar, 1);
  s.plan.sole.half_width = half_width;
  s.formulation = key;
  try {
    GaitExperiment g = build_gait_experiment(s);
    return is_balanced(g.run().summary) ? 1 : 0;
  } catch (const DegenerateSetError&) {
    return -1;
  }
}

}  // namespace

TEST(ClaimMap, EveryCellIsTheVerdictOfTwoDirectRunsAndTheMapDiscriminates) {
  const GaitScenario s = section4();
  // wbar 0.25 is where the verdict turns with the sole (on a 2 cm half-width both fail, on 6.5 cm not).
  const ClaimMap map = claim_map(s, "eq18", "constant+", {0.25, 2.0}, ClaimParameter{"half_width", {0.02, 0.065}}, 0);
  ASSERT_EQ(map.cells.size(), map.pairs.size() * 4);
  int restricted_only = 0, empty = 0;
  for (const ClaimCell& c : map.cells) {
    const int r = direct(s, c.restricted, c.wbar, c.value), n = direct(s, c.nominal, c.wbar, c.value);
    ASSERT_NE(n, -1) << c.nominal << " has no restriction to empty";
    EXPECT_EQ(c.restricted_built, r != -1) << c.restricted << " wbar " << c.wbar << " half-width " << c.value;
    EXPECT_EQ(c.restricted_balanced, r == 1) << c.restricted << " wbar " << c.wbar << " half-width " << c.value;
    EXPECT_EQ(c.nominal_balanced, n == 1) << c.nominal << " wbar " << c.wbar << " half-width " << c.value;
    const ClaimClass want = r == 1 ? (n == 1 ? ClaimClass::kBoth : ClaimClass::kRestrictedOnly)
                                   : (n == 1 ? ClaimClass::kNominalOnly : ClaimClass::kNeither);
    EXPECT_EQ(c.cls, want) << c.restricted << " wbar " << c.wbar << " half-width " << c.value;
    if (c.cls == ClaimClass::kRestrictedOnly) ++restricted_only;
    if (!c.restricted_built) ++empty;
  }
  // The map can tell: some cell has the restricted formulation alone balanced, some has none.
  EXPECT_GT(restricted_only, 0);
  EXPECT_GT(empty, 0);
  const std::string text = map.summary(default_formulations());
  EXPECT_NE(text.find("the claim holds (only the restricted balances)"), std::string::npos) << text;
}

// simulation.start: rest puts the CoM and the ZMP at rest on the first box's centre; from there the
// restricted IS-MPC of Section 4 (the hold at h = 30) meets infeasible QPs even without a
// disturbance, while from the reference it does not (the independent prototype, reproduced).
TEST(ClaimMap, FromRestTheHeldIsMpcIsInfeasibleWithoutADisturbance) {
  std::string text = read_file(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/section4_is_mpc.yaml", 1 << 20);
  for (const bool rest : {false, true}) {
    GaitScenario s = parse_gait_scenario(text + (rest ? "simulation: {start: rest}\n" : ""),
                                         std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios");
    EXPECT_EQ(s.start_at_rest, rest);
    for (auto& a : s.axis) a.generator.kind = DisturbanceKind::kZero;
    GaitExperiment g = build_gait_experiment(s);
    const GaitRunResult r = g.run();
    for (int a = 0; a < 2; ++a) {
      const double centre = 0.5 * (g.plan.box_lower(0, a) + g.plan.box_upper(0, a));
      if (rest) {
        EXPECT_EQ(r.log[0].x[a], Eigen::Vector3d(centre, 0.0, centre)) << "axis " << a;
      } else {
        EXPECT_EQ(r.log[0].x[a], g.axis(a).reference_states().row(0).transpose()) << "axis " << a;
      }
    }
    const int infeasible = r.summary.infeasible_steps[0] + r.summary.infeasible_steps[1];
    std::printf("start %s: %d infeasible QPs, balanced %d\n", rest ? "rest" : "reference", infeasible, int(is_balanced(r.summary)));
    if (rest) EXPECT_GT(infeasible, 0);
    else EXPECT_EQ(infeasible, 0);
  }
  EXPECT_THROW(parse_gait_scenario(text + "simulation: {start: standing}\n", "."), ScenarioError);
}

// Each second axis of a map sets what it names, and refuses values it cannot take.
TEST(ClaimMap, EachParameterSetsItsFieldAndRefusesBadValues) {
  GaitScenario s = section4();
  ClaimParameter{"half_width", {}}.apply(0.03, &s);
  EXPECT_EQ(s.plan.sole.half_width, 0.03);
  ClaimParameter{"horizon", {}}.apply(40, &s);
  EXPECT_EQ(s.horizon, 40);
  EXPECT_EQ(s.lqr.horizon, 40);
  EXPECT_EQ(s.is_mpc.horizon, 40);
  ClaimParameter{"input_weight", {}}.apply(0.5, &s);
  EXPECT_EQ(s.lqr.input_weight, 0.5);
  ClaimParameter{"tracking_weight", {}}.apply(7.0, &s);
  EXPECT_EQ(s.is_mpc.zmp_tracking_weight, 7.0);
  ClaimParameter{"start", {}}.apply(1.0, &s);
  EXPECT_TRUE(s.start_at_rest);
  EXPECT_THROW(ClaimParameter({"horizon", {}}).apply(2.5, &s), InvalidValueError);
  EXPECT_THROW(ClaimParameter({"start", {}}).apply(0.5, &s), InvalidValueError);
  EXPECT_THROW(ClaimParameter({"delta", {}}).apply(0.01, &s), InvalidValueError);
  EXPECT_THROW(claim_map(s, "eq18", "constant+", {0.1}, ClaimParameter{"half_width", {-1.0}}), InvalidValueError);
}
