// When and where a push on the robot's pelvis acts (robot/humanoid_gait.hpp, PelvisPush):
//   t_push = t_SS(step) + T_SS(step) / 2   mid single support number `step` (1: the plan's first),
//   t_push = t_SS(step) + T_SS(step)       the start of the double support that follows it,
// and the unit vector of a push direction in the world's plane (forward: +x, left: +y).
#pragma once

#include <Eigen/Core>
#include <string>

#include "tubempc/gait/plane_plan.hpp"

namespace tubempc {

enum class PushPhase { kMidSingleSupport, kStartDoubleSupport };

// InvalidValueError for a step the plan lacks (naming the step and how many the plan has).
double push_time(const PlanePlan& plan, PushPhase phase, int step);
// "mid-single-support" / "start-double-support"; InvalidValueError naming `field` otherwise.
PushPhase parse_push_phase(const std::string& name, const std::string& field = "phase");
const char* push_phase_name(PushPhase phase);
// forward (+x), backward, left (+y), right; InvalidValueError naming `field` otherwise.
Eigen::Vector2d robot_push_unit(const std::string& direction, const std::string& field = "direction");

}  // namespace tubempc
