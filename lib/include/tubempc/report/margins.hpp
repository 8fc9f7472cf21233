// Robustness margins of the gait formulations (DESIGN §7): for a formulation, a disturbance
// direction and a generator, the largest amplitude wbar for which the closed loop of the true
// system completes the plan with the true ZMP inside the true support polygon at every sample,
// no infeasible QP, and the divergent component within the sole's half-length of the
// reference's. Monotonicity in wbar is not guaranteed: a doubling search brackets the first
// failure, bisection narrows it to the requested relative precision, then a grid below the
// result is re-checked and the first failing grid point (if any) reported beside it. The
// omega margin is the same with the plant's omega* = omega (1 + eps), for each sign of eps.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "tubempc/experiment/gait_experiment.hpp"

namespace tubempc {

struct MarginOptions {
  double relative_precision = 0.01;  // bisection stops at (hi - lo) <= this * lo
  double start = 0.02;               // the doubling search's first amplitude
  double max_amplitude = 10.0;       // stop doubling here (the margin is then ">= max")
  int grid_points = 5;               // checked below the bisection result
  int random_seeds = 20;             // a random cell passes only if every seed does
  int threads = 0;                   // 0: the machine's cores
  bool progress = false;             // a progress line on standard error
  bool IsValid(std::string* why) const;
};

struct MarginCell {
  std::string formulation;          // the registry key
  std::string label;                // the registry label
  std::string direction;            // "eq17", "eq18", "eq19", "omega+", "omega-"
  std::string generator;            // constant+, constant-, flip, random, adversarial (zero for omega)
  double margin = 0.0;              // largest passing amplitude found (0: fails at the start)
  bool unbounded = false;           // passed at max_amplitude
  double grid_failure = -1.0;       // the first grid point below `margin` that fails (-1: none)
  double failing_amplitude = -1.0;  // the smallest amplitude the search saw fail (-1: none)
  int runs = 0;                     // closed loops simulated
  std::string first_failure;        // why the first failing amplitude failed
};

struct MarginTable {
  std::vector<MarginCell> cells;
  double seconds = 0.0;
  int threads = 1;
  std::vector<std::string> formulations;  // the registry keys, in order (the CSV's formulation codes)
  std::string to_markdown() const;
  CsvTable to_csv() const;
  std::string to_json() const;
};

// Whether one closed loop passes: the run is balanced (is_balanced, gait/balance.hpp). `why` gets
// balance_failure's text.
bool margin_run_passes(const GaitSummary& summary, std::string* why);

// Every registered formulation x direction (eqs. 17, 18, 19) x generator, and the omega margins,
// on the scenario's plan and parameters (its disturbance replaced by each push: with_push).
MarginTable robustness_margins(const GaitScenario& scenario, const MarginOptions& options = {},
                               const FormulationRegistry& registry = default_formulations(),
                               const PlantKindRegistry& plants = default_plant_kinds());
// One cell: a registry key, direction eq17 | eq18 | eq19 | omega+ | omega-, generator as in
// experiment/push.hpp (ignored for omega). InvalidValueError / ScenarioError for other names.
MarginCell margin_cell(const GaitScenario& scenario, const std::string& formulation, const std::string& direction,
                       const std::string& generator, const MarginOptions& options = {},
                       const FormulationRegistry& registry = default_formulations(),
                       const PlantKindRegistry& plants = default_plant_kinds());

}  // namespace tubempc
