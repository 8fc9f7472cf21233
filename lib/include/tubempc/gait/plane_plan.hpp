// Footstep plans in the plane (DESIGN §3): contacts with foot side, position and yaw, the timing
// of the walking controller's state machine, the sole and the CoM height. The phases follow the
// LIPM walking controller (shared/external/README.md): an initial double support on contacts
// 0 and 1, then for each step k (contact k + 2 lands) a single support on contact k + 1 while the
// foot swings from contact k to k + 2, followed by a double support on k + 1 and k + 2; the
// double support after the last step lasts final_double_support. Heights (z) are kept but the
// constant-height LIP ignores them (has_height_changes() says so).
#pragma once

#include <string>
#include <vector>

namespace tubempc {

enum class Foot { kLeft, kRight };
const char* to_string(Foot f);

struct Contact {
  Foot foot = Foot::kLeft;
  double x = 0.0, y = 0.0, z = 0.0, yaw = 0.0;
  double double_support_after = -1.0;  // > 0: this plan's duration of the DSP after this contact lands
};

struct PlanTiming {
  double initial_double_support = 0.6, single_support = 0.8, double_support = 0.2, final_double_support = 0.6;
};

struct Sole {
  double half_length = 0.112, half_width = 0.065;
};

struct PlanePhase {
  enum class Kind { kDoubleSupport, kSingleSupport };
  Kind kind = Kind::kDoubleSupport;
  double t_start = 0.0, duration = 0.0;
  int support_first = 0, support_second = -1;  // contact indices (second: -1 in single support)
  int swing_from = -1, swing_to = -1;          // single support only
};

struct PlanePlan {
  std::string name;
  std::vector<Contact> contacts;  // contacts 0 and 1: the initial stance
  PlanTiming timing;
  Sole sole;
  double com_height = 0.78;
  int num_steps() const { return contacts.size() >= 2 ? static_cast<int>(contacts.size()) - 2 : 0; }
  std::vector<PlanePhase> phases() const;
  double duration() const;
  bool has_height_changes() const;
};

// Validation limits: the reach bounds the distance a foot swings (contact k to k + 2).
struct PlanLimits {
  double max_swing_distance = 1.0;  // m; the HRP-4 plans swing at most 0.8 m
  double min_lateral_separation = 0.0;  // m; the left foot must lie this far left of the right one
};

// Throws ScenarioError naming the contact index and the field: fewer than two contacts, feet not
// alternating, non-finite values, zero or negative durations or sole sizes, a swing longer than
// the reach, feet crossing (the next contact on the wrong side of the previous one, measured in
// the previous foot's frame).
void validate_plan(const PlanePlan& plan, const PlanLimits& limits = {});

// Standard plans (all validated): options are plain parameters.
PlanePlan straight_plan(int steps, double step_length, double step_width = 0.18, const PlanTiming& t = {});
PlanePlan turning_plan(int steps, double radius, double yaw_per_step, double step_width = 0.18, const PlanTiming& t = {});
PlanePlan side_step_plan(int steps, double lateral_step, double step_width = 0.18, const PlanTiming& t = {});
// Walk, stop in double support for `pause` seconds after step `stop_after`, walk on.
PlanePlan stop_and_go_plan(int steps, double step_length, int stop_after, double pause, double step_width = 0.18,
                           const PlanTiming& t = {});

// The four standard plans committed in datasets/plans/ (tubempc standard-plans -o datasets/plans):
// straight_10 (10 steps of 0.2 m), turning_12 (radius 1 m, 0.2 rad per step), side_step_8 (8
// steps of 0.1 m to the left), stop_and_go_10 (0.2 m steps, a 2 s stop after step 4); HRP-4 sole,
// CoM height 0.78 m, SSP 0.7 s, DSP 0.1 s, initial and final DSP 0.6 s.
std::vector<PlanePlan> standard_plans();

}  // namespace tubempc
