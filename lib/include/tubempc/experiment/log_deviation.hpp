// W~ from a log (`tubempc fit --deviation N`, DESIGN §9): the observer with its default design run
// along a logged walk with the fitted omega, on the continuous push direction D = [0; 1; 0] that
// `fit` writes, and the extremes of the held-estimate deviation w_{k+i} - d^_k (i < N) per axis
// beside those of w (held_estimate_deviation). The logged state is (CoM, CoM velocity, ZMP) and
// the input the ZMP's difference quotient, u_k = (x_z,k+1 - x_z,k) / delta.
#pragma once

#include <string>
#include <vector>

#include "tubempc/fit/gait_log.hpp"
#include "tubempc/fit/lip_fit.hpp"
#include "tubempc/observer/disturbance_observer.hpp"

namespace tubempc {

struct AxisLogDeviation {
  int axis = 0;
  HeldEstimateDeviation deviation;
  std::string describe() const;  // one line: W~ beside the range of w
};

// Fills fit->deviation_* (the range widened to contain 0) and returns the per-axis figures. Throws
// InvalidValueError for a log without CoM velocity, with gaps or with non-uniform sampling.
std::vector<AxisLogDeviation> add_log_deviation(const GaitLog& log, int horizon, LipFitResult* fit);

}  // namespace tubempc
