// A plane plan sampled for the per-axis MPCs: at t_k = k dt the ZMP box of each axis (its centre
// the reference ZMP path) and the true support polygon of the phase.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "tubempc/gait/plane_plan.hpp"
#include "tubempc/gait/support_polygon.hpp"

namespace tubempc {

// The plan sampled at t_k = k dt: samples = floor((duration + stand) / dt) + 1 (k = 0..samples-1),
// and the arrays padded by `horizon` + 1 samples beyond. Beyond the plan's duration its final
// double support is held as it ends (the robot standing): for `stand` seconds of the closed loop
// (a robot is judged standing still after its last step, gait/balance.hpp) and over the padding. Per axis a (0: x, 1: y): the ZMP box and its centre (the reference ZMP path).
struct SampledPlan {
  double dt = 0.0;
  int samples = 0, horizon = 0;
  Eigen::MatrixXd box_lower, box_upper, zmp_reference;  // (samples + horizon + 1) x 2
  std::vector<ConvexPolygon> phase_polygons;            // the true support polygon of each phase
  std::vector<int> sample_phase;                        // per padded sample: its phase
  int padded() const { return int(box_lower.rows()); }
  const ConvexPolygon& polygon(int k) const { return phase_polygons[size_t(sample_phase[size_t(std::min(k, padded() - 1))])]; }
};
// Throws InvalidValueError for dt <= 0, horizon < 1 or stand < 0; validates the plan. The boxes
// inside turned soles maximise hx hy^zmp_box_y_weight (support_polygon.hpp; > 0, else
// InvalidValueError).
SampledPlan sample_plan(const PlanePlan& plan, double dt, int horizon, double stand = 0.0, double zmp_box_y_weight = 1.0);
// Refused before any allocation: a plan sampled into more than kMaxPlanSamples samples
// (ResourceLimitError naming sampling.delta).
inline constexpr long kMaxPlanSamples = 2000000;
void check_plan_samples(const PlanePlan& plan, double dt, int horizon, double stand = 0.0);

}  // namespace tubempc
