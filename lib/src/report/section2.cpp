// `tubempc reproduce`, paper Section 2.3: restricted constraints on the LTI example.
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
#include "tubempc/report/claim_map.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/process.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/sets/reachable_sets.hpp"
#include "tubempc/sim/closed_loop.hpp"

namespace tubempc::reproduce_detail {

namespace {

// Where Section 2.3's claim holds ("the restricted MPC keeps the original constraints under every
// admissible disturbance, where the nominal one violates them"): over W scaled by f (the paper's
// |w| <= 0.2 at f = 1) and the horizon N, 200 steps from x0 under the constant upper vertex and
// under the adversary; a controller holds when it has no output or input violation and no
// infeasible QP (an empty restriction: it does not exist, it does not hold).
void section2_claim_map(ReportBuilder& rb, const Scenario& base) {
  const std::vector<double> scale{0.25, 0.5, 1.0, 1.5, 2.0, 3.0};
  const std::vector<int> horizon{5, 10, 20, 40};
  const std::pair<DisturbanceKind, const char*> kinds[2] = {{DisturbanceKind::kConstantVertex, "constant+"},
                                                            {DisturbanceKind::kAdversarial, "adversarial"}};
  CsvTable t;
  t.header = {"generator", "scale", "horizon", "restricted_built", "restricted_holds", "nominal_holds", "class",
              "nominal_output_violations", "restricted_output_violations", "scale_index", "horizon_index"};
  std::string& md = rb.markdown;
  md += "### Where the claim of Section 2.3 holds\n\n"
        "**Claim map:** the restricted MPC keeps Y and U (no violation, no infeasible QP, 200 steps from x0) where the "
        "nominal one does not, over W scaled by f (f = 1: the paper's |w| <= 0.2) and the horizon N, under the constant "
        "upper vertex and under the adversary (`section2_claim_map.csv`; class 0 both hold, 1 only the restricted, 2 only "
        "the nominal, 3 neither).\n\n";
  for (int g = 0; g < 2; ++g) {
    int count[4] = {0, 0, 0, 0}, empty = 0;
    double flo = INFINITY, fhi = -INFINITY;
    for (size_t j = 0; j < horizon.size(); ++j)
      for (size_t i = 0; i < scale.size(); ++i) {
        Scenario sc = base;
        sc.disturbance = Box(base.disturbance.lower() * scale[i], base.disturbance.upper() * scale[i]);
        sc.mpc.horizon = horizon[j];
        bool holds[2] = {false, false}, built = true;
        int out[2] = {0, 0};
        for (int restricted = 0; restricted < 2; ++restricted) {
          try {
            RestrictedConstraintMpc mpc = scenario_mpc(sc, restricted == 1);
            DisturbanceGenerator gen(sc.disturbance, {kinds[g].first, 1, 3});
            const ClosedLoopSummary sm = simulate_closed_loop(mpc, sc.x0, 200, gen).summary;
            out[restricted] = sm.output_violations;
            holds[restricted] = sm.output_violations == 0 && sm.input_violations == 0 && sm.infeasible_steps == 0;
          } catch (const DegenerateSetError&) {
            if (restricted == 1) built = false;
          }
        }
        const int cls = holds[1] ? (holds[0] ? 0 : 1) : (holds[0] ? 2 : 3);
        ++count[cls];
        if (!built) ++empty;
        if (cls == 1) flo = std::min(flo, scale[i]), fhi = std::max(fhi, scale[i]);
        t.rows.push_back({double(g), scale[i], double(horizon[j]), double(built), double(holds[1]), double(holds[0]), double(cls),
                          double(out[0]), double(out[1]), double(i), double(j)});
      }
    md += std::string("- **restricted vs nominal MPC** (") + kinds[g].second + "): ";
    if (count[1] == 0)
      md += "the claim holds in no cell of " + std::to_string(scale.size() * horizon.size()) + " (both hold in " +
            std::to_string(count[0]) + ", only the nominal in " + std::to_string(count[2]) + ", neither in " +
            std::to_string(count[3]) + "; the restriction is empty in " + std::to_string(empty) + ").\n";
    else
      md += "the claim holds in " + std::to_string(count[1]) + " of " + std::to_string(scale.size() * horizon.size()) +
            " cells, for f " + fmt(flo, 3) + "–" + fmt(fhi, 3) + "; both hold in " + std::to_string(count[0]) +
            ", only the nominal in " + std::to_string(count[2]) + ", neither in " + std::to_string(count[3]) +
            " (the restriction empty in " + std::to_string(empty) + ").\n";
  }
  rb.write("section2_claim_map.csv", t.to_string());
  std::ostringstream gp;
  gp << "set multiplot layout 1,2 title \"Section 2.3: the restricted MPC keeps Y and U where the nominal does not\\n"
        "light blue: both hold, green: only the restricted, orange: only the nominal, red: neither\" noenhanced\n"
     << "set datafile separator ','\nset cbrange [-0.5:3.5]\nunset colorbox\nset key off\n"
     << kClaimClassPalette
     << "set xlabel 'W scale f (f = 1: |w| <= 0.2)'\nset ylabel 'horizon N'\n"
     << "set xrange [-0.5:" << scale.size() - 0.5 << "]\nset yrange [-0.5:" << horizon.size() - 0.5 << "]\nset xtics (";
  for (size_t i = 0; i < scale.size(); ++i) gp << (i ? ", " : "") << "'" << fmt(scale[i], 3) << "' " << i;
  gp << ")\nset ytics (";
  for (size_t j = 0; j < horizon.size(); ++j) gp << (j ? ", " : "") << "'" << horizon[j] << "' " << j;
  gp << ")\n";
  for (int g = 0; g < 2; ++g)
    gp << "set title '" << kinds[g].second << "'\nplot 'section2_claim_map.csv' skip 1 using ($1 == " << g
       << " ? $10 : 1/0):11:(0.5):(0.5):7 with boxxyerror fs solid 1.0 noborder lc palette\n";
  gp << "unset multiplot\n";
  rb.plot("section2_claim_map", gp.str());
  md += "\n![Section 2.3 claim map](section2_claim_map.svg)\n\n";
}

}  // namespace

void section2(ReportBuilder& rb) {
  const Scenario s = parse_scenario(embedded::kSection23Scenario);
  const LqrSolution lqr = scenario_feedback(s);
  std::string& md = rb.markdown;
  md += "## Section 2.3: restricted constraints (Chisci et al. 2001)\n\n";
  md += "Scenario `datasets/scenarios/section2_3.yaml` (embedded): A = " + matrix_text(s.system.A()) + ", B = " +
        matrix_text(s.system.B()) + ", C = " + matrix_text(s.system.C()) + ", D = I, U = [-1, 1], Y = [0.05, 2], "
        "|w|_inf <= 0.2, N = " + std::to_string(s.mpc.horizon) + ", Q = I, R = 0.01; x0 = " +
        matrix_text(s.x0.transpose()) + " (ours: the paper gives none).\n\n";
  md += "LQR: F = " + matrix_text(lqr.F) + ", Psi = R + B'PB = " + matrix_text(lqr.Psi) +
        ", rho(Phi) = " + fmt(lqr.spectral_radius) + ", relative DARE residual " + fmt(lqr.relative_residual, 3) + ".\n\n";

  // Figures 1 and 2: nominal and restricted closed loops under the same random disturbance.
  ClosedLoopSummary summaries[2];
  for (int restricted = 0; restricted < 2; ++restricted) {
    RestrictedConstraintMpc mpc = scenario_mpc(s, restricted == 1);
    DisturbanceGenerator gen(s.disturbance, s.simulation_disturbance);
    const ClosedLoopResult r = simulate_closed_loop(mpc, s.x0, s.steps, gen);
    summaries[restricted] = r.summary;
    const std::string key = std::string("section2.closed_loop.") + (restricted ? "restricted" : "nominal");
    rb.number(key + ".output_violations", r.summary.output_violations);
    rb.number(key + ".worst_output_margin", r.summary.worst_output_margin);
    const std::string name = restricted ? "fig2_restricted" : "fig1_nominal";
    rb.write(name + ".csv", r.to_csv().to_string());
    std::ostringstream gp;
    gp << "set title '" << (restricted ? "Figure 2: restricted MPC under a random disturbance"
                                       : "Figure 1: nominal MPC under a random disturbance") << "'\n"
       << "set xlabel 'step k'\nset ylabel 'state / output'\nset yrange [-1:2.2]\n"
       << "plot '" << name << ".csv' skip 1 using 1:4 with lines lw 3 title 'y = x_1', \\\n"
       << "     '' skip 1 using 1:3 with lines lw 1.5 title 'x_2', \\\n"
       << "     0.05 with lines dt 2 lw 2 lc rgb 'red' title 'y_{min} = 0.05', \\\n"
       << "     2 with lines dt 2 lw 2 lc rgb 'dark-red' title 'y_{max} = 2'\n";
    rb.plot(name, gp.str());
  }
  md += "| closed loop (" + std::to_string(s.steps) + " steps, random w, seed " + std::to_string(s.simulation_disturbance.seed) +
        ") | output violations | input violations | infeasible QPs | worst output margin | final y |\n|---|---|---|---|---|---|\n";
  for (int restricted = 0; restricted < 2; ++restricted) {
    const ClosedLoopSummary& sm = summaries[restricted];
    md += std::string("| ") + (restricted ? "restricted" : "nominal") + " | " + std::to_string(sm.output_violations) + " | " +
          std::to_string(sm.input_violations) + " | " + std::to_string(sm.infeasible_steps) + " | " +
          fmt(sm.worst_output_margin, 4) + " | " + fmt(sm.final_output, 4) + " |\n";
  }
  md += "\n![Figure 1](fig1_nominal.svg)\n\n![Figure 2](fig2_restricted.svg)\n\n";

  // Every generator, 200 steps.
  md += "Violations of the original constraints over 200 steps (output / input / infeasible QPs):\n\n"
        "| disturbance | nominal | restricted |\n|---|---|---|\n";
  CsvTable gens;
  gens.header = {"generator", "vertex", "nominal_output_violations", "restricted_output_violations",
                 "restricted_input_violations", "restricted_infeasible", "restricted_worst_output_margin"};
  int gi = 0;
  for (DisturbanceKind kind : {DisturbanceKind::kZero, DisturbanceKind::kConstantVertex, DisturbanceKind::kFlip,
                               DisturbanceKind::kRandom, DisturbanceKind::kAdversarial}) {
    ClosedLoopSummary sm[2];
    for (int restricted = 0; restricted < 2; ++restricted) {
      RestrictedConstraintMpc mpc = scenario_mpc(s, restricted == 1);
      DisturbanceGenerator gen(s.disturbance, {kind, s.simulation_disturbance.seed, 0});
      sm[restricted] = simulate_closed_loop(mpc, s.x0, 200, gen).summary;
    }
    md += std::string("| ") + to_string(kind) + " | " + std::to_string(sm[0].output_violations) + " / " +
          std::to_string(sm[0].input_violations) + " / " + std::to_string(sm[0].infeasible_steps) + " | " +
          std::to_string(sm[1].output_violations) + " / " + std::to_string(sm[1].input_violations) + " / " +
          std::to_string(sm[1].infeasible_steps) + " |\n";
    for (int restricted = 0; restricted < 2; ++restricted) {
      rb.number(std::string("section2.generators.") + to_string(kind) + (restricted ? ".restricted" : ".nominal") +
                    ".output_violations", sm[restricted].output_violations);
    }
    gens.rows.push_back({double(gi++), 0.0, double(sm[0].output_violations), double(sm[1].output_violations),
                         double(sm[1].input_violations), double(sm[1].infeasible_steps), sm[1].worst_output_margin});
  }
  rb.write("section2_generators.csv", gens.to_string());
  md += "\n(generator index in `section2_generators.csv`: 0 zero, 1 constant vertex, 2 flip (a sign flip every sample), 3 random, 4 adversarial)\n\n";

  // Figure 3: restricted output bounds against n for several LQR weightings, and their limits.
  struct Weighting {
    double q, r;
  };
  const std::vector<Weighting> weightings{{1.0, 0.01}, {1.0, 0.1}, {1.0, 1.0}, {10.0, 0.01}};
  const int N = s.mpc.horizon;
  CsvTable t;
  t.header.push_back("n");
  std::ostringstream lim;
  md += "Figure 3 data: restricted output bounds Y (-) C R_n, n = 0.." + std::to_string(N) +
        ", and the limit Y (-) C F(alpha, s) from the RKKM outer approximation of R_inf (eps = " + fmt(s.rinf_epsilon, 2) +
        "):\n\n| Q, R | rho(Phi) | y bounds at n = N | limit (R_inf) | s | alpha | achieved eps |\n|---|---|---|---|---|---|---|\n";
  std::vector<RestrictedBounds> all;
  CsvTable limits;
  limits.header = {"weighting", "q", "r", "rho", "limit_lower", "limit_upper", "s", "alpha", "epsilon"};
  for (size_t w = 0; w < weightings.size(); ++w) {
    const Eigen::MatrixXd Q = weightings[w].q * Eigen::MatrixXd::Identity(2, 2);
    const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, weightings[w].r);
    const LqrSolution l = solve_lqr(s.system.A(), s.system.B(), Q, R);
    const ReachableSetSequence reach(l.Phi, s.system.D(), s.disturbance);
    all.push_back(restricted_bounds(reach, s.system.C(), s.output.lower, s.output.upper, N));
    const RinfApproximation F = approximate_minimal_rpi(l.Phi, s.system.D(), s.disturbance, {s.rinf_epsilon});
    const Eigen::VectorXd c = s.system.C().row(0).transpose();
    const double lo = s.output.lower(0) + F.set.support(-c), hi = s.output.upper(0) - F.set.support(c);
    const std::string label = "Q = " + fmt(weightings[w].q) + " I, R = " + fmt(weightings[w].r);
    t.header.push_back("lower_w" + std::to_string(w));
    t.header.push_back("upper_w" + std::to_string(w));
    md += "| " + label + " | " + fmt(l.spectral_radius, 4) + " | [" + fmt(all.back().lower(N, 0), 5) + ", " +
          fmt(all.back().upper(N, 0), 5) + "] | [" + fmt(lo, 5) + ", " + fmt(hi, 5) + "] | " + std::to_string(F.s) + " | " +
          fmt(F.alpha, 3) + " | " + fmt(F.epsilon, 3) + " |\n";
    limits.rows.push_back({double(w), weightings[w].q, weightings[w].r, l.spectral_radius, lo, hi, double(F.s), F.alpha, F.epsilon});
    lim << "     " << lo << " with lines dt 3 lc " << (w + 1) << " notitle, \\\n     " << hi << " with lines dt 3 lc " << (w + 1)
        << " notitle" << (w + 1 < weightings.size() ? ", \\\n" : "\n");
  }
  for (int n = 0; n <= N; ++n) {
    std::vector<double> row{double(n)};
    for (const auto& b : all) {
      row.push_back(b.lower(n, 0));
      row.push_back(b.upper(n, 0));
    }
    t.rows.push_back(row);
  }
  rb.write("fig3_restricted_output_bounds.csv", t.to_string());
  rb.write("fig3_limits.csv", limits.to_string());
  std::ostringstream gp;
  gp << "set title 'Figure 3: output constraint restricted by C R_{n} (dotted: limit from R_{inf})'\n"
     << "set xlabel 'prediction step n'\nset ylabel 'restricted bounds on y'\nset yrange [0:2.1]\nplot ";
  for (size_t w = 0; w < weightings.size(); ++w) {
    const std::string label = "Q=" + fmt(weightings[w].q) + "I, R=" + fmt(weightings[w].r);
    gp << "'fig3_restricted_output_bounds.csv' skip 1 using 1:" << (2 + 2 * w) << " with linespoints lc " << (w + 1)
       << " pt 7 ps 0.5 title '" << label << "', \\\n     '' skip 1 using 1:" << (3 + 2 * w) << " with linespoints lc "
       << (w + 1) << " pt 7 ps 0.5 notitle, \\\n";
  }
  gp << lim.str();
  rb.plot("fig3_restricted_output_bounds", gp.str());
  md += "\n![Figure 3](fig3_restricted_output_bounds.svg)\n\n";
  section2_claim_map(rb, s);
}

}  // namespace tubempc::reproduce_detail
