#include "invariants.hpp"

#include <random>
#include <sstream>

namespace tubempc::verify {

::testing::AssertionResult IsContained(const ConvexSet& inner, const HPolytope& outer, double tol) {
  for (Eigen::Index i = 0; i < outer.num_constraints(); ++i) {
    const Eigen::VectorXd a = outer.G().row(i).transpose();
    const double h = inner.support(a);
    if (h > outer.g()(i) + tol * std::max(1.0, a.norm())) {
      return ::testing::AssertionFailure() << "facet " << i << " a = " << a.transpose()
                                           << ": h_inner(a) = " << h << " > g = " << outer.g()(i);
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult SupportsAreBelow(const ConvexSet& A, const ConvexSet& B,
                                            const Eigen::MatrixXd& directions, double tol) {
  for (Eigen::Index j = 0; j < directions.cols(); ++j) {
    const double ha = A.support(directions.col(j)), hb = B.support(directions.col(j));
    if (ha > hb + tol) {
      return ::testing::AssertionFailure() << "direction " << directions.col(j).transpose()
                                           << ": h_A = " << ha << " > h_B = " << hb << " + " << tol;
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult IsRobustPositivelyInvariant(const Zonotope& S, const Eigen::MatrixXd& Phi,
                                                       const Eigen::MatrixXd& D, const Box& W,
                                                       double tol) {
  const HPolytope H = S.to_hpolytope();
  const Zonotope image = S.linear_map(Phi).minkowski_sum(W.to_zonotope().linear_map(D));
  return IsContained(image, H, tol);
}

Eigen::MatrixXd test_directions(int n, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0, 1);
  Eigen::MatrixXd d(n, count + 2 * n);
  for (int j = 0; j < count; ++j) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = nd(rng);
    d.col(j) = v.normalized();
  }
  d.rightCols(2 * n) << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
  return d;
}

}  // namespace tubempc::verify
