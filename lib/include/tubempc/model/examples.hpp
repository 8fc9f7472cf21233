// Reference systems of the paper, for tests, benchmarks and examples.
#pragma once

#include <Eigen/Core>

#include "tubempc/model/lti_system.hpp"

namespace tubempc::examples {

// Paper Section 2.3 (Chisci et al. 2001): A = [1.1 1; 0 1.3], B = [1; 1], C = [1 0], D = I.
inline LtiSystem section23_system() {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 1.1, 1, 0, 1.3;
  B << 1, 1;
  C << 1, 0;
  return LtiSystem(A, B, C, Eigen::MatrixXd::Identity(2, 2), TimeDomain::kDiscrete, 1.0);
}

}  // namespace tubempc::examples
