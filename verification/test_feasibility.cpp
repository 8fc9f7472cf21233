// Recursive feasibility of the restricted IS-MPC with the hold rule, measured (issue 10 item 5):
// at the Section 4.2 scenario (eq. 18, lateral half-width 0.04 m), the constant-push margin is
// computed first (a bisection of closed loops); below 0.9 x margin every vertex sequence up to
// depth 10 from 18 starting samples and a long adversarial run stay feasible (asserted: what
// the numbers support); above the margin the rates are reported, not asserted.
#include <gtest/gtest.h>

#include "tubempc/report/feasibility.hpp"

using namespace tubempc;

TEST(RecursiveFeasibility, RestrictedIsMpcBelowItsMarginEveryVertexSequenceStaysFeasible) {
  GaitScenario s;
  s.plan = standard_plans()[0];
  s.plan.sole.half_width = 0.04;
  s.com_height = 0.8;
  s.formulation = "restricted-is-mpc";
  s.D = Eigen::Vector3d(0, 1, 1);
  s.continuous_disturbance = true;
  MarginOptions mo;
  mo.relative_precision = 0.02;
  const MarginCell c = margin_cell(s, "restricted-is-mpc", "eq18", "constant+", mo);
  ASSERT_GT(c.margin, 0.1) << c.first_failure;
  for (double f : {0.5, 0.9}) {
    const FeasibilityRates r = recursive_feasibility(s, f * c.margin, 10, 50);
    std::cout << "wbar " << r.wbar << " (" << f << " x margin " << c.margin << "): " << r.sequences << " sequences feasible, "
              << r.failed_sequences << " cut, " << r.nodes << " QPs over " << r.starts << " starts; adversarial run: "
              << r.adversarial_infeasible << " infeasible of " << r.adversarial_steps << "\n";
    EXPECT_EQ(r.failed_sequences, 0) << "wbar " << r.wbar;
    EXPECT_EQ(r.adversarial_infeasible, 0) << "wbar " << r.wbar;
    EXPECT_EQ(r.sequences, long(r.starts) * 2 * (1L << 10)) << "every leaf of both axes' trees";
  }
  for (double f : {1.2, 2.0}) {  // measured only
    const FeasibilityRates r = recursive_feasibility(s, f * c.margin, 10, 50);
    std::cout << "wbar " << r.wbar << " (" << f << " x margin): sequence feasibility " << r.sequence_rate()
              << ", adversarial run " << r.adversarial_infeasible << " infeasible of " << r.adversarial_steps << "\n";
    RecordProperty("rate_at_" + std::to_string(f), std::to_string(r.sequence_rate()));
  }
}
