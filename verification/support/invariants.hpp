// The mathematical invariants of tubempc as reusable GoogleTest predicates (in the spirit of
// Ceres' manifold_test_utils.h). Each returns an AssertionResult that explains a failure
// with the offending direction and values.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "tubempc/sets/sets.hpp"

namespace tubempc::verify {

// inner subset outer, up to tol on each facet (floating point).
::testing::AssertionResult IsContained(const ConvexSet& inner, const HPolytope& outer, double tol);

// h_A(d) <= h_B(d) + tol(d) for the given unit directions (columns): A subset B if the
// directions are all directions; used as a necessary test of containment for any two sets.
::testing::AssertionResult SupportsAreBelow(const ConvexSet& A, const ConvexSet& B,
                                            const Eigen::MatrixXd& directions, double tol);

// Phi S (+) D W subset S in floating point, through S's H-representation (low dimension).
::testing::AssertionResult IsRobustPositivelyInvariant(const Zonotope& S, const Eigen::MatrixXd& Phi,
                                                       const Eigen::MatrixXd& D, const Box& W,
                                                       double tol);

// `count` random unit directions in R^n (seeded) plus the +-unit vectors.
Eigen::MatrixXd test_directions(int n, int count, unsigned seed);

}  // namespace tubempc::verify
