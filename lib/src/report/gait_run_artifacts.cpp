#include "tubempc/report/gait_run_artifacts.hpp"

#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/gait/balance.hpp"

namespace tubempc {

std::string write_gait_run_artifacts(OutputDirectory& out, const std::string& title, const GaitExperiment& g,
                                     const GaitRunResult& r) {
  out.write("trajectory.csv", r.to_csv().to_string());
  out.write("summary.json", run_summary_json(r.summary, g));
  std::string text = g.last_run ? g.last_run->write_artifacts(out, title, r) : std::string();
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
