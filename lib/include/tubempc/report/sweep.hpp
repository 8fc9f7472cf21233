// `tubempc sweep GRID.yaml`: closed loops over a grid of parameters (documented in
// datasets/README.md), parallel over the cores of one machine, split across machines by
// `--shard i/n` (cells with index % n == i), resumable (each finished cell is written atomically
// as DIR/cells/cell_INDEX.csv and skipped when the sweep is run again), and `tubempc merge`
// joining shard folders into the table an unsharded run writes. The table holds deterministic
// results only (no timings), so that merged and unsharded tables are byte-identical.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/margins.hpp"

namespace tubempc {

struct SweepGrid {
  GaitScenario base;
  std::vector<double> wbar{0.12}, omega_error{0.0}, delta{0.01};
  std::vector<int> horizon{100};
  std::vector<GaitFormulation> formulation{GaitFormulation::kLqrTube};
  std::vector<std::string> plan_names;   // "(scenario)" for the base's plan, or standard names / files
  std::vector<PlanePlan> plans;
  std::vector<std::string> direction{"eq19"};   // eq17 | eq18 | eq19
  std::vector<std::string> generator{"random"};  // constant+ | constant- | alternating | random | adversarial
  std::string text_hash;                   // of the grid file: shards of different grids are not merged
  std::size_t size() const;
};

// Throws ScenarioError naming the key. `base_dir` resolves the scenario and plan files.
SweepGrid parse_sweep_grid(const std::string& yaml_text, const std::filesystem::path& base_dir);
SweepGrid load_sweep_grid(const std::filesystem::path& path);

struct SweepOptions {
  int shard = 0, shards = 1;
  int threads = 0;        // 0: the machine's cores
  bool progress = false;  // a progress line on standard error
};

struct SweepRun {
  std::size_t cells_total = 0, cells_in_shard = 0, cells_run = 0, cells_skipped = 0;
  double seconds = 0.0;
};

// Runs the shard's cells not yet in dir/cells, then writes dir/sweep_shard_I_of_N.csv (or
// dir/sweep.csv for one shard) from the cell files. dir is created if needed.
SweepRun run_sweep(const SweepGrid& grid, const std::filesystem::path& dir, const SweepOptions& options);

// Joins the cell files of the folders (every cell exactly once, the same grid) into out/sweep.csv.
// Throws InvalidValueError naming missing or duplicated cells, or a different grid.
void merge_sweeps(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

}  // namespace tubempc
