// Uses the installed headers and libraries; exits non-zero if the results are wrong.
#include <tubempc/exact/certificates.hpp>
#include <tubempc/lqr/dare.hpp>
#include <tubempc/model/examples.hpp>
#include <tubempc/sets/reachable_sets.hpp>

#include <iostream>

int main() {
  const tubempc::LtiSystem sys = tubempc::examples::section23_system();
  const auto lqr = tubempc::solve_lqr(sys.A(), sys.B(), Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Constant(1, 1, 0.01));
  const auto F = tubempc::approximate_minimal_rpi(lqr.Phi, Eigen::MatrixXd::Identity(2, 2),
                                                  tubempc::Box::symmetric(2, 0.2), {1e-3});
  const auto cert = tubempc::certify_rinf_condition(F, lqr.Phi);
  std::cout << cert.BriefReport() << "\n";
  return (lqr.spectral_radius < 1.0 && cert.holds()) ? 0 : 1;
}
