// Preassigned footsteps and the ZMP bounds they imply along one axis (DESIGN §3): in single
// support the foot's box, in double support a box moving linearly from one foot to the next.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tubempc/mpc/zmp_schedule.hpp"

namespace tubempc {

// One support phase on one axis: the ZMP box centre moves linearly from `center_start` to
// `center_end` over [t_start, t_end).
struct SupportPhase {
  enum class Kind { kStanding, kSingleSupport, kDoubleSupport };
  Kind kind = Kind::kStanding;
  double t_start = 0.0, t_end = 0.0;
  double center_start = 0.0, center_end = 0.0;
};

struct FootstepPlan {
  std::vector<double> footsteps;      // foot positions along the axis, in order of landing
  std::vector<SupportPhase> phases;   // contiguous, starting at t = 0
  double zmp_half_width = 0.05;       // half the side of the ZMP box (0.1 m box: 0.05)
  double duration() const { return phases.empty() ? 0.0 : phases.back().t_end; }
};

struct StraightWalkOptions {
  int steps = 20;
  double step_length = 0.2;
  double single_support = 0.4;
  double double_support = 0.1;
  double initial_standing = 0.5;
  double final_standing = 1.0;
  double zmp_box = 0.1;  // side of the ZMP box
  bool IsValid(std::string* why) const;
};

// Sagittal straight walk: footsteps 0, L, 2L, ..., steps*L; standing on the first, then for
// each step single support on the previous foot and double support to the next; standing on
// the last. Throws InvalidValueError naming the option for bad values.
FootstepPlan straight_walk(const StraightWalkOptions& options = {});

// ZMP bounds and reference (the box centre) sampled at t_k = k delta, k = 0..count-1; times
// past the end of the plan hold the final phase.
ZmpSchedule sample_zmp_bounds(const FootstepPlan& plan, double delta, Eigen::Index count);

}  // namespace tubempc
