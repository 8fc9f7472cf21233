#include "tubempc/experiment/synthetic_log.hpp"

#include <cmath>
#include <random>

#include "tubempc/common/errors.hpp"

namespace tubempc {

bool LogNoise::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(position_sigma >= 0) || !(velocity_sigma >= 0) || !std::isfinite(position_sigma) || !std::isfinite(velocity_sigma))
    return fail("noise sigmas must be finite and >= 0");
  if (!(outlier_fraction >= 0 && outlier_fraction <= 1)) return fail("outlier_fraction must lie in [0, 1]");
  if (!(outlier_size >= 0) || !std::isfinite(outlier_size)) return fail("outlier_size must be finite and >= 0");
  return true;
}

GaitLog make_gait_log(const GaitRunResult& run, const LogNoise& n) {
  std::string why;
  if (!n.IsValid(&why)) throw InvalidValueError("LogNoise: " + why);
  const Eigen::Index K = Eigen::Index(run.log.size());
  std::mt19937 rng(n.seed);
  std::normal_distribution<double> N01(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  GaitLog g;
  g.t.resize(K);
  g.com.resize(K, 2);
  g.zmp.resize(K, 2);
  if (n.velocity) g.com_velocity.resize(K, 2);
  for (Eigen::Index k = 0; k < K; ++k) {
    const GaitStepLog& s = run.log[size_t(k)];
    g.t(k) = s.t;
    for (int a = 0; a < 2; ++a) {
      g.com(k, a) = s.x[a](0) + n.position_sigma * N01(rng);
      g.zmp(k, a) = s.x[a](2) + n.position_sigma * N01(rng);
      if (n.velocity) g.com_velocity(k, a) = s.x[a](1) + n.velocity_sigma * N01(rng);
    }
    if (n.outlier_fraction > 0 && U(rng) < n.outlier_fraction) {
      const int a = U(rng) < 0.5 ? 0 : 1;
      const double d = (U(rng) < 0.5 ? -1.0 : 1.0) * n.outlier_size;
      if (U(rng) < 0.5) g.com(k, a) += d;
      else g.zmp(k, a) += d;
    }
  }
  g.median_interval = K > 1 ? run.log[1].t - run.log[0].t : 0.0;
  return g;
}

}  // namespace tubempc
