#include "tubempc/report/feasibility.hpp"

#include <functional>

#include "tubempc/common/errors.hpp"

namespace tubempc {

FeasibilityRates recursive_feasibility(const GaitScenario& base, double wbar, int depth, int start_every) {
  if (depth < 1 || depth > 20 || start_every < 1) {
    throw InvalidValueError("recursive_feasibility: depth in 1..20 and start_every >= 1 (got " + std::to_string(depth) +
                            ", " + std::to_string(start_every) + ")");
  }
  GaitScenario s = base;
  for (auto& a : s.axis) {
    a.lower = -wbar;
    a.upper = wbar;
  }
  FeasibilityRates r;
  r.wbar = wbar;
  r.depth = depth;
  GaitExperiment g = build_gait_experiment(s);
  const LtiSystem P = lip_discrete_closed_form(g.plant.omega, s.delta, Eigen::MatrixXd(g.plant.D));
  const Eigen::Matrix3d A = P.A();
  const Eigen::Vector3d B = P.B();
  GaitAxisController* axes[2] = {g.x.get(), g.y.get()};
  for (int k0 = 0; k0 + depth < g.plan.samples; k0 += start_every) {
    ++r.starts;
    for (int a = 0; a < 2; ++a) {
      GaitAxisController& ctl = *axes[a];
      // Depth-first over the vertex sequences; a branch ends at an infeasible QP.
      std::function<void(int, const Eigen::Vector3d&)> visit = [&](int level, const Eigen::Vector3d& x) {
        const int k = k0 + level;
        const AxisStepResult& st = ctl.step(k, x);
        ++r.nodes;
        if (st.status != QpStatus::kOptimal) {
          ++r.infeasible_nodes;
          ++r.failed_sequences;
          return;
        }
        if (level + 1 == depth) {
          r.sequences += 2;  // both last vertices are applied after a feasible last QP
          return;
        }
        const double u = st.input;
        for (double w : {-wbar, wbar}) visit(level + 1, A * x + B * u + g.plant.D * w);
      };
      visit(0, ctl.reference_states().row(k0).transpose());
    }
  }
  // A long adversarial run over the whole plan.
  GaitScenario adv = s;
  for (auto& a : adv.axis) a.generator.kind = DisturbanceKind::kAdversarial;
  GaitExperiment ga = build_gait_experiment(adv);
  const GaitSummary m = simulate_gait(ga.plan, *ga.x, *ga.y, ga.plant).summary;
  r.adversarial_steps = m.steps;
  r.adversarial_infeasible = m.infeasible_steps[0] + m.infeasible_steps[1];
  return r;
}

}  // namespace tubempc
