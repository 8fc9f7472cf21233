#include "tubempc/gait/gait_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "tubempc/common/errors.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/lip_walking_plant.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t i = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(i), v.end());
  return v[i];
}
}  // namespace

std::string GaitSummary::to_json() const {
  nlohmann::ordered_json j;
  j["steps"] = steps;
  j["infeasible_steps"] = {infeasible_steps[0], infeasible_steps[1]};
  j["polygon_violations"] = polygon_violations;
  j["min_polygon_margin"] = min_polygon_margin;
  j["max_dcm_error"] = max_dcm_error;
  j["max_dcm_error_axis"] = {max_dcm_error_axis[0], max_dcm_error_axis[1]};
  j["planned_steps"] = planned_steps;
  j["balanced"] = is_balanced(*this);
  j["why_not_balanced"] = balance_failure(*this);
  j["first_dcm_violation"] = first_dcm_violation;
  j["fallen_at"] = fallen_at;
  j["fall_cause"] = fall_cause;
  j["judged_by_fall"] = judged_by_fall;
  if (judged_by_fall) {
    j["no_zmp_samples"] = no_zmp_samples;
    j["stand_time"] = stand_time;
    j["final_com_speed"] = final_com_speed;
    j["final_com_margin"] = final_com_margin;
  }
  j["diverged_at"] = diverged_at;
  j["divergence"] = divergence;
  j["solve_median_us"] = solve_median_us;
  j["solve_p90_us"] = solve_p90_us;
  j["loop_ms"] = loop_ms;
  return j.dump(2) + "\n";
}

CsvTable GaitRunResult::to_csv() const {
  CsvTable t;
  t.header = {"t",        "com_x",   "com_vx",  "zmp_x",   "com_y",   "com_vy",   "zmp_y",    "ref_com_x", "ref_zmp_x",
              "ref_com_y", "ref_zmp_y", "box_x_lo", "box_x_hi", "box_y_lo", "box_y_hi", "w_x",      "w_y",       "u_x",
              "u_y",      "polygon_margin", "dcm_error_x", "dcm_error_y", "status_x", "status_y", "iterations_x",
              "iterations_y", "solve_us_x", "solve_us_y", "d_hat_x", "d_hat_y"};
  for (const GaitStepLog& s : log) {
    t.rows.push_back({s.t, s.x[0](0), s.x[0](1), s.x[0](2), s.x[1](0), s.x[1](1), s.x[1](2), s.x_ref[0](0), s.x_ref[0](2),
                      s.x_ref[1](0), s.x_ref[1](2), s.box_lower[0], s.box_upper[0], s.box_lower[1], s.box_upper[1], s.w[0],
                      s.w[1], s.u[0], s.u[1], s.polygon_margin, s.dcm_error[0], s.dcm_error[1], double(int(s.status[0])),
                      double(int(s.status[1])), double(s.iterations[0]), double(s.iterations[1]), s.solve_us[0],
                      s.solve_us[1], s.disturbance_estimate[0], s.disturbance_estimate[1]});
  }
  return t;
}

double gait_dcm_error(const Eigen::Vector3d& x, const Eigen::Vector3d& x_ref, double omega) {
  return std::abs((x(0) + x(1) / omega) - (x_ref(0) + x_ref(1) / omega));
}

double account_gait_sample(const SampledPlan& plan, int k, const double dcm_limit[2], GaitStepLog* L, GaitSummary* sum) {
  return account_gait_sample(plan.polygon(k).signed_distance(Eigen::Vector2d(L->x[0](2), L->x[1](2))), k, dcm_limit, L, sum);
}

double account_gait_sample(double polygon_margin, int k, const double dcm_limit[2], GaitStepLog* L, GaitSummary* sum,
                           double outside_tolerance) {
  L->polygon_margin = polygon_margin;
  if (std::isnan(polygon_margin)) {
    ++sum->no_zmp_samples;  // no polygon and no ZMP: not a margin, and not one of the minimum's samples
  } else {
    sum->min_polygon_margin = std::min(sum->min_polygon_margin, polygon_margin);
    if (polygon_margin < -outside_tolerance) ++sum->polygon_violations;
  }
  const double dcm = std::max(L->dcm_error[0], L->dcm_error[1]);
  sum->max_dcm_error = std::max(sum->max_dcm_error, dcm);
  for (int a = 0; a < 2; ++a) {
    sum->max_dcm_error_axis[a] = std::max(sum->max_dcm_error_axis[a], L->dcm_error[a]);
    if (dcm_limit[a] > 0 && L->dcm_error[a] > dcm_limit[a] && sum->first_dcm_violation < 0) sum->first_dcm_violation = k;
  }
  return dcm;
}

void close_gait_summary(int steps, int planned_steps, std::vector<double> solve_us, GaitSummary* sum) {
  sum->steps = steps;
  sum->planned_steps = planned_steps;
  sum->solve_median_us = percentile(solve_us, 0.5);
  sum->solve_p90_us = percentile(std::move(solve_us), 0.9);
}

GaitRunResult run_gait_loop(const SampledPlan& plan, GaitAxisController& ax, GaitAxisController& ay, WalkingPlant& plant) {
  const auto t0 = Clock::now();
  GaitAxisController* axes[2] = {&ax, &ay};
  const double om = plant.omega();  // the true divergent component: the plant's omega* (DESIGN §7)
  const double dcm_limit[2] = {plant.dcm_limit(0), plant.dcm_limit(1)};
  plant.reset(ax, ay);
  GaitRunResult out;
  out.log.reserve(size_t(plan.samples));
  std::vector<double> times;
  times.reserve(size_t(2 * plan.samples));
  GaitSummary& sum = out.summary;
  sum.min_polygon_margin = kInf;
  sum.sample_time = plan.dt;
  sum.judged_by_fall = plant.can_fall();
  WalkingPlantSample m;
  for (int k = 0; k < plan.samples; ++k) {
    plant.measure(k, &m);
    // A diverged simulation is no walk: the run stops before this sample is logged or judged, so
    // that no figure (the log, the DCM error, the LIP residuals) comes from the diverged part.
    if (!m.divergence.empty()) {
      sum.diverged_at = k;
      sum.divergence = m.divergence;
      break;
    }
    GaitStepLog L;
    L.t = k * plan.dt;
    for (int a = 0; a < 2; ++a) {
      GaitAxisController& ctl = *axes[a];
      L.x[a] = m.x[a];
      L.seen[a] = m.seen[a];
      L.x_ref[a] = ctl.reference_states().row(k).transpose();
      L.box_lower[a] = plan.box_lower(k, a);
      L.box_upper[a] = plan.box_upper(k, a);
      L.dcm_error[a] = gait_dcm_error(m.x[a], L.x_ref[a], om);
      ctl.measure(k, m.x[a]);
      const AxisStepResult& r = ctl.step(k, m.seen[a]);
      L.u[a] = r.input;
      L.status[a] = r.status;
      L.disturbance_estimate[a] = r.disturbance_estimate;
      L.iterations[a] = r.iterations;
      L.solve_us[a] = r.solve_time * 1e6;
      times.push_back(L.solve_us[a]);
      if (r.status != QpStatus::kOptimal) ++sum.infeasible_steps[a];
      L.w[a] = plant.disturbance(k, a, m.x[a], r.input, ctl);
    }
    const double dcm = account_gait_sample(m.polygon_margin, k, dcm_limit, &L, &sum, plant.outside_tolerance());
    out.log.push_back(L);
    plant.record(k, out.log.back());
    if ((plant.fall_distance() > 0 && dcm > plant.fall_distance()) || m.fallen) {
      sum.fallen_at = k;
      sum.fall_cause = m.fallen ? m.fall_cause : "the DCM error " + format_double(dcm) + " m beyond the fall distance " +
                                                    format_double(plant.fall_distance()) + " m";
      break;
    }
    plant.advance(k, L.u, L.w);
  }
  plant.finish(int(out.log.size()), &sum);
  close_gait_summary(int(out.log.size()), plan.samples, std::move(times), &sum);
  sum.loop_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

GaitRunResult simulate_gait(const SampledPlan& plan, GaitAxisController& ax, GaitAxisController& ay, const GaitPlant& plant) {
  LipWalkingPlant lip(plan, plant);
  return run_gait_loop(plan, ax, ay, lip);
}

CsvTable horizon_bounds_table(const GaitAxisController& ax, const GaitAxisController& ay, int k, double dt) {
  CsvTable t;
  t.header = {"j", "t", "x_lower", "x_upper", "x_restricted_lower", "x_restricted_upper",
              "y_lower", "y_upper", "y_restricted_lower", "y_restricted_upper"};
  Eigen::VectorXd l[2], u[2], rl[2], ru[2];
  ax.horizon_bounds(k, &l[0], &u[0], &rl[0], &ru[0]);
  ay.horizon_bounds(k, &l[1], &u[1], &rl[1], &ru[1]);
  for (Eigen::Index j = 0; j < l[0].size(); ++j) {
    t.rows.push_back({double(j + 1), (k + j + 1) * dt, l[0](j), u[0](j), rl[0](j), ru[0](j), l[1](j), u[1](j), rl[1](j), ru[1](j)});
  }
  return t;
}

}  // namespace tubempc
