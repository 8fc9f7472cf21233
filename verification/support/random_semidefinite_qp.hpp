// Seeded convex QPs whose H is positive semidefinite and singular (rank 0 to n - 1), for the
// dense method's proximal loop (qp/proximal_qp_solver.hpp), with what makes them hard drawn
// on purpose: rank 0 (an LP), f with components in H's null space (the flat directions have
// a slope) or in its range only (a whole face of minimisers), equalities that remove some null
// directions, one- and two-sided rows, and near-degenerate scales.
// Every number is a small integer times a power of two, so H = V V' is exactly positive
// semidefinite and the relations below hold exactly (the exact oracle sees the same problem).
//   bounded:    x0 is feasible and a box x0 +- [0.5, 3] bounds every variable: an optimum exists;
//   unbounded:  an integer d with H d = 0, f'd < 0, E d = 0 and every row's normal either
//               orthogonal to d (two-sided) or one-sided with a'd of the side that lets x0 + t d
//               stay feasible: x0 + t d is feasible for t >= 0 and the objective falls linearly.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc::verify {

struct SemidefiniteQpCase {
  QpProblem problem;
  int rank = 0;
  bool unbounded = false;
  Eigen::VectorXd feasible_point;  // x0
  Eigen::VectorXd ray;             // unbounded: the constructed d
  std::string description;
};

SemidefiniteQpCase random_semidefinite_qp(std::uint32_t seed, int min_n, int max_n, bool unbounded);

// A centroidal MPC QP of a quadruped (the kind on which the dense solver refused
// SINGULAR_HESSIAN before): the CoM's position and velocity (3 + 3) over `horizon` steps of dt,
// x_{k+1} = x_k + dt v_k, v_{k+1} = v_k + dt (sum_legs f / m + g) as equalities, four feet's
// forces (3 each) in a linearised friction pyramid |f_x|, |f_y| <= mu f_z, 0 <= f_z <= f_max, and
// a cost on the CoM's tracking error only: the forces have zero weight, so H is singular.
// Variables per step: 6 states + 12 forces.
QpProblem centroidal_quadruped_qp(int horizon, double force_weight = 0.0);

}  // namespace tubempc::verify
