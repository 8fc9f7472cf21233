#include "tubempc/observer/disturbance_observer.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/lqr/dare.hpp"

namespace tubempc {

bool ObserverOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& name, double v, const char* rule) {
    if (why) *why = name + " = " + number_text(v) + " " + rule;
    return false;
  };
  struct Entry {
    const char* name;
    double value;
  };
  const Entry positive[] = {{"position_std", position_std}, {"zmp_std", zmp_std}, {"velocity_std", velocity_std},
                            {"disturbance_rate_std", disturbance_rate_std}};
  for (const Entry& e : positive)
    if (!(e.value > 0) || !std::isfinite(e.value)) return fail(e.name, e.value, "must be positive and finite");
  const Entry nonnegative[] = {{"position_process_std", position_process_std},
                               {"velocity_process_std", velocity_process_std},
                               {"zmp_process_std", zmp_process_std}};
  for (const Entry& e : nonnegative)
    if (!(e.value >= 0) || !std::isfinite(e.value)) return fail(e.name, e.value, "must be finite and >= 0");
  if (!std::isfinite(initial_estimate)) return fail("initial_estimate", initial_estimate, "must be finite");
  if (!std::isfinite(rate_bound)) return fail("rate_bound", rate_bound, "must be finite (negative: not stated)");
  if (!(decay_time > 0)) return fail("decay_time", decay_time, "must be positive (s; infinite: held constant)");
  return true;
}

DisturbanceObserverModel::DisturbanceObserverModel(const Eigen::Matrix3d& A, const Eigen::Vector3d& B, const Eigen::Vector3d& D,
                                                   double sample_time, const ObserverOptions& options)
    : dt_(sample_time), options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("ObserverOptions: " + why);
  if (!(sample_time > 0)) throw InvalidValueError("DisturbanceObserverModel: sample_time = " + number_text(sample_time));
  A_.setZero();
  A_.topLeftCorner<3, 3>() = A;
  A_.block<3, 1>(0, 3) = D;
  A_(3, 3) = std::exp(-sample_time / options.decay_time);
  B_.setZero();
  B_.head<3>() = B;
  const int m = options.measure_velocity ? 3 : 2;
  C_.setZero(m, 4);
  Eigen::VectorXd variance(m);
  C_(0, 0) = 1.0;
  variance(0) = options.position_std * options.position_std;
  if (options.measure_velocity) {
    C_(1, 1) = 1.0;
    variance(1) = options.velocity_std * options.velocity_std;
  }
  C_(m - 1, 2) = 1.0;
  variance(m - 1) = options.zmp_std * options.zmp_std;
  measured_count_ = m;
  measured_[0] = 0;
  measured_[1] = options.measure_velocity ? 1 : 2;
  measured_[2] = 2;
  Eigen::Vector4d q(options.position_process_std, options.velocity_process_std, options.zmp_process_std,
                    options.disturbance_rate_std);
  const Eigen::MatrixXd Q = q.cwiseProduct(q).asDiagonal();
  const Eigen::MatrixXd V = variance.asDiagonal();
  // The filter's DARE is the regulator's on the dual pair (A_a', C_m').
  const LqrSolution dual = solve_lqr(A_.transpose(), C_.transpose(), Q, V);
  P_ = dual.P;
  const Eigen::MatrixXd S = C_ * P_ * C_.transpose() + V;
  K_ = P_ * C_.transpose() * S.inverse();
  M_ = (Eigen::Matrix4d::Identity() - K_ * C_) * A_;
  rho_ = M_.eigenvalues().cwiseAbs().maxCoeff();
  if (!(rho_ < 1.0)) throw InvalidValueError("DisturbanceObserverModel: the error dynamics are not Schur (rho = " + number_text(rho_) + ")");
  // ebar / rbar = sum_n |e_4' M^n (I - K C) G|, summed until ||M^n||_F < 1e-15; the rest of the
  // series is at most ||M^n||_F times the part summed so far (each later term is e_4' M^j M^n G).
  const Eigen::Vector4d G = (Eigen::Matrix4d::Identity() - K_ * C_) * Eigen::Vector4d::UnitW();
  Eigen::Matrix4d power = Eigen::Matrix4d::Identity();
  double sum = 0.0;
  for (int n = 0; n < 1000000; ++n) {
    sum += std::abs((power * G)(3));
    power = M_ * power;
    if (power.norm() < 1e-15) break;
  }
  rate_gain_ = sum * (1.0 + 2.0 * power.norm());
}

double DisturbanceObserverModel::settling_time(double fraction) const {
  Eigen::Matrix4d power = Eigen::Matrix4d::Identity();
  int last_above = -1;
  for (int j = 0; j < 1000000 && power.norm() > fraction * 1e-6; ++j) {
    if (std::abs(power(3, 3)) > fraction) last_above = j;
    power = M_ * power;
  }
  return double(last_above + 1) * dt_;
}

std::vector<double> DisturbanceObserverModel::prediction_factors(int horizon) const {
  std::vector<double> f(size_t(std::max(horizon, 0)));
  for (size_t i = 0; i < f.size(); ++i) f[i] = std::pow(decay(), double(i));
  return f;
}

void DisturbanceObserver::reset(const Eigen::Vector3d& x, double d0) {
  z_.head<3>() = x;
  z_(3) = d0;
}

double DisturbanceObserver::update(double previous_input, const Eigen::Vector3d& measured) {
  const DisturbanceObserverModel& m = *model_;
  prior_.noalias() = m.A() * z_;
  prior_ += m.B() * previous_input;
  const Eigen::MatrixXd& K = m.gain();
  const int rows = m.measured_count();
  // C_m selects components: the innovation of row i is that component's measurement minus its prior.
  for (int i = 0; i < rows; ++i) innovation_(i) = measured(m.measured_index(i)) - prior_(m.measured_index(i));
  z_ = prior_;
  for (int i = 0; i < rows; ++i) z_ += K.col(i) * innovation_(i);
  return z_(3);
}

}  // namespace tubempc

namespace tubempc {

HeldEstimateDeviation held_estimate_deviation(const DisturbanceObserverModel& model, const std::vector<Eigen::Vector3d>& states,
                                              const std::vector<double>& inputs, int horizon, int skip) {
  const int K = int(states.size());
  if (skip < 0) skip = int(std::ceil(model.settling_time() / model.sample_time() - 1e-9));
  if (horizon < 1) throw InvalidValueError("held_estimate_deviation: horizon = " + std::to_string(horizon) + " must be >= 1");
  if (int(inputs.size()) != K - 1)
    throw InvalidValueError("held_estimate_deviation: " + std::to_string(inputs.size()) + " inputs for " + std::to_string(K) +
                            " states (expected one fewer)");
  if (K < skip + horizon + 1)
    throw InvalidValueError("held_estimate_deviation: " + std::to_string(K) + " samples, fewer than the " + std::to_string(skip) +
                            " skipped (the observer's settling) plus the horizon " + std::to_string(horizon) + " plus one");
  const Eigen::Matrix3d A = model.A().topLeftCorner<3, 3>();
  const Eigen::Vector3d B = model.B().head<3>(), D = model.D();
  const double dd = D.squaredNorm();
  std::vector<double> w(static_cast<size_t>(K - 1));
  std::vector<double> estimate(static_cast<size_t>(K));
  DisturbanceObserver obs(model);
  obs.reset(states[0], model.options().initial_estimate);
  estimate[0] = obs.disturbance();
  for (int k = 0; k + 1 < K; ++k) {
    w[size_t(k)] = D.dot(states[size_t(k + 1)] - A * states[size_t(k)] - B * inputs[size_t(k)]) / dd;
    estimate[size_t(k + 1)] = obs.update(inputs[size_t(k)], states[size_t(k + 1)]);
  }
  const std::vector<double> held = model.prediction_factors(horizon);
  HeldEstimateDeviation r;
  r.skipped = skip;
  r.samples = K - 1 - skip;
  r.lower = r.w_lower = INFINITY;
  r.upper = r.w_upper = -INFINITY;
  for (int k = skip; k + 1 < K; ++k) {
    r.w_lower = std::min(r.w_lower, w[size_t(k)]);
    r.w_upper = std::max(r.w_upper, w[size_t(k)]);
    for (int i = 0; i < horizon && k + i + 1 < K; ++i) {
      const double dev = w[size_t(k + i)] - held[size_t(i)] * estimate[size_t(k)];
      r.lower = std::min(r.lower, dev);
      r.upper = std::max(r.upper, dev);
    }
  }
  return r;
}

}  // namespace tubempc
