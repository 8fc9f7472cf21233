// The ZMP bounds an MPC of one axis is given: lower(k) <= z(t_k) <= upper(k) and the reference
// reference(k) (the box centre), sampled at t_k = k delta; indices past the end hold the last.
#pragma once

#include <Eigen/Core>

namespace tubempc {

struct ZmpSchedule {
  Eigen::VectorXd lower, upper, reference;
  double delta = 0.0;
  Eigen::Index size() const { return lower.size(); }
};

}  // namespace tubempc
