// The rule every controller of this project applies when its QP is not OPTIMAL: the previous
// plan shifted by one step,
//   v_j <- v_{j+1} (j = 0..N-2, in blocks of m inputs),  v_{N-1} <- 0,
// and its first block applied (zeros before any optimal plan: the pre-stabiliser alone, or a
// still ZMP for IS-MPC). One implementation for the LTI closed loop, the LQR tube's axis and the
// IS-MPC controller. Allocates in the constructor only.
#pragma once

#include <Eigen/Core>

#include "tubempc/common/errors.hpp"

namespace tubempc {

class ShiftedPlan {
 public:
  explicit ShiftedPlan(Eigen::Index steps = 1, Eigen::Index block = 1)
      : block_(block), plan_(Eigen::VectorXd::Zero(steps * block)) {
    if (steps < 1 || block < 1) throw InvalidValueError("ShiftedPlan: steps and block must be >= 1");
  }
  // A new optimal plan (the same length).
  void accept(const Eigen::VectorXd& plan) {
    if (plan.size() != plan_.size()) throw InvalidValueError("ShiftedPlan::accept: a plan of another length");
    plan_ = plan;
  }
  // Write a new optimal plan in place.
  Eigen::VectorXd& values() { return plan_; }
  // The fallback: shift by one step, zeros entering at the end.
  void shift() {
    const Eigen::Index n = plan_.size();
    for (Eigen::Index i = 0; i + block_ < n; ++i) plan_(i) = plan_(i + block_);
    plan_.tail(block_).setZero();
  }
  const Eigen::VectorXd& plan() const { return plan_; }
  double first() const { return plan_(0); }
  Eigen::VectorXd::ConstSegmentReturnType first_block() const { return plan_.head(block_); }

 private:
  Eigen::Index block_;
  Eigen::VectorXd plan_;
};

}  // namespace tubempc
