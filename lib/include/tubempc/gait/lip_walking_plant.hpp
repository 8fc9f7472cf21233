// The LIP as a walking plant (gait/walking_plant.hpp): the exact discrete LIP with its own omega*
// (DESIGN §5) per axis,
//   x_{k+1} = A(omega*, delta) x_k + B u_k + D w_k,
// measured exactly (the controllers step on the true state), the true support polygon the plan's,
// the disturbance from each axis's source on W = [w_lower, w_upper] (sim/disturbance_source.hpp).
// The adversary looks one step ahead for the vertex that drives the divergent component furthest
// from the reference's, plus the ZMP's excess over the next box.
#pragma once

#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/gait/walking_plant.hpp"
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc {

class LipWalkingPlant final : public WalkingPlant {
 public:
  // Throws InvalidValueError for omega* <= 0.
  LipWalkingPlant(const SampledPlan& plan, const GaitPlant& plant);
  double omega() const override { return plant_.omega; }
  double dcm_limit(int axis) const override { return plant_.dcm_limit[axis]; }
  double fall_distance() const override { return plant_.fall_distance; }
  double outside_tolerance() const override { return 1e-9; }
  void reset(GaitAxisController& ax, GaitAxisController& ay) override;
  void measure(int k, WalkingPlantSample* sample) override;
  double disturbance(int k, int axis, const Eigen::Vector3d& x, double u, const GaitAxisController& ctl) override;
  void record(int, const GaitStepLog&) override {}
  void advance(int k, const double u[2], const double w[2]) override;
  void finish(int, GaitSummary*) override {}

 private:
  const SampledPlan& plan_;
  GaitPlant plant_;
  Eigen::Matrix3d A_;
  Eigen::Vector3d B_;
  DisturbanceGenerator sources_[2];
  Eigen::Vector3d x_[2];
};

}  // namespace tubempc
