// Gait scenario files (YAML, `kind: gait`; documented in datasets/README.md): the model (CoM
// height, g), sampling (delta, N), a plan (a file, one of the standard plans, or a generator),
// the formulation and its weights, the disturbance on each axis, the plant's omega* and the
// tube's bound. Errors are ScenarioErrors naming the key path.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "tubempc/gait/is_mpc_gait.hpp"
#include "tubempc/gait/lqr_tube_gait.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

struct GaitAxisDisturbance {
  double lower = 0.0, upper = 0.0;
  DisturbanceOptions generator;  // kind, seed, vertex (bit 0: upper)
};

struct GaitScenario {
  std::string name;
  PlanePlan plan;
  std::string plan_source;         // "file PATH", "standard NAME" or "generator ..."
  double com_height = 0.0;         // the model's h (default: the plan's)
  bool com_height_from_plan = true;  // false: model.com_height was stated
  double gravity = 9.81;
  double delta = 0.01;
  int horizon = 100;
  std::string formulation = "lqr-tube";  // or "is-mpc"
  LqrTubeOptions lqr;              // weights and restriction (horizon copied from `horizon`)
  IsMpcGaitOptions is_mpc;         // formulation is-mpc: Psi, beta, tail (restriction from `restriction`)
  Eigen::Vector3d D = Eigen::Vector3d(0, 0.01, 0);  // as given
  bool continuous_disturbance = false;               // D in continuous time (eqs. 17-18)
  GaitAxisDisturbance axis[2];
  double plant_omega_scale = 1.0;  // omega* = omega * scale (plant.omega_scale or plant.com_height)
  std::optional<double> tube_omega_error;  // the tube's W from omega (1 +- e) (DESIGN §5) instead
  double dcm_limit = 0.0;          // 0: twice the sole's half-length (see build_gait_experiment)
  double fall_distance = 1.0;
  double omega() const;
};

// `base_dir` resolves a relative plan.file. Throws ScenarioError naming the key.
GaitScenario parse_gait_scenario(const std::string& yaml_text, const std::filesystem::path& base_dir = ".");
GaitScenario load_gait_scenario(const std::filesystem::path& path, std::uintmax_t max_input_bytes = kDefaultMaxInputBytes);
// The scenario with another plan (sweep grids, compare --plans): one rule for every command —
// the model's CoM height is the scenario's model.com_height when it states one, else the new
// plan's own; the caller reports a plan whose stated height is not the one used.
GaitScenario scenario_on_plan(const GaitScenario& base, const PlanePlan& plan, const std::string& source);
// True when the file's top level has `kind: gait` (the other scenarios are LTI ones).
bool is_gait_scenario_text(const std::string& yaml_text);

// A gait scenario made runnable: the sampled plan, the two axis controllers and the plant.
struct GaitExperiment {
  SampledPlan plan;
  AxisDisturbance tube_disturbance[2];  // what the restriction uses
  std::optional<OmegaUncertaintyBound> omega_bound;
  std::unique_ptr<GaitAxisController> x, y;
  GaitPlant plant;
  // The formulation's axis objects (one pair is null).
  LqrTubeAxis* lqr(int axis) const { return dynamic_cast<LqrTubeAxis*>(axis == 0 ? x.get() : y.get()); }
  IsMpcAxis* is_mpc(int axis) const { return dynamic_cast<IsMpcAxis*>(axis == 0 ? x.get() : y.get()); }
};
// Throws DegenerateSetError (where the restriction empties) or ScenarioError (unsupported
// formulation). `restriction` overrides the scenario's.
GaitExperiment build_gait_experiment(const GaitScenario& s, std::optional<bool> restriction = std::nullopt);

}  // namespace tubempc
