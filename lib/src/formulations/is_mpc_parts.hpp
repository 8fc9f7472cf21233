// Pieces that two IS-MPC formulation files share (private to lib/src/formulations).
#pragma once

#include <string>

#include "tubempc/formulations/formulation.hpp"

namespace tubempc {

// The scenario's IS-MPC options with the ZMP-tracking cost beta = kZmpTrackingRatio Psi
// (tracking_is_mpc.cpp), unless the scenario states is_mpc.zmp_tracking_weight.
inline constexpr double kZmpTrackingRatio = 100.0;
IsMpcGaitOptions tracking_options(const FormulationInputs& in);
// The CGAL certificate of the reachable-set restriction's hold (restricted_is_mpc.cpp).
std::string certify_reachable_is_mpc(const GaitAxisController& axis, const AxisDisturbance& d);

}  // namespace tubempc
