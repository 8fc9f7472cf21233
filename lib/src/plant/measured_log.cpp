#include "tubempc/plant/measured_log.hpp"

namespace tubempc {

GaitLog gait_log_of_run(const GaitRunResult& run) {
  const Eigen::Index n = Eigen::Index(run.log.size());
  GaitLog l;
  l.t.resize(n);
  l.com.resize(n, 2);
  l.zmp.resize(n, 2);
  l.com_velocity.resize(n, 2);
  for (Eigen::Index k = 0; k < n; ++k) {
    const GaitStepLog& s = run.log[size_t(k)];
    l.t(k) = s.t;
    for (int a = 0; a < 2; ++a) {
      l.com(k, a) = s.x[a](0);
      l.com_velocity(k, a) = s.x[a](1);
      l.zmp(k, a) = s.x[a](2);
    }
  }
  l.median_interval = n > 1 ? (l.t(n - 1) - l.t(0)) / double(n - 1) : 0.0;
  return l;
}

}  // namespace tubempc
