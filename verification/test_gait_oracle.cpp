// Nightly: every QP of a full gait checked against the exact CGAL oracle (issue 12), for every
// registered formulation (condensed_qp of the axis interface) on straight_10 at delta = 0.05,
// N = 20 under a random eq.-18 disturbance on both axes: for each sample and axis the
// controller's QP status must equal the oracle's and, when OPTIMAL and the controller reports
// its objective (AxisStepResult::objective), the objective agree to 1e-9.
#include <gtest/gtest.h>

#include <cmath>

#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/experiment/gait_experiment.hpp"

using namespace tubempc;

namespace {
GaitScenario walk(const std::string& formulation) {
  GaitScenario s;
  s.plan = standard_plans()[0];
  s.com_height = 0.8;
  s.delta = 0.05;
  s.horizon = 20;
  s.lqr.horizon = 20;
  s.is_mpc.horizon = 20;
  s.formulation = formulation;
  s.D = Eigen::Vector3d(0, 1, 1);
  s.continuous_disturbance = true;
  for (auto& a : s.axis) {
    a.lower = -0.1;
    a.upper = 0.1;
    a.generator.kind = DisturbanceKind::kRandom;
  }
  return s;
}
}  // namespace

TEST(GaitOracle, EveryQpOfAFullGaitMatchesTheExactOracle) {
  for (const Formulation& formulation : default_formulations().all()) {
    const std::string& f = formulation.key;
    GaitExperiment g = build_gait_experiment(walk(f));
    const GaitRunResult r = g.run();
    // Re-run the controllers along the logged states (the same QPs), comparing each with CGAL.
    GaitExperiment h = build_gait_experiment(walk(f));
    int compared = 0;
    for (size_t k = 0; k < r.log.size(); ++k) {
      for (int a = 0; a < 2; ++a) {
        const Eigen::Vector3d& x = r.log[k].x[a];
        GaitAxisController& ctl = a == 0 ? *h.x : *h.y;
        const AxisStepResult& st = ctl.step(int(k), x);
        const QpProblem qp = ctl.condensed_qp(int(k), x);
        const ExactQpSolution ex = solve_qp_exact(qp);
        ASSERT_EQ(st.status, ex.status) << f << " k " << k << " axis " << a;
        if (ex.status == QpStatus::kOptimal && std::isfinite(st.objective)) {
          EXPECT_LE(std::abs(st.objective - ex.objective), 1e-9 * std::max(1.0, std::abs(ex.objective))) << f << " k " << k;
        }
        ++compared;
      }
    }
    std::cout << f << ": " << compared << " QPs compared with the exact oracle\n";
    EXPECT_EQ(compared, int(2 * r.log.size()));
  }
}
