#include "tubempc/experiment/gait_experiment.hpp"

#include "tubempc/common/errors.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "tubempc/gait/balance.hpp"
#include "tubempc/experiment/plant_identity.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

GaitRunResult GaitExperiment::run() {
  if (robot) {
#ifdef TUBEMPC_HAVE_ROBOT
    return simulate_gait_on_humanoid(plane_plan, plan, *x, *y, model_omega, *robot, walk, &landings, &film, &robot_stats, &joint_log);
#endif
  }
  return simulate_gait(plan, *x, *y, plant);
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

JudgedRun judge_run(const GaitScenario& s, const FormulationRegistry& registry) {
  return judge_run([&] { return build_gait_experiment(s, registry); });
}

std::string run_summary_json(const GaitSummary& summary, const GaitExperiment& g) {
  if (g.walk.pushes.empty() || !g.robot) return summary.to_json();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(summary.to_json());
  nlohmann::ordered_json pushes = nlohmann::ordered_json::array();
  for (const PelvisPush& p : g.walk.pushes) {
    const Eigen::Vector2d unit = p.impulse.normalized();
    pushes.push_back({{"direction", {unit.x(), unit.y()}}, {"impulse", p.impulse.norm()}, {"t_start", p.t_start}, {"duration", p.duration}});
  }
  j["push"] = pushes.size() == 1 ? pushes.front() : pushes;
  return j.dump(2) + "\n";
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
  // |w_{k+i} - d^_k| <= |w_{k+i} - w_k| + |w_k - d^_k|, i < N (DESIGN §9).
  const double b = std::min(double(s.horizon - 1) * rate, width) + observer.steady_error_bound(rate);
  return AxisDisturbance{w.D, -b, b};
}

GaitExperiment build_gait_experiment(const GaitScenario& scenario, const FormulationRegistry& registry) {
  GaitExperiment g;
  g.formulation = &registry.at(scenario.formulation);
  GaitScenario s = scenario;
  if (s.robot && s.start_at_rest)
    throw ScenarioError("simulation.start: rest is for the LIP plant (the robot starts standing on the reference's CoM)");
  if (s.robot) {
    // plant.start_stand: the walk starts from rest (before the pushes are timed on the plan).
    if (s.robot->start_stand > s.plan.timing.initial_double_support) s.plan.timing.initial_double_support = s.robot->start_stand;
#ifdef TUBEMPC_HAVE_ROBOT
    HumanoidOptions ho;
    try {
      ho.robot = load_robot_description(s.robot->robot);
      g.robot = std::make_shared<Humanoid>(ho);
    } catch (const IoError& e) {
      throw robot_files_error(e);
    }
    const double control_sample = g.robot->steps_per_sample() * g.robot->timestep();
    if (std::abs(control_sample - s.delta) > 1e-9)
      throw ScenarioError("sampling.delta: " + format_double(s.delta) + " s is not the control sample of " + ho.robot.name + ", " +
                          std::to_string(g.robot->steps_per_sample()) + " steps (steps_per_sample in " + ho.robot.file + ") of " +
                          format_double(g.robot->timestep()) + " s");
    g.robot_mass = g.robot->mass();
    s.plan.sole.half_length = g.robot->sole_half_size().x();
    s.plan.sole.half_width = g.robot->sole_half_size().y();
    g.walk.com_height = s.robot->com_height > 0 ? s.robot->com_height : ho.robot.com_height;
    g.walk.fall_pelvis_height = ho.robot.fall_pelvis_height;
    if (!(g.walk.com_height > g.walk.fall_pelvis_height)) {
      throw ScenarioError("plant.com_height: " + format_double(g.walk.com_height) + " m is not above the fall height, the pelvis at " +
                          format_double(g.walk.fall_pelvis_height) + " m (the robot would count as fallen standing)");
    }
    g.walk.command_correction = s.robot->command_correction;
    g.walk.zmp_admittance_gain = s.robot->zmp_admittance_gain;
    g.walk.zmp_admittance_bandwidth = s.robot->zmp_admittance_bandwidth;
    if (s.robot->push) {
      const RobotPushSpec& p = *s.robot->push;
      PelvisPush push;
      push.duration = p.duration;
      try {
        push.t_start = push_time(s.plan, parse_push_phase(p.phase, "plant.push.phase"), p.step);
      } catch (const InvalidValueError& e) {
        throw ScenarioError(std::string("plant.push.step: ") + e.what());
      }
      push.impulse = p.impulse * robot_push_unit(p.direction, "plant.push.direction");
      g.walk.pushes = {push};
    }
#else
    throw ScenarioError("plant.kind: mujoco: this build of tubempc has no MuJoCo (install libmujoco-dev and configure again)");
#endif
  }
  g.plane_plan = s.plan;
  g.model_omega = s.omega();
  // On a plant that can fall, the stand: the plan's final stance held kStandAfterLastStep beyond
  // its end (a robot is judged standing still after its last step, gait/balance.hpp).
  g.plan = sample_plan(s.plan, s.delta, s.horizon, s.robot ? kStandAfterLastStep : 0.0);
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
  for (int a = 0; a < 2; ++a) g.walk.dcm_limit[a] = g.plant.dcm_limit[a];
  return g;
}

}  // namespace tubempc
