// Shared pieces of the reproduction sections (reproduce_parts.hpp).
#include "reproduce_parts.hpp"

#include <algorithm>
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
#include "tubempc/gait/support_polygon.hpp"
#include "tubempc/report/claim_map.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/process.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/sets/reachable_sets.hpp"
#include "tubempc/sim/closed_loop.hpp"

namespace tubempc::reproduce_detail {

std::string fmt(double v, int prec) {
  std::ostringstream os;
  os.precision(prec);
  os << v;
  return os.str();
}

std::string matrix_text(const Eigen::MatrixXd& m) {
  std::ostringstream os;
  os << "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) os << (j ? " " : "") << fmt(m(i, j));
    if (i + 1 < m.rows()) os << "; ";
  }
  os << "]";
  return os.str();
}

// The scenario with its formulation's nominal counterpart (the registry's `nominal`).
GaitScenario nominal_of(const GaitScenario& s) {
  GaitScenario t = s;
  t.formulation = default_formulations().nominal_of(s.formulation);
  return t;
}

// Section 3: the LQR tube gait. One run (its balance: is_balanced, DESIGN §7).
GaitSummary gait_run(const GaitScenario& s, bool restriction, double wbar, double omega_scale) {
  GaitScenario t = restriction ? s : nominal_of(s);
  for (auto& a : t.axis) {
    a.lower = -wbar;
    a.upper = wbar;
  }
  t.plant_omega_scale = omega_scale;
  GaitExperiment g = build_gait_experiment(t);
  return g.run().summary;
}

// The largest wbar in (0, hi] for which `ok` holds: the one amplitude search of margins
// (experiment/amplitude_search.hpp: doubling from 0.02, bisection to a relative 2.5e-4, then a
// grid of 10 below). Returns the amplitude and the first grid point that fails (or -1).
std::pair<double, double> largest_passing(const std::function<bool(double)>& ok, double hi) {
  AmplitudeSearchOptions o;
  o.start = 0.02;
  o.cap = hi;
  o.relative_precision = 2.5e-4;
  o.grid_points = 10;
  const AmplitudeSearchResult r = largest_passing_amplitude(ok, o);
  return {r.amplitude, r.grid_failure};
}

std::string gait_plots(const std::string& title, const std::string& a, const std::string& b, const std::string& la,
                       const std::string& lb, double t_end, const double* tightening) {
  // Two panels, x and y: the ZMP box as a band, CoM and ZMP of both runs.
  std::ostringstream gp;
  gp << "set multiplot layout 2,1 title '" << title << "' noenhanced\nset xlabel 't [s]'\nset key outside right top\n"
     << "set xrange [0:" << format_double(t_end) << "]\n";
  for (int axis = 0; axis < 2; ++axis) {
    const int com = axis ? 5 : 2, zmp = axis ? 7 : 4, lo = axis ? 14 : 12, hi = axis ? 15 : 13;
    const char* n = axis ? "y" : "x";
    gp << "set ylabel '" << n << " [m]'\n"
       << "plot '" << a << "' skip 1 using 1:" << lo << ":" << hi << " with filledcurves lc rgb '#d8e8d8' title 'ZMP box (" << n
       << ")', \\\n     '' skip 1 using 1:" << com << " with lines lw 2 lc rgb '#1f77b4' title 'CoM " << la
       << "', \\\n     '' skip 1 using 1:" << zmp << " with lines lw 1.5 lc rgb '#2ca02c' title 'ZMP " << la
       << "', \\\n     '" << b << "' skip 1 using 1:" << com << " with lines lw 2 dt 2 lc rgb '#d62728' title 'CoM " << lb
       << "', \\\n     '' skip 1 using 1:" << zmp << " with lines lw 1.5 dt 2 lc rgb '#ff7f0e' title 'ZMP " << lb << "'";
    if (tightening && tightening[axis] > 0) {
      const std::string t = format_double(tightening[axis]);
      gp << ", \\\n     '" << a << "' skip 1 using 1:($" << lo << " + " << t << ") with lines lw 1 dt 3 lc rgb '#555555' title 'box tightened by "
         << fmt(tightening[axis], 3) << " m', \\\n     '' skip 1 using 1:($" << hi << " - " << t << ") with lines lw 1 dt 3 lc rgb '#555555' notitle";
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

std::string summary_row(const std::string& label, const GaitSummary& m) {
  return "| " + label + " | " + std::to_string(m.steps) + " | " + std::to_string(m.polygon_violations) + " | " +
         fmt(m.min_polygon_margin, 4) + " | " + fmt(m.max_dcm_error, 4) + " | " +
         std::to_string(m.infeasible_steps[0] + m.infeasible_steps[1]) + " | " + (is_balanced(m) ? "yes" : "**no**") + " | " +
         fmt(m.solve_median_us, 3) + " |\n";
}

void claim_map_section(ReportBuilder& rb, const GaitScenario& s, const std::string& name, const std::string& claim,
                       const std::string& direction, const std::string& generator, const ClaimParameter& parameter) {
  const FormulationRegistry& registry = rb.formulations ? *rb.formulations : default_formulations();
  // The amplitudes from a quarter of the paper's to 16 times it.
  const bool omega = direction == "omega+" || direction == "omega-";
  const std::vector<double> wbar = omega ? std::vector<double>{0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4}
                                         : std::vector<double>{0.03, 0.06, 0.12, 0.25, 0.5, 1.0, 2.0};
  const ClaimMap map = claim_map(s, direction, generator, wbar, parameter, 0, registry);
  // The claim-map counts: per pair, the cells of each class.
  for (const auto& [restricted, nominal] : map.pairs) {
    for (const auto& [c, label] : {std::pair<ClaimClass, const char*>{ClaimClass::kBoth, "both"}, {ClaimClass::kRestrictedOnly, "restricted_only"},
                                   {ClaimClass::kNominalOnly, "nominal_only"}, {ClaimClass::kNeither, "neither"}}) {
      int count = 0;
      for (const ClaimCell& cell : map.cells) count += cell.restricted == restricted && cell.cls == c;
      rb.number(name + "." + restricted + "." + label, count);
    }
  }
  rb.write(name + ".csv", "# restricted, nominal: registry codes (" + registry.keys() + " = 0, 1, ...); class: 0 both hold, "
                          "1 only the restricted, 2 only the nominal, 3 neither; margins in m (-1: not built)\n" +
                              map.to_csv(registry).to_string());
  // Two panels a row, 300 px a row.
  const double rows = double((map.pairs.size() + 1) / 2);
  rb.plot(name, map.gnuplot(name + ".csv", claim + " (" + direction + ", " + generator + ")", registry), std::max(1.0, 0.6 * rows));
  rb.markdown += "**Claim map: " + claim + "** under " + (omega ? "the omega error " + direction + " (the amplitude is e: omega* = omega (1 " + (direction == "omega+" ? "+" : "-") + " e), the tube from the §5 bound for e)" : "the " + direction + " push (" + generator + ")") + ", on this scenario's plan and"
                 " weights, every restricted formulation of the registry against its nominal counterpart, over the amplitude"
                 " and the " + parameter.label() + " (`" + name + ".csv` has each cell's class, and the deciding quantity: the nominal"
                 " run's minimum polygon margin beside the restricted one's).\n\n" + map.summary(registry) + "\n![" + claim + "](" +
                 name + ".svg)\n\n";
}

std::string soles_csv(const PlanePlan& plan) {
  std::ostringstream soles;
  soles << "x,y\n";
  for (const Contact& c : plan.contacts) {
    const ConvexPolygon p = sole_polygon(c, plan.sole);
    for (size_t i = 0; i <= p.vertices.size(); ++i) {
      const Eigen::Vector2d& v = p.vertices[i % p.vertices.size()];
      soles << format_double(v(0)) << "," << format_double(v(1)) << "\n";
    }
    soles << "\n";
  }
  return soles.str();
}

}  // namespace tubempc::reproduce_detail
