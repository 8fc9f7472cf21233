// What the observer tests share: one axis of the model's discrete LIP pushed along a named push
// direction (experiment/push.hpp), and the paper's Section 3 scenario they start from. Needs
// TUBEMPC_SOURCE_DIR (the test target's compile definition).
#pragma once

#include <Eigen/Core>
#include <string>

#include "tubempc/experiment/push.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc::verify {

// x+ = A x + B u + D w of one axis: D the direction's own (discretised where it is continuous).
struct Lip {
  Eigen::Matrix3d A;
  Eigen::Vector3d B, D;
};
inline Lip lip(double omega, double dt, const std::string& direction) {
  const PushDirection& p = push_direction(direction);
  const Eigen::Vector3d D = p.continuous ? discretize_lip_disturbance(omega, dt, p.D) : p.D;
  const LtiSystem m = lip_discrete_closed_form(omega, dt, Eigen::MatrixXd(D));
  return Lip{m.A(), m.B().col(0), D};
}

inline GaitScenario section3() {
  return load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/section3_lqr_tube.yaml");
}

}  // namespace tubempc::verify
