#include "tubempc/gait/plane_plan.hpp"

#include <array>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

const char* to_string(Foot f) { return f == Foot::kLeft ? "left" : "right"; }

std::vector<PlanePhase> PlanePlan::phases() const {
  std::vector<PlanePhase> out;
  if (contacts.size() < 2) return out;
  double t = 0.0;
  auto push = [&](PlanePhase p) {
    p.t_start = t;
    t += p.duration;
    out.push_back(p);
  };
  push({PlanePhase::Kind::kDoubleSupport, 0.0, timing.initial_double_support, 0, 1, -1, -1});
  const int n = num_steps();
  for (int k = 0; k < n; ++k) {
    push({PlanePhase::Kind::kSingleSupport, 0.0, timing.single_support, k + 1, -1, k, k + 2});
    const Contact& landed = contacts[size_t(k + 2)];
    const double dsp = k + 1 == n ? timing.final_double_support
                                  : (landed.double_support_after > 0 ? landed.double_support_after : timing.double_support);
    push({PlanePhase::Kind::kDoubleSupport, 0.0, dsp, k + 1, k + 2, -1, -1});
  }
  if (n == 0) out.back().duration += timing.final_double_support;  // standing only
  return out;
}

double PlanePlan::duration() const {
  const std::vector<PlanePhase> p = phases();
  return p.empty() ? 0.0 : p.back().t_start + p.back().duration;
}

bool PlanePlan::has_height_changes() const {
  for (const Contact& c : contacts) {
    if (c.z != 0.0) return true;
  }
  return false;
}

namespace {
[[noreturn]] void fail(const std::string& where, const std::string& what) { throw ScenarioError(where + ": " + what); }
std::string at(size_t i, const char* field) { return "footsteps[" + std::to_string(i) + "]." + field; }
std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
void positive(double v, const std::string& where) {
  if (!(v > 0.0) || !std::isfinite(v)) fail(where, "must be finite and > 0, got " + num(v));
}
}  // namespace

void validate_plan(const PlanePlan& p, const PlanLimits& limits) {
  if (p.contacts.size() < 2) fail("footsteps", "a plan needs at least the two contacts of the initial stance, got " + std::to_string(p.contacts.size()));
  positive(p.timing.initial_double_support, "timing.init_dsp_duration");
  positive(p.timing.single_support, "timing.single_support_duration");
  positive(p.timing.double_support, "timing.double_support_duration");
  positive(p.timing.final_double_support, "timing.final_dsp_duration");
  positive(p.sole.half_length, "sole.half_length");
  positive(p.sole.half_width, "sole.half_width");
  positive(p.com_height, "com_height");
  for (size_t i = 0; i < p.contacts.size(); ++i) {
    const Contact& c = p.contacts[i];
    for (const auto& [v, f] : {std::pair{c.x, "x"}, std::pair{c.y, "y"}, std::pair{c.z, "z"}, std::pair{c.yaw, "yaw"}}) {
      if (!std::isfinite(v)) fail(at(i, f), "must be finite, got " + num(v));
    }
    if (c.double_support_after != -1.0) positive(c.double_support_after, at(i, "double_support"));
    if (i > 0 && c.foot == p.contacts[i - 1].foot) {
      fail(at(i, "foot"), std::string("the feet must alternate: contact ") + std::to_string(i - 1) + " is also " + to_string(c.foot));
    }
    if (i >= 2) {
      const Contact& from = p.contacts[i - 2];
      const double d = std::hypot(c.x - from.x, c.y - from.y);
      if (d > limits.max_swing_distance) {
        fail(at(i, "x"), "the " + std::string(to_string(c.foot)) + " foot swings " + num(d) + " m from contact " +
                             std::to_string(i - 2) + ", beyond the reach of " + num(limits.max_swing_distance) + " m");
      }
    }
    if (i >= 1) {
      // The new contact in the frame of the previous one: a left foot must lie to its left.
      const Contact& prev = p.contacts[i - 1];
      const double cs = std::cos(prev.yaw), sn = std::sin(prev.yaw);
      const double lateral = -sn * (c.x - prev.x) + cs * (c.y - prev.y);
      const double signed_lateral = prev.foot == Foot::kRight ? lateral : -lateral;
      if (!(signed_lateral > limits.min_lateral_separation)) {
        fail(at(i, "y"), "the feet cross: contact " + std::to_string(i) + " (" + to_string(c.foot) + ") lies " + num(signed_lateral) +
                             " m to the " + (c.foot == Foot::kLeft ? "left" : "right") + " of contact " + std::to_string(i - 1) +
                             " in its frame (at least " + num(limits.min_lateral_separation) + " m needed)");
      }
    }
  }
}

namespace {
// Contacts for a path of stance-centre poses (x, y, yaw): feet at +-width/2 across the path,
// right foot first, alternating.
PlanePlan from_centres(const std::string& name, const std::vector<std::array<double, 3>>& centres, double width,
                       const PlanTiming& t) {
  PlanePlan p;
  p.name = name;
  p.timing = t;
  for (size_t i = 0; i < centres.size(); ++i) {
    const auto& [x, y, yaw] = centres[i];
    const Foot foot = i % 2 == 0 ? Foot::kRight : Foot::kLeft;
    const double side = foot == Foot::kLeft ? 0.5 * width : -0.5 * width;
    p.contacts.push_back({foot, x - std::sin(yaw) * side, y + std::cos(yaw) * side, 0.0, yaw, -1.0});
  }
  validate_plan(p);
  return p;
}
void check_steps(int steps) {
  if (steps < 0 || steps > 100000) throw InvalidValueError("steps = " + std::to_string(steps) + " must be in [0, 100000]");
}
}  // namespace

// Stance centre of step k (contact k + 2 lands): each step advances one step length, except the
// last, which brings the feet together beside the previous contact.
PlanePlan straight_plan(int steps, double step_length, double step_width, const PlanTiming& t) {
  check_steps(steps);
  std::vector<std::array<double, 3>> c{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  for (int k = 0; k < steps; ++k) {
    const bool last = k == steps - 1 && steps >= 2;
    c.push_back(last ? c.back() : std::array<double, 3>{(k + 1) * step_length, 0.0, 0.0});
  }
  return from_centres("straight_" + std::to_string(steps), c, step_width, t);
}

// The same along an arc of the given radius turning left by yaw_per_step per step.
PlanePlan turning_plan(int steps, double radius, double yaw_per_step, double step_width, const PlanTiming& t) {
  check_steps(steps);
  std::vector<std::array<double, 3>> c{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  for (int k = 0; k < steps; ++k) {
    const bool last = k == steps - 1 && steps >= 2;
    const double a = (k + 1) * yaw_per_step;
    c.push_back(last ? c.back() : std::array<double, 3>{radius * std::sin(a), radius * (1.0 - std::cos(a)), a});
  }
  return from_centres("turning_" + std::to_string(steps), c, step_width, t);
}

// Stepping sideways to the left: the stance starts with the left foot, which leads each pair.
PlanePlan side_step_plan(int steps, double lateral_step, double step_width, const PlanTiming& t) {
  check_steps(steps);
  PlanePlan p;
  p.name = "side_step_" + std::to_string(steps);
  p.timing = t;
  double left = 0.5 * step_width, right = -0.5 * step_width;
  p.contacts.push_back({Foot::kLeft, 0.0, left, 0.0, 0.0, -1.0});
  p.contacts.push_back({Foot::kRight, 0.0, right, 0.0, 0.0, -1.0});
  for (int k = 0; k < steps; ++k) {
    if (k % 2 == 0) p.contacts.push_back({Foot::kLeft, 0.0, left += lateral_step, 0.0, 0.0, -1.0});
    else p.contacts.push_back({Foot::kRight, 0.0, right += lateral_step, 0.0, 0.0, -1.0});
  }
  validate_plan(p);
  return p;
}

PlanePlan stop_and_go_plan(int steps, double step_length, int stop_after, double pause, double step_width,
                           const PlanTiming& t) {
  PlanePlan p = straight_plan(steps, step_length, step_width, t);
  if (stop_after < 0 || stop_after >= steps) {
    throw InvalidValueError("stop_after = " + std::to_string(stop_after) + " must be a step index in [0, " + std::to_string(steps) + ")");
  }
  if (!(pause > 0.0)) throw InvalidValueError("pause = " + num(pause) + " must be > 0");
  p.name = "stop_and_go_" + std::to_string(steps);
  p.contacts[size_t(stop_after + 2)].double_support_after = pause;
  validate_plan(p);
  return p;
}

std::vector<PlanePlan> standard_plans() {
  const PlanTiming t{0.6, 0.7, 0.1, 0.6};
  std::vector<PlanePlan> plans{straight_plan(10, 0.2, 0.18, t), turning_plan(12, 1.0, 0.2, 0.18, t),
                               side_step_plan(8, 0.1, 0.18, t), stop_and_go_plan(10, 0.2, 4, 2.0, 0.18, t)};
  plans[0].name = "straight_10";
  plans[1].name = "turning_12";
  plans[2].name = "side_step_8";
  plans[3].name = "stop_and_go_10";
  return plans;
}

}  // namespace tubempc
