// Closed-loop simulation of the restricted-constraint MPC on the true system
// x+ = A x + B u + D w with disturbance generators, a per-step log and a summary.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "tubempc/io/files.hpp"
#include "tubempc/sim/disturbance_source.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"

namespace tubempc {

struct ClosedLoopStep {
  int k = 0;
  Eigen::VectorXd x, y, u, c0, w;
  MpcStatus status = MpcStatus::kNotRun;
  int iterations = 0;
  double solve_time = 0.0;
  double output_margin = 0.0, input_margin = 0.0;  // min distance to Y, U (< 0: violated)
};

struct ClosedLoopSummary {
  int steps = 0;
  int output_violations = 0, input_violations = 0, state_violations = 0;
  int infeasible_steps = 0;
  bool infeasible_initial_state = false;
  std::string first_infeasibility;  // the MPC's message at the first infeasible step
  double worst_output_margin = 0.0, worst_input_margin = 0.0, worst_state_margin = 0.0;
  double final_output = 0.0;        // y_0 of the last step (first output)
  std::string to_json() const;
};

struct ClosedLoopResult {
  std::vector<ClosedLoopStep> log;
  ClosedLoopSummary summary;
  CsvTable to_csv() const;
};

// Runs `steps` steps from x0. Rule for a step whose QP is infeasible (or hits max iterations):
// apply the previous plan shifted by one step (c = previous c_1, ..., then 0: the LQR alone)
// and record the status; the simulation goes on. A violation is a margin below -1e-9.
ClosedLoopResult simulate_closed_loop(RestrictedConstraintMpc& mpc, const Eigen::VectorXd& x0, int steps,
                                      DisturbanceGenerator& disturbance);

// min_i min(v_i - lower_i, upper_i - v_i); +inf for empty bounds.
double bounds_margin(const Bounds& b, const Eigen::VectorXd& v);

// The LTI loop's adversary (DisturbanceGenerator::next): how bad w is from (x, u), the smallest
// margin of the next output y+ = C (A x + B u + D w) and state to their bounds, negated.
std::function<double(const Eigen::VectorXd&)> lti_badness(const LtiSystem& sys, const Eigen::VectorXd& x,
                                                          const Eigen::VectorXd& u, const Bounds& output, const Bounds& state);

}  // namespace tubempc
