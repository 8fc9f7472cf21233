#include "tubempc/report/robot_studies.hpp"

#include "tubempc/experiment/log_deviation.hpp"

#include "parallel.hpp"
#include "text_format.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/plant_identity.hpp"
#include "tubempc/gait/balance.hpp"

namespace tubempc {

namespace {

void require_robot(const GaitScenario& s, const char* what) {
  if (!s.robot) throw ScenarioError(std::string("plant.kind: ") + what + " needs a scenario on the robot (plant.kind: mujoco)");
}

// One walk: balanced, or why not (an empty restriction included).
bool walk(const GaitScenario& s, const FormulationRegistry& registry, std::string* why, int* fallen_at, bool* built) {
  const JudgedRun r = judge_run(s, registry);
  if (built) *built = r.built;
  if (fallen_at && r.built) *fallen_at = r.summary.fallen_at;
  *why = r.failure;
  return r.balanced();
}

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

}  // namespace

RobotHeightTable robot_height_mismatch(const GaitScenario& base, const std::vector<std::string>& formulations,
                                       const std::vector<double>& errors, int threads, const FormulationRegistry& registry) {
  require_robot(base, "the height study");
  for (double e : errors)
    if (!(e > -0.5 && e < 0.5)) throw InvalidValueError("height error = " + format_double(e) + " must lie in (-0.5, 0.5)");
  const auto t0 = std::chrono::steady_clock::now();
  RobotHeightTable t;
  t.robot_height = walk_com_height(base);
  for (const std::string& f : formulations)
    for (double e : errors) {
      RobotHeightCell c;
      const Formulation& fm = registry.at(f, "formulation");
      c.formulation = f;
      c.label = fm.label;
      c.restricted = fm.restricted;
      c.height_error = e;
      c.model_height = t.robot_height * (1 + e);
      c.omega_error = std::sqrt(1 + e) - 1;
      t.cells.push_back(c);
    }
  const std::exception_ptr error = report_detail::parallel_for(
      t.cells.size(), report_detail::worker_threads(threads, t.cells.size()),
      [&](size_t i) {
        RobotHeightCell& c = t.cells[i];
        GaitScenario s = base;
        s.formulation = c.formulation;
        s.com_height = c.model_height;
        s.com_height_from_plan = false;
        s.robot->com_height = t.robot_height;
        c.walks = walk(s, registry, &c.failure, &c.fallen_at, nullptr);
        if (c.restricted) {
          s.tube_omega_error = std::abs(c.omega_error);
          c.bound_wbar = omega_uncertainty_bound(sample_plan(s.plan, s.delta, s.horizon, 0.0, s.zmp_box_y_weight), s.omega(), std::abs(c.omega_error)).wbar_exact;
          c.bound_walks = walk(s, registry, &c.bound_failure, nullptr, &c.bound_built);
        }
      },
      [](size_t) {});
  if (error) std::rethrow_exception(error);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

std::string RobotHeightTable::to_markdown() const {
  std::ostringstream os;
  os << "| formulation | e = h / h* - 1 | model h [m] | eps = omega* / omega - 1 | walks (error unknown) | with the §5 tube: w̄ [m/s²] | with the §5 tube |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const RobotHeightCell& c : cells) {
    os << "| " << c.label << " | " << fixed(c.height_error, 2) << " | " << fixed(c.model_height, 3) << " | " << fixed(c.omega_error, 4)
       << " | " << (c.walks ? "walks" : "no: " + c.failure) << " | ";
    if (!c.restricted) os << "- | - |\n";
    else os << fixed(c.bound_wbar, 3) << " | " << (!c.bound_built ? "restriction empty" : c.bound_walks ? "walks" : "no: " + c.bound_failure) << " |\n";
  }
  return os.str();
}

std::string RobotHeightTable::to_latex() const {
  std::ostringstream os;
  os << "\\begin{tabular}{lrrrll}\n\\toprule\nformulation & $e$ & $h$ [m] & $\\epsilon$ & error unknown & \\S5 tube \\\\\n\\midrule\n";
  for (const RobotHeightCell& c : cells) {
    os << report_detail::latex_text(c.label) << " & " << fixed(c.height_error, 2) << " & " << fixed(c.model_height, 3) << " & " << fixed(c.omega_error, 4) << " & "
       << (c.walks ? "walks" : c.fallen_at >= 0 ? "falls" : "unbalanced") << " & "
       << (!c.restricted ? "--" : !c.bound_built ? "empty" : c.bound_walks ? "walks" : "no") << " \\\\\n";
  }
  os << "\\bottomrule\n\\end{tabular}\n";
  return os.str();
}

CsvTable RobotHeightTable::to_csv() const {
  CsvTable t;
  t.header = {"cell", "height_error", "model_height", "omega_error", "walks", "fallen_at", "restricted", "bound_wbar", "bound_built", "bound_walks"};
  for (size_t i = 0; i < cells.size(); ++i) {
    const RobotHeightCell& c = cells[i];
    t.rows.push_back({double(i), c.height_error, c.model_height, c.omega_error, double(c.walks), double(c.fallen_at), double(c.restricted),
                      c.bound_wbar, double(c.bound_built), double(c.bound_walks)});
  }
  return t;
}

RobotFitStudy robot_fit_study(const GaitScenario& base, const std::string& fit_formulation, const std::vector<std::string>& formulations,
                              const std::vector<std::pair<std::string, PlanePlan>>& held_out, int threads,
                              const FormulationRegistry& registry) {
  require_robot(base, "the fit study");
  RobotFitStudy st;
  st.fit_plan = base.plan.name;
  st.fit_formulation = fit_formulation;
  st.robot_height = walk_com_height(base);
  st.robot_omega = std::sqrt(base.gravity / st.robot_height);
  GaitScenario s = base;
  s.formulation = fit_formulation;
  GaitExperiment g = build_gait_experiment(s, registry);
  const GaitRunResult run = g.run();
  if (!is_balanced(run.summary))
    throw InvalidValueError("robot_fit_study: the walk to fit does not balance: " + balance_failure(run.summary));
  st.residuals = lip_residuals(run, s.omega(), s.delta);
  // Through the log's text, as `tubempc fit` reads it.
  st.log = parse_gait_log(gait_log_of_run(run).to_csv());
  LipFitOptions fo;
  fo.gravity = base.gravity;
  st.fit = fit_lip(st.log, fo);
  if (st.fit.status != LipFitResult::Status::kConverged) {
    st.free_fit = st.fit;
    fo.known_omega = st.robot_omega;
    st.fit = fit_lip(st.log, fo);
  }
  if (st.fit.status == LipFitResult::Status::kConverged) add_log_deviation(st.log, base.horizon, &st.fit);
  st.fragment = st.fit.to_yaml("robot walk " + fit_formulation + " on " + st.fit_plan);
  if (st.fit.status != LipFitResult::Status::kConverged) return st;
  // The fitted tube: model h, omega error and W on xdot_c (continuous), as the fragment states.
  GaitScenario fitted = base;
  fitted.com_height = st.fit.com_height;
  fitted.com_height_from_plan = false;
  fitted.robot->com_height = st.robot_height;
  fitted.tube_omega_error = st.fit.omega_relative_error;
  fitted.D = Eigen::Vector3d(0, 1, 0);
  fitted.continuous_disturbance = true;
  for (int a = 0; a < 2; ++a) {
    fitted.axis[a] = GaitAxisDisturbance{-st.fit.w_max(a), st.fit.w_max(a), {}};
    fitted.tube_deviation[a] = std::make_pair(st.fit.deviation_lower(a), st.fit.deviation_upper(a));
  }
  const std::vector<bool> heights = st.fit.omega_given ? std::vector<bool>{false} : std::vector<bool>{true, false};
  for (const std::string& f : formulations) {
    for (bool fitted_height : heights)
      for (const auto& [name, plan] : held_out) st.walks.push_back(RobotFitWalk{name, f, fitted_height, false, false, ""});
  }
  const std::exception_ptr error = report_detail::parallel_for(
      st.walks.size(), report_detail::worker_threads(threads, st.walks.size()),
      [&](size_t i) {
        RobotFitWalk& w = st.walks[i];
        PlanePlan plan;
        for (const auto& [name, p] : held_out)
          if (name == w.plan) plan = p;
        GaitScenario on = scenario_on_plan(fitted, plan, w.plan);
        on.com_height = w.fitted_height ? st.fit.com_height : st.robot_height;
        on.com_height_from_plan = false;
        on.formulation = w.formulation;
        w.walks = walk(on, registry, &w.why, nullptr, &w.built);
      },
      [](size_t) {});
  if (error) std::rethrow_exception(error);
  return st;
}

std::string RobotFitStudy::to_markdown() const {
  // W~ exists only where the fit converged (LipFitResult::deviation_horizon > 0).
  auto deviation_row = [&] {
    std::ostringstream r;
    r << "| W̃ x / y [m/s²] (w − d̂, the observer's estimate held over " << fit.deviation_horizon << " samples; DESIGN §9) | ["
      << fixed(fit.deviation_lower(0), 3) << ", " << fixed(fit.deviation_upper(0), 3) << "] / [" << fixed(fit.deviation_lower(1), 3) << ", "
      << fixed(fit.deviation_upper(1), 3) << "] | w itself, same residuals: [" << fixed(fit.residual_w_lower(0), 3) << ", "
      << fixed(fit.residual_w_upper(0), 3) << "] / [" << fixed(fit.residual_w_lower(1), 3) << ", " << fixed(fit.residual_w_upper(1), 3)
      << "] |\n";
    return r.str();
  };
  std::ostringstream os;
  os << "Fitted: the " << fit_formulation << " walk of " << fit_plan << " (" << log.size() << " samples of the measured CoM, CoM velocity and ZMP).\n\n";
  if (free_fit) {
    os << "The free fit (omega fitted) is refused: " << free_fit->message << " (its omega " << fixed(free_fit->omega, 4) << " ["
       << fixed(free_fit->omega_lower, 4) << ", " << fixed(free_fit->omega_upper, 4) << "]). The table is the fit with omega held at the robot's "
       << "sqrt(g / h*) = " << fixed(robot_omega, 4) << " 1/s (`tubempc fit --omega`): only the ZMP offsets and the bounds are identified, "
       << "and the bounds cover the slow part of the residual (lag-1 correlation " << fixed(fit.residual_lag1, 3)
       << ") that the LIP does not explain.\n\n";
  }
  os << "| quantity | fit | the robot |\n|---|---|---|\n"
     << "| omega [1/s] | " << fixed(fit.omega, 4)
     << (fit.omega_given ? std::string(" (given)") : " [" + fixed(fit.omega_lower, 4) + ", " + fixed(fit.omega_upper, 4) + "]") << " | "
     << fixed(robot_omega, 4) << " (h* = " << fixed(robot_height, 3) << " m) |\n"
     << "| h [m] | " << fixed(fit.com_height, 4) << " | " << fixed(robot_height, 3) << " |\n"
     << "| ZMP offset x / y [m] | " << fixed(fit.zmp_offset(0), 4) << " / " << fixed(fit.zmp_offset(1), 4) << " | - |\n"
     << "| push bound w̄ x / y [m/s²] (max over " << fit.push_window << "-interval windows) | " << fixed(fit.w_max(0), 3) << " / "
     << fixed(fit.w_max(1), 3) << " | residual / δ: p99 " << fixed(residuals.stats[0].p99(1) / residuals.delta, 3) << " / "
     << fixed(residuals.stats[1].p99(1) / residuals.delta, 3) << ", max " << fixed(residuals.stats[0].max_abs(1) / residuals.delta, 3)
     << " / " << fixed(residuals.stats[1].max_abs(1) / residuals.delta, 3) << " |\n"
     << (fit.deviation_horizon > 0 ? deviation_row() : std::string("| W̃ x / y [m/s²] (w − d̂; DESIGN §9) | not computed (the status below) | - |\n"))
     << "| status | " << (fit.status == LipFitResult::Status::kConverged ? std::string(fit.omega_given ? "converged (omega given)" : "converged")
                                                                             : "not converged: " + fit.message) << " | |\n\n";
  if (!walks.empty()) {
    os << (fit.omega_given ? "The fitted tube on plans the fit did not see, with the model's h the robot's own (the fragment as written):\n\n"
                           : "The fitted tube on plans the fit did not see, with the model's h the fitted one (the fragment as written) and the robot's own:\n\n")
       << "| formulation | plan | model h [m] | tube | walks |\n|---|---|---|---|---|\n";
    for (const RobotFitWalk& w : walks)
      os << "| " << w.formulation << " | " << w.plan << " | " << fixed(w.fitted_height ? fit.com_height : robot_height, 3) << " | "
         << (w.built ? "built" : "restriction empty") << " | "
         << (w.walks ? std::string("walks") : "no: " + w.why) << " |\n";
  }
  return os.str();
}

}  // namespace tubempc
