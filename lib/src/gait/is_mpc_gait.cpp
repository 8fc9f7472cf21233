#include "tubempc/gait/is_mpc_gait.hpp"

#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/gait/lip_reference.hpp"

namespace tubempc {

ZmpSchedule axis_schedule(const SampledPlan& plan, int axis) {
  if (axis != 0 && axis != 1) throw InvalidValueError("axis_schedule: axis = " + std::to_string(axis) + " (0: x, 1: y)");
  ZmpSchedule s;
  s.lower = plan.box_lower.col(axis);
  s.upper = plan.box_upper.col(axis);
  s.reference = plan.zmp_reference.col(axis);
  s.delta = plan.dt;
  return s;
}

bool IsMpcGaitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (horizon < 1) return fail("horizon = " + std::to_string(horizon) + " must be >= 1");
  if (!(input_weight > 0) || !std::isfinite(input_weight)) return fail("input_weight (Psi) = " + number_text(input_weight) + " must be positive");
  if (!(zmp_tracking_weight >= 0) || !std::isfinite(zmp_tracking_weight))
    return fail("zmp_tracking_weight (beta) = " + number_text(zmp_tracking_weight) + " must be finite and >= 0");
  return true;
}

namespace {
std::optional<IsMpcRestriction> reachable_restriction(const SampledPlan& plan, int axis, double omega, const AxisDisturbance& d,
                                                      const IsMpcGaitOptions& options) {
  if (!options.restriction) return std::nullopt;
  if (axis != 0 && axis != 1) throw InvalidValueError("IsMpcAxis: axis = " + std::to_string(axis) + " (0: x, 1: y)");
  return is_mpc_restriction(omega, plan.dt, options.horizon, d.D, d.lower, d.upper, axis_schedule(plan, axis));
}
}  // namespace

IsMpcAxis::IsMpcAxis(const SampledPlan& plan, int axis, double omega, const AxisDisturbance& d,
                     const IsMpcGaitOptions& options)
    : IsMpcAxis(plan, axis, omega, options, reachable_restriction(plan, axis, omega, d, options)) {}

IsMpcAxis::IsMpcAxis(const SampledPlan& plan, int axis, double omega, const IsMpcGaitOptions& options,
                     std::optional<IsMpcRestriction> r)
    : omega_(omega) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("IsMpcGaitOptions: " + why);
  IsMpcOptions o;
  o.omega = omega;
  o.delta = plan.dt;
  o.horizon = options.horizon;
  o.input_weight = options.input_weight;
  o.zmp_tracking_weight = options.zmp_tracking_weight;
  o.tail = options.tail;
  o.on_infeasible = options.on_infeasible;
  if (options.horizon != plan.horizon) {
    throw InvalidValueError("IsMpcAxis: horizon = " + std::to_string(options.horizon) + " but the plan was sampled for " +
                            std::to_string(plan.horizon));
  }
  ZmpSchedule sched = axis_schedule(plan, axis);
  qp_ = std::make_unique<IsMpcQp>(o, std::move(sched), std::move(r));
  controller_ = std::make_unique<IsMpcController>(*qp_);
  ref_states_ = lip_reference(omega, plan.dt, plan.zmp_reference.col(axis)).states;
}

const AxisStepResult& IsMpcAxis::step(int k, const Eigen::Vector3d& x) {
  const IsMpcController::Step s = controller_->step(x, k);
  result_.status = s.status;
  result_.input = s.input;
  result_.c0 = 0.0;
  result_.iterations = s.iterations;
  result_.active = 0;
  result_.solve_time = s.solve_time;
  result_.used_previous_plan = s.status != QpStatus::kOptimal && !s.nearest_bounded;
  return result_;
}

void IsMpcAxis::horizon_bounds(int k, Eigen::VectorXd* lower, Eigen::VectorXd* upper, Eigen::VectorXd* rlower,
                               Eigen::VectorXd* rupper) const {
  const int N = qp_->options().horizon;
  const ZmpSchedule& s = qp_->schedule();
  for (Eigen::VectorXd* v : {lower, upper, rlower, rupper}) v->resize(N);
  for (int n = 1; n <= N; ++n) {
    const Eigen::Index idx = std::min<Eigen::Index>(k + n, s.size() - 1);
    (*lower)(n - 1) = s.lower(idx);
    (*upper)(n - 1) = s.upper(idx);
    (*rlower)(n - 1) = qp_->lower_bound(k, n);
    (*rupper)(n - 1) = qp_->upper_bound(k, n);
  }
}

std::string IsMpcAxis::describe_restriction(int k) const {
  std::ostringstream os;
  const auto& r = qp_->restriction();
  if (!r) return "IS-MPC, nominal: no restriction";
  const int N = qp_->options().horizon;
  os << "IS-MPC: tightening per side pair at n = 1: " << r->tight_upper(1) + r->tight_lower(1) << ", at n = N = " << N << ": "
     << r->tight_upper(N) + r->tight_lower(N) << "; h (the last step whose restricted box is non-empty, held beyond) at sample "
     << k << ": " << r->hold[size_t(std::min<size_t>(size_t(k), r->hold.size() - 1))] << ", smallest over the plan: " << r->min_hold()
     << ", first step empty in the narrowest box: " << r->first_empty_step;
  return os.str();
}

IsMpcRestriction linear_is_mpc_restriction(double shrink, int N, const ZmpSchedule& schedule, double dt) {
  if (!(shrink >= 0) || !std::isfinite(shrink))
    throw InvalidValueError("linear_is_mpc_restriction: shrink = " + number_text(shrink) + " m must be finite and >= 0");
  if (N < 1 || schedule.size() == 0) throw InvalidValueError("linear_is_mpc_restriction: horizon >= 1 and a schedule are needed");
  IsMpcRestriction r;
  r.tight_upper.resize(N + 1);
  for (int n = 0; n <= N; ++n) r.tight_upper(n) = shrink * double(n) / double(N);
  r.tight_lower = r.tight_upper;
  const Eigen::Index K = schedule.size();
  r.hold.assign(size_t(K), N);
  const Eigen::VectorXd width = schedule.upper - schedule.lower;
  for (int n = 1; n <= N && r.first_empty_step < 0; ++n)
    if (2 * r.tight_upper(n) > width.minCoeff()) r.first_empty_step = n;
  for (Eigen::Index k = 0; k < K; ++k) {
    for (int n = 1; n <= N; ++n) {
      const double w = width(std::min<Eigen::Index>(k + n, K - 1));
      if (w < 2 * r.tight_upper(n)) {
        std::ostringstream os;
        os << "the linearly shrinking ZMP bounds are empty at t = " << double(k) * dt << " s (sample " << k << "), prediction step "
           << n << ": box width " << w << " m < 2 x " << r.tight_upper(n) << " m";
        throw DegenerateSetError(os.str());
      }
    }
  }
  return r;
}

}  // namespace tubempc
