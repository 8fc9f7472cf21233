#include "tubempc/mpc/is_mpc.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

bool IsMpcOptions::IsValid(std::string* why) const {
  auto bad = [&](const char* name, double v, const char* req) {
    if (why) {
      std::ostringstream os;
      os << name << " = " << v << " " << req;
      *why = os.str();
    }
    return false;
  };
  if (!(omega > 0) || !std::isfinite(omega)) return bad("omega", omega, "must be finite and > 0");
  if (!(delta > 0) || !std::isfinite(delta)) return bad("delta", delta, "must be finite and > 0");
  if (horizon < 1) return bad("horizon", horizon, "must be >= 1");
  if (!(input_weight > 0) || !std::isfinite(input_weight)) return bad("input_weight", input_weight, "must be finite and > 0");
  if (!(zmp_tracking_weight >= 0) || !std::isfinite(zmp_tracking_weight))
    return bad("zmp_tracking_weight", zmp_tracking_weight, "must be finite and >= 0");
  return true;
}

int IsMpcRestriction::min_hold() const {
  int h = int(tight_upper.size()) - 1;
  for (int v : hold) h = std::min(h, v);
  return h;
}

IsMpcRestriction is_mpc_restriction(double omega, double delta, int N, const Eigen::Vector3d& D, double wlo, double whi,
                                    const ZmpSchedule& schedule) {
  if (!(wlo <= whi) || !std::isfinite(wlo) || !std::isfinite(whi)) {
    std::ostringstream os;
    os << "is_mpc_restriction: W = [" << wlo << ", " << whi << "] is not an interval";
    throw InvalidValueError(os.str());
  }
  if (N < 1 || schedule.size() == 0) throw InvalidValueError("is_mpc_restriction: horizon >= 1 and a schedule are needed");
  const LtiSystem lip = lip_discrete_closed_form(omega, delta, Eigen::MatrixXd(D));
  IsMpcRestriction r;
  r.tight_upper = Eigen::VectorXd::Zero(N + 1);
  r.tight_lower = Eigen::VectorXd::Zero(N + 1);
  // h_{R_n}(+-C') = sum_{i<n} max_{w in W} +-C A^i D w, by the recursion g_i = A^i D.
  Eigen::Vector3d g = D;
  for (int n = 1; n <= N; ++n) {
    const double cz = g(2);
    r.tight_upper(n) = r.tight_upper(n - 1) + std::max(cz * wlo, cz * whi);
    r.tight_lower(n) = r.tight_lower(n - 1) + std::max(-cz * wlo, -cz * whi);
    g = lip.A() * g;
  }
  const Eigen::VectorXd width = schedule.upper - schedule.lower;
  const double narrowest = width.minCoeff();
  for (int n = 1; n <= N && r.first_empty_step < 0; ++n)
    if (r.tight_upper(n) + r.tight_lower(n) > narrowest) r.first_empty_step = n;
  const Eigen::Index K = schedule.size();
  r.hold.assign(size_t(K), 0);
  auto w_at = [&](Eigen::Index s) { return width(std::min(s, K - 1)); };
  // The largest h with width(k + n) >= t(min(n, h)) for n = 1..N: the steps n <= h check their
  // own t(n) (a prefix condition), the later ones t(h) against their narrowest box (a suffix
  // minimum), O(N) per sample.
  std::vector<double> suffix(size_t(N) + 2);
  for (Eigen::Index k = 0; k < K; ++k) {
    suffix[size_t(N) + 1] = std::numeric_limits<double>::infinity();
    for (int n = N; n >= 1; --n) suffix[size_t(n)] = std::min(suffix[size_t(n) + 1], w_at(k + n));
    int best = 0;
    for (int h = 1; h <= N; ++h) {
      const double t = r.tight_upper(h) + r.tight_lower(h);
      if (w_at(k + h) < t) break;                      // the prefix fails from here on
      if (t <= suffix[size_t(h) + 1]) best = h;        // the held restriction fits every later box
    }
    r.hold[size_t(k)] = best;
  }
  return r;
}

double IsMpcQp::lower_bound(Eigen::Index k, int n) const {
  double b = bound_at(schedule_.lower, k + n);
  if (restriction_) {
    const int h = restriction_->hold[size_t(std::min<Eigen::Index>(k, Eigen::Index(restriction_->hold.size()) - 1))];
    b += restriction_->tight_lower(std::min(n, h));
  }
  return b;
}

double IsMpcQp::upper_bound(Eigen::Index k, int n) const {
  double b = bound_at(schedule_.upper, k + n);
  if (restriction_) {
    const int h = restriction_->hold[size_t(std::min<Eigen::Index>(k, Eigen::Index(restriction_->hold.size()) - 1))];
    b -= restriction_->tight_upper(std::min(n, h));
  }
  return b;
}

IsMpcQp::IsMpcQp(IsMpcOptions options, ZmpSchedule schedule, std::optional<IsMpcRestriction> restriction)
    : options_(options), schedule_(std::move(schedule)), restriction_(std::move(restriction)) {
  if (restriction_ && (restriction_->tight_upper.size() != options.horizon + 1 || restriction_->hold.empty())) {
    throw InvalidValueError("IsMpcQp: the restriction was computed for horizon " +
                            std::to_string(restriction_->tight_upper.size() - 1) + ", the QP has " +
                            std::to_string(options.horizon));
  }
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidValueError("IsMpcOptions: " + why);
  if (schedule_.size() == 0) throw InvalidValueError("IsMpcQp: the ZMP schedule is empty");
  if (std::abs(schedule_.delta - options_.delta) > 1e-12 * options_.delta) {
    std::ostringstream os;
    os << "IsMpcQp: schedule delta = " << schedule_.delta << " differs from options delta = " << options_.delta;
    throw InvalidValueError(os.str());
  }
  const int N = options_.horizon;
  const double d = options_.delta, psi = options_.input_weight, beta = options_.zmp_tracking_weight;
  lambda_ = std::exp(-options_.omega * d);
  tail_weights_.resize(N);
  for (int i = 0; i < N; ++i) tail_weights_(i) = std::pow(lambda_, i);
  // z = x_z 1 + delta L u, L lower-triangular ones.
  const Eigen::MatrixXd L = Eigen::MatrixXd::Ones(N, N).triangularView<Eigen::Lower>();
  template_.H = 2.0 * psi * Eigen::MatrixXd::Identity(N, N);
  if (beta > 0) template_.H += 2.0 * beta * d * d * L.transpose() * L;
  template_.f = Eigen::VectorXd::Zero(N);
  template_.E = ((1.0 - lambda_) / options_.omega) * tail_weights_.transpose();
  template_.e = Eigen::VectorXd::Zero(1);
  template_.A = d * L;
  template_.l = Eigen::VectorXd::Zero(N);
  template_.u = Eigen::VectorXd::Zero(N);
}

double IsMpcQp::bound_at(const Eigen::VectorXd& v, Eigen::Index k) const {
  return v(std::min<Eigen::Index>(k, v.size() - 1));
}

double IsMpcQp::stability_rhs(const Eigen::Vector3d& x, Eigen::Index k) const {
  const double omega = options_.omega;
  const double xu = x(0) + x(1) / omega, xz = x(2);
  const int N = options_.horizon;
  switch (options_.tail) {
    case IsMpcTail::kTruncated:
      return xu - xz;
    case IsMpcTail::kPeriodic:
      return (1.0 - std::pow(lambda_, N)) * (xu - xz);
    case IsMpcTail::kAnticipative: {
      // u~_i = (z_ref(k+i+1) - z_ref(k+i)) / delta for i >= N, until the reference is constant.
      double tail = 0.0, w = std::pow(lambda_, N);
      const Eigen::Index last = schedule_.size() - 1;
      for (Eigen::Index i = N; k + i < last; ++i) {
        tail += w * (schedule_.reference(k + i + 1) - schedule_.reference(k + i)) / options_.delta;
        w *= lambda_;
      }
      return xu - xz - ((1.0 - lambda_) / omega) * tail;
    }
  }
  return xu - xz;
}

void IsMpcQp::fill_dense_vectors(const Eigen::Vector3d& x, Eigen::Index k, QpProblem* qp) const {
  const int N = options_.horizon;
  const double d = options_.delta, beta = options_.zmp_tracking_weight, xz = x(2);
  qp->e(0) = stability_rhs(x, k);
  // f = 2 beta delta L' (x_z 1 - r): suffix sums of (x_z - r_i).
  double suffix = 0.0;
  for (int i = N - 1; i >= 0; --i) {
    suffix += xz - bound_at(schedule_.reference, k + i + 1);
    qp->f(i) = 2.0 * beta * d * suffix;
  }
  for (int i = 0; i < N; ++i) {
    qp->l(i) = lower_bound(k, i + 1) - xz;
    qp->u(i) = upper_bound(k, i + 1) - xz;
  }
}

QpProblem IsMpcQp::dense(const Eigen::Vector3d& x, Eigen::Index k) const {
  QpProblem qp = template_;
  fill_dense_vectors(x, k, &qp);
  return qp;
}

void IsMpcQp::fill_zmp_form(const Eigen::Vector3d& x, Eigen::Index k, TridiagonalQp* qp) const {
  const int N = options_.horizon;
  const double d = options_.delta, psi = options_.input_weight, beta = options_.zmp_tracking_weight;
  const double z0 = x(2), c = psi / (d * d);
  qp->diagonal.resize(N);
  qp->off_diagonal.resize(N - 1);
  qp->f.resize(N);
  qp->lower.resize(N);
  qp->upper.resize(N);
  qp->equality_row.resize(N);
  // Psi/delta^2 sum_{i<N} (z_{i+1} - z_i)^2 + beta sum (z_i - r_i)^2, z_0 = x_z fixed.
  for (int i = 0; i < N; ++i) {
    qp->diagonal(i) = 2.0 * c * (i + 1 < N ? 2.0 : 1.0) + 2.0 * beta;
    if (i + 1 < N) qp->off_diagonal(i) = -2.0 * c;
    qp->f(i) = -2.0 * beta * bound_at(schedule_.reference, k + i + 1);
    qp->lower(i) = lower_bound(k, i + 1);
    qp->upper(i) = upper_bound(k, i + 1);
    // sum_i lambda^i (z_{i+1} - z_i): coefficient of z_j is lambda^{j-1} - lambda^j (j < N).
    qp->equality_row(i) = tail_weights_(i) - (i + 1 < N ? tail_weights_(i + 1) : 0.0);
  }
  qp->f(0) -= 2.0 * c * z0;
  qp->has_equality = true;
  qp->equality_rhs = stability_rhs(x, k) * options_.omega * d / (1.0 - lambda_) + z0;
}

TridiagonalQp IsMpcQp::zmp_form(const Eigen::Vector3d& x, Eigen::Index k) const {
  TridiagonalQp qp;
  fill_zmp_form(x, k, &qp);
  return qp;
}

Eigen::VectorXd IsMpcQp::inputs_from_zmp(const Eigen::VectorXd& z, double x_z) const {
  Eigen::VectorXd u(z.size());
  inputs_from_zmp(z, x_z, &u);
  return u;
}

void IsMpcQp::inputs_from_zmp(const Eigen::VectorXd& z, double x_z, Eigen::VectorXd* u) const {
  if (u->size() != z.size()) throw DimensionError("IsMpcQp::inputs_from_zmp: u has another size than z");
  double prev = x_z;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    (*u)(i) = (z(i) - prev) / options_.delta;
    prev = z(i);
  }
}

double IsMpcQp::cost(const Eigen::VectorXd& u, const Eigen::Vector3d& x, Eigen::Index k) const {
  double J = options_.input_weight * u.squaredNorm();
  double z = x(2);
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    z += options_.delta * u(i);
    const double e = z - bound_at(schedule_.reference, k + i + 1);
    J += options_.zmp_tracking_weight * e * e;
  }
  return J;
}


IsMpcController::IsMpcController(const IsMpcQp& qp) : qp_(qp) {
  const int N = qp_.options().horizon;
  structured_solver_.reserve(N);
  qp_.fill_zmp_form(Eigen::Vector3d::Zero(), 0, &structured_);  // sizes the workspace once
  dense_ = qp_.dense_template();
  // The dense fallback exists only where the dense method is allowed (QpSettings::max_variables):
  // above it the structured solver's own status stands.
  try {
    dense_solver_.setup(dense_);
    dense_available_ = true;
  } catch (const ResourceLimitError&) {
    dense_available_ = false;
  }
  warm_.reserve(size_t(N));
  plan_ = ShiftedPlan(N);
}

IsMpcController::Step IsMpcController::step(const Eigen::Vector3d& x, Eigen::Index k) {
  Step out;
  const int N = qp_.options().horizon;
  qp_.fill_zmp_form(x, k, &structured_);
  // Shift the previous bound states by one sample (the horizon recedes), repeat the last.
  if (static_cast<int>(warm_.size()) == N) {
    for (int i = 0; i + 1 < N; ++i) warm_[size_t(i)] = warm_[size_t(i + 1)];
  }
  const TridiagonalQpResult& r = structured_solver_.solve(structured_, warm_);
  out.iterations = r.iterations;
  out.solve_time = r.solve_time;
  if (r.status == QpStatus::kOptimal) {
    out.status = QpStatus::kOptimal;
    warm_ = r.bound_state;
    qp_.inputs_from_zmp(r.z, x(2), &plan_.values());
  } else if (r.status == QpStatus::kInfeasible) {
    // Decided exactly by the structured solver (the stability equality cannot be met inside the
    // bounds): a status, not a reason to ask the dense solver.
    out.status = QpStatus::kInfeasible;
    warm_.clear();
  } else if (!dense_available_) {
    out.status = r.status;
    warm_.clear();
  } else {
    out.used_fallback = true;
    qp_.fill_dense_vectors(x, k, &dense_);
    dense_solver_.update_vectors(dense_.f, dense_.e, dense_.l, dense_.u);
    const QpResult& d = dense_solver_.solve();
    out.status = d.status;
    out.iterations += d.iterations;
    out.solve_time += d.solve_time;
    warm_.clear();
    if (d.status == QpStatus::kOptimal) plan_.accept(d.x);
  }
  if (out.status == QpStatus::kInfeasible && qp_.options().on_infeasible == IsMpcInfeasibleRule::kNearestBounded) {
    // Every coefficient a_j of the equality a'z = b in the ZMP positions is positive, so a'z over
    // the bounds ranges over [a'lower, a'upper]; infeasible means b lies outside it, and the plan
    // nearest to the equality is then unique: every ZMP on the bound on b's side.
    const TridiagonalQp& t = structured_;
    const double above = t.equality_row.dot(t.upper) - t.equality_rhs, below = t.equality_row.dot(t.lower) - t.equality_rhs;
    const bool to_upper = above < 0.0, to_lower = below > 0.0;
    if (to_upper || to_lower) {
      qp_.inputs_from_zmp(to_upper ? t.upper : t.lower, x(2), &plan_.values());
      out.nearest_bounded = true;
      // In the units of the dense form's E u - e: a'z - b times (1 - lambda) / (omega delta).
      const double omega = qp_.options().omega, delta = qp_.options().delta;
      out.equality_miss = (to_upper ? above : below) * (1.0 - qp_.lambda()) / (omega * delta);
    }
  }
  if (out.status == QpStatus::kOptimal || out.nearest_bounded) {
    out.input = plan_.first();
    out.cost = out.status == QpStatus::kOptimal ? qp_.cost(plan_.plan(), x, k) : std::numeric_limits<double>::quiet_NaN();
  } else {
    // Documented rule (mpc/shifted_plan.hpp): the previous plan shifted by one step, zeros
    // entering at the end; its first input applied (0 if there is none).
    plan_.shift();
    out.input = plan_.first();
    out.cost = std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

IsMpcWalk simulate_is_mpc_nominal(const IsMpcQp& qp, const Eigen::Vector3d& x0, Eigen::Index steps) {
  const LtiSystem lip = lip_discrete_closed_form(qp.options().omega, qp.options().delta, Eigen::Vector3d::Zero());
  IsMpcController controller(qp);
  IsMpcWalk walk;
  walk.states.push_back(x0);
  Eigen::Vector3d x = x0;
  for (Eigen::Index k = 0; k < steps; ++k) {
    const IsMpcController::Step s = controller.step(x, k);
    walk.steps.push_back(s);
    walk.fallbacks += s.used_fallback;
    walk.infeasible += s.status == QpStatus::kInfeasible;
    x = lip.A() * x + lip.B() * s.input;
    walk.states.push_back(x);
  }
  return walk;
}

}  // namespace tubempc
