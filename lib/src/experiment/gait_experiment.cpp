#include "tubempc/experiment/gait_experiment.hpp"

#include "tubempc/common/errors.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "tubempc/gait/balance.hpp"
#include "tubempc/experiment/plant_identity.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

GaitRunResult GaitExperiment::run() {
  last_run.reset();  // the last run's plant lets go of the model (the robot) before a new one takes it
  last_run = plant_model->start(plan, plane_plan, plant);
  return run_gait_loop(plan, *x, *y, last_run->plant());
}

JudgedRun judge_run(const std::function<GaitExperiment()>& make) {
  JudgedRun r;
  try {
    GaitExperiment g = make();
    r.built = true;
    r.summary = g.run().summary;
    r.failure = balance_failure(r.summary);
  } catch (const DegenerateSetError& e) {
    r.failure = std::string("restriction empty: ") + e.what();
  } catch (const IllConditionedError& e) {
    r.failure = std::string("ill-conditioned: ") + e.what();
  }
  return r;
}

JudgedRun judge_run(const GaitScenario& s, const FormulationRegistry& registry, const PlantKindRegistry& plants) {
  return judge_run([&] { return build_gait_experiment(s, registry, plants); });
}

std::string run_summary_json(const GaitSummary& summary, const GaitExperiment& g) {
  return g.last_run ? g.last_run->summary_json(summary) : summary.to_json();
}

bool robot_plant_available() {
#ifdef TUBEMPC_HAVE_ROBOT
  return true;
#else
  return false;
#endif
}

AxisDisturbance deviation_bound(const GaitScenario& s, double omega, const AxisDisturbance& w, int axis) {
  if (const auto& stated = s.tube_deviation[axis]) return AxisDisturbance{w.D, stated->first, stated->second};
  const double width = w.upper - w.lower;
  const double rate = s.observer.rate_bound >= 0 ? s.observer.rate_bound : width;
  if (w.D.isZero()) return AxisDisturbance{w.D, 0.0, 0.0};
  const LtiSystem m = lip_discrete_closed_form(omega, s.delta, Eigen::MatrixXd(w.D));
  const DisturbanceObserverModel observer(m.A(), m.B().col(0), w.D, s.delta, s.observer);
  // The prediction holds a^i d^_k (a = 1: held; DESIGN §9). For i < N, exactly
  //   w_{k+i} - a^i d^_k = a^i (w_{k+i} - w_k) + (1 - a^i) w_{k+i} + a^i (w_k - d^_k),
  // and the model's rate d_{k+1} - a d_k = a (w_{k+1} - w_k) + (1 - a) w_{k+1} of a w with
  // |w_{k+1} - w_k| <= rbar is at most a rbar + (1 - a) |w|max, which bounds |w_k - d^_k| by ebar of it.
  const double a = observer.decay(), wmax = std::max(std::abs(w.lower), std::abs(w.upper));
  const double ebar = observer.steady_error_bound(a * rate + (1.0 - a) * wmax);
  const std::vector<double> held = observer.prediction_factors(s.horizon);
  double b = 0.0;
  for (size_t i = 0; i < held.size(); ++i)
    b = std::max(b, held[i] * (std::min(double(i) * rate, width) + ebar) + (1.0 - held[i]) * wmax);
  return AxisDisturbance{w.D, -b, b};
}

GaitExperiment build_gait_experiment(const GaitScenario& scenario, const FormulationRegistry& registry, const PlantKindRegistry& plants) {
  GaitExperiment g;
  g.formulation = &registry.at(scenario.formulation);
  const PlantKind& kind = plants.at(scenario.plant_kind);
  PlantSetup setup = kind.make(scenario);
  g.plant_model = std::move(setup.model);
  // The scenario on the plan the kind runs (a robot's own sole, its start stand).
  GaitScenario s = scenario;
  s.plan = std::move(setup.plan);
  g.plane_plan = s.plan;
  g.plan = sample_plan(s.plan, s.delta, s.horizon, setup.stand_after, s.zmp_box_y_weight);
  const double omega = s.omega();
  const Eigen::Vector3d D = s.continuous_disturbance ? discretize_lip_disturbance(omega, s.delta, s.D) : s.D;
  for (int a = 0; a < 2; ++a) g.tube_disturbance[a] = AxisDisturbance{D, s.axis[a].lower, s.axis[a].upper};
  if (s.tube_omega_error) {
    // DESIGN §5: w = (omega*^2 - omega^2)(x_c - x_z) on xdot_c, bounded over the nominal gait.
    // A disturbance given in the same direction (D = [0; 1; 0], continuous: what `tubempc fit`
    // writes) adds to it; any other direction is replaced by the omega bound.
    g.omega_bound = omega_uncertainty_bound(g.plan, omega, *s.tube_omega_error);
    const Eigen::Vector3d Dw = discretize_lip_disturbance(omega, s.delta, Eigen::Vector3d(0, 1, 0));
    const bool same = s.continuous_disturbance && s.D == Eigen::Vector3d(0, 1, 0);
    for (int a = 0; a < 2; ++a) {
      const double wb = g.omega_bound->wbar_exact;
      g.tube_disturbance[a] = same ? AxisDisturbance{Dw, s.axis[a].lower - wb, s.axis[a].upper + wb} : AxisDisturbance{Dw, -wb, wb};
    }
  }
  for (int a = 0; a < 2; ++a) g.tube_deviation[a] = deviation_bound(s, omega, g.tube_disturbance[a], a);
  for (int a = 0; a < 2; ++a) {
    const FormulationInputs in{g.plan, a, omega, g.tube_disturbance[a], s.lqr, s.is_mpc, s.observer, g.tube_deviation[a]};
    (a == 0 ? g.x : g.y) = g.formulation->make_axis(in);
  }
  g.plant.omega = omega * s.plant_omega_scale;
  // The plant's disturbance input, discretised with the plant's own omega when continuous.
  g.plant.D = s.continuous_disturbance ? discretize_lip_disturbance(g.plant.omega, s.delta, s.D) : s.D;
  for (int a = 0; a < 2; ++a) {
    g.plant.w_lower[a] = s.axis[a].lower;
    g.plant.w_upper[a] = s.axis[a].upper;
    g.plant.disturbance[a] = s.axis[a].generator;
    g.plant.dcm_limit[a] = s.dcm_limit[a] > 0 ? s.dcm_limit[a] : default_dcm_limit(s.plan.sole, a);
  }
  g.plant.fall_distance = s.fall_distance;
  g.plant.start_at_rest = s.start_at_rest;
  return g;
}

}  // namespace tubempc
