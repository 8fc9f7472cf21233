// The tube's disturbance bound for an uncertain CoM height (DESIGN §5).
#pragma once

#include "tubempc/gait/sampled_plan.hpp"

namespace tubempc {

// The equivalent disturbance of an omega error (DESIGN §5): w = (omega*^2 - omega^2)(x_c - x_z)
// on xdot_c (D = [0;1;0] in continuous time), bounded over the nominal gait.
struct OmegaUncertaintyBound {
  double omega = 0.0, relative_error = 0.0;  // omega* = omega (1 +- relative_error)
  double max_com_zmp_distance = 0.0;         // max_t |x_c,ref - x_z,ref| over both axes
  double wbar_exact = 0.0;                   // max over both signs |omega*^2 - omega^2| * distance
  double wbar_first_order = 0.0;             // 2 omega^2 relative_error * distance
  double height_relative_exact[2] = {0, 0};  // h*/h - 1 for omega* = omega (1 - e), omega (1 + e)
  double height_relative_first_order = 0.0;  // 2 e (from dw/w = -dh / (2 h))
};
OmegaUncertaintyBound omega_uncertainty_bound(const SampledPlan& plan, double omega, double relative_error);

}  // namespace tubempc
