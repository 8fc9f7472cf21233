// `tubempc reproduce`: every registered formulation on the paper's scenarios.
#include "reproduce_parts.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/embedded_scenarios.hpp"
#include "tubempc/exact/certificates.hpp"
#include "tubempc/formulations/is_mpc_certificate.hpp"
#include "tubempc/experiment/amplitude_search.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/process.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/sets/reachable_sets.hpp"
#include "tubempc/sim/closed_loop.hpp"

namespace tubempc::reproduce_detail {

// Every registered formulation on the paper's two gait scenarios (the compare table).
void formulations(ReportBuilder& rb) {
  const FormulationRegistry& registry = rb.formulations ? *rb.formulations : default_formulations();
  CompareOptions o;
  o.feasible_grid = 11;
  std::vector<ComparisonReport> reports;
  for (const char* text : {embedded::kSection3Scenario, embedded::kSection4Scenario}) {
    ComparisonReport r = compare_formulations(parse_gait_scenario(text), o, registry);
    reports.push_back(std::move(r));
  }
  reports[0].plan += " (Section 3 scenario)";
  reports[1].plan += " (Section 4 scenario)";
  rb.markdown += "## Every registered formulation on the paper's scenarios\n\n"
                 "The formulation registry (`tubempc --help` lists it) run on the Section 3 scenario (eq. 19 push 0.12) "
                 "and the Section 4 scenario (eq. 18 push 0.133), each with its own disturbance. Columns as in `tubempc "
                 "compare`; the feasible area here on an 11 x 11 grid. A restricted formulation's mean width against the "
                 "box's shows its conservatism (the shrinking box does not depend on the disturbance).\n\n";
  rb.markdown += comparison_markdown(reports, "") + "\n";
  // formulation: the row's position in the registry (the table's order).
  rb.write("formulations.csv", comparison_csv(reports).to_string());
}

}  // namespace tubempc::reproduce_detail
