#include "tubempc/gait/push_timing.hpp"

#include "tubempc/common/errors.hpp"

namespace tubempc {

PushPhase parse_push_phase(const std::string& name, const std::string& field) {
  if (name == "mid-single-support") return PushPhase::kMidSingleSupport;
  if (name == "start-double-support") return PushPhase::kStartDoubleSupport;
  throw InvalidValueError(field + ": expected mid-single-support or start-double-support, got '" + name + "'");
}

const char* push_phase_name(PushPhase phase) {
  return phase == PushPhase::kMidSingleSupport ? "mid-single-support" : "start-double-support";
}

double push_time(const PlanePlan& plan, PushPhase phase, int step) {
  int seen = 0;
  for (const PlanePhase& ph : plan.phases()) {
    if (ph.kind != PlanePhase::Kind::kSingleSupport) continue;
    if (++seen == step) return phase == PushPhase::kMidSingleSupport ? ph.t_start + 0.5 * ph.duration : ph.t_start + ph.duration;
  }
  throw InvalidValueError("push step = " + std::to_string(step) + ": the plan has " + std::to_string(seen) +
                          " single supports (steps are counted from 1)");
}

Eigen::Vector2d robot_push_unit(const std::string& direction, const std::string& field) {
  if (direction == "forward") return {1.0, 0.0};
  if (direction == "backward") return {-1.0, 0.0};
  if (direction == "left") return {0.0, 1.0};
  if (direction == "right") return {0.0, -1.0};
  throw InvalidValueError(field + ": expected forward, backward, left or right, got '" + direction + "'");
}

}  // namespace tubempc
