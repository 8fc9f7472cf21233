// Uses the installed headers and libraries; exits non-zero if the results are wrong.
#include <tubempc/exact/certificates.hpp>
#include <tubempc/lqr/dare.hpp>
#include <tubempc/sets/reachable_sets.hpp>

#include <iostream>

int main() {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 1.1, 1, 0, 1.3;
  B << 1, 1;
  const auto lqr = tubempc::solve_lqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Constant(1, 1, 0.01));
  const auto F = tubempc::approximate_minimal_rpi(lqr.Phi, Eigen::MatrixXd::Identity(2, 2),
                                                  tubempc::Box::symmetric(2, 0.2), {1e-3});
  const auto cert = tubempc::certify_rinf_condition(F, lqr.Phi);
  std::cout << cert.BriefReport() << "\n";
  return (lqr.spectral_radius < 1.0 && cert.holds()) ? 0 : 1;
}
