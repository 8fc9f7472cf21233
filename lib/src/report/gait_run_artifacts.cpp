#include "tubempc/report/gait_run_artifacts.hpp"

#include <optional>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/fit/gait_log.hpp"
#include "tubempc/report/robot_studies.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/lip_residual.hpp"
#include "tubempc/report/report_builder.hpp"
#include "tubempc/report/robot_filmstrip.hpp"

namespace tubempc {

namespace {

// The robot's own files; returns the residual line of the console summary.
std::string write_robot_artifacts(OutputDirectory& out, const std::string& title, const GaitExperiment& g, const GaitRunResult& r) {
  // The disturbance the LIP sees on the robot (gait/lip_residual.hpp).
  const LipResiduals residuals = lip_residuals(r, g.model_omega, g.plan.dt);
  out.write("lip_residuals.csv", residuals.to_csv().to_string());
  out.write("lip_residuals.json", residuals.to_json());
  const LipResidualPhases by_phase = lip_residuals_by_phase(residuals, g.plane_plan);
  out.write("lip_residuals_by_phase.json", by_phase.to_json());
  std::ostringstream landings;
  landings << "contact,t,position_error,yaw_error\n";
  for (const FootLanding& l : g.landings)
    landings << l.contact << "," << format_double(l.t) << "," << format_double(l.position_error) << "," << format_double(l.yaw_error) << "\n";
  out.write("landings.csv", landings.str());
  out.write("joints.csv", g.joint_log.joints_csv().to_string());
  out.write("contact_forces.csv", g.joint_log.contact_forces_csv().to_string());
  // The measured CoM, CoM velocity and ZMP in the log format `tubempc fit` reads.
  out.write("robot_log.csv", gait_log_of_run(r).to_csv());
  if (!g.film.empty()) {
    ReportBuilder rb;
    rb.output = &out;
    std::optional<FilmstripPush> arrow;
    if (!g.walk.pushes.empty()) {
      const PelvisPush& p = g.walk.pushes.front();
      arrow = FilmstripPush{p.t_start, p.impulse.normalized()};
    }
    const std::string film_title = (title.empty() ? std::string("robot walk") : title) +
                                   (arrow ? ", pushed " + format_double(g.walk.pushes.front().impulse.norm()) + " N s" : std::string());
    write_robot_filmstrip(rb, "filmstrip", g.film, g.robot->sole_half_size(), film_title, arrow ? &*arrow : nullptr, &g.plane_plan);
  }
  std::ostringstream os;
  os << "robot: the LIP's one-step velocity residual, p99 / max: x " << format_double(residuals.stats[0].p99(1)) << " / "
     << format_double(residuals.stats[0].max_abs(1)) << ", y " << format_double(residuals.stats[1].p99(1)) << " / "
     << format_double(residuals.stats[1].max_abs(1)) << " m/s per sample (lip_residuals.{csv,json}); p99 in single / double support: x "
     << format_double(by_phase.stats[1][0].p99(1)) << " / " << format_double(by_phase.stats[0][0].p99(1)) << ", y "
     << format_double(by_phase.stats[1][1].p99(1)) << " / " << format_double(by_phase.stats[0][1].p99(1))
     << " (lip_residuals_by_phase.json)\n";
  return os.str();
}

}  // namespace

std::string write_gait_run_artifacts(OutputDirectory& out, const std::string& title, const GaitExperiment& g,
                                     const GaitRunResult& r) {
  out.write("trajectory.csv", r.to_csv().to_string());
  out.write("summary.json", run_summary_json(r.summary, g));
  std::string text = g.robot ? write_robot_artifacts(out, title, g, r) : std::string();
  const GaitSummary& m = r.summary;
  std::ostringstream os;
  os << "wrote " << (out.target() / "trajectory.csv").string() << " and " << (out.target() / "summary.json").string() << ": "
     << m.steps << " samples, " << m.polygon_violations << " outside the true polygon (min margin "
     << format_double(m.min_polygon_margin) << " m), max DCM error " << format_double(m.max_dcm_error) << " m, "
     << m.infeasible_steps[0] + m.infeasible_steps[1] << " infeasible QPs, "
     << (is_balanced(m) ? "balanced" : "NOT balanced: " + balance_failure(m))
     << (m.fallen_at >= 0 && !m.judged_by_fall ? " (fell at sample " + std::to_string(m.fallen_at) + ")" : std::string()) << "\n";
  return text + os.str();
}

}  // namespace tubempc
