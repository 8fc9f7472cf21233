#include "tubempc/report/walk_qps.hpp"

#include <cmath>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/resources.hpp"
#include "tubempc/gait/footstep_plan.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/qp_json.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

bool WalkQpsOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (horizon < 1) return fail("--horizon = " + std::to_string(horizon) + " must be >= 1");
  if (!(delta > 0) || !std::isfinite(delta)) return fail("--delta = " + format_double(delta) + " must be positive");
  if (!(zmp_tracking_weight >= 0) || !std::isfinite(zmp_tracking_weight))
    return fail("--tracking = " + format_double(zmp_tracking_weight) + " must be finite and >= 0");
  if (!(com_height > 0) || !std::isfinite(com_height)) return fail("--com-height = " + format_double(com_height) + " must be positive");
  return true;
}

WalkQpsSummary write_walk_qps(const WalkQpsOptions& w, OutputDirectory& out) {
  std::string why;
  if (!w.IsValid(&why)) throw InvalidValueError(why);
  const FootstepPlan plan = straight_walk();
  const Eigen::Index K = static_cast<Eigen::Index>(std::ceil(plan.duration() / w.delta)) + 1;
  IsMpcOptions o;
  o.omega = lip_omega(9.81, w.com_height);
  o.delta = w.delta;
  o.horizon = w.horizon;
  o.input_weight = 10.0;
  o.zmp_tracking_weight = w.zmp_tracking_weight;
  o.tail = w.tail;
  // Each dense QP file holds about (N^2 + 3 N) numbers of ~25 bytes.
  const double N = w.horizon;
  check_memory_estimate("--horizon " + std::to_string(w.horizon) + " --delta " + format_double(w.delta) + " (" +
                            std::to_string(K) + " QP files on disk)",
                        double(K) * (N * N + 3 * N) * 25.0, w.max_memory_bytes);
  const IsMpcQp qp(o, sample_zmp_bounds(plan, w.delta, K));
  const IsMpcWalk walk = simulate_is_mpc_nominal(qp, Eigen::Vector3d::Zero(), K - 1);
  CsvTable t;
  t.header = {"k", "x_c", "xdot_c", "x_z", "status", "iterations", "solve_time_us", "cost"};
  for (Eigen::Index k = 0; k + 1 < static_cast<Eigen::Index>(walk.states.size()); ++k) {
    const Eigen::Vector3d& x = walk.states[size_t(k)];
    out.write("qp_" + std::to_string(k) + ".json", qp_to_json(qp.dense(x, k)));
    const auto& st = walk.steps[size_t(k)];
    t.rows.push_back({double(k), x(0), x(1), x(2), double(static_cast<int>(st.status)), double(st.iterations),
                      st.solve_time * 1e6, st.cost});
  }
  out.write("walk.csv", t.to_string());
  WalkQpsSummary s;
  s.qps = long(walk.steps.size());
  s.infeasible = walk.infeasible;
  s.fallbacks = walk.fallbacks;
  return s;
}

}  // namespace tubempc
