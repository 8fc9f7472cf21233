#include "tubempc/qp/dense_qp_solver.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Below this a Givens rotation loses its accuracy: a / hypot(a, b) of subnormal numbers is not
// a unit rotation (cs^2 + sn^2 = 1.0059 was seen), and J = L^{-T} Q stops being an orthogonal
// transform. The entries of J'n decay geometrically along a banded H (tridiagonal H, n >= 260)
// into that range; they are set to 0 instead (an error below 1e-292 in a normal's component).
constexpr double kNegligible = std::numeric_limits<double>::min() / std::numeric_limits<double>::epsilon();
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

bool QpSettings::IsValid(std::string* why) const {
  if (!(feasibility_tolerance > 0) || !(dependency_tolerance > 0)) {
    if (why) *why = "tolerances must be > 0";
    return false;
  }
  if (max_iterations < 0) {
    if (why) *why = "max_iterations = " + std::to_string(max_iterations) + " must be >= 0";
    return false;
  }
  if (!(optimality_tolerance > 0) || !(min_rcond >= 0) || max_variables < 1) {
    if (why) *why = "optimality_tolerance must be > 0, min_rcond >= 0 and max_variables >= 1";
    return false;
  }
  return true;
}

DenseQpSolver::DenseQpSolver(QpSettings settings) : settings_(settings) {
  std::string why;
  if (!settings_.IsValid(&why)) throw InvalidValueError("QpSettings: " + why);
}

void DenseQpSolver::setup(const QpProblem& problem) {
  const auto t0 = Clock::now();
  problem.Validate();
  {
    const double n = double(problem.num_variables()), rows = double(problem.num_equalities() + problem.num_inequalities());
    if (problem.num_variables() > settings_.max_variables) {
      throw ResourceLimitError("DenseQpSolver: " + std::to_string(problem.num_variables()) +
                               " variables, above max_variables = " + std::to_string(settings_.max_variables) +
                               " (the dense method costs O(n^3) per solve; use a structured solver or raise the limit)");
    }
    // H, L^{-T}, J, R and the copy of the rows.
    check_memory_estimate("DenseQpSolver with " + std::to_string(problem.num_variables()) + " variables",
                          8.0 * (4.0 * n * n + rows * n) + 64.0 * rows, settings_.max_memory_bytes);
  }
  problem_ = problem;
  if (problem_.E.rows() == 0) problem_.E.resize(0, problem_.H.rows());
  if (problem_.A.rows() == 0) problem_.A.resize(0, problem_.H.rows());
  const Eigen::Index n = problem_.num_variables();
  const Eigen::Index me = problem_.num_equalities(), mi = problem_.num_inequalities();
  Eigen::LLT<Eigen::MatrixXd> llt(problem_.H);
  convex_ = llt.info() == Eigen::Success;
  factor_status_ = QpStatus::kNotRun;
  factor_message_.clear();
  if (!convex_) {
    factor_status_ = QpStatus::kNotConvex;
    factor_message_ = "H is not positive definite (Cholesky failed)";
  } else {
    // Numerically singular H: the Cholesky factor exists but x = -H^{-1} f means nothing.
    const double rcond = llt.rcond();
    if (!(rcond >= settings_.min_rcond)) {
      convex_ = false;
      factor_status_ = QpStatus::kIllConditioned;
      std::ostringstream os;
      os << "H is numerically singular: reciprocal condition estimate " << rcond << " < min_rcond = " << settings_.min_rcond;
      factor_message_ = os.str();
    }
  }
  if (convex_) {
    // J0 = L^{-T}: J0 J0' = H^{-1}.
    L_inv_t_ = Eigen::MatrixXd::Identity(n, n);
    llt.matrixL().transpose().solveInPlace(L_inv_t_);
    convex_ = L_inv_t_.allFinite();
    if (!convex_) {
      factor_status_ = QpStatus::kIllConditioned;
      factor_message_ = "H is numerically singular: L^{-1} overflows";
    }
  }
  recovery_set_.reserve(static_cast<size_t>(n));
  J_.resize(n, n);
  R_.setZero(n, n);
  x_.resize(n);
  d_.resize(n);
  z_.resize(n);
  r_.resize(n);
  u_.resize(n);
  np_.resize(n);
  tmp_.resize(std::max<Eigen::Index>(n, mi));
  eq_sign_.assign(static_cast<size_t>(me), 1.0);
  active_.reserve(static_cast<size_t>(n));
  is_active_.assign(static_cast<size_t>(me + 2 * mi), 0);
  result_ = QpResult{};
  result_.message.reserve(256);
  result_.x.resize(n);
  result_.y_equality.resize(me);
  result_.z_inequality.resize(mi);
  result_.active_set.reserve(static_cast<size_t>(n));
  result_.setup_time = seconds_since(t0);
}

void DenseQpSolver::update_vectors(const Eigen::VectorXd& f, const Eigen::VectorXd& e, const Eigen::VectorXd& l,
                                   const Eigen::VectorXd& u) {
  if (f.size() != problem_.f.size() || e.size() != problem_.e.size() || l.size() != problem_.l.size() ||
      u.size() != problem_.u.size()) {
    std::ostringstream os;
    os << "DenseQpSolver::update_vectors: sizes f " << f.size() << ", e " << e.size() << ", l " << l.size()
       << ", u " << u.size() << " do not match the problem (" << problem_.f.size() << ", " << problem_.e.size()
       << ", " << problem_.l.size() << ", " << problem_.u.size() << ")";
    throw DimensionError(os.str());
  }
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    if (!(l(i) <= u(i)) || std::isnan(l(i)) || std::isnan(u(i))) {
      std::ostringstream os;
      os << "DenseQpSolver::update_vectors: row " << i << " has l = " << l(i) << ", u = " << u(i);
      throw InvalidValueError(os.str());
    }
  }
  problem_.f = f;
  problem_.e = e;
  problem_.l = l;
  problem_.u = u;
}

// Constraint ids: c < me equality (sign eq_sign_), me + 2i lower side of row i (a'x >= l),
// me + 2i + 1 upper side (-a'x >= -u). Every constraint reads n'x >= b.
double DenseQpSolver::bound(int c) const {
  const int me = static_cast<int>(problem_.num_equalities());
  if (c < me) return eq_sign_[size_t(c)] * problem_.e(c);
  const int i = (c - me) / 2;
  return ((c - me) % 2 == 0) ? problem_.l(i) : -problem_.u(i);
}

double DenseQpSolver::row_value(int c, const Eigen::VectorXd& x) const {
  const int me = static_cast<int>(problem_.num_equalities());
  if (c < me) return eq_sign_[size_t(c)] * problem_.E.row(c).dot(x);
  const int i = (c - me) / 2;
  const double v = problem_.A.row(i).dot(x);
  return ((c - me) % 2 == 0) ? v : -v;
}

void DenseQpSolver::normal(int c, Eigen::Ref<Eigen::VectorXd> out) const {
  const int me = static_cast<int>(problem_.num_equalities());
  if (c < me) {
    out = eq_sign_[size_t(c)] * problem_.E.row(c).transpose();
    return;
  }
  const int i = (c - me) / 2;
  if ((c - me) % 2 == 0) out = problem_.A.row(i).transpose();
  else out = -problem_.A.row(i).transpose();
}

// d = J' n_p is in d_. Rotate d(q..n-1) onto d(q) (Givens, bottom up; J's columns alike), then
// R(:, q) = d(0..q).
bool DenseQpSolver::add_to_factor(int c) {
  const Eigen::Index n = J_.rows();
  for (Eigen::Index k = n - 1; k > q_; --k) {
    const double a = d_(k - 1), b = d_(k);
    if (std::abs(b) < kNegligible) {
      d_(k) = 0.0;
      continue;
    }
    const double h = std::hypot(a, b), cs = a / h, sn = b / h;
    d_(k - 1) = h;
    d_(k) = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double j1 = J_(i, k - 1), j2 = J_(i, k);
      J_(i, k - 1) = cs * j1 + sn * j2;
      J_(i, k) = -sn * j1 + cs * j2;
    }
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  active_.push_back(c);
  is_active_[size_t(c)] = 1;
  ++q_;
  return true;
}

// Removes the active constraint at `pos`: delete its column of R, restore the triangle with
// Givens rotations on rows pos..q-1 (and the same on J's columns).
void DenseQpSolver::drop_from_factor(int pos) {
  const Eigen::Index n = J_.rows();
  is_active_[size_t(active_[size_t(pos)])] = 0;
  for (int j = pos; j < q_ - 1; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    u_(j) = u_(j + 1);
    active_[size_t(j)] = active_[size_t(j + 1)];
  }
  active_.pop_back();
  --q_;
  for (int j = pos; j < q_; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (std::abs(b) < kNegligible) {
      R_(j + 1, j) = 0.0;
      continue;
    }
    const double h = std::hypot(a, b), cs = a / h, sn = b / h;
    for (int k = j; k < q_; ++k) {
      const double r1 = R_(j, k), r2 = R_(j + 1, k);
      R_(j, k) = cs * r1 + sn * r2;
      R_(j + 1, k) = -sn * r1 + cs * r2;
    }
    R_(j + 1, j) = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double j1 = J_(i, j), j2 = J_(i, j + 1);
      J_(i, j) = cs * j1 + sn * j2;
      J_(i, j + 1) = -sn * j1 + cs * j2;
    }
  }
}

void DenseQpSolver::reset_iterate() {
  J_ = L_inv_t_;
  // R is not cleared: only its upper triangle of the first q columns (and, while a column is
  // dropped, the subdiagonal entry the shift writes) is ever read, and every column is written
  // whole when its constraint enters.
  q_ = 0;
  for (int c : active_) is_active_[size_t(c)] = 0;
  active_.clear();
  // x = -H^{-1} f = -J J' f.
  tmp_.head(J_.rows()).noalias() = J_.transpose() * problem_.f;
  x_.noalias() = -J_ * tmp_.head(J_.rows());
}

const QpResult& DenseQpSolver::solve() { return run(nullptr); }
const QpResult& DenseQpSolver::solve(const std::vector<ActiveConstraint>& warm) { return run(&warm); }

const QpResult& DenseQpSolver::run(const std::vector<ActiveConstraint>* warm) {
  const auto t0 = Clock::now();
  result_.message.clear();
  if (!convex_) {
    result_.iterations = 0;
    finish(factor_status_);
    result_.message = factor_message_;
    result_.solve_time = seconds_since(t0);
    return result_;
  }
  iterate(warm);
  if (result_.status == QpStatus::kOptimal && !optimality_holds()) {
    // Recovery: J and R rebuilt from L^{-T}, the final working set made active again.
    const int first = result_.iterations;
    recovery_set_.assign(result_.active_set.begin(), result_.active_set.end());
    iterate(&recovery_set_);
    result_.iterations += first;
    if (result_.status == QpStatus::kOptimal) {
      if (optimality_holds()) result_.message.clear();
      else result_.status = QpStatus::kInaccurate;
    }
  }
  result_.solve_time = seconds_since(t0);
  return result_;
}

bool DenseQpSolver::optimality_holds() {
  const Eigen::Index n = problem_.num_variables();
  const int me = static_cast<int>(problem_.num_equalities());
  const double tol = settings_.optimality_tolerance;
  tmp_.head(n).noalias() = problem_.H * x_;
  const double gscale = std::max({1.0, problem_.f.cwiseAbs().maxCoeff(), tmp_.head(n).cwiseAbs().maxCoeff()});
  const double stationarity = result_.dual_residual / gscale;
  const double primal = relative_primal_;  // computed by finish() with the absolute one
  double umax = 1.0;
  for (int j = 0; j < q_; ++j) umax = std::max(umax, std::abs(u_(j)));
  double sign = 0.0, slack = 0.0;
  for (int j = 0; j < q_; ++j) {
    const int c = active_[size_t(j)];
    slack = std::max(slack, std::abs(row_value(c, x_) - bound(c)) / std::max(1.0, std::abs(bound(c))));
    if (c >= me) sign = std::max(sign, -u_(j) / umax);
  }
  const char* worst = nullptr;
  double value = 0.0;
  if (!(primal <= tol)) worst = "relative primal violation", value = primal;
  else if (!(stationarity <= tol)) worst = "relative stationarity residual", value = stationarity;
  else if (!(sign <= tol)) worst = "wrong-signed multiplier (relative)", value = sign;
  else if (!(slack <= tol)) worst = "active row off its bound (relative)", value = slack;
  if (worst == nullptr) return true;
  char buf[160];
  std::snprintf(buf, sizeof buf, "KKT check failed: %s %.3g > optimality_tolerance %.3g", worst, value, tol);
  result_.message = buf;
  return false;
}

const QpResult& DenseQpSolver::iterate(const std::vector<ActiveConstraint>* warm) {
  const auto t0 = Clock::now();
  result_.iterations = 0;
  const Eigen::Index n = problem_.num_variables();
  const int me = static_cast<int>(problem_.num_equalities());
  const int mi = static_cast<int>(problem_.num_inequalities());
  const int max_iter = settings_.max_iterations > 0 ? settings_.max_iterations
                                                    : static_cast<int>(10 * (n + me + mi) + 50);
  const double ftol = settings_.feasibility_tolerance, dtol = settings_.dependency_tolerance;
  reset_iterate();
  int iter = 0;
  auto done = [&](QpStatus status) -> const QpResult& {
    finish(status);
    result_.iterations = std::min(iter, max_iter);
    result_.solve_time = seconds_since(t0);
    return result_;
  };

  auto violation_scale = [&](int c) { return std::max(1.0, std::abs(bound(c))); };
  bool infeasibility_certified = false;

  // One GI step sequence making constraint p active (or proving infeasibility). `force` adds
  // p with a full step of any sign (warm start); otherwise p is violated and t >= 0.
  // Returns false on infeasibility.
  auto make_active = [&](int p, bool force, bool is_equality) -> bool {
    double up = 0.0;  // multiplier of p so far
    while (true) {
      if (++iter > max_iter) return true;  // caller sees iter > max_iter
      normal(p, np_);
      d_.noalias() = J_.transpose() * np_;
      const Eigen::Index free = n - q_;
      if (free > 0) z_.noalias() = J_.rightCols(free) * d_.tail(free);
      else z_.setZero();
      if (q_ > 0) {
        r_.head(q_) = d_.head(q_);
        R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_.head(q_));
      }
      const double s = row_value(p, x_) - bound(p);
      const double znp = z_.dot(np_);
      const bool dependent = znp <= dtol * dtol * np_.squaredNorm() || free == 0;
      double t1 = kInf;
      int block = -1;
      if (!force) {
        for (int j = 0; j < q_; ++j) {
          if (active_[size_t(j)] < me) continue;  // equality multipliers are free
          if (r_(j) > 0.0) {
            const double ratio = u_(j) / r_(j);
            if (ratio < t1) {
              t1 = ratio;
              block = j;
            }
          }
        }
      }
      const double t2 = dependent ? kInf : -s / znp;
      if (dependent && (force || is_equality) && std::abs(s) <= ftol * violation_scale(p)) {
        return true;  // redundant: consistent with the active set, nothing to add
      }
      if (t1 == kInf && t2 == kInf) {
        // Dependent and no multiplier can decrease: n_p = sum_j r_j n_j with r_j <= 0 on the
        // inequalities (Farkas). Checked before it is believed: the combination must reproduce
        // n_p and give b_p - sum_j r_j b_j > 0 (then n_p'x <= sum r_j b_j < b_p for every x).
        tmp_.head(n) = np_;
        double gap = bound(p), scale = np_.cwiseAbs().maxCoeff();
        for (int j = 0; j < q_; ++j) {
          normal(active_[size_t(j)], z_);
          tmp_.head(n) -= r_(j) * z_;
          gap -= r_(j) * bound(active_[size_t(j)]);
          scale = std::max(scale, std::abs(r_(j)) * z_.cwiseAbs().maxCoeff());
        }
        const double residual = tmp_.head(n).cwiseAbs().maxCoeff();
        infeasibility_certified = residual <= 1e-9 * std::max(1.0, scale) && gap > ftol * violation_scale(p);
        if (!infeasibility_certified) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "infeasibility certificate fails: combination residual %.3g, bound gap %.3g",
                        residual, gap);
          result_.message = buf;
        }
        return false;
      }
      if (t2 == kInf) {
        // Dual step only: shift multipliers, then drop the blocking constraint.
        for (int j = 0; j < q_; ++j) u_(j) -= t1 * r_(j);
        up += t1;
        drop_from_factor(block);
        continue;
      }
      const double t = std::min(t1, t2);
      x_.noalias() += t * z_;
      for (int j = 0; j < q_; ++j) u_(j) -= t * r_(j);
      up += t;
      if (t == t2) {
        add_to_factor(p);
        u_(q_ - 1) = up;
        return true;
      }
      drop_from_factor(block);
    }
  };

  // Equalities: always active, the sign chosen so that the row starts violated or satisfied.
  for (int c = 0; c < me; ++c) {
    eq_sign_[size_t(c)] = 1.0;
    if (row_value(c, x_) - bound(c) > 0) eq_sign_[size_t(c)] = -1.0;
    if (!make_active(c, false, true)) {
      return done(infeasibility_certified ? QpStatus::kInfeasible : QpStatus::kInaccurate);
    }
    if (iter > max_iter) break;
  }

  if (warm != nullptr && iter <= max_iter) {
    for (const ActiveConstraint& w : *warm) {
      if (w.kind == ActiveConstraint::Kind::kEquality || w.index < 0 || w.index >= mi) continue;
      const int lower_side = me + 2 * w.index;
      const int c = lower_side + (w.kind == ActiveConstraint::Kind::kUpper ? 1 : 0);
      // Skip a row already in the working set on either side.
      if (is_active_[size_t(lower_side)] || is_active_[size_t(lower_side + 1)] || !std::isfinite(bound(c))) continue;
      if (q_ >= n) break;
      make_active(c, true, false);
      if (iter > max_iter) break;
    }
    // Restore dual feasibility: multipliers from J1' g = R u, drop the most negative until none.
    while (iter <= max_iter) {
      tmp_.head(n).noalias() = problem_.H * x_;
      tmp_.head(n) += problem_.f;
      if (q_ > 0) {
        u_.head(q_).noalias() = J_.leftCols(q_).transpose() * tmp_.head(n);
        R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(u_.head(q_));
      }
      // Any multiplier below rounding level is wrong-signed (a tolerance like -ftol kept
      // constraints with multipliers of -1e-12 and left x off the optimum by as much).
      int worst = -1;
      double umax = 1.0;
      for (int j = 0; j < q_; ++j) umax = std::max(umax, std::abs(u_(j)));
      double most = -64.0 * std::numeric_limits<double>::epsilon() * umax;
      for (int j = 0; j < q_; ++j) {
        if (active_[size_t(j)] >= me && u_(j) < most) {
          most = u_(j);
          worst = j;
        }
      }
      if (worst < 0) break;
      drop_from_factor(worst);
      ++iter;
      // Optimum on the larger face: x -= J2 J2' (H x + f).
      tmp_.head(n).noalias() = problem_.H * x_;
      tmp_.head(n) += problem_.f;
      const Eigen::Index free = n - q_;
      d_.head(free).noalias() = J_.rightCols(free).transpose() * tmp_.head(n);
      x_.noalias() -= J_.rightCols(free) * d_.head(free);
    }
  }

  // Main loop: add the most violated inequality until none is.
  while (iter <= max_iter) {
    int p = -1;
    double worst = 0.0;
    if (mi > 0) tmp_.head(mi).noalias() = problem_.A * x_;
    for (int i = 0; i < mi; ++i) {
      const double ax = tmp_(i);
      const double lo = problem_.l(i), hi = problem_.u(i);
      const int cl = me + 2 * i;
      if (!is_active_[size_t(cl)] && lo > -kInf) {
        const double v = (lo - ax) / std::max(1.0, std::abs(lo));
        if (v > ftol && v > worst) {
          worst = v;
          p = cl;
        }
      }
      if (!is_active_[size_t(cl + 1)] && hi < kInf) {
        const double v = (ax - hi) / std::max(1.0, std::abs(hi));
        if (v > ftol && v > worst) {
          worst = v;
          p = cl + 1;
        }
      }
    }
    if (p < 0) {
      return done(QpStatus::kOptimal);
    }
    if (!make_active(p, false, false)) {
      return done(infeasibility_certified ? QpStatus::kInfeasible : QpStatus::kInaccurate);
    }
  }
  return done(QpStatus::kMaxIterations);
}

void DenseQpSolver::finish(QpStatus status) {
  result_.status = status;
  const Eigen::Index n = problem_.num_variables();
  const int me = static_cast<int>(problem_.num_equalities());
  result_.active_set.clear();
  result_.y_equality.setZero();
  result_.z_inequality.setZero();
  if (!convex_) {
    result_.x.setZero();
    result_.objective = std::numeric_limits<double>::quiet_NaN();
    result_.primal_residual = result_.dual_residual = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  result_.x = x_;
  for (int j = 0; j < q_; ++j) {
    const int c = active_[size_t(j)];
    if (c < me) {
      result_.y_equality(c) = -eq_sign_[size_t(c)] * u_(j);
      result_.active_set.push_back({ActiveConstraint::Kind::kEquality, c});
    } else {
      const int i = (c - me) / 2;
      const bool lower = (c - me) % 2 == 0;
      result_.z_inequality(i) = lower ? -u_(j) : u_(j);
      result_.active_set.push_back({lower ? ActiveConstraint::Kind::kLower : ActiveConstraint::Kind::kUpper, i});
    }
  }
  // Residuals (absolute): stationarity and the worst constraint violation.
  d_.noalias() = problem_.H * x_;
  result_.objective = 0.5 * x_.dot(d_) + problem_.f.dot(x_);
  d_ += problem_.f;
  if (me > 0) d_.noalias() += problem_.E.transpose() * result_.y_equality;
  if (problem_.num_inequalities() > 0) d_.noalias() += problem_.A.transpose() * result_.z_inequality;
  result_.dual_residual = d_.head(n).cwiseAbs().maxCoeff();
  // Primal violation, absolute (reported) and relative to max(1, |bound|) (the KKT gate).
  double primal = 0.0, relative = 0.0;
  for (int c = 0; c < me; ++c) {
    const double v = std::abs(problem_.E.row(c).dot(x_) - problem_.e(c));
    primal = std::max(primal, v);
    relative = std::max(relative, v / std::max(1.0, std::abs(problem_.e(c))));
  }
  for (Eigen::Index i = 0; i < problem_.num_inequalities(); ++i) {
    const double ax = problem_.A.row(i).dot(x_), lo = problem_.l(i), hi = problem_.u(i);
    primal = std::max({primal, lo - ax, ax - hi});
    if (std::isfinite(lo)) relative = std::max(relative, (lo - ax) / std::max(1.0, std::abs(lo)));
    if (std::isfinite(hi)) relative = std::max(relative, (ax - hi) / std::max(1.0, std::abs(hi)));
  }
  result_.primal_residual = primal;
  relative_primal_ = relative;
}

}  // namespace tubempc
