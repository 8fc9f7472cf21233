// Scenario files (YAML; documented in datasets/README.md). Unknown keys, wrong types and bad
// values are rejected with a ScenarioError whose message starts with the key's path,
// e.g. "mpc.horizon: expected an integer >= 1, got -3".
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "tubempc/io/files.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"
#include "tubempc/sets/sets.hpp"
#include "tubempc/sim/closed_loop.hpp"

namespace tubempc {

struct Scenario {
  std::string name;
  LtiSystem system{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                   Eigen::MatrixXd::Zero(1, 1), TimeDomain::kDiscrete};  // always discrete here
  Bounds output, input, state;
  Box disturbance{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)};
  Eigen::MatrixXd Q, R;                    // LQR weights (also used for Psi with a given F)
  std::optional<Eigen::MatrixXd> feedback;  // a given F instead of the LQR gain
  RestrictedMpcOptions mpc;
  double rinf_epsilon = 1e-6;
  std::optional<Eigen::VectorXd> target_output;
  Eigen::VectorXd x0;
  int steps = 100;
  DisturbanceOptions simulation_disturbance;
};

Scenario parse_scenario(const std::string& yaml_text);
// ScenarioError also for unreadable, non-regular or oversized files.
Scenario load_scenario(const std::filesystem::path& path, std::uintmax_t max_input_bytes = kDefaultMaxInputBytes);

// The pre-stabiliser of a scenario: solve_lqr(A, B, Q, R), or closed_loop_from_gain with F.
LqrSolution scenario_feedback(const Scenario& s);
// The target equilibrium (if target_output is set); ScenarioError naming mpc.target_output when
// it is not strictly inside Y (-) C R_inf and U (-) F R_inf (checked with the RKKM outer
// approximation, so the check is sufficient for the guarantee).
std::optional<Equilibrium> scenario_target(const Scenario& s);
// A RestrictedConstraintMpc built from the scenario, restriction and terminal as given
// unless overridden.
RestrictedConstraintMpc scenario_mpc(const Scenario& s, std::optional<bool> restriction = std::nullopt,
                                     std::optional<bool> terminal = std::nullopt);

}  // namespace tubempc
