// Balance, the one definition every tool uses (DESIGN §7).
// On a plant that can fall (summary.judged_by_fall: the robot) balance is what the robot did: a
// run is balanced when
//   it did not fall (the plant's verdict: the pelvis above its stated height and no body but the
//     feet on the floor, robot/humanoid_gait.hpp) through every sample of the plan and of the stand
//     that follows it (the experiment holds the final stance kStandAfterLastStep = 2 s beyond the
//     plan's final double support), the stand lasting at least kStandAfterLastStep after the last
//     planned touchdown, and
//   it ended at rest above its feet: the CoM's speed in the plane below kRestSpeed = 0.05 m/s and
//     its ground point in the true support polygon (the soles in contact) at the last sample.
//   The DCM error, the infeasible QPs and the ZMP margin are reported beside the verdict
//   (balance_remarks), not folded into it.
// On a plant that cannot fall (the LIP, which stands in for a robot: DESIGN §7) a run is balanced when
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

inline constexpr double kStandAfterLastStep = 2.0;  // s
inline constexpr double kRestSpeed = 0.05;          // m/s

bool is_balanced(const GaitSummary& s);
// Why a run is not balanced (every failed clause, with its count), "" when it is. A fall says
// when and what: "fell at 5.7 s: pelvis at 0.41 m, below 0.5 m".
std::string balance_failure(const GaitSummary& s);
// What is reported beside the verdict of a plant that can fall: the largest DCM error per axis
// (and from which sample it passed its limit), the infeasible QPs and the smallest ZMP margin.
std::string balance_remarks(const GaitSummary& s);

// The default DCM limit of axis a (0: x, 1: y): twice the sole's half-size on that axis. The DCM
// is a weighted mean of the future ZMP, x_u(t) = omega int_t^inf e^{-omega (s - t)} x_z(s) ds, so
// a balanced robot whose ZMP stays in the box is within the box's half-size of the reference's
// DCM; a falling robot's error grows like e^{omega* t} and crosses twice that within a fraction of
// a second. The data behind the factor is in docs/DESIGN.md §7.
inline constexpr double kDefaultDcmLimitFactor = 2.0;
double default_dcm_limit(const Sole& sole, int axis);

}  // namespace tubempc
