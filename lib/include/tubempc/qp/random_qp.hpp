// Seeded random strictly convex QPs for tests and benchmarks (a public test utility): each
// instance is a pure function of (seed, options).
#pragma once

#include <cstdint>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

struct RandomQpOptions {
  int min_variables = 1, max_variables = 10;
  bool allow_equalities = true;
  bool allow_degenerate_rows = true;   // duplicate rows, l = u rows, redundant equalities
  double infeasible_probability = 0.15;
  double diagonal_H_probability = 0.3;
  bool IsValid(std::string* why) const {
    auto fail = [&](const std::string& m) {
      if (why) *why = m;
      return false;
    };
    if (min_variables < 1 || max_variables < min_variables)
      return fail("need 1 <= min_variables <= max_variables (" + std::to_string(min_variables) + ", " + std::to_string(max_variables) + ")");
    if (!(infeasible_probability >= 0 && infeasible_probability <= 1)) return fail("infeasible_probability must lie in [0, 1]");
    if (!(diagonal_H_probability >= 0 && diagonal_H_probability <= 1)) return fail("diagonal_H_probability must lie in [0, 1]");
    return true;
  }
};

struct RandomQp {
  QpProblem problem;
  bool constructed_infeasible = false;  // an infeasibility was planted on purpose
  std::string description;              // which features this instance has
};

// Feasible instances are built around a random point x0 (all rows hold at x0); infeasible ones
// plant a contradiction (a row whose lower bound exceeds the upper bound of a parallel row,
// or an l = u row against an equality). Entries are multiples of 1/64 so that every value is
// exact in binary and the exact oracle sees the same numbers.
RandomQp random_qp(std::uint32_t seed, const RandomQpOptions& options = {});

}  // namespace tubempc
