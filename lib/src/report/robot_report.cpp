#include "tubempc/report/robot_report.hpp"

#include <chrono>
#include <algorithm>
#include <map>
#include <filesystem>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/plant_identity.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/push_timing.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/io/report_builder.hpp"
#include "tubempc/plant/robot_plant.hpp"
#include "tubempc/robot/robot_filmstrip.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/report/robot_pushes.hpp"
#include "tubempc/report/robot_studies.hpp"
#include "tubempc/robot/robot_description.hpp"
#include "text_format.hpp"


namespace tubempc {

std::string restriction_binding_summary(const RobotPushTable& t, const Eigen::Vector3d& D) {
  struct Cells {
    int robot = 0, robot_binding = 0, lip = 0, lip_binding = 0;
    int examined = 0, zero = 0;  // cells whose binding was computed; of them, with no restricted row
  };
  std::map<std::string, Cells> by;  // per label
  for (const RobotPushCell& c : t.cells) {
    if (!c.restricted) continue;
    Cells& n = by[c.label];
    ++n.robot;
    n.robot_binding += c.binding.binding > 0;
    if (c.lip_margin >= 0) {
      ++n.lip;
      n.lip_binding += c.lip_binding.binding > 0;
    }
    if (c.binding.samples > 0 && c.binding.not_comparable.empty()) {
      ++n.examined;
      n.zero += c.binding.restricted_rows == 0;
    }
  }
  std::ostringstream md;
  md << "**Does the restriction act?** In the run at each margin, the samples where a restricted row of the QP is active and"
        " the nominal counterpart's plan, from the same state, crosses the restricted bound (the last two columns;"
        " experiment/restriction_binding.hpp). Cells where it binds at least once:";
  for (const auto& [label, n] : by)
    md << " " << label << ": " << n.robot_binding << " of " << n.robot << " on the robot, " << n.lip_binding << " of " << n.lip
       << " on the LIP;";
  md << " in a cell where it never binds, the run at the margin is its nominal counterpart's run, sample for sample:"
        " that cell cannot tell the tube from no tube.";
  std::vector<std::string> zero;
  for (const auto& [label, n] : by)
    if (n.examined > 0 && n.zero == n.examined) zero.push_back(label);
  if (!zero.empty()) {
    const bool one = zero.size() == 1;
    md << (one ? " The restriction of " : " The restrictions of ");
    for (size_t k = 0; k < zero.size(); ++k) md << (k == 0 ? "" : k + 1 == zero.size() ? " and " : ", ") << zero[k];
    md << (one ? " is zero on this scenario: in every cell where it was examined, no row of its QP differs from its nominal"
                 " counterpart's, so no push can tell it from no tube."
               : " are zero on this scenario: in every cell where they were examined, no row of their QPs differs from their"
                 " nominal counterparts', so no push can tell them from no tube.");
    if (D(2) == 0.0)
      md << " An IS-MPC restriction after n samples is the ZMP row of the sum of A^i D W, n |D_z| w (the ZMP row of the"
            " LIP's A is [0 0 1]: DESIGN §4), and this scenario's D has no ZMP component (D = ["
         << report_detail::significant(D(0), 4) << ", " << report_detail::significant(D(1), 4) << ", 0]). For it to act, W must enter the ZMP, as in the paper's Section 4.2"
            " (eq. 18, D = [0, 1, 1]: datasets/scenarios/jvrc1_section4.yaml, docs/ROBOT.md \"The paper's Section 4 tube on"
            " the robot\").";
  }
  md << "\n\n";
  return md.str();
}

RobotReportOptions RobotReportOptions::Quick() {
  RobotReportOptions o;
  o.push_plans = {};
  o.held_out_plans = {"forward_25cm_steps"};
  o.height_errors = {-0.2, 0.0, 0.2};
  o.formulations = {"lqr-tube", "restricted-tracking-is-mpc"};
  o.directions = {"forward"};
  o.phases = {"mid-single-support"};
  o.relative_precision = 0.2;
  return o;
}

namespace {

// One sentence per compensated restricted formulation of the push table: built in how many
// cells, and its margins against its nominal counterpart and against the uncompensated one.
std::string robot_compensation_summary(const RobotPushTable& t, const FormulationRegistry& registry) {
  std::ostringstream os;
  const double tie = t.options.relative_precision * 2.5;
  auto same_column = [](const RobotPushCell& a, const RobotPushCell& b) {
    return a.plan == b.plan && a.direction == b.direction && a.phase == b.phase;
  };
  std::vector<std::string> seen;
  for (const RobotPushCell& c : t.cells) {
    const Formulation* f = registry.find(c.formulation);
    if (!f || !f->compensated || !f->restricted || std::find(seen.begin(), seen.end(), f->key) != seen.end()) continue;
    seen.push_back(f->key);
    int cells = 0, built = 0;
    int vs[2][3] = {{0, 0, 0}, {0, 0, 0}};  // [nominal, uncompensated][larger, smaller, tied]
    int compared[2] = {0, 0};
    for (const RobotPushCell& a : t.cells) {
      if (a.formulation != f->key) continue;
      ++cells;
      built += a.unpushed_failure.rfind("restriction empty", 0) != 0;
      const std::string other[2] = {f->nominal, f->uncompensated};
      for (int o = 0; o < 2; ++o) {
        for (const RobotPushCell& b : t.cells) {
          if (b.formulation != other[o] || !same_column(a, b)) continue;
          ++compared[o];
          const double m = std::max(a.margin, b.margin);
          if (std::abs(a.margin - b.margin) <= tie * m) ++vs[o][2];
          else ++vs[o][a.margin > b.margin ? 0 : 1];
        }
      }
    }
    os << "**Does a tube on the observed deviation help (" << f->label << ")?** Its restriction is non-empty in " << built << " of " << cells
       << " cells. Against its nominal counterpart (" << registry.at(f->nominal).label << ") it survives a larger push in " << vs[0][0]
       << " of " << compared[0] << " cells, a smaller one in " << vs[0][1] << ", the same within the search's precision in " << vs[0][2]
       << "; against the same controller without the observer (" << registry.at(f->uncompensated).label << ") larger in " << vs[1][0]
       << " of " << compared[1] << ", smaller in " << vs[1][1] << ", the same in " << vs[1][2] << ".\n\n";
  }
  return os.str();
}

// A number for the report's prose: 4 significant digits.
std::string num(double v) { return report_detail::significant(v, 4); }

std::vector<std::pair<std::string, PlanePlan>> load_plans(const std::filesystem::path& dir, const std::vector<std::string>& names) {
  std::vector<std::pair<std::string, PlanePlan>> out;
  for (const std::string& n : names) {
    PlanePlan p = load_plan(dir / (n + ".yaml"));
    p.name = n;
    out.push_back({n, p});
  }
  return out;
}

// Pairs of walking formulations ordered the same way by the robot's and the LIP's margins, per
// (plan, direction, phase); ties on either side are not counted.
struct Ranking {
  int concordant = 0, discordant = 0, tied = 0;
};

Ranking ranking(const RobotPushTable& t) {
  Ranking r;
  for (size_t i = 0; i < t.cells.size(); ++i)
    for (size_t j = i + 1; j < t.cells.size(); ++j) {
      const RobotPushCell &a = t.cells[i], &b = t.cells[j];
      if (a.plan != b.plan || a.direction != b.direction || a.phase != b.phase || a.formulation == b.formulation) continue;
      const double dr = a.margin - b.margin, dl = a.lip_margin - b.lip_margin;
      if (std::abs(dr) <= t.options.relative_precision * std::max(a.margin, b.margin) ||
          std::abs(dl) <= t.options.relative_precision * std::max(a.lip_margin, b.lip_margin)) {
        ++r.tied;
      } else if ((dr > 0) == (dl > 0)) {
        ++r.concordant;
      } else {
        ++r.discordant;
      }
    }
  return r;
}

// What a pushed walk did, short enough for a title: the verdict (balance.hpp: on the robot,
// survived, or fell with its time and cause) and the largest DCM error beside it. A failure's
// parenthesised detail (MuJoCo's own words on a divergence) stays in the table, not the title.
std::string push_outcome(const GaitSummary& m) {
  if (!is_balanced(m)) {
    std::string failure = balance_failure(m);
    const size_t detail = failure.find(" (");
    if (detail != std::string::npos) failure.resize(detail);
    return failure;
  }
  const int worse = m.max_dcm_error_axis[1] > m.max_dcm_error_axis[0] ? 1 : 0;
  return std::string(m.judged_by_fall ? "survived" : "balanced") + ", " + (worse == 1 ? "lateral" : "forward") + " DCM error " +
         report_detail::significant(m.max_dcm_error_axis[worse], 2) + " m";
}

// A walk with a push of `impulse` on the first push cell's setting, filmed.
void film_push(ReportBuilder& rb, const GaitScenario& s, const RobotPushCell& c, double impulse, double step, double duration,
               const std::string& name) {
  GaitScenario p = s;
  p.robot->push = RobotPushSpec{c.direction, c.phase, int(step), duration, impulse};
  GaitExperiment g = build_gait_experiment(p);
  g.plant_as<RobotPlantModel>()->walk.film_period = 0.25;
  const GaitRunResult r = g.run();
  std::ostringstream title;
  title << c.label << ", " << c.plan << ": " << num(impulse) << " N s " << c.direction << " at " << num(c.push_time)
        << " s (" << push_outcome(r.summary) << ")";
  const FilmstripPush arrow{c.push_time, robot_push_unit(c.direction)};
  write_robot_filmstrip(rb, name, g.run_as<RobotPlantRun>()->film, Eigen::Vector2d(g.plane_plan.sole.half_length, g.plane_plan.sole.half_width), title.str(),
                        &arrow, &g.plane_plan);
}

}  // namespace

RobotReportTimes write_robot_report(const GaitScenario& scenario, const std::filesystem::path& out_dir, const RobotReportOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  RobotReportTimes times;
  if (!scenario.robot) throw ScenarioError("plant.kind: robot-report needs a scenario on the robot (plant.kind: mujoco)");
  OutputDirectory out(out_dir, "-o");
  ReportBuilder rb;
  rb.output = &out;
  rb.figures = o.figures;
  std::vector<std::string> formulations = o.formulations;
  if (formulations.empty())
    for (const Formulation& f : default_formulations().all()) formulations.push_back(f.key);
  std::vector<std::pair<std::string, PlanePlan>> push_plans{{scenario.plan.name, scenario.plan}};
  for (auto& p : load_plans(o.plans_dir, o.push_plans)) push_plans.push_back(p);
  const auto held_out = load_plans(o.plans_dir, o.held_out_plans);
  const double h = walk_com_height(scenario);
  const RobotDescription robot = scenario_robot(scenario);
  const std::string robot_folder = std::filesystem::path(robot.file).parent_path().filename().string();
  std::ostringstream md;
  md << "# The tubes on a multibody humanoid\n\n"
     << "Generated by `tubempc robot-report` from the scenario `" << scenario.name << "` (docs/ROBOT.md has the design).\n\n"
     << "**Setup.** " << robot.name << " in MuJoCo (robots/" << robot_folder << "/robot.yaml, " << num(1000 * scenario.delta / robot.steps_per_sample)
     << " ms step) walks the plans with its CoM at h* = " << num(h)
     << " m. The whole-body controller is the same for every formulation: damped least-squares IK (CoM, both feet, pelvis, posture)"
        " on a stiff joint servo. ";
  const RobotPlantSpec& plant = *scenario.robot;
  const double kappa = plant.command_correction;
  if (plant.zmp_admittance_gain > 0) {
    md << "Its stabiliser (plant.stabiliser) is a ZMP admittance of the CoM target, per axis at the model's step:"
          " dc'' = K (p_measured - p_commanded) - 2 w dc' - w^2 dc, the target c_commanded + dc, with K = "
       << num(plant.zmp_admittance_gain) << " 1/s^2 and w = " << num(plant.zmp_admittance_bandwidth) << " rad/s. ";
    if (kappa >= 1)
      md << "The MPC steps on the measured CoM and CoM velocity every sample (kappa = 1), its ZMP the commanded one.";
    else
      md << "The MPC steps on a state estimate: the commanded LIP, corrected towards the measured CoM and CoM velocity by kappa = "
         << num(kappa) << " per sample (a time constant of " << num(-scenario.delta / std::log1p(-kappa)) << " s), its ZMP the commanded one.";
  } else {
    md << "No stabiliser beyond the MPC's own feedback. The MPC steps on a state estimate: the commanded LIP,"
          " corrected towards the measured CoM and CoM velocity by kappa = "
       << num(kappa) << " per sample.";
  }
  md << infeasible_rule_sentence(scenario);
  if (plant.start_stand > 0)
    md << " Every plan's initial double support is lengthened to at least " << num(plant.start_stand) << " s (plant.start_stand), so the walk starts from rest.";
  if (plant.landing_from_stance)
    md << " Each swing's goal is corrected by the stance foot's measured position error (plant.landing_from_stance), so that a"
          " stance foot's creep does not carry into the next landing.";
  md << " **Balance** on the robot is what the robot did (gait/balance.hpp): no fall (the pelvis above "
     << num(robot.fall_pelvis_height) << " m and no body but the feet on the floor) through the plan and a stand of "
     << num(kStandAfterLastStep) << " s after its last step, ending with the CoM at rest (below " << num(kRestSpeed)
     << " m/s) above its feet. A push margin is the largest impulse survived. The DCM error, the infeasible QPs and the ZMP margin"
        " are reported beside the verdict, not folded into it; the LIP counterpart keeps the LIP's DCM clause. The tube of every"
        " restricted formulation is the scenario's W; the robot ignores the scenario's injected disturbance (its disturbance is its own, plus the push).\n\n";
  // 1. Push margins.
  RobotPushOptions po;
  po.relative_precision = o.relative_precision;
  po.threads = o.threads;
  po.progress = o.progress;
  const RobotPushTable pushes = robot_push_margins(scenario, formulations, push_plans, o.directions, o.phases, po);
  times.push_cells = int(pushes.cells.size());
  times.push_seconds = pushes.seconds;
  times.threads = pushes.threads;
  const std::string pushes_md = pushes.to_markdown();
  rb.write("pushes.md", pushes_md);
  rb.write("pushes.tex", pushes.to_latex());
  rb.write("pushes.csv", "# cells in the order of pushes.md\n" + pushes.to_csv().to_string());
  rb.write("pushes.json", pushes.to_json());
  const Ranking rk = ranking(pushes);
  md << "## 1. Push recovery\n\n"
     << "A force on the pelvis for " << num(po.duration) << " s, from the middle of single support " << po.step
     << " (mid-single-support) or from the start of the double support after it (start-double-support); the largest impulse survived,"
        " found by the amplitude search of `margins` (doubling from " << num(po.start) << " N s, bisection to "
     << num(100 * po.relative_precision) << " %, " << po.grid_points
     << " grid points re-checked below). The LIP column: the same controllers on the exact LIP with the equivalent pulse"
        " w = I / (m T) on the CoM acceleration for the same samples (m = "
     << num(pushes.robot_mass) << " kg).\n\n"
     << pushes_md << "\n"
     << "**Does the LIP's ranking hold on the robot?** Over the pairs of formulations in the same column (plan, push, phase): "
     << rk.concordant << " pairs ordered the same way, " << rk.discordant << " the other way, " << rk.tied
     << " tied within the search's precision on either plant.\n\n";
  md << restriction_binding_summary(pushes, scenario.D);
  // The compensated formulations (DESIGN §9) beside their nominal counterpart and beside the same
  // controller without the observer, column by column (plan, push, phase).
  md << robot_compensation_summary(pushes, default_formulations());
  // Filmstrips of the first cell that has a margin and a failure.
  for (const RobotPushCell& c : pushes.cells) {
    if (!c.walks_unpushed || c.margin <= 0 || c.failing_impulse <= 0) continue;
    GaitScenario on = scenario;
    for (const auto& [name, plan] : push_plans)
      if (name == c.plan) on = scenario_on_plan(scenario, plan, name);
    on.formulation = c.formulation;
    film_push(rb, on, c, c.margin, po.step, po.duration, "push_recovered");
    film_push(rb, on, c, c.failing_impulse, po.step, po.duration, "push_failed");
    md << "Filmstrips (" << c.label << ", " << c.plan << ", " << c.direction << " at " << num(c.push_time)
       << " s): the largest push survived, " << num(c.margin) << " N s, and the smallest seen to fail, "
       << num(c.failing_impulse)
       << " N s. Top view: the soles (solid: loaded), the CoM's ground projection and the measured ZMP, which stays in the loaded soles.\n\n"
       << "![recovered](push_recovered_side.svg)\n![recovered, top](push_recovered_top.svg)\n"
       << "![failed](push_failed_side.svg)\n![failed, top](push_failed_top.svg)\n\n";
    break;
  }
  // 2. CoM-height mismatch.
  const RobotHeightTable heights = robot_height_mismatch(scenario, formulations, o.height_errors, o.threads);
  const std::string heights_md = heights.to_markdown();
  rb.write("height.md", heights_md);
  rb.write("height.tex", heights.to_latex());
  rb.write("height.csv", "# cells in the order of height.md\n" + heights.to_csv().to_string());
  md << "## 2. CoM-height mismatch\n\n"
     << "The robot walks at h* = " << num(h) << " m; the MPC's model at h = h* (1 + e). Each formulation walks with the error"
        " unknown; a restricted one also with its tube built from the DESIGN §5 bound for |eps| (tube.omega_error).\n\n"
     << heights_md << "\n";
  // 3. Log -> fit -> tube.
  const RobotFitStudy fit = robot_fit_study(scenario, "lqr-tube", formulations, held_out, o.threads);
  rb.write("robot_log.csv", fit.log.to_csv());
  rb.write("fit_bounds.yaml", fit.fragment);
  const std::string fit_md = fit.to_markdown();
  rb.write("fit.md", fit_md);
  md << "## 3. From the robot's log to a tube\n\n" << fit_md << "\n"
     << "robot_log.csv is the log (the format of `tubempc simulate-log`); `tubempc fit robot_log.csv"
     << (fit.fit.omega_given ? " --omega " + format_double(fit.fit.omega) : std::string())
     << (fit.fit.deviation_horizon > 0 ? " --deviation " + std::to_string(fit.fit.deviation_horizon) : std::string()) << " -o fit_bounds.yaml` writes the"
        " fragment above.\n";
  rb.write("report.md", md.str());
  out.commit();
  times.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return times;
}

}  // namespace tubempc
