// exact: rational certificates accept what holds and reject what does not.
#include <gtest/gtest.h>

#include "invariants.hpp"
#include "random_systems.hpp"
#include "tubempc/exact/certificates.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/lqr/dare.hpp"

using namespace tubempc;

TEST(Exact, DInvarianceOfRinfAndFailureOfAShrunkCopy) {
  const auto s = verify::random_stable_system(7, 2, 2, 0.5, 0.8, true);
  const RinfApproximation F = approximate_minimal_rpi(s.Phi, s.D, s.W, {1e-3});
  const Certificate ok = certify_d_invariance(F.set, s.Phi, s.D, s.W);
  EXPECT_TRUE(ok.holds()) << ok.BriefReport();
  EXPECT_GE(ok.worst_margin, 0.0);
  // Every RPI set contains R_inf, and F is within 1e-3 of it: 0.9 F cannot be RPI.
  const Certificate bad = certify_d_invariance(F.set.scaled(0.9), s.Phi, s.D, s.W);
  EXPECT_FALSE(bad.holds()) << bad.BriefReport();
  EXPECT_LT(bad.worst_margin, 0.0);
  // The H-polytope route (exact LPs) on a slightly enlarged H-representation agrees.
  const HPolytope H = F.set.scaled(1.01).to_hpolytope();
  EXPECT_TRUE(certify_d_invariance(H, s.Phi, s.D, s.W).holds());
  const HPolytope Hs = F.set.scaled(0.9).to_hpolytope();
  EXPECT_FALSE(certify_d_invariance(Hs, s.Phi, s.D, s.W).holds());
}

TEST(Exact, RinfConditionRejectsATooSmallAlpha) {
  const auto s = verify::random_stable_system(11, 3, 3, 0.5, 0.8, true);
  RinfApproximation F = approximate_minimal_rpi(s.Phi, s.D, s.W, {1e-4});
  EXPECT_TRUE(certify_rinf_condition(F, s.Phi).holds());
  F.alpha *= 0.5;  // Phi^s W subset alpha W cannot hold for half the minimal alpha
  EXPECT_FALSE(certify_rinf_condition(F, s.Phi).holds());
}

TEST(Exact, ContainmentCertificates) {
  const HPolytope unit = Box::symmetric(2, 1.0).to_hpolytope();
  EXPECT_TRUE(certify_containment(Box::symmetric(2, 1.0).to_zonotope(), unit).holds());  // touching
  const Certificate c = certify_containment(Box::symmetric(2, 1.0 + 1e-15).to_zonotope(), unit);
  EXPECT_FALSE(c.holds()) << c.BriefReport();  // exact: a 1e-15 violation is seen
  EXPECT_TRUE(certify_containment(Box::symmetric(2, 0.5).to_hpolytope(), unit).holds());
  EXPECT_FALSE(certify_containment(Box::symmetric(2, 2.0).to_hpolytope(), unit).holds());
  Certificate none;
  EXPECT_EQ(none.status, Certificate::Status::kNotRun);
}

TEST(Exact, LipRinfCertificate) {
  // The 3-state LIP closed by LQR with the paper's Sec. 3.2 disturbance D = [0; 0.01; 0].
  const double omega = lip_omega(9.81, 0.8), dt = 0.01;
  const LtiSystem lip = lip_discrete_closed_form(omega, dt, Eigen::Vector3d(0, 0.01, 0));
  const LqrSolution lqr = solve_lqr(lip.A(), lip.B(), Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Constant(1, 1, 1.0));
  const RinfApproximation F = approximate_minimal_rpi(lqr.Phi, lip.D(), Box::symmetric(1, 0.12), {1e-5});
  EXPECT_GT(F.eta, 0.0);
  const Certificate c = certify_rinf_condition(F, lqr.Phi);
  EXPECT_TRUE(c.holds()) << c.BriefReport();
}
