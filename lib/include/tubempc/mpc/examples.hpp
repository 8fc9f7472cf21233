// The paper's Section 2.3 restricted MPC, for tests, benchmarks and examples.
#pragma once

#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/examples.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"

namespace tubempc::examples {

// U = [-1, 1], Y = [0.05, 2], |w|_inf <= 0.2, LQR with Q = I, R = 0.01, no terminal tail.
inline RestrictedConstraintMpc section23_mpc(int horizon) {
  const LtiSystem sys = section23_system();
  const LqrSolution lqr = solve_lqr(sys.A(), sys.B(), Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Constant(1, 1, 0.01));
  const Bounds Y{Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 2.0)};
  const Bounds U{Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
  RestrictedMpcOptions o;
  o.horizon = horizon;
  return RestrictedConstraintMpc(sys, lqr, Y, U, Bounds{}, Box::symmetric(2, 0.2), o);
}

}  // namespace tubempc::examples
