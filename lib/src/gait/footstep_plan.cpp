#include "tubempc/gait/footstep_plan.hpp"

#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

bool StraightWalkOptions::IsValid(std::string* why) const {
  auto bad = [&](const char* name, double v, const char* req) {
    if (why) {
      std::ostringstream os;
      os << name << " = " << v << " " << req;
      *why = os.str();
    }
    return false;
  };
  if (steps < 0) return bad("steps", steps, "must be >= 0");
  if (!std::isfinite(step_length)) return bad("step_length", step_length, "must be finite");
  if (!(single_support > 0) || !std::isfinite(single_support)) return bad("single_support", single_support, "must be > 0");
  if (!(double_support > 0) || !std::isfinite(double_support)) return bad("double_support", double_support, "must be > 0");
  if (!(initial_standing >= 0) || !std::isfinite(initial_standing)) return bad("initial_standing", initial_standing, "must be >= 0");
  if (!(final_standing > 0) || !std::isfinite(final_standing)) return bad("final_standing", final_standing, "must be > 0");
  if (!(zmp_box > 0) || !std::isfinite(zmp_box)) return bad("zmp_box", zmp_box, "must be > 0");
  return true;
}

FootstepPlan straight_walk(const StraightWalkOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("StraightWalkOptions: " + why);
  FootstepPlan plan;
  plan.zmp_half_width = 0.5 * o.zmp_box;
  for (int j = 0; j <= o.steps; ++j) plan.footsteps.push_back(j * o.step_length);
  double t = 0.0;
  auto push = [&](SupportPhase::Kind kind, double duration, double c0, double c1) {
    if (duration <= 0) return;
    plan.phases.push_back({kind, t, t + duration, c0, c1});
    t += duration;
  };
  push(SupportPhase::Kind::kStanding, o.initial_standing, 0.0, 0.0);
  for (int j = 1; j <= o.steps; ++j) {
    const double from = plan.footsteps[size_t(j - 1)], to = plan.footsteps[size_t(j)];
    push(SupportPhase::Kind::kSingleSupport, o.single_support, from, from);
    push(SupportPhase::Kind::kDoubleSupport, o.double_support, from, to);
  }
  const double last = plan.footsteps.back();
  push(SupportPhase::Kind::kStanding, o.final_standing, last, last);
  return plan;
}

ZmpSchedule sample_zmp_bounds(const FootstepPlan& plan, double delta, Eigen::Index count) {
  if (!(delta > 0) || !std::isfinite(delta)) {
    std::ostringstream os;
    os << "sample_zmp_bounds: delta = " << delta << " must be finite and > 0";
    throw InvalidValueError(os.str());
  }
  if (plan.phases.empty()) throw InvalidValueError("sample_zmp_bounds: the plan has no phases");
  if (count < 0) throw InvalidValueError("sample_zmp_bounds: count = " + std::to_string(count) + " < 0");
  ZmpSchedule s;
  s.delta = delta;
  s.lower.resize(count);
  s.upper.resize(count);
  s.reference.resize(count);
  size_t phase = 0;
  for (Eigen::Index k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) * delta;
    // Advance to the phase containing t (tolerant to rounding of k * delta at boundaries).
    while (phase + 1 < plan.phases.size() && t >= plan.phases[phase].t_end - 1e-9 * delta) ++phase;
    const SupportPhase& p = plan.phases[phase];
    const double span = p.t_end - p.t_start;
    const double a = std::clamp((t - p.t_start) / span, 0.0, 1.0);
    const double c = p.center_start + a * (p.center_end - p.center_start);
    s.reference(k) = c;
    s.lower(k) = c - plan.zmp_half_width;
    s.upper(k) = c + plan.zmp_half_width;
  }
  return s;
}

}  // namespace tubempc
