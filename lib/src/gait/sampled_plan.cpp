#include "tubempc/gait/sampled_plan.hpp"

#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"

namespace tubempc {

void check_plan_samples(const PlanePlan& plan, double dt, int horizon, double stand) {
  const double samples = (plan.duration() + stand) / dt + double(horizon) + 2.0;
  if (!(samples <= double(kMaxPlanSamples))) {
    std::ostringstream os;
    os.precision(6);
    os << "sampling.delta = " << dt << " s: the plan's " << plan.duration() << " s and the horizon " << horizon << " need " << samples
       << " samples, above the limit of " << kMaxPlanSamples << " (about 1 kB each in the closed loop's log)";
    throw ResourceLimitError(os.str());
  }
}

SampledPlan sample_plan(const PlanePlan& plan, double dt, int horizon, double stand, double zmp_box_y_weight) {
  if (!(dt > 0) || !std::isfinite(dt)) throw InvalidValueError("sample_plan: dt = " + number_text(dt) + " must be positive");
  if (horizon < 1) throw InvalidValueError("sample_plan: horizon = " + std::to_string(horizon) + " must be >= 1");
  if (!(stand >= 0) || !std::isfinite(stand)) throw InvalidValueError("sample_plan: stand = " + number_text(stand) + " must be >= 0");
  if (!(zmp_box_y_weight > 0) || !std::isfinite(zmp_box_y_weight)) {
    throw InvalidValueError("sample_plan: zmp_box_y_weight = " + number_text(zmp_box_y_weight) + " must be positive and finite");
  }
  validate_plan(plan);
  check_plan_samples(plan, dt, horizon, stand);
  SampledPlan s;
  s.dt = dt;
  s.horizon = horizon;
  const double T = plan.duration();
  s.samples = int(std::floor((T + stand) / dt + 1e-9)) + 1;
  const int padded = s.samples + horizon + 1;
  s.box_lower.resize(padded, 2);
  s.box_upper.resize(padded, 2);
  s.zmp_reference.resize(padded, 2);
  s.sample_phase.resize(size_t(padded));
  const std::vector<PlanePhase> phases = plan.phases();
  for (const PlanePhase& p : phases) s.phase_polygons.push_back(support_polygon_at(plan, p.t_start + 0.5 * p.duration));
  size_t phase = 0;
  for (int k = 0; k < padded; ++k) {
    const double t = std::min(k * dt, T);  // beyond the plan: the final stance held
    while (phase + 1 < phases.size() && t >= phases[phase].t_start + phases[phase].duration) ++phase;
    s.sample_phase[size_t(k)] = int(phase);
    const AxisBox b = zmp_box_at(plan, t, zmp_box_y_weight);
    for (int a = 0; a < 2; ++a) {
      s.box_lower(k, a) = b.center(a) - b.half(a);
      s.box_upper(k, a) = b.center(a) + b.half(a);
      s.zmp_reference(k, a) = b.center(a);
    }
  }
  return s;
}

}  // namespace tubempc
