// sets: support functions, Minkowski sums, Pontryagin differences, emptiness, containment,
// zonotope H-representations and vertex enumeration, each against a second computation.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "invariants.hpp"
#include "random_systems.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/exact/certificates.hpp"
#include "tubempc/sets/linear_program.hpp"
#include "tubempc/sets/sets.hpp"

using namespace tubempc;
using tubempc::verify::test_directions;

namespace {
int dim_from(std::uint32_t seed, int max_dim = 6) { return 1 + static_cast<int>(seed % static_cast<unsigned>(max_dim)); }
}  // namespace

RC_GTEST_PROP(Sets, SupportOfMinkowskiSumIsSumOfSupports, (std::uint32_t seed)) {
  const int n = dim_from(seed);
  const Zonotope a = verify::random_zonotope(seed, n, 1 + seed % 7, 0.5, 1.0);
  const Zonotope b = verify::random_zonotope(seed + 1, n, 1 + (seed / 3) % 5, 0.5, 1.0);
  const Zonotope sum = a.minkowski_sum(b);
  const VPolytope va(Box(-Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n)).vertices());
  const VPolytope vb = VPolytope(Box::symmetric(n, 0.5).vertices()).linear_map(Eigen::MatrixXd::Random(n, n));
  const VPolytope vsum = va.minkowski_sum(vb);
  const Eigen::MatrixXd d = test_directions(n, 20, seed);
  for (Eigen::Index j = 0; j < d.cols(); ++j) {
    const Eigen::VectorXd dj = d.col(j);
    RC_ASSERT(std::abs(sum.support(dj) - a.support(dj) - b.support(dj)) <= 1e-12);
    RC_ASSERT(std::abs(vsum.support(dj) - va.support(dj) - vb.support(dj)) <= 1e-12);
  }
}

// The zonotope support formula a'c + sum |a'g_j| against a brute-force maximum over all 2^k sign
// vectors (the two sides of SupportOfMinkowskiSum use the same formula, so that test alone
// cannot catch a wrong formula).
RC_GTEST_PROP(Sets, ZonotopeSupportMatchesBruteForceOverSigns, (std::uint32_t seed)) {
  const int n = dim_from(seed);
  const int k = 1 + static_cast<int>(seed % 9);
  const Zonotope z = verify::random_zonotope(seed, n, k, 0.5, 1.0);
  const Eigen::MatrixXd d = test_directions(n, 10, seed);
  for (Eigen::Index j = 0; j < d.cols(); ++j) {
    const Eigen::VectorXd a = d.col(j);
    double best = -INFINITY;
    for (int signs = 0; signs < (1 << k); ++signs) {
      Eigen::VectorXd v = z.center();
      for (int g = 0; g < k; ++g) v += ((signs >> g) & 1 ? 1.0 : -1.0) * z.generators().col(g);
      best = std::max(best, a.dot(v));
    }
    RC_ASSERT(std::abs(z.support(a) - best) <= 1e-12 * std::max(1.0, std::abs(best)));
  }
}

RC_GTEST_PROP(Sets, LpSupportOfHPolytopeMatchesVertexEnumeration, (std::uint32_t seed)) {
  const int n = 1 + static_cast<int>(seed % 3);
  const HPolytope P = verify::random_polytope(seed, n, 3 + seed % 8);
  const VPolytope V(enumerate_vertices(P));  // CGAL hull: a second algorithm
  const Eigen::MatrixXd d = test_directions(n, 20, seed);
  for (Eigen::Index j = 0; j < d.cols(); ++j) {
    RC_ASSERT(std::abs(P.support(d.col(j)) - V.support(d.col(j))) <= 1e-9);
  }
}

RC_GTEST_PROP(Sets, PontryaginDifferencePlusSubtrahendIsInsideMinuend, (std::uint32_t seed)) {
  const int n = dim_from(seed);
  const HPolytope P = verify::random_polytope(seed, n, 2 * n + 4);
  const Zonotope Q = verify::random_zonotope(seed ^ 0x9e37u, n, 1 + seed % 5, 0.15);
  const HPolytope diff = pontryagin_difference(P, Q);
  RC_ASSERT(!diff.is_empty());
  // (P - Q) + Q subset P: h_{P-Q}(G_i) (an LP) + h_Q(G_i) <= g_i.
  for (Eigen::Index i = 0; i < P.num_constraints(); ++i) {
    const Eigen::VectorXd a = P.G().row(i).transpose();
    RC_ASSERT(diff.support(a) + Q.support(a) <= P.g()(i) + 1e-9);
  }
}

RC_GTEST_PROP(Sets, PontryaginDifferenceWithOriginIsIdentity, (std::uint32_t seed)) {
  const int n = dim_from(seed);
  const HPolytope P = verify::random_polytope(seed, n, n + 3);
  const HPolytope diff = pontryagin_difference(P, Zonotope::point(Eigen::VectorXd::Zero(n)));
  RC_ASSERT(diff.G() == P.G());
  RC_ASSERT(diff.g() == P.g());
}

RC_GTEST_PROP(Sets, BoundedPolytopeMinusItselfIsTheOrigin, (std::uint32_t seed)) {
  const int n = dim_from(seed);
  const HPolytope P = verify::random_polytope(seed, n, n + 3);
  const HPolytope diff = pontryagin_difference(P, P);
  RC_ASSERT(!diff.is_empty());  // {0}, not the empty set
  RC_ASSERT(diff.contains(Eigen::VectorXd::Zero(n), 1e-9));
  const Eigen::MatrixXd d = test_directions(n, 10, seed);
  for (Eigen::Index j = 0; j < d.cols(); ++j) RC_ASSERT(std::abs(diff.support(d.col(j))) <= 1e-8);
}

RC_GTEST_PROP(Sets, ZonotopeHRepresentationHasTheSameSupport, (std::uint32_t seed)) {
  const int n = 1 + static_cast<int>(seed % 4);
  const Zonotope z = verify::random_zonotope(seed, n, n + static_cast<int>(seed % 4), 0.5, 1.0);
  const HPolytope h = z.to_hpolytope();
  const Eigen::MatrixXd d = test_directions(n, 15, seed);
  for (Eigen::Index j = 0; j < d.cols(); ++j) {
    RC_ASSERT(std::abs(h.support(d.col(j)) - z.support(d.col(j))) <= 1e-9);
  }
}

TEST(Sets, EmptinessAndContainment) {
  Eigen::MatrixXd G(2, 1);
  G << 1, -1;
  EXPECT_TRUE(HPolytope(G, Eigen::Vector2d(-1, 0.5)).is_empty());   // x <= -1 and x >= -0.5
  EXPECT_FALSE(HPolytope(G, Eigen::Vector2d(1, -0.5)).is_empty());  // 0.5 <= x <= 1
  EXPECT_THROW(HPolytope(G, Eigen::Vector2d(-1, 0.5)).support(Eigen::VectorXd::Ones(1)), DegenerateSetError);
  const HPolytope unit = Box::symmetric(2, 1.0).to_hpolytope();
  EXPECT_TRUE(is_contained(Box::symmetric(2, 0.5), unit));
  EXPECT_FALSE(is_contained(Box::symmetric(2, 1.1), unit));
  EXPECT_NEAR(containment_margin(unit, Box::symmetric(2, 0.25)), 0.75, 1e-15);
  // Unbounded direction of a half-plane.
  Eigen::MatrixXd Gh(1, 2);
  Gh << 1, 0;
  EXPECT_TRUE(std::isinf(HPolytope(Gh, Eigen::VectorXd::Ones(1)).support(Eigen::Vector2d(0, 1))));
  EXPECT_TRUE(verify::IsContained(Box::symmetric(2, 0.5), unit, 0.0));
  EXPECT_FALSE(verify::IsContained(Box::symmetric(2, 1.5), unit, 0.0));
}

TEST(Sets, BadInputIsATypedError) {
  try {
    Box(Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0.5));
    FAIL();
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("index 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Box(Eigen::Vector2d(0, 1), Eigen::Vector3d(1, 2, 3)), DimensionError);
  EXPECT_THROW(Box(Eigen::Vector2d(0, std::nan("")), Eigen::Vector2d(1, 2)), InvalidValueError);
  try {
    Box::from_center(Eigen::Vector2d(0, 0), Eigen::Vector2d(0.1, -0.1));
    FAIL();
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("centre"), std::string::npos) << e.what();
  }
  EXPECT_THROW(HPolytope(Eigen::MatrixXd::Ones(2, 2), Eigen::VectorXd::Ones(3)), DimensionError);
  EXPECT_THROW(Zonotope(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Ones(3, 2)), DimensionError);
  EXPECT_THROW(Box::symmetric(2, 1).support(Eigen::VectorXd::Ones(3)), DimensionError);
  EXPECT_THROW(Zonotope(Eigen::VectorXd::Zero(2), Eigen::MatrixXd::Ones(2, 1)).to_hpolytope(), DegenerateSetError);
  EXPECT_THROW(pontryagin_difference(Box::symmetric(2, 1).to_hpolytope(), Box::symmetric(3, 1)), DimensionError);
}

TEST(Sets, VertexEnumerationOfABox) {
  const Eigen::MatrixXd V = enumerate_vertices(Box(Eigen::Vector3d(-1, -2, 0), Eigen::Vector3d(1, 2, 3)).to_hpolytope());
  EXPECT_EQ(V.cols(), 8);
  EXPECT_NEAR(V.row(2).maxCoeff(), 3.0, 1e-12);
  EXPECT_THROW(enumerate_vertices(Box::symmetric(4, 1).to_hpolytope()), DimensionError);
}
