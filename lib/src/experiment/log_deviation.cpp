#include "tubempc/experiment/log_deviation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

std::string AxisLogDeviation::describe() const {
  const HeldEstimateDeviation& d = deviation;
  std::ostringstream os;
  os << "W~ (" << (axis == 0 ? "x" : "y") << "): w - d^ in [" << format_double(d.lower) << ", " << format_double(d.upper)
     << "] m/s^2 over " << d.samples << " residuals (the first " << d.skipped << " samples, the observer's settling, skipped), beside w in ["
     << format_double(d.w_lower) << ", " << format_double(d.w_upper) << "] m/s^2: the largest |w - d^| is "
     << format_double(std::max(-d.lower, d.upper) / std::max(-d.w_lower, d.w_upper)) << " of the largest |w| (the half-width of the uncompensated tube's W)";
  return os.str();
}

std::vector<AxisLogDeviation> add_log_deviation(const GaitLog& log, int horizon, LipFitResult* fit) {
  if (!log.has_velocity())
    throw InvalidValueError("fit --deviation: the log has no CoM velocity (com_vx, com_vy), which the observer measures");
  if (!log.gaps.empty())
    throw InvalidValueError("fit --deviation: the log has " + std::to_string(log.gaps.size()) + " gaps; the observer needs uniform sampling");
  const double dt = log.median_interval;
  for (Eigen::Index k = 0; k + 1 < log.size(); ++k) {
    const double h = log.t(k + 1) - log.t(k);
    if (std::abs(h - dt) > 1e-6 * dt)
      throw InvalidValueError("fit --deviation: the interval at t = " + format_double(log.t(k)) + " s is " + format_double(h) +
                              " s, not the median " + format_double(dt) + " s; the observer needs uniform sampling");
  }
  const Eigen::Vector3d D = discretize_lip_disturbance(fit->omega, dt, Eigen::Vector3d(0, 1, 0));
  const LtiSystem m = lip_discrete_closed_form(fit->omega, dt, Eigen::MatrixXd(D));
  const DisturbanceObserverModel model(m.A(), m.B().col(0), D, dt, ObserverOptions{});
  fit->deviation_horizon = horizon;
  std::vector<AxisLogDeviation> out;
  for (int a = 0; a < 2; ++a) {
    std::vector<Eigen::Vector3d> states(size_t(log.size()));
    std::vector<double> inputs(size_t(log.size() - 1));
    for (Eigen::Index k = 0; k < log.size(); ++k) states[size_t(k)] = Eigen::Vector3d(log.com(k, a), log.com_velocity(k, a), log.zmp(k, a));
    for (Eigen::Index k = 0; k + 1 < log.size(); ++k) inputs[size_t(k)] = (log.zmp(k + 1, a) - log.zmp(k, a)) / dt;
    AxisLogDeviation d{a, held_estimate_deviation(model, states, inputs, horizon)};
    fit->deviation_lower(a) = std::min(d.deviation.lower, 0.0);
    fit->deviation_upper(a) = std::max(d.deviation.upper, 0.0);
    fit->residual_w_lower(a) = d.deviation.w_lower;
    fit->residual_w_upper(a) = d.deviation.w_upper;
    out.push_back(d);
  }
  return out;
}

}  // namespace tubempc
