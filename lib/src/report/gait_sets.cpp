#include "tubempc/report/gait_sets.hpp"

#include <optional>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

std::string gait_sets_report(const GaitScenario& s, long sample, const FormulationRegistry& registry) {
  const SampledPlan sp = sample_plan(s.plan, s.delta, s.horizon, 0.0, s.zmp_box_y_weight);
  if (sample >= sp.samples) {
    throw InvalidValueError("--sample " + std::to_string(sample) + ": the plan has samples 0.." + std::to_string(sp.samples - 1));
  }
  std::optional<GaitExperiment> g;
  std::string empty;
  try {
    g.emplace(build_gait_experiment(s, registry));
  } catch (const DegenerateSetError& e) {
    empty = e.what();
    GaitScenario n = s;
    n.formulation = registry.nominal_of(s.formulation);
    if (n.formulation == s.formulation) throw;  // no nominal counterpart to show
    g.emplace(build_gait_experiment(n, registry));  // the bounds before the restriction
  }
  std::ostringstream os;
  os << horizon_bounds_table(*g->x, *g->y, int(sample), s.delta).to_string();
  os << "# plan " << s.plan_source << ": " << s.plan.num_steps() << " steps, " << sp.samples << " samples of "
     << format_double(s.delta) << " s, horizon " << s.horizon << "; omega = " << format_double(s.omega()) << "; formulation "
     << s.formulation << " (" << registry.at(s.formulation).label << ")\n";
  for (int a = 0; a < 2; ++a) {
    os << "# " << (a == 0 ? "x" : "y") << ": W = [" << format_double(g->tube_disturbance[a].lower) << ", "
       << format_double(g->tube_disturbance[a].upper) << "], ";
    if (g->formulation->compensated && g->formulation->restricted)
      os << "the tube's W~ (the deviation w - d^, DESIGN §9) = [" << format_double(g->tube_deviation[a].lower) << ", "
         << format_double(g->tube_deviation[a].upper) << "], ";
    os << g->axis(a).describe_restriction(int(sample));
    if (g->formulation->exact_check && empty.empty())
      os << "\n#   " << g->formulation->exact_check(g->axis(a), g->tube_disturbance[a]);
    os << "\n";
  }
  if (g->omega_bound) {
    const OmegaUncertaintyBound& b = *g->omega_bound;
    os << "# omega error " << format_double(b.relative_error) << ": max |x_c - x_z| = " << format_double(b.max_com_zmp_distance)
       << " m, wbar = " << format_double(b.wbar_exact) << " (first order " << format_double(b.wbar_first_order)
       << "), h*/h - 1 = " << format_double(b.height_relative_exact[0]) << " / " << format_double(b.height_relative_exact[1])
       << " (first order +-" << format_double(b.height_relative_first_order) << ")\n";
  }
  if (!empty.empty()) os << "# restriction empty: " << empty << " (the columns restricted_* are the unrestricted ones)\n";
  return os.str();
}

}  // namespace tubempc
