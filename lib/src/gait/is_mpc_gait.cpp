#include "tubempc/gait/is_mpc_gait.hpp"

#include "tubempc/common/errors.hpp"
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

IsMpcAxis::IsMpcAxis(const SampledPlan& plan, int axis, double omega, const AxisDisturbance& d,
                     const IsMpcGaitOptions& options)
    : omega_(omega) {
  IsMpcOptions o;
  o.omega = omega;
  o.delta = plan.dt;
  o.horizon = options.horizon;
  o.input_weight = options.input_weight;
  o.zmp_tracking_weight = options.zmp_tracking_weight;
  o.tail = options.tail;
  if (options.horizon != plan.horizon) {
    throw InvalidValueError("IsMpcAxis: horizon = " + std::to_string(options.horizon) + " but the plan was sampled for " +
                            std::to_string(plan.horizon));
  }
  ZmpSchedule sched = axis_schedule(plan, axis);
  std::optional<IsMpcRestriction> r;
  if (options.restriction) r = is_mpc_restriction(omega, plan.dt, options.horizon, d.D, d.lower, d.upper, sched);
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
  result_.used_previous_plan = s.status != QpStatus::kOptimal;
  return result_;
}

CsvTable is_mpc_horizon_table(const IsMpcAxis& ax, const IsMpcAxis& ay, int k, double dt) {
  CsvTable t;
  t.header = {"j", "t", "x_lower", "x_upper", "x_restricted_lower", "x_restricted_upper",
              "y_lower", "y_upper", "y_restricted_lower", "y_restricted_upper"};
  const int N = ax.qp().options().horizon;
  for (int n = 1; n <= N; ++n) {
    std::vector<double> row{double(n), (k + n) * dt};
    for (const IsMpcAxis* a : {&ax, &ay}) {
      const ZmpSchedule& s = a->qp().schedule();
      const Eigen::Index idx = std::min<Eigen::Index>(k + n, s.size() - 1);
      row.push_back(s.lower(idx));
      row.push_back(s.upper(idx));
      row.push_back(a->qp().lower_bound(k, n));
      row.push_back(a->qp().upper_bound(k, n));
    }
    t.rows.push_back(row);
  }
  return t;
}

}  // namespace tubempc
