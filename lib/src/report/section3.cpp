// `tubempc reproduce`, paper Section 3: the LQR-pre-stabilised tube gait (Figures 4-6).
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

void section3(ReportBuilder& rb) {
  const GaitScenario s = parse_gait_scenario(embedded::kSection3Scenario);
  std::string& md = rb.markdown;
  const double omega = s.omega();
  md += "## Section 3: the LQR-pre-stabilised tube gait\n\n"
        "Scenario `datasets/scenarios/section3_lqr_tube.yaml` (embedded): plan `" + s.plan_source + "` (" +
        std::to_string(s.plan.num_steps()) + " steps of 0.2 m, HRP-4 sole " + fmt(2 * s.plan.sole.half_length) + " x " +
        fmt(2 * s.plan.sole.half_width) + " m), h = " + fmt(s.com_height) + " m, omega = " + fmt(omega, 5) +
        " 1/s, delta = " + fmt(s.delta) + " s, N = " + std::to_string(s.horizon) + ", Psi = " + fmt(s.lqr.psi) +
        ", LQR Q = " + fmt(s.lqr.state_weight) + " I, R = " + fmt(s.lqr.input_weight) +
        " (ours: the paper gives h and Psi only). Disturbance eq. 19: D = [0; 0.01; 0] (discrete), |w| <= 0.12, a constant "
        "push on both axes. u = F (x - x_ref) + u_ref + c with (x_ref, u_ref) the exact discrete LIP trajectory that follows "
        "the ZMP boxes' centres; the error dynamics, hence R_n, do not depend on the reference. The plant starts on the "
        "reference. ZMP boxes: in single support the largest axis-aligned box centred on the foot inside its sole, in "
        "double support a box moving from one foot's box to the next; the simulated ZMP is checked against the true "
        "polygon (sole rectangle, convex hull of both soles).\n\n";

  // Figure 4: the horizon at t = 1 s (single support), before and after the restriction.
  GaitExperiment tube = build_gait_experiment(s);
  const int k4 = int(std::lround(1.0 / s.delta));
  rb.write("fig4_horizon_bounds.csv", horizon_bounds_table(*tube.x, *tube.y, k4, s.delta).to_string());
  // The paper's LQR tube itself, for the numbers of its tube (rho(Phi), h_{R_N}).
  LqrTubeOptions lqr_options = s.lqr;
  lqr_options.horizon = s.horizon;
  lqr_options.restriction = true;
  const LqrTubeAxis paper_tube(tube.plan, 0, omega, tube.tube_disturbance[0], lqr_options);
  {
    std::ostringstream gp;
    gp << "set multiplot layout 2,1 title 'Figure 4: ZMP bounds along the horizon at t = 1 s, before (band) and after the "
          "restriction by C R_{n}'\nset xlabel 'predicted time t + n delta [s]'\n";
    for (int axis = 0; axis < 2; ++axis) {
      const int c = axis ? 7 : 3;
      const char* n = axis ? "y" : "x";
      gp << "set ylabel 'ZMP " << n << " [m]'\nplot 'fig4_horizon_bounds.csv' skip 1 using 2:" << c << ":" << c + 1
         << " with filledcurves lc rgb '#d8e8d8' title 'box (" << n << ")', \\\n     '' skip 1 using 2:" << c + 2
         << " with lines lw 2 lc rgb '#d62728' title 'restricted lower', \\\n     '' skip 1 using 2:" << c + 3
         << " with lines lw 2 lc rgb '#1f77b4' title 'restricted upper'\n";
    }
    gp << "unset multiplot\n";
    rb.plot("fig4_horizon_bounds", gp.str());
  }
  rb.number("section3.tightening_at_N", paper_tube.tightening_upper()(s.horizon));
  rb.number("section3.spectral_radius", paper_tube.lqr().spectral_radius);
  md += "Figure 4: the ZMP bounds along the horizon at t = 1 s. The tightening h_{R_N}(C') after N = " +
        std::to_string(s.horizon) + " steps is " + fmt(paper_tube.tightening_upper()(s.horizon), 5) +
        " m on each side (rho(Phi) = " + fmt(paper_tube.lqr().spectral_radius, 5) + ").\n\n![Figure 4](fig4_horizon_bounds.svg)\n\n";

  // Figure 5: nominal vs tube under the constant eq.-19 push.
  // The tightening at n = N (the same on both axes: the same W and error dynamics).
  const double fig5_tightening[2] = {paper_tube.tightening_upper()(s.horizon), paper_tube.tightening_upper()(s.horizon)};
  GaitExperiment nominal = build_gait_experiment(nominal_of(s));
  const GaitRunResult rn = nominal.run();
  const GaitRunResult rt = tube.run();
  rb.write("fig5_nominal.csv", rn.to_csv().to_string());
  rb.write("fig5_tube.csv", rt.to_csv().to_string());
  rb.plot("fig5_gait_disturbance",
          gait_plots("Figure 5: nominal and tube MPC under the eq. 19 push (|w| = 0.12, constant)", "fig5_nominal.csv",
                     "fig5_tube.csv", "nominal", "tube", (tube.plan.samples - 1) * s.delta, fig5_tightening));
  // The plane view: soles and the ZMP/CoM paths of the tube run.
  {
    rb.write("fig5_soles.csv", soles_csv(s.plan));
    rb.plot("fig5_plane",
            "set title 'Figure 5 (plane): soles, ZMP and CoM of the tube MPC under the eq. 19 push'\n"
            "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\n"
            "plot 'fig5_soles.csv' skip 1 using 1:2 with lines lw 1.5 lc rgb 'black' title 'soles', \\\n"
            "     'fig5_tube.csv' skip 1 using 4:7 with lines lw 1.5 lc rgb '#2ca02c' title 'ZMP (tube)', \\\n"
            "     '' skip 1 using 2:5 with lines lw 2 lc rgb '#1f77b4' title 'CoM (tube)'\n");
  }
  md += "| run | samples | ZMP outside the true polygon | min polygon margin [m] | max DCM error [m] | infeasible QPs | "
        "balanced | QP median [us] |\n|---|---|---|---|---|---|---|---|\n";
  rb.number("section3.fig5.nominal.min_polygon_margin", rn.summary.min_polygon_margin);
  rb.number("section3.fig5.tube.min_polygon_margin", rt.summary.min_polygon_margin);
  md += summary_row("nominal, eq. 19 push 0.12", rn.summary);
  md += summary_row("tube, eq. 19 push 0.12", rt.summary);
  md += "\n![Figure 5](fig5_gait_disturbance.svg)\n\n![Figure 5, plane](fig5_plane.svg)\n\n";

  // Where the nominal MPC loses balance and where the tube stops existing (constant push).
  const auto nominal_limit = largest_passing([&](double w) { return is_balanced(gait_run(s, false, w)); }, 2.0);
  const auto tube_exists = largest_passing(
      [&](double w) {
        try {
          GaitScenario t = s;
          for (auto& a : t.axis) {
            a.lower = -w;
            a.upper = w;
          }
          build_gait_experiment(t);
          return true;
        } catch (const DegenerateSetError&) {
          return false;
        }
      },
      2.0);
  const auto tube_limit = largest_passing(
      [&](double w) {
        if (w > tube_exists.first) return false;
        return is_balanced(gait_run(s, true, w));
      },
      2.0);
  auto grid = [](const std::pair<double, double>& r) {
    return r.second < 0 ? std::string("confirmed on a grid of 10 below") : "grid point " + fmt(r.second, 4) + " fails";
  };
  md += "The paper's Figure 5 shows the nominal MPC destabilised at |w| = 0.12. Here it is not: with the parameters above "
        "both stay balanced. Measured by the amplitude search of `tubempc margins` (doubling, then bisection to a relative 2.5e-4) on the constant eq. 19 push (both axes): the nominal "
        "MPC keeps balance up to |w| = " + fmt(nominal_limit.first, 4) + " (" + grid(nominal_limit) +
        "); the tube's restriction stays non-empty up to |w| = " + fmt(tube_exists.first, 4) + " (" + grid(tube_exists) +
        "), and the tube keeps balance up to |w| = " + fmt(tube_limit.first, 4) + " (" + grid(tube_limit) +
        "). The paper's figure therefore depends on parameters it does not state (delta, N, Q, R, the box); we did not "
        "tune them until it looked alike.\n\n";
  rb.number("section3.margin.nominal_balance_limit", nominal_limit.first);
  rb.number("section3.margin.tube_nonempty_limit", tube_exists.first);
  rb.number("section3.margin.tube_balance_limit", tube_limit.first);
  CsvTable margins;
  margins.header = {"quantity", "wbar"};
  margins.rows = {{0.0, nominal_limit.first}, {1.0, tube_exists.first}, {2.0, tube_limit.first}};
  rb.write("section3_margins.csv", "# quantity: 0 nominal balance limit, 1 tube restriction non-empty, 2 tube balance limit\n" +
                                       margins.to_string());

  // Figure 6: omega* = omega (1 -+ 10 %), the tube from the omega bound (DESIGN §5).
  const GaitScenario so = parse_gait_scenario(embedded::kSection3OmegaScenario);
  GaitExperiment tube_o = build_gait_experiment(so);
  const OmegaUncertaintyBound& b = *tube_o.omega_bound;
  LqrTubeOptions lqr_options_o = so.lqr;
  lqr_options_o.horizon = so.horizon;
  lqr_options_o.restriction = true;
  const LqrTubeAxis paper_tube_o(tube_o.plan, 0, so.omega(), tube_o.tube_disturbance[0], lqr_options_o);
  md += "### Figure 6: omega uncertainty\n\nScenario `datasets/scenarios/section3_omega.yaml` (embedded). A 10 % error in "
        "omega is h*/h - 1 = " + fmt(b.height_relative_exact[0], 4) + " (omega* = 0.9 omega) or " +
        fmt(b.height_relative_exact[1], 4) + " (1.1 omega) exactly, +-" + fmt(b.height_relative_first_order, 3) +
        " to first order (the paper's 4.6 % does not follow from its eq. 20). Over the nominal gait max |x_c - x_z| = " +
        fmt(b.max_com_zmp_distance, 4) + " m, so the equivalent disturbance on xdot_c (D = [0; 1; 0], continuous) is "
        "bounded by wbar = " + fmt(b.wbar_exact, 4) + " m/s^2 (first order " + fmt(b.wbar_first_order, 4) +
        "); the tube built from it tightens the ZMP box by " + fmt(paper_tube_o.tightening_upper()(so.horizon), 4) +
        " m per side at n = N.\n\n| run | samples | ZMP outside | min margin [m] | max DCM error [m] | infeasible | balanced | "
        "QP median [us] |\n|---|---|---|---|---|---|---|---|\n";
  rb.number("section3.omega.wbar", b.wbar_exact);
  rb.number("section3.omega.tightening_at_N", paper_tube_o.tightening_upper()(so.horizon));
  const char* names[2] = {"fig6_minus", "fig6_plus"};
  const double fig6_tightening[2] = {paper_tube_o.tightening_upper()(so.horizon), paper_tube_o.tightening_upper()(so.horizon)};
  for (int sign = 0; sign < 2; ++sign) {
    const double scale = sign == 0 ? 0.9 : 1.1;
    for (int restricted = 0; restricted < 2; ++restricted) {
      GaitScenario t = so;
      t.plant_omega_scale = scale;
      GaitExperiment g = build_gait_experiment(restricted == 1 ? t : nominal_of(t));
      const GaitRunResult r = g.run();
      rb.write(std::string(names[sign]) + (restricted ? "_tube.csv" : "_nominal.csv"), r.to_csv().to_string());
      md += summary_row(std::string(restricted ? "tube" : "nominal") + ", omega* = " + fmt(scale) + " omega", r.summary);
      rb.number(std::string("section3.fig6.") + (sign == 0 ? "minus." : "plus.") + (restricted ? "tube" : "nominal") +
                    ".min_polygon_margin", r.summary.min_polygon_margin);
    }
    rb.plot(names[sign], gait_plots(std::string("Figure 6: omega* = ") + (sign == 0 ? "0.9" : "1.1") +
                                        " omega, nominal and tube (W from the omega bound)",
                                    std::string(names[sign]) + "_nominal.csv", std::string(names[sign]) + "_tube.csv",
                                    "nominal", "tube", (tube_o.plan.samples - 1) * so.delta, fig6_tightening));
  }
  md += "\n![Figure 6, 0.9 omega](fig6_minus.svg)\n\n![Figure 6, 1.1 omega](fig6_plus.svg)\n\n";
  // The half-widths from a 4 cm wide sole to the HRP-4's 13 cm; N and R around the scenario's.
  const ClaimParameter half{"half_width", {0.02, 0.035, 0.05, 0.065}};
  const ClaimParameter horizon{"horizon", {20, 50, 100, 200}};
  const ClaimParameter input_weight{"input_weight", {0.0001, 0.01, 1.0, 100.0}};
  const std::string claim5 = "Figure 5: the tube balances where the nominal does not";
  md += "### Where the claim of Section 2.3 and Figure 5 holds\n\n";
  claim_map_section(rb, s, "claim_map_fig5_eq19", claim5, "eq19", "constant+", half);
  claim_map_section(rb, s, "claim_map_fig5_eq18", claim5, "eq18", "constant+", half);
  claim_map_section(rb, s, "claim_map_fig5_eq18_horizon", claim5, "eq18", "constant+", horizon);
  claim_map_section(rb, s, "claim_map_fig5_eq18_input_weight", claim5, "eq18", "constant+", input_weight);
  md += "### Where the claim of Figure 6 holds\n\n";
  const std::string claim6 = "Figure 6: the omega tube balances where the nominal does not";
  claim_map_section(rb, so, "claim_map_fig6_omega_minus", claim6, "omega-", "zero", half);
  claim_map_section(rb, so, "claim_map_fig6_omega_plus", claim6, "omega+", "zero", half);
}

}  // namespace tubempc::reproduce_detail
