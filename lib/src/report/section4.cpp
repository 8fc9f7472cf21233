// `tubempc reproduce`, paper Section 4: IS-MPC with the hold rule (Figures 7-8).
#include "reproduce_parts.hpp"

#include "tubempc/gait/support_polygon.hpp"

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

void section4(ReportBuilder& rb) {
  const GaitScenario s = parse_gait_scenario(embedded::kSection4Scenario);
  std::string& md = rb.markdown;
  const double wbar = s.axis[1].upper;
  GaitExperiment restricted = build_gait_experiment(s);
  GaitExperiment nominal = build_gait_experiment(nominal_of(s));
  // The paper's restricted IS-MPC itself, for its hold and the exact certificate.
  IsMpcGaitOptions io = s.is_mpc;
  io.horizon = s.horizon;
  io.restriction = true;
  const IsMpcAxis rx(restricted.plan, 0, s.omega(), restricted.tube_disturbance[0], io);
  const IsMpcAxis ry(restricted.plan, 1, s.omega(), restricted.tube_disturbance[1], io);
  const IsMpcRestriction& rest = *ry.qp().restriction();
  md += "## Section 4: IS-MPC restricted by the open-loop reachable sets, with the hold rule\n\n"
        "Scenario `datasets/scenarios/section4_is_mpc.yaml` (embedded): plan `" + s.plan_source + "`, h = " +
        fmt(s.com_height) + " m, delta = " + fmt(s.delta) + " s, N = " + std::to_string(s.horizon) + ", Psi = " +
        fmt(s.is_mpc.input_weight) + ", beta = " + fmt(s.is_mpc.zmp_tracking_weight) +
        ", anticipative tail; D = [0; 1; 1] in continuous time (eq. 18), |w| <= " + fmt(wbar) +
        ". R_n = (+)_{i<n} A^i D W with the open-loop A. Hold rule: per sample k, h(k) is the largest h such that every "
        "step n of the horizon keeps a non-empty box Y(k+n) (-) C R_{min(n,h)}; the steps beyond h keep the restriction of "
        "step h (applied to their own box, which moves with the footsteps). The plant starts on the nominal reference.\n\n";
  // h in closed form and checked exactly.
  const double a_y = 0.5 * (s.plan.sole.half_width * 2);
  md += "The ZMP row of the open-loop A is [0 0 1] and the z-entry of D_d = int e^{A tau} dtau [0;1;1] is delta, so "
        "h_{R_n}(C') = n delta wbar: a box of half-width a keeps non-empty restricted sets exactly for n <= floor(a / "
        "(delta wbar)). Here: lateral a = " + fmt(a_y) + " m gives h = " + std::to_string(rest.min_hold()) +
        " (closed form " + std::to_string(int(std::floor(a_y / (s.delta * wbar) + 1e-9))) + "), sagittal a = " +
        fmt(s.plan.sole.half_length) + " m gives h = " + std::to_string(rx.qp().restriction()->min_hold()) +
        ". The paper's 30 therefore needs a = 0.04 m at delta = 0.01 (any h_CoM), or, with HRP-4's a = 0.065 m, delta in (" +
        fmt(0.065 / (31 * wbar), 4) + ", " + fmt(0.065 / (30 * wbar), 4) + "] s.\n\n";
  for (int axis = 0; axis < 2; ++axis) {
    const RestrictionHorizonReport c = certify_is_mpc_horizon((axis ? ry : rx).qp(), restricted.tube_disturbance[axis].D,
                                                              -wbar, wbar);
    md += std::string("- exact (CGAL) on the ") + (axis ? "lateral" : "sagittal") + " axis, tightest box (sample " +
          std::to_string(c.sample) + ", width " + fmt(c.width, 4) + " m): Y_" + std::to_string(c.h) + " non-empty, Y_" +
          std::to_string(c.h + 1) + " empty: **" + (c.certificate.holds() ? "proved" : "NOT proved") + "** (" +
          c.certificate.what + ")\n";
  }
  md += "\n";
  // Figure 7: the restricted sets along the horizon at t = 1 s, with the hold.
  const int k7 = int(std::lround(1.0 / s.delta));
  rb.write("fig7_restricted_sets.csv", horizon_bounds_table(*restricted.x, *restricted.y, k7, s.delta).to_string());
  {
    std::ostringstream gp;
    gp << "set multiplot layout 3,1 title 'Figure 7: IS-MPC ZMP bounds along the horizon at t = 1 s, restricted by C R_{n} "
          "and held beyond h'\nset xlabel 'predicted time t + n delta [s]'\nset key outside right top\n";
    for (int axis = 0; axis < 2; ++axis) {
      const int c = axis ? 7 : 3;
      const int h = (axis ? ry : rx).qp().restriction()->hold[size_t(k7)];
      rb.number(std::string("section4.hold_h_at_1s.") + (axis ? "y" : "x"), h);
      gp << "set ylabel 'ZMP " << (axis ? "y" : "x") << " [m]'\nset arrow 1 from " << (k7 + h) * s.delta
         << ", graph 0 to " << (k7 + h) * s.delta << ", graph 1 nohead dt 3 lc rgb 'gray'\nset label 1 'h = " << h
         << "' at " << (k7 + h) * s.delta << ", graph 0.1 right offset -0.5,0 front\n"
         << "plot 'fig7_restricted_sets.csv' skip 1 using 2:" << c << ":" << c + 1
         << " with filledcurves lc rgb '#d8e8d8' title 'box', \\\n     '' skip 1 using 2:" << c + 2
         << " with lines lw 2 lc rgb '#d62728' title 'restricted lower', \\\n     '' skip 1 using 2:" << c + 3
         << " with lines lw 2 lc rgb '#1f77b4' title 'restricted upper'\nunset arrow 1\nunset label 1\n";
    }
    // The held lateral window is a fraction of a millimetre wide: its width on its own scale.
    gp << "set ylabel 'width [mm] (log scale)'\nset logscale y\nset title 'lateral restricted set: upper - lower (the held window)'\n"
       << "plot 'fig7_restricted_sets.csv' skip 1 using 2:(($10 - $9) * 1000) with lines lw 2 lc rgb '#9467bd' title 'y width'\n"
       << "unset title\nunset logscale y\nunset multiplot\n";
    rb.plot("fig7_restricted_sets", gp.str());
  }
  md += "![Figure 7](fig7_restricted_sets.svg)\n\n";
  // Figure 8: nominal vs restricted IS-MPC under the constant push.
  const GaitRunResult rn = nominal.run();
  const GaitRunResult rr = restricted.run();
  rb.write("fig8_nominal.csv", rn.to_csv().to_string());
  rb.write("fig8_restricted.csv", rr.to_csv().to_string());
  rb.plot("fig8_is_mpc_disturbance",
          gait_plots("Figure 8: nominal and restricted IS-MPC under the eq. 18 push (|w| = 0.133, constant)",
                     "fig8_nominal.csv", "fig8_restricted.csv", "nominal", "restricted", (restricted.plan.samples - 1) * restricted.plan.dt));
  md += "| run | samples | ZMP outside the true polygon | min polygon margin [m] | max DCM error [m] | infeasible QPs | "
        "balanced | QP median [us] |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& [name, r] : {std::pair<const char*, const GaitRunResult*>{"nominal", &rn}, {"restricted", &rr}}) {
    const std::string key = std::string("section4.fig8.") + name;
    rb.number(key + ".min_polygon_margin", r->summary.min_polygon_margin);
    rb.number(key + ".polygon_violations", r->summary.polygon_violations);
    rb.number(key + ".infeasible_qps", r->summary.infeasible_steps[0] + r->summary.infeasible_steps[1]);
  }
  md += summary_row("nominal IS-MPC, eq. 18 push 0.133", rn.summary);
  md += summary_row("restricted IS-MPC (hold), eq. 18 push 0.133", rr.summary);
  {
    rb.write("fig8_soles.csv", soles_csv(s.plan));
    rb.plot("fig8_plane",
            "set title 'Figure 8 (plane): soles, ZMP and CoM of the nominal and the restricted IS-MPC under the eq. 18 push'\n"
            "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\nset key outside right top\n"
            "plot 'fig8_soles.csv' skip 1 using 1:2 with lines lw 1.5 lc rgb 'black' title 'soles', \\\n"
            "     'fig8_nominal.csv' skip 1 using 4:7 with lines lw 1.5 lc rgb '#ff7f0e' title 'ZMP (nominal)', \\\n"
            "     'fig8_restricted.csv' skip 1 using 4:7 with lines lw 1.5 lc rgb '#2ca02c' title 'ZMP (restricted)', \\\n"
            "     '' skip 1 using 2:5 with lines lw 2 lc rgb '#1f77b4' title 'CoM (restricted)'\n");
  }
  md += "\n![Figure 8](fig8_is_mpc_disturbance.svg)\n\n![Figure 8, plane](fig8_plane.svg)\n\n";
  // Every generator, and the hold rule down to h = 1 (lateral half-width (h + 1/2) delta wbar).
  md += "Every generator (both axes), and the lateral box shrunk until h = 1 (a = (h + 1/2) delta wbar; sagittal "
        "unchanged). Cells: yes = balanced (DESIGN §7: the whole plan with the ZMP inside the true polygon at every sample, "
        "no infeasible QP, and the DCM of the plant's omega* within twice the sole's half-size on each axis); the "
        "infeasible QPs in brackets:\n\n| lateral h | a [m] |";
  const std::vector<std::pair<DisturbanceKind, int>> gens = {{DisturbanceKind::kConstantVertex, 1},
                                                             {DisturbanceKind::kConstantVertex, 0},
                                                             {DisturbanceKind::kFlip, 0},
                                                             {DisturbanceKind::kSquare, 1},
                                                             {DisturbanceKind::kRandom, 0},
                                                             {DisturbanceKind::kAdversarial, 0}};
  for (const auto& [kind, v] : gens) md += std::string(" ") + to_string(kind) + (kind == DisturbanceKind::kConstantVertex ? (v ? " +" : " -") : "") + " |";
  md += "\n|---|---|---|---|---|---|---|---|\n";
  CsvTable hold_table;
  hold_table.header = {"h", "half_width", "generator", "vertex", "balanced", "infeasible", "min_polygon_margin", "max_dcm_error"};
  for (int h : {30, 10, 4, 2, 1}) {
    GaitScenario t = s;
    t.plan.sole.half_width = (h + 0.5) * s.delta * wbar;
    md += "| " + std::to_string(h) + " | " + fmt(t.plan.sole.half_width, 4) + " |";
    for (const auto& [kind, v] : gens) {
      for (auto& a : t.axis) {
        a.generator.kind = kind;
        a.generator.vertex = v;
      }
      GaitExperiment g = build_gait_experiment(t);
      const GaitSummary m = g.run().summary;
      const int inf = m.infeasible_steps[0] + m.infeasible_steps[1];
      md += std::string(" ") + (is_balanced(m) ? "yes" : "**no**") + " (" + std::to_string(inf) + ") |";
      hold_table.rows.push_back({double(h), t.plan.sole.half_width, double(disturbance_registry().index_of(kind.name)), double(v), double(is_balanced(m)), double(inf),
                                 m.min_polygon_margin, m.max_dcm_error});
    }
    md += "\n";
  }
  rb.write("section4_hold_rule.csv", hold_table.to_string());
  md += "\n(`section4_hold_rule.csv`: generator 1 constant, 2 flip, 3 random, 4 adversarial, 6 square of period " +
        std::to_string(DisturbanceOptions{}.square_period) + " samples, two steps.)\n\n";
  // The hold rule's h without the sole's confound: h from shrinking the sole (above) and from
  // enlarging W on the fixed box, with the three ways of failing apart, and the start from rest.
  {
    const double a0 = s.plan.sole.half_width;
    const double om2 = s.omega() * s.omega();
    md += "**The h sweep without the sole's confound.** Above, a small h comes from shrinking the sole, a = (h + 1/2) delta wbar: "
          "under a constant push a sole narrower than the capture bound wbar / omega^2 (" + fmt(wbar / om2 * 1000, 3) +
          " mm here) cannot hold the robot whatever the controller. Below, h comes two ways: *sole* shrinks the lateral "
          "half-width at wbar = " + fmt(wbar) + "; *W* enlarges wbar on the fixed box (a = " + fmt(a0) +
          " m), wbar = a / ((h + 1/2) delta), the paper's reading (\"disturbances that result in an empty set\"). Per generator: "
          "samples with the ZMP outside the polygon / infeasible QPs / the sample it fell at (- : it did not), and whether it "
          "balanced; from the reference (the paper's start) and from rest (the CoM and ZMP at rest on the first box's centre).\n\n"
          "| way | h | a [m] | wbar | wbar / omega^2 [m] | start | constant+ | flip | square | adversarial |\n|---|---|---|---|---|---|---|---|---|---|\n";
    CsvTable ct;
    ct.header = {"way", "h", "half_width", "wbar", "capture_bound", "start_at_rest", "generator", "built", "zmp_outside",
                 "infeasible", "fallen_at", "dcm_violation", "balanced"};
    const std::vector<std::pair<DisturbanceKind, int>> three = {
        {DisturbanceKind::kConstantVertex, 1}, {DisturbanceKind::kFlip, 0}, {DisturbanceKind::kSquare, 1},
        {DisturbanceKind::kAdversarial, 0}};
    for (int way = 0; way < 2; ++way)
      for (int h : {30, 10, 4, 2, 1})
        for (int rest = 0; rest < 2; ++rest) {
          GaitScenario t = s;
          const double w = way == 0 ? wbar : a0 / ((h + 0.5) * s.delta);
          t.plan.sole.half_width = way == 0 ? (h + 0.5) * s.delta * wbar : a0;
          for (auto& ax : t.axis) {
            ax.lower = -w;
            ax.upper = w;
          }
          t.start_at_rest = rest == 1;
          md += std::string("| ") + (way == 0 ? "sole" : "W") + " | " + std::to_string(h) + " | " + fmt(t.plan.sole.half_width, 4) +
                " | " + fmt(w, 4) + " | " + fmt(w / om2, 4) + " | " + (rest ? "rest" : "reference") + " |";
          for (const auto& [kind, v] : three) {
            for (auto& ax : t.axis) {
              ax.generator.kind = kind;
              ax.generator.vertex = v;
            }
            bool built = true;
            GaitSummary m;
            try {
              GaitExperiment g = build_gait_experiment(t);
              m = g.run().summary;
            } catch (const DegenerateSetError&) {
              built = false;
            }
            const int inf = m.infeasible_steps[0] + m.infeasible_steps[1];
            if (!built) md += " restriction empty |";
            else
              md += " " + std::to_string(m.polygon_violations) + " / " + std::to_string(inf) + " / " +
                    (m.fallen_at >= 0 ? std::to_string(m.fallen_at) : std::string("-")) + (is_balanced(m) ? " yes" : " **no**") + " |";
            ct.rows.push_back({double(way), double(h), t.plan.sole.half_width, w, w / om2, double(rest), double(disturbance_registry().index_of(kind.name)), double(built),
                               double(m.polygon_violations), double(inf), double(m.fallen_at), double(m.first_dcm_violation),
                               double(built && is_balanced(m))});
          }
          md += "\n";
        }
    rb.write("section4_h_sweep.csv", "# way: 0 the sole shrunk, 1 W enlarged on the fixed box; generator: 1 constant, 2 flip, 6 square, "
                                     "4 adversarial; fallen_at, dcm_violation: sample, -1 none\n" + ct.to_string());
    const double hc = 1.0 / (om2 * s.delta) - 0.5;
    rb.number("section4.capture_hold_limit", hc);
    md += "\n(`section4_h_sweep.csv`.) Both ways give the same condition for the capture bound to exceed the half-width: "
          "wbar / omega^2 > a with a = (h + 1/2) delta wbar (sole) or wbar = a / ((h + 1/2) delta) (W) is (h + 1/2) omega^2 delta < 1, "
          "i.e. h < " + fmt(hc, 3) + " here: below it no controller holds a constant push, whichever way h was made small, so the "
          "hold rule is judged there only by the non-constant generators. From rest every case fails with infeasible QPs from the "
          "first samples (the reference's CoM already moves towards the first support foot; the hold's sets are built around it): "
          "the paper's Figure 8 is a start on the reference.\n\n";
  }
  md += "### Where the claim of Figure 8 holds\n\n";
  const std::string claim8 = "Figure 8: the restricted IS-MPC balances where the nominal does not";
  claim_map_section(rb, s, "claim_map_fig8_eq18_adversarial", claim8, "eq18", "adversarial",
                    ClaimParameter{"half_width", {0.02, 0.035, 0.05, 0.065}});
  claim_map_section(rb, s, "claim_map_fig8_eq18_tracking_weight", claim8, "eq18", "constant+",
                    ClaimParameter{"tracking_weight", {0.0, 1.0, 100.0, 10000.0}});
  claim_map_section(rb, s, "claim_map_fig8_eq18_start", claim8, "eq18", "constant+", ClaimParameter{"start", {0.0, 1.0}});
}

}  // namespace tubempc::reproduce_detail
