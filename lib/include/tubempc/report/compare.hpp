// `tubempc compare`: every registered formulation (formulations/formulation.hpp: the LQR tube,
// the IS-MPC variants and their nominal versions) on one plan and disturbance set: the closed loop
// (true-polygon margin, CoM deviation from the reference, infeasible QPs, QP time median and
// p90), conservatism (the mean width of the restricted ZMP bounds along the horizon; the area of
// the initial (x_c, xdot_c) of the sagittal axis from which the first QP is feasible, on a grid
// around the reference's initial state), and optionally the robustness margins.
#pragma once

#include <string>
#include <vector>

#include "tubempc/report/margins.hpp"

namespace tubempc {

struct CompareOptions {
  bool margins = false;      // add the eq.-scenario-direction margins (slow: a bisection per cell)
  MarginOptions margin_options;
  int feasible_grid = 41;    // points per side of the (x_c, xdot_c) grid
  double grid_position = 0.3, grid_velocity = 1.5;  // half-sizes of the grid (m, m/s)
  bool IsValid(std::string* why) const;
};

struct ComparisonRow {
  std::string formulation, label, source;  // the registry entry's key, label and source
  bool built = false;          // false: the restriction is empty (the formulation does not exist here)
  std::string why_not;
  GaitSummary run;
  double max_com_deviation = 0.0;    // max over samples and axes of |x_c - x_c,ref|
  double mean_width[2] = {0, 0};     // mean restricted ZMP width over samples and horizon steps
  double feasible_area = 0.0;        // m^2/s: the trapezoidal-rule area of the grid points with a feasible first QP
  bool area_is_grid = false;         // every grid point feasible: the area is at least the grid's
  double margin = -1.0;              // the constant-push margin in the scenario's direction (-1: not run)
  // On the robot (plant.kind: mujoco): the touchdowns reached against the plan's, and the worst
  // landing's distance [m] and yaw [rad] from its planned contact (robot/humanoid_gait.hpp).
  bool robot = false;
  int landings = 0, planned_landings = 0;
  double worst_landing = 0.0, worst_landing_yaw = 0.0;
};

struct ComparisonReport {
  std::string plan;
  std::vector<ComparisonRow> rows;
  std::string to_markdown() const;
  std::string to_latex() const;       // booktabs
};

// One row per registered formulation, in the registry's order.
ComparisonReport compare_formulations(const GaitScenario& scenario, const CompareOptions& options = {},
                                      const FormulationRegistry& registry = default_formulations(),
                                      const PlantKindRegistry& plants = default_plant_kinds());
// The Markdown "balanced" cell of a run: "yes" exactly when is_balanced (gait/balance.hpp).
std::string comparison_balanced_cell(const GaitSummary& run);

// The Markdown preamble of compare.md: the command, what the columns mean (balance, conservatism),
// the plans refused and the CoM-height notes (either may be empty), the plant's own sentences
// (PlantKind::report_text of `plants`' entry for the scenario's kind), and the two figures.
std::string comparison_preamble(const std::string& command, const GaitScenario& base, const std::string& refused_plans,
                                const std::string& height_notes, const CompareOptions& options,
                                const PlantKindRegistry& plants = default_plant_kinds());

// The sentence a report adds when its IS-MPCs apply a rule other than the previous plan on an
// infeasible QP (is_mpc.on_infeasible, DESIGN §4), with a leading space; empty for the default.
std::string infeasible_rule_sentence(const GaitScenario& s);

// One scenario in a line (a report of several names each one): its plant kind (and robot), delta,
// N and the W of each axis, e.g. "plant.kind mujoco, robot ../robots/g1/robot.yaml, delta = 0.01 s,
// N = 100, W x [-0.12, 0.12], y [-0.12, 0.12]".
std::string comparison_scenario_text(const GaitScenario& s);

// What a run did, as the outcome figure (compare_outcome.svg) colours it: the restriction empty;
// the simulation diverged; the robot fell; balanced (gait/balance.hpp); or not balanced without
// a fall (the LIP's DCM clause, a robot not at rest after its stand).
enum class ComparisonOutcome { kBalanced = 0, kNotBalanced = 1, kFell = 2, kDiverged = 3, kNotBuilt = 4 };
ComparisonOutcome comparison_outcome(const ComparisonRow& row);

// Several plans: one Markdown document and one LaTeX table with a block per plan.
std::string comparison_markdown(const std::vector<ComparisonReport>& reports, const std::string& header);
std::string comparison_latex(const std::vector<ComparisonReport>& reports);
CsvTable comparison_csv(const std::vector<ComparisonReport>& reports);

// A Markdown table of a Google Benchmark JSON file (`--benchmark_out_format=json`): the machine
// (context), then per benchmark its median and p90 per QP where it counts them, else its time.
// Throws ScenarioError on a file that is not such JSON.
std::string benchmark_table_markdown(const std::string& json_text, const std::string& source);

struct ReportBuilder;
// Two figures (SVG and PDF, data as CSV): the minimum true-polygon ZMP margin and the mean
// restricted lateral width of each formulation, per plan (clustered bars; a formulation whose
// restriction is empty has no bar).
void comparison_figures(const std::vector<ComparisonReport>& reports, ReportBuilder& rb);

}  // namespace tubempc
