// Reachable sets R_j and the RKKM05 outer approximation of R_inf on random stable systems.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "invariants.hpp"
#include "random_systems.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/exact/certificates.hpp"
#include "tubempc/sets/linear_program.hpp"
#include "tubempc/sets/reachable_sets.hpp"

using namespace tubempc;
using tubempc::verify::test_directions;

namespace {
// Independent tail bound: Phi = V diag(l) V^{-1} gives |Phi^n|_2 <= kappa(V) rho^n, so
// h_{R_inf}(a) - h_{R_j}(a) <= kappa rho^j / (1 - rho) |a|_2 sum_i wbar_i |D_i|_2.
double tail_bound(const verify::RandomStableSystem& s, const Eigen::VectorXd& a, int j) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(s.Phi);
  const Eigen::MatrixXcd V = es.eigenvectors();
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(V);
  const double kappa = svd.singularValues()(0) / svd.singularValues()(V.cols() - 1);
  double w = 0;
  for (Eigen::Index i = 0; i < s.D.cols(); ++i) w += s.W.radius()(i) * s.D.col(i).norm();
  return kappa * std::pow(s.rho, j) / (1 - s.rho) * a.norm() * w * (1 + 1e-9) + 1e-12;
}

verify::RandomStableSystem system_for(std::uint32_t seed) {
  const int n = 1 + static_cast<int>(seed % 6);
  const int p = 1 + static_cast<int>((seed / 6) % static_cast<unsigned>(n));
  return verify::random_stable_system(seed, n, p, 0.2, 0.85, (seed / 36) % 2 == 0);
}
}  // namespace

RC_GTEST_PROP(ReachableSets, SequenceIsNestedAndMatchesZonotope, (std::uint32_t seed)) {
  const auto s = system_for(seed);
  RC_LOG() << s;
  const ReachableSetSequence R(s.Phi, s.D, s.W);
  const int n = static_cast<int>(s.Phi.rows());
  const Eigen::MatrixXd d = test_directions(n, 10, seed);
  for (Eigen::Index k = 0; k < d.cols(); ++k) {
    const auto& h = R.support_sequence(d.col(k), 30);
    RC_ASSERT(h[0] == 0.0);
    for (int j = 0; j < 30; ++j) RC_ASSERT(h[size_t(j)] <= h[size_t(j + 1)] + 1e-15);
    // The cached prefix sums agree with the explicit zonotope R_j.
    RC_ASSERT(std::abs(h[12] - R.set(12).support(d.col(k))) <= 1e-12 * std::max(1.0, h[12]));
  }
}

RC_GTEST_PROP(ReachableSets, RinfApproximationIsCertifiedAndCloseToRj, (std::uint32_t seed)) {
  const auto s = system_for(seed);
  RC_LOG() << s;
  const int n = static_cast<int>(s.Phi.rows());
  const double eps = 1e-4;
  const RinfApproximation F = approximate_minimal_rpi(s.Phi, s.D, s.W, {eps});
  RC_LOG() << "s=" << F.s << " alpha=" << F.alpha << " eps=" << F.epsilon << " eta=" << F.eta;
  RC_ASSERT(F.epsilon <= eps);
  RC_ASSERT(F.alpha < 1.0);
  // Exact: the RKKM condition (proves F RPI by RKKM05 Thm 1).
  const Certificate cert = certify_rinf_condition(F, s.Phi);
  RC_LOG() << cert.BriefReport();
  RC_ASSERT(cert.holds());
  // Exact: the d-invariance of F itself through its facets, where they are few.
  if (n <= 2 && F.set.num_generators() <= 200) {
    const Certificate direct = certify_d_invariance(F.set, s.Phi, s.D, s.W);
    RC_LOG() << direct.BriefReport();
    RC_ASSERT(direct.holds());
  }
  // R_j subset F subset R_inf (+) eps B_inf, and R_inf within the tail bound of R_j.
  const ReachableSetSequence R(s.Phi, s.D, s.W);
  const Eigen::MatrixXd d = test_directions(n, 15, seed);
  const int J = 400;
  for (Eigen::Index k = 0; k < d.cols(); ++k) {
    const Eigen::VectorXd a = d.col(k);
    const double hF = F.set.support(a);
    const auto& h = R.support_sequence(a, J);
    RC_ASSERT(h[J] <= hF + 1e-12);
    RC_ASSERT(hF <= h[J] + tail_bound(s, a, J) + eps * a.lpNorm<1>() + 1e-12);
    for (int j : {0, 1, 2, 5, 10, 20}) {
      RC_ASSERT(h[J] - h[size_t(j)] <= tail_bound(s, a, j));
    }
  }
}

RC_GTEST_PROP(ReachableSets, RinfApproximationHandlesRankDeficientDAndOffsetW, (std::uint32_t seed)) {
  const int n = 2 + static_cast<int>(seed % 3);
  auto s = verify::random_stable_system(seed, n, 1, 0.2, 0.85, false, true);  // one column D
  RC_LOG() << s;
  const RinfApproximation F = approximate_minimal_rpi(s.Phi, s.D, s.W, {1e-3});
  RC_ASSERT(F.eta > 0.0);
  RC_ASSERT(F.epsilon <= 1e-3);
  RC_ASSERT(certify_rinf_condition(F, s.Phi).holds());
  // Offset W: F is centred at (I - Phi)^{-1} D m, and R_j shifts likewise.
  const ReachableSetSequence R(s.Phi, s.D, s.W);
  const Eigen::MatrixXd d = test_directions(n, 10, seed);
  for (Eigen::Index k = 0; k < d.cols(); ++k) {
    RC_ASSERT(R.support(d.col(k), 400) <= F.set.support(d.col(k)) + 1e-9);
    RC_ASSERT(F.set.support(d.col(k)) <= R.support(d.col(k), 400) + 1e-3 * d.col(k).lpNorm<1>() + 1e-9);
  }
  if (n == 2) RC_ASSERT(verify::IsRobustPositivelyInvariant(F.set, s.Phi, s.D, s.W, 1e-9));
}

TEST(ReachableSets, RestrictedBoundsFollowTheSupports) {
  Eigen::MatrixXd Phi(2, 2);
  Phi << 0.5, 0.1, 0.0, 0.4;
  const ReachableSetSequence R(Phi, Eigen::MatrixXd::Identity(2, 2), Box::symmetric(2, 0.2));
  const Eigen::MatrixXd C = Eigen::RowVector2d(1, 0);
  const RestrictedBounds b = restricted_bounds(R, C, Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 2.0), 5);
  EXPECT_EQ(b.upper(0, 0), 2.0);
  EXPECT_EQ(b.lower(0, 0), 0.05);
  // n = 1: h_{C D W}(1) = 0.2; n = 2: + h(C Phi W) = 0.2 (0.5 + 0.1)
  EXPECT_NEAR(b.upper(1, 0), 2.0 - 0.2, 1e-15);
  EXPECT_NEAR(b.upper(2, 0), 2.0 - 0.2 - 0.2 * 0.6, 1e-15);
  EXPECT_NEAR(b.lower(2, 0), 0.05 + 0.2 + 0.2 * 0.6, 1e-15);
  EXPECT_EQ(b.first_empty_step(), -1);
  const RestrictedBounds tight = restricted_bounds(R, C, Eigen::VectorXd::Constant(1, -0.1), Eigen::VectorXd::Constant(1, 0.1), 5);
  EXPECT_EQ(tight.first_empty_step(), 1);
}

TEST(ReachableSets, BadInputIsATypedError) {
  Eigen::MatrixXd unstable(2, 2);
  unstable << 1.1, 0, 0, 0.5;
  try {
    approximate_minimal_rpi(unstable, Eigen::MatrixXd::Identity(2, 2), Box::symmetric(2, 0.1));
    FAIL();
  } catch (const NotSchurError& e) {
    EXPECT_NE(std::string(e.what()).find("1.1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReachableSetSequence(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(3, 3), Box::symmetric(3, 1)),
               DimensionError);
  EXPECT_THROW(ReachableSetSequence(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(2, 2), Box::symmetric(3, 1)),
               DimensionError);
  const Eigen::MatrixXd half = 0.5 * Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(approximate_minimal_rpi(half, Eigen::MatrixXd::Identity(2, 2), Box::symmetric(2, 0.1), {-1.0}), InvalidValueError);
  Eigen::MatrixXd nanPhi = half;
  nanPhi(0, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ReachableSetSequence(nanPhi, Eigen::MatrixXd::Identity(2, 2), Box::symmetric(2, 1)), InvalidValueError);
}

// The set approximate_minimal_rpi returns is certified RPI exactly, for n up to 6, with
// rank-deficient D (p < n: the eta inflation) and off-centre W; and a set half as large (then smaller than the minimal RPI set R_inf in some direction) is not.
RC_GTEST_PROP(ReachableSets, TheReturnedOuterApproximationIsCertifiedRpiUpToSixStates, ()) {
  const int n = *rc::gen::inRange(1, 7);
  const int p = *rc::gen::inRange(1, n + 1);
  const auto seed = *rc::gen::arbitrary<std::uint32_t>();
  const auto s = verify::random_stable_system(seed, n, p, 0.2, 0.9, false, true);
  RC_LOG() << s;
  const RinfApproximation F = approximate_minimal_rpi(s.Phi, s.D, s.W, {1e-4});
  RC_LOG() << "s=" << F.s << " alpha=" << F.alpha << " eta=" << F.eta;
  const Certificate cert = certify_returned_rinf(F, s.Phi, s.D, s.W);
  RC_LOG() << cert.BriefReport();
  RC_ASSERT(cert.holds());
  RinfApproximation shrunk = F;
  shrunk.set = Zonotope(F.set.center(), 0.5 * F.set.generators());
  RC_ASSERT(!certify_returned_rinf(shrunk, s.Phi, s.D, s.W).holds());
}

// Found by the nightly seed 20261213 (case 497 of the property above and its shrinks): D W is
// a thin set in R^5 (a column of D has an entry of 1.3e-5; the inflation eta ~ 1e-5), and the
// LP over its exact H-representation (70 or 140 facets) declared a direction unbounded (a
// degenerate dual, or a drifted phase 1) or returned a support below the zonotope's (a drifted
// tableau). Now the LP's support equals the zonotope's closed-form support in every +-e_i and
// in random directions, and the returned R_inf approximation is certified.
TEST(ReachableSets, ThinDisturbanceSetsOfTheNightlySeedAreCertified) {
  for (const auto& [p, seed] : {std::pair{2, 336181606u}, std::pair{3, 336181606u}, std::pair{3, 336181526u}}) {
    const auto s = verify::random_stable_system(seed, 5, p, 0.2, 0.9, false, true);
    const RinfApproximation F = approximate_minimal_rpi(s.Phi, s.D, s.W, {1e-4});
    const Zonotope WD(Eigen::VectorXd::Zero(5), F.inflated_disturbance_generators);
    const HPolytope& h = F.inflated_disturbance_hrep;
    const Eigen::MatrixXd directions = test_directions(5, 40, 11);  // with every +-e_i
    for (Eigen::Index c = 0; c < directions.cols(); ++c) {
      const Eigen::VectorXd d = directions.col(c);
      const LpResult lp = maximize_linear(h.G(), h.g(), d);
      ASSERT_EQ(lp.status, LpStatus::kOptimal) << "p " << p << " seed " << seed << " direction " << d.transpose();
      EXPECT_NEAR(lp.value, WD.support(d), 1e-9 * std::max(1.0, WD.support(d)))
          << "p " << p << " seed " << seed << " direction " << d.transpose();
    }
    const Certificate cert = certify_returned_rinf(F, s.Phi, s.D, s.W);
    EXPECT_TRUE(cert.holds()) << "p " << p << " seed " << seed << ": " << cert.BriefReport();
  }
}
