// `tubempc sweep GRID.yaml`: closed loops over a grid of parameters (documented in
// datasets/README.md), parallel over the cores of one machine, split across machines by
// `--shard i/n` (cells with index % n == i), resumable (each finished cell is written atomically
// as DIR/cells/cell_INDEX.csv and skipped when the sweep is run again), and `tubempc merge`
// joining shard folders into the table an unsharded run writes. The table holds deterministic
// results only (no timings), so that merged and unsharded tables are byte-identical.
//
// A cell file is "# tubempc sweep cell INDEX grid IDENTITY" and the cell's row. The identity
// hashes the grid's text, the parsed base scenario (with its plan and every included file's
// values), every plan of the grid and the program's version, so that an edited scenario is a new
// grid. On resume a cell file that is not this grid's cell INDEX (another identity or index, a
// row whose grid coordinates or shape are wrong, garbage) is redone and named; merge refuses it
// by name, and refuses a cell that two folders both hold.
//
// The model's CoM height in a cell (one rule for sweep and compare, scenario_on_plan): the base
// scenario's model.com_height when it states one, else the plan's own; a plan whose height
// differs from the one used is listed in SweepGrid::notes.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/margins.hpp"
#include "tubempc/report/robot_pushes.hpp"

namespace tubempc {

// `measure: robot-push-margin` (a base scenario on the robot, plant.kind: mujoco): each cell is the
// push-margin search of report/robot_pushes.hpp (robot_push_cell) for a plan x formulation x
// push_direction x push_phase (grid keys; `push: {step, duration, precision}` the options), the
// table's columns index, plan, formulation, push_direction, push_phase, horizon, delta,
// walks_unpushed, margin, unbounded, grid_failure, failing_impulse, runs, lip_margin,
// lip_unbounded, lip_runs; grid.id then reads "IDENTITY CELLS robot-push-margin".
enum class SweepMeasure { kRun, kRobotPushMargin };

struct SweepGrid {
  GaitScenario base;
  SweepMeasure measure = SweepMeasure::kRun;
  std::vector<std::string> push_direction{"forward"}, push_phase{"mid-single-support"};
  RobotPushOptions push;  // measure: robot-push-margin (threads: 1 per cell, the sweep's pool runs the cells)
  std::vector<double> wbar{0.12}, omega_error{0.0}, delta{0.01};
  std::vector<int> horizon{100};
  std::vector<std::string> formulation{"lqr-tube"};  // registry keys
  const FormulationRegistry* registry = &default_formulations();  // where the keys are looked up
  const PlantKindRegistry* plants = &default_plant_kinds();        // where plant.kind is looked up
  std::vector<std::string> plan_names;   // "(scenario)" for the base's plan, or standard names / files
  std::vector<PlanePlan> plans;
  std::vector<std::string> direction{"eq19"};   // eq17 | eq18 | eq19
  std::vector<std::string> generator{"random"};  // constant+ | constant- | flip | random | adversarial
  std::string identity;                    // see above: shards of different grids are not merged
  std::vector<std::string> notes;          // plans whose own CoM height is not the one used
  std::size_t size() const;
  // The work of the whole grid: the sum over cells of samples x (N + 1) (the closed loop's cost
  // grows with both; about 1e-7 s per unit on one core here (LQR tube 0.9e-7, IS-MPC 1.7e-7,
  // measured on small grids of straight_10; hard cells with many infeasible QPs cost more)).
  double estimated_work() const;
};

// Throws ScenarioError naming the key. `base_dir` resolves the scenario and plan files; the
// formulation keys are checked against `registry`, the base scenario's plant.kind against `plants`
// (both must outlive the grid).
SweepGrid parse_sweep_grid(const std::string& yaml_text, const std::filesystem::path& base_dir,
                           const FormulationRegistry& registry = default_formulations(),
                           const PlantKindRegistry& plants = default_plant_kinds());
SweepGrid load_sweep_grid(const std::filesystem::path& path, const FormulationRegistry& registry = default_formulations(),
                          const PlantKindRegistry& plants = default_plant_kinds());

// Cell `index` of the grid (cells are numbered with the plan slowest and push_phase fastest):
// its scenario (the base on the cell's plan, formulation, horizon, delta, push and omega error),
// and its row of sweep.csv, computed now (what `run_sweep` writes for it; the Python module's
// sweep cells). InvalidValueError for an index beyond the grid.
GaitScenario sweep_cell_scenario(const SweepGrid& grid, std::size_t index);
std::string sweep_cell_row(const SweepGrid& grid, std::size_t index);
// The header of sweep.csv for the grid's measure.
std::string sweep_header(SweepMeasure measure);

// A cell's result fields (built = 1): balanced (is_balanced), polygon violations, min margin, max
// DCM error, infeasible QPs, samples, fallen_at.
std::string sweep_result_fields(const GaitSummary& m);

struct SweepOptions {
  int shard = 0, shards = 1;
  int threads = 0;        // 0: the machine's cores
  bool progress = false;  // a progress line on standard error
  double max_work = 3.6e10; // refuse a shard whose estimated_work() / shards exceeds this (about 1 h)
  bool IsValid(std::string* why) const;
};

struct SweepRun {
  std::size_t cells_total = 0, cells_in_shard = 0, cells_run = 0, cells_skipped = 0;
  int threads = 1;
  std::vector<std::string> redone;  // "FILE: why" for each cell file that was invalid and redone
  double seconds = 0.0;
};

// Runs the shard's cells not yet in dir/cells, then writes dir/sweep_shard_I_of_N.csv (or
// dir/sweep.csv for one shard) from the cell files. dir is created if needed.
SweepRun run_sweep(const SweepGrid& grid, const std::filesystem::path& dir, const SweepOptions& options);

// The row of a cell file when it is cell `index` of the grid `identity` (header, index, 17
// fields (16 for measure: robot-push-margin), numbers where numbers belong), else "" with *why saying what is wrong (also the fuzz
// target's entry point).
std::string check_sweep_cell(const std::string& content, const std::string& identity, std::size_t index, std::string* why,
                             SweepMeasure measure = SweepMeasure::kRun);

// Joins the cell files of the folders (every cell exactly once, the same grid) into out/sweep.csv.
// Throws InvalidValueError naming missing or duplicated cells, or a different grid.
void merge_sweeps(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

}  // namespace tubempc
