// Balance, the one definition every tool uses (DESIGN §7). A closed-loop run is balanced when
//   it completed every sample of the plan (it did not fall: the DCM error stayed below the
//     plant's fall_distance),
//   the true ZMP lay in the true support polygon at every sample (signed margin >= -1e-9 m),
//   no QP was infeasible (every step's status OPTIMAL), and
//   on each axis a, |x_u - x_u,ref| <= dcm_limit[a] throughout, x_u = x_c + xdot_c / omega* with
//   the plant's omega* (the true divergent component of the true state).
// margins, compare, sweep, reproduce and `run` all call is_balanced; none has its own rule.
#pragma once

#include <string>

#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/gait/plane_plan.hpp"

namespace tubempc {

bool is_balanced(const GaitSummary& s);
// Why a run is not balanced (every failed clause, with its count), "" when it is.
std::string balance_failure(const GaitSummary& s);

// The default DCM limit of axis a (0: x, 1: y): twice the sole's half-size on that axis. The DCM
// is a weighted mean of the future ZMP, x_u(t) = omega int_t^inf e^{-omega (s - t)} x_z(s) ds, so
// a balanced robot whose ZMP stays in the box is within the box's half-size of the reference's
// DCM; a falling robot's error grows like e^{omega* t} and crosses twice that within a fraction of
// a second. The data behind the factor is in docs/DESIGN.md §7.
inline constexpr double kDefaultDcmLimitFactor = 2.0;
double default_dcm_limit(const Sole& sole, int axis);

}  // namespace tubempc
