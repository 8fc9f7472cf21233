// The exact check of the IS-MPC hold rule (paper Sec. 4): on the plan's tightest box, h is the
// last prediction step n whose restricted box Y(k+n) (-) C R_n is non-empty, R_n = (+)_{i<n} A^i D W
// with the open-loop LIP A; certify_restriction_horizon (exact/certificates.hpp) proves in
// rationals that Y_h is non-empty and Y_{h+1} empty.
#pragma once

#include <Eigen/Core>

#include "tubempc/exact/certificates.hpp"
#include "tubempc/mpc/is_mpc.hpp"

namespace tubempc {

// D discrete (3 x 1), W = [w_lower, w_upper]; the QP's own restriction when it has one, else the
// reachable-set restriction of (D, W).
RestrictionHorizonReport certify_is_mpc_horizon(const IsMpcQp& qp, const Eigen::Vector3d& D_discrete, double w_lower,
                                                double w_upper);

}  // namespace tubempc
