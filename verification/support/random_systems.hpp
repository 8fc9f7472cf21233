// Seeded random problem generators shared by the tests and the benchmarks. Each generator is a
// pure function of its seed, so a counterexample can be replayed from the printed seed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <ostream>
#include <random>

#include "tubempc/sets/sets.hpp"

namespace tubempc::verify {

// A stable closed loop x+ = Phi x + D w with a box W.
struct RandomStableSystem {
  std::uint32_t seed = 0;
  Eigen::MatrixXd Phi;  // n x n, spectral radius = rho
  Eigen::MatrixXd D;    // n x p
  Box W{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)};
  double rho = 0.0;
};

// n states, p disturbances (p = n and D = I when identity_D), spectral radius in [rho_min, rho_max];
// W = [-wbar, wbar] with wbar in [0.05, 1] (+ a centre offset inside the box when offset).
RandomStableSystem random_stable_system(std::uint32_t seed, int n, int p, double rho_min = 0.2,
                                        double rho_max = 0.9, bool identity_D = false,
                                        bool offset = false);

// An open-loop (A, B) with a random A (entries in [-1.5, 1.5]) and B, stabilisable a.s.
struct RandomOpenLoop {
  Eigen::MatrixXd A, B, Q, R;
};
RandomOpenLoop random_open_loop(std::uint32_t seed, int n, int m);

// A bounded full-dimensional H-polytope containing the ball of radius r around 0:
// `rows` random unit normals with offsets in [r, 2r], plus the box [-3r, 3r]^n.
HPolytope random_polytope(std::uint32_t seed, int n, int rows, double r = 1.0);

// A random zonotope with `k` generators of norm <= scale, centre in [-c, c]^n.
Zonotope random_zonotope(std::uint32_t seed, int n, int k, double scale = 0.3, double c = 0.0);

std::ostream& operator<<(std::ostream& os, const RandomStableSystem& s);

}  // namespace tubempc::verify

namespace tubempc::verify {

// A hard restricted-MPC case for the properties: n in 1..6 states, m in 1..3 inputs, q in 1..3
// outputs, p in 1..3 disturbances with D rank-deficient in about a third of the draws (a
// repeated or zero column), W an off-centre box, output, input and state constraints all at
// once (wide enough that the restriction stays non-empty over the horizon), and, when m == q,
// a target equilibrium in about half of the draws.
struct RandomMpcCase {
  std::uint32_t seed = 0;
  Eigen::MatrixXd A, B, C, D, Q, R;
  Box W{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1)};
  Eigen::VectorXd y_lower, y_upper, u_lower, u_upper, x_lower, x_upper;
  bool with_target = false;
  Eigen::VectorXd target_output;
  int horizon = 5;
};
RandomMpcCase random_mpc_case(std::uint32_t seed);
std::ostream& operator<<(std::ostream& os, const RandomMpcCase& c);

}  // namespace tubempc::verify
