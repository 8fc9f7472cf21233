#include "tubempc/qp/dense_qp_solver.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"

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

QpStatus classify_hessian(const Eigen::MatrixXd& H, std::string* why) {
  const Eigen::Index n = H.rows();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H, Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending
  const double lmax = n > 0 ? lambda.cwiseAbs().maxCoeff() : 0.0;
  // Rounding of a symmetric eigensolver: |error| <~ n eps |H|_2.
  const double zero = 64.0 * double(std::max<Eigen::Index>(n, 1)) * std::numeric_limits<double>::epsilon() * lmax;
  std::ostringstream os;
  if (n > 0 && lambda(0) < -zero) {
    os << "H is not positive semidefinite: eigenvalue " << lambda(0) << " < 0 (|H|_2 = " << lmax << ")";
    if (why) *why = os.str();
    return QpStatus::kNotConvex;
  }
  Eigen::Index null_dim = 0;
  while (null_dim < n && lambda(null_dim) <= zero) ++null_dim;
  if (null_dim > 0) {
    os << "H is positive semidefinite and singular: null-space dimension " << null_dim << " of " << n
       << " (eigenvalues <= " << zero << ", |H|_2 = " << lmax
       << "); the problem is convex but not strictly: solve it with the exact oracle (solve_qp_exact), "
          "or regularise H + eps I";
    if (why) *why = os.str();
    return QpStatus::kSingularHessian;
  }
  os << "H is positive definite but numerically singular: smallest eigenvalue " << lambda(0) << ", largest " << lmax;
  if (why) *why = os.str();
  return QpStatus::kIllConditioned;
}

bool QpSettings::IsValid(std::string* why) const {
  if (!(feasibility_tolerance > 0) || !(dependency_tolerance > 0)) {
    if (why) *why = "tolerances must be > 0";
    return false;
  }
  if (max_iterations < 0) {
    if (why) *why = "max_iterations = " + std::to_string(max_iterations) + " must be >= 0";
    return false;
  }
  if (!(infeasibility_radius > 0)) {
    if (why) *why = "infeasibility_radius = " + number_text(infeasibility_radius) + " must be > 0";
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
                               " (the dense method costs O(n^3) per setup; use a structured solver or raise the limit)");
    }
    // H, L, K, C (twice), P, M, G, U and the vectors.
    check_memory_estimate("DenseQpSolver with " + std::to_string(problem.num_variables()) + " variables and " +
                              std::to_string(problem.num_equalities() + problem.num_inequalities()) + " rows",
                          8.0 * (4.0 * n * n + 6.0 * rows * n + rows * rows) + 128.0 * rows, settings_.max_memory_bytes);
  }
  problem_ = problem;
  if (problem_.E.rows() == 0) problem_.E.resize(0, problem_.H.rows());
  if (problem_.A.rows() == 0) problem_.A.resize(0, problem_.H.rows());
  const Eigen::Index n = problem_.num_variables();
  me_ = static_cast<int>(problem_.num_equalities());
  mi_ = static_cast<int>(problem_.num_inequalities());
  rows_ = me_ + mi_;
  Eigen::LLT<Eigen::MatrixXd> llt(problem_.H);
  convex_ = llt.info() == Eigen::Success;
  factor_status_ = QpStatus::kNotRun;
  factor_message_.clear();
  const double rcond = convex_ ? llt.rcond() : 0.0;
  if (!convex_ || !(rcond >= settings_.min_rcond)) {
    // No usable Cholesky factor: the eigenvalues say why (O(n^3), as the factorisation).
    convex_ = false;
    factor_status_ = classify_hessian(problem_.H, &factor_message_);
    if (factor_status_ == QpStatus::kIllConditioned) {
      std::ostringstream os;
      os << factor_message_ << "; reciprocal condition estimate " << rcond << " < min_rcond = " << settings_.min_rcond;
      factor_message_ = os.str();
    }
  }
  C_.resize(rows_, n);
  C_.topRows(me_) = problem_.E;
  C_.bottomRows(mi_) = problem_.A;
  if (convex_) {
    // M = L^{-1} C', P = L^{-T} M = H^{-1} C', G = M'M, H^{-1} = L^{-T} L^{-1}.
    M_ = C_.transpose();
    P_.resize(n, rows_);
    G_.setZero(rows_, rows_);
    if (rows_ > 0) {  // (Eigen's triangular solve takes a reference to the first entry)
      llt.matrixL().solveInPlace(M_);
      P_ = M_;
      llt.matrixL().transpose().solveInPlace(P_);
      G_.selfadjointView<Eigen::Lower>().rankUpdate(M_.transpose());
      G_.triangularView<Eigen::StrictlyUpper>() = G_.transpose();
    }
    K_.resize(n + rows_, n);
    K_.topRows(n).setIdentity();
    llt.solveInPlace(K_.topRows(n));
    K_.bottomRows(rows_) = P_.transpose();
    convex_ = K_.allFinite() && G_.allFinite();
    if (!convex_) {
      factor_status_ = QpStatus::kIllConditioned;
      factor_message_ = "H is numerically singular: H^{-1} C' overflows";
    }
  }
  recovery_set_.reserve(static_cast<size_t>(n));
  U_.setZero(n, n);
  kf_.resize(n + rows_);
  x0_.resize(n);
  r0_.resize(rows_);
  val_.resize(rows_);
  x_.resize(n);
  hx_.resize(n);
  u_.setZero(n);
  wvec_.resize(n);
  lvec_.resize(n);
  rvec_.resize(n);
  zvec_.resize(n);
  tmp_.resize(std::max<Eigen::Index>(n, rows_));
  inv_scale_.resize(2 * mi_);
  inv_diag_.resize(n);
  eq_sign_.assign(static_cast<size_t>(me_), 1.0);
  active_.reserve(static_cast<size_t>(n));
  is_active_.assign(static_cast<size_t>(me_ + 2 * mi_), 0);
  q_ = 0;
  result_ = QpResult{};
  result_.message.reserve(256);
  result_.x.resize(n);
  result_.y_equality.resize(me_);
  result_.z_inequality.resize(mi_);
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
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    if (!std::isfinite(f(i))) {
      std::ostringstream os;
      os << "DenseQpSolver::update_vectors: f(" << i << ") = " << f(i) << " is not finite";
      throw InvalidValueError(os.str());
    }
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

double DenseQpSolver::bound(int c) const {
  if (c < me_) return eq_sign_[size_t(c)] * problem_.e(c);
  const int i = (c - me_) / 2;
  return ((c - me_) % 2 == 0) ? problem_.l(i) : -problem_.u(i);
}

double DenseQpSolver::row_value(int c, const Eigen::VectorXd& x) const {
  return sign_of(c) * C_.row(row_of(c)).dot(x);
}

// wvec_(j) = m_{a_j}' m_c for the working set: signed entries of G.
void DenseQpSolver::gram_column(int c) {
  const int rc = row_of(c);
  const double sc = sign_of(c);
  const double* col = G_.data() + Eigen::Index(rc) * rows_;
  for (int j = 0; j < q_; ++j) {
    const int a = active_[size_t(j)];
    wvec_(j) = sc * sign_of(a) * col[row_of(a)];
  }
}

// G_W = U'U: lvec_ = U^{-T} wvec_, rvec_ = U^{-1} lvec_.
void DenseQpSolver::solve_factor(Eigen::Index q) {
  for (Eigen::Index i = 0; i < q; ++i) {
    const double* ui = U_.data() + i * U_.rows();  // column i of U = row i of L
    double acc = wvec_(i);
    for (Eigen::Index j = 0; j < i; ++j) acc -= ui[j] * lvec_(j);
    lvec_(i) = acc * inv_diag_(i);
  }
  for (Eigen::Index i = q - 1; i >= 0; --i) {
    double acc = lvec_(i);
    for (Eigen::Index j = i + 1; j < q; ++j) acc -= U_(i, j) * rvec_(j);
    rvec_(i) = acc * inv_diag_(i);
  }
}

void DenseQpSolver::append_to_factor(int c, double diagonal) {
  const Eigen::Index q = q_;
  for (Eigen::Index j = 0; j < q; ++j) U_(j, q) = lvec_(j);
  U_(q, q) = diagonal;
  inv_diag_(q) = 1.0 / diagonal;
  active_.push_back(c);
  is_active_[size_t(c)] = 1;
  ++q_;
}

// Removes the active constraint at `pos`: delete its column of U, restore the triangle with
// Givens rotations on rows pos..q-1.
void DenseQpSolver::drop_from_factor(int pos) {
  is_active_[size_t(active_[size_t(pos)])] = 0;
  for (int j = pos; j < q_ - 1; ++j) {
    U_.col(j).head(j + 2) = U_.col(j + 1).head(j + 2);
    u_(j) = u_(j + 1);
    active_[size_t(j)] = active_[size_t(j + 1)];
  }
  active_.pop_back();
  --q_;
  for (int j = pos; j < q_; ++j) {
    const double a = U_(j, j), b = U_(j + 1, j);
    if (std::abs(b) < kNegligible) {
      U_(j + 1, j) = 0.0;
      continue;
    }
    const double h = std::hypot(a, b), cs = a / h, sn = b / h;
    for (int k = j; k < q_; ++k) {
      const double r1 = U_(j, k), r2 = U_(j + 1, k);
      U_(j, k) = cs * r1 + sn * r2;
      U_(j + 1, k) = -sn * r1 + cs * r2;
    }
    U_(j + 1, j) = 0.0;
  }
  for (int j = pos; j < q_; ++j) inv_diag_(j) = 1.0 / U_(j, j);
  u_(q_) = 0.0;
}

// beta_j = b_j - n_j' x0 on the working set; u = G_W^{-1} beta.
void DenseQpSolver::multipliers_from_scratch() {
  for (int j = 0; j < q_; ++j) {
    const int c = active_[size_t(j)];
    wvec_(j) = bound(c) - sign_of(c) * r0_(row_of(c));
  }
  solve_factor(q_);
  u_.head(q_) = rvec_.head(q_);
}

void DenseQpSolver::row_values_from_multipliers() {
  val_ = r0_;
  for (int j = 0; j < q_; ++j) {
    const int c = active_[size_t(j)];
    val_.noalias() += (u_(j) * sign_of(c)) * G_.col(row_of(c));
  }
}

void DenseQpSolver::primal_from_multipliers() {
  x_ = x0_;
  for (int j = 0; j < q_; ++j) {
    const int c = active_[size_t(j)];
    x_.noalias() += (u_(j) * sign_of(c)) * P_.col(row_of(c));
  }
  if (rows_ > 0) val_.noalias() = C_ * x_;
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
    // Recovery: the factor rebuilt from G, the final working set made active again.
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
  const double tol = settings_.optimality_tolerance;
  // hx_ = H x was computed by finish().
  const double gscale = std::max({1.0, problem_.f.cwiseAbs().maxCoeff(), hx_.cwiseAbs().maxCoeff()});
  const double stationarity = result_.dual_residual / gscale;
  const double primal = relative_primal_;  // computed by finish() with the absolute one
  double umax = 1.0;
  for (int j = 0; j < q_; ++j) umax = std::max(umax, std::abs(u_(j)));
  double sign = 0.0, slack = 0.0;
  for (int j = 0; j < q_; ++j) {
    const int c = active_[size_t(j)];
    slack = std::max(slack, std::abs(sign_of(c) * val_(row_of(c)) - bound(c)) / std::max(1.0, std::abs(bound(c))));
    if (c >= me_) sign = std::max(sign, -u_(j) / umax);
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
  const int me = me_, mi = mi_;
  const int max_iter = settings_.max_iterations > 0 ? settings_.max_iterations
                                                    : static_cast<int>(10 * (n + me + mi) + 50);
  const double ftol = settings_.feasibility_tolerance, dtol = settings_.dependency_tolerance;
  for (int c : active_) is_active_[size_t(c)] = 0;
  active_.clear();
  q_ = 0;
  // The unconstrained minimiser x0 = -H^{-1} f and every row's value there, in one product.
  kf_.noalias() = K_ * problem_.f;
  x0_ = -kf_.head(n);
  r0_ = -kf_.tail(rows_);
  val_ = r0_;
  // 1 / max(1, |bound|) per side: the violation scale, without a division per row and iteration.
  for (int i = 0; i < mi; ++i) {
    inv_scale_(2 * i) = 1.0 / std::max(1.0, std::abs(problem_.l(i)));
    inv_scale_(2 * i + 1) = 1.0 / std::max(1.0, std::abs(problem_.u(i)));
  }
  int iter = 0;
  auto done = [&](QpStatus status) -> const QpResult& {
    finish(status);
    result_.iterations = std::min(iter, max_iter);
    result_.solve_time = seconds_since(t0);
    return result_;
  };
  auto violation_scale = [&](int c) { return std::max(1.0, std::abs(bound(c))); };
  bool infeasibility_certified = false;
  bool breakdown = false;  // make_active found no finite step: ILL_CONDITIONED
  // The most negative multiplier of an inequality below rounding level (-1: none). A tolerance
  // like -ftol kept constraints with multipliers of -1e-12 and left x off the optimum by as much.
  auto most_negative = [&]() {
    double umax = 1.0;
    for (int j = 0; j < q_; ++j) umax = std::max(umax, std::abs(u_(j)));
    double most = -64.0 * std::numeric_limits<double>::epsilon() * umax;
    int worst = -1;
    for (int j = 0; j < q_; ++j) {
      if (active_[size_t(j)] >= me && u_(j) < most) {
        most = u_(j);
        worst = j;
      }
    }
    return worst;
  };

  // The GI step sequence making violated constraint p active (t >= 0), or proving the problem
  // infeasible (returns false).
  auto make_active = [&](int p, bool is_equality) -> bool {
    double up = 0.0;  // multiplier of p so far
    const int rp = row_of(p);
    const double sp = sign_of(p);
    const double gpp = G_(rp, rp);
    while (true) {
      if (++iter > max_iter) return true;  // caller sees iter > max_iter
      const Eigen::Index q = q_;
      gram_column(p);
      solve_factor(q);
      // z = m_p - M_W r; |z|^2 = m_p'z = G_pp - w'r, recomputed from M when that cancels.
      double zz = gpp - lvec_.head(q).squaredNorm();
      if (q > 0 && !(zz > 1e-6 * gpp)) {
        zvec_ = sp * M_.col(rp);
        for (Eigen::Index j = 0; j < q; ++j) {
          const int a = active_[size_t(j)];
          zvec_.noalias() -= (rvec_(j) * sign_of(a)) * M_.col(row_of(a));
        }
        zz = zvec_.squaredNorm();
      }
      bool dependent = q >= n || !(zz > dtol * dtol * gpp);
      const double s = sp * val_(rp) - bound(p);  // < 0: violated
      double t1 = kInf;
      int block = -1;
      for (Eigen::Index j = 0; j < q; ++j) {
        if (active_[size_t(j)] < me) continue;  // equality multipliers are free
        if (rvec_(j) > 0.0) {
          const double ratio = u_(j) / rvec_(j);
          if (ratio < t1) {
            t1 = ratio;
            block = int(j);
          }
        }
      }
      if (dependent && is_equality && std::abs(s) <= ftol * violation_scale(p)) {
        return true;  // redundant: consistent with the active set, nothing to add
      }
      if (dependent && t1 == kInf) {
        // Dependent and no multiplier can decrease: n_p = sum_j r_j n_j with r_j <= 0 on the
        // inequalities (Farkas). Checked in the original rows before it is believed: the
        // combination reproduces n_p up to a residual rho_vec, and b_p - sum_j r_j b_j = gap > 0
        // then excludes every x with |x|_inf < gap / |rho_vec|_1.
        tmp_.head(n) = sp * C_.row(rp).transpose();
        double gap = bound(p);
        for (Eigen::Index j = 0; j < q; ++j) {
          const int a = active_[size_t(j)];
          tmp_.head(n).noalias() -= (rvec_(j) * sign_of(a)) * C_.row(row_of(a)).transpose();
          gap -= rvec_(j) * bound(a);
        }
        const double residual = tmp_.head(n).lpNorm<1>();
        const double radius = residual > 0 ? gap / residual : kInf;
        infeasibility_certified = gap > ftol * violation_scale(p) && radius >= settings_.infeasibility_radius;
        if (infeasibility_certified) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "infeasible: a checked combination of %d rows excludes every x with |x|_inf < %.3g (bound gap %.3g)",
                        int(q) + 1, radius, gap);
          result_.message = buf;
          return false;
        }
        if (q >= n || !(zz > 0) || !std::isfinite(zz)) {
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "infeasibility not proven: the combination's residual %.3g and bound gap %.3g exclude only "
                        "|x|_inf < %.3g, below infeasibility_radius %.3g",
                        residual, gap, radius, settings_.infeasibility_radius);
          result_.message = buf;
          return false;
        }
        dependent = false;  // not dependent after all: a (long) primal step adds the row
      }
      const double t2 = dependent ? kInf : -s / zz;
      if (block < 0 && !(t2 < kInf)) {
        // Neither step is finite (zz underflowed, or s is not a number): no GI step exists.
        char buf[160];
        std::snprintf(buf, sizeof buf, "numerical breakdown: no finite step adds row %d (|z|^2 = %.3g, slack %.3g)", p,
                      zz, s);
        result_.message = buf;
        breakdown = true;
        return false;
      }
      if (t2 == kInf) {
        // Dual step only: shift multipliers, then drop the blocking constraint.
        for (Eigen::Index j = 0; j < q; ++j) u_(j) -= t1 * rvec_(j);
        up += t1;
        drop_from_factor(block);
        continue;
      }
      const double t = std::min(t1, t2);
      // v += t z: the row values move by t M'z = t (sign_p G(:, p) - sum_j r_j sign_j G(:, j)).
      val_.noalias() += (t * sp) * G_.col(rp);
      for (Eigen::Index j = 0; j < q; ++j) {
        const int a = active_[size_t(j)];
        val_.noalias() -= (t * rvec_(j) * sign_of(a)) * G_.col(row_of(a));
      }
      for (Eigen::Index j = 0; j < q; ++j) u_(j) -= t * rvec_(j);
      up += t;
      if (t == t2) {
        append_to_factor(p, std::sqrt(zz));
        u_(q_ - 1) = up;
        return true;
      }
      drop_from_factor(block);
    }
  };

  // Equalities: always active, the sign chosen so that the row starts violated (or satisfied).
  for (int c = 0; c < me; ++c) {
    eq_sign_[size_t(c)] = 1.0;
    if (val_(c) - problem_.e(c) > 0) eq_sign_[size_t(c)] = -1.0;
    if (!make_active(c, true)) {
      return done(infeasibility_certified ? QpStatus::kInfeasible
                  : breakdown             ? QpStatus::kIllConditioned
                                          : QpStatus::kInaccurate);
    }
    if (iter > max_iter) break;
  }

  if (warm != nullptr && iter <= max_iter) {
    // The warm rows join the factor without moving x (no GI step); the multipliers then come
    // from G_W u = beta_W, and wrong-signed ones leave until every multiplier has its sign.
    bool added = false;
    for (const ActiveConstraint& w : *warm) {
      if (w.kind == ActiveConstraint::Kind::kEquality || w.index < 0 || w.index >= mi) continue;
      const int lower_side = me + 2 * w.index;
      const int c = lower_side + (w.kind == ActiveConstraint::Kind::kUpper ? 1 : 0);
      // Skip a row already in the working set on either side.
      if (is_active_[size_t(lower_side)] || is_active_[size_t(lower_side + 1)] || !std::isfinite(bound(c))) continue;
      if (q_ >= n) break;
      const double gcc = G_(row_of(c), row_of(c));
      gram_column(c);
      solve_factor(q_);
      const double zz = gcc - lvec_.head(q_).squaredNorm();
      if (!(zz > 1e-6 * gcc)) continue;  // (nearly) dependent: left to the iteration
      append_to_factor(c, std::sqrt(zz));
      added = true;
    }
    if (added) {
      while (true) {
        multipliers_from_scratch();
        const int worst = most_negative();
        if (worst < 0) break;
        drop_from_factor(worst);
        ++iter;
      }
      row_values_from_multipliers();
    }
  }

  // Main loop: add the most violated inequality until none is; then x afresh from the
  // multipliers and the row values from it, and again if that shows a violation.
  for (int pass = 0; pass < 3; ++pass) {
    while (iter <= max_iter) {
      int p = -1;
      double worst = 0.0;
      for (int i = 0; i < mi; ++i) {
        const double ax = val_(me + i);
        const double lo = problem_.l(i), hi = problem_.u(i);
        const int cl = me + 2 * i;
        if (!is_active_[size_t(cl)] && lo > -kInf) {
          const double v = (lo - ax) * inv_scale_(2 * i);
          if (v > ftol && v > worst) {
            worst = v;
            p = cl;
          }
        }
        if (!is_active_[size_t(cl + 1)] && hi < kInf) {
          const double v = (ax - hi) * inv_scale_(2 * i + 1);
          if (v > ftol && v > worst) {
            worst = v;
            p = cl + 1;
          }
        }
      }
      if (p < 0) break;
      if (!make_active(p, false)) {
        return done(infeasibility_certified ? QpStatus::kInfeasible
                  : breakdown             ? QpStatus::kIllConditioned
                                          : QpStatus::kInaccurate);
      }
    }
    if (iter > max_iter) return done(QpStatus::kMaxIterations);
    // Polish: the multipliers from scratch on the final working set (the incremental updates
    // drift over many adds and drops); a multiplier that turns wrong-signed leaves.
    multipliers_from_scratch();
    for (int worst = most_negative(); worst >= 0 && iter <= max_iter; worst = most_negative()) {
      drop_from_factor(worst);
      ++iter;
      multipliers_from_scratch();
    }
    primal_from_multipliers();
    bool violated = false;
    for (int i = 0; i < mi && !violated; ++i) {
      const double ax = val_(me + i), lo = problem_.l(i), hi = problem_.u(i);
      violated = (lo - ax) / std::max(1.0, std::abs(lo)) > ftol || (ax - hi) / std::max(1.0, std::abs(hi)) > ftol;
    }
    if (!violated) return done(QpStatus::kOptimal);
  }
  return done(QpStatus::kOptimal);  // the KKT check in finish()/optimality_holds() decides
}

void DenseQpSolver::finish(QpStatus status) {
  result_.status = status;
  const Eigen::Index n = problem_.num_variables();
  const int me = me_;
  result_.active_set.clear();
  result_.y_equality.setZero();
  result_.z_inequality.setZero();
  if (!convex_) {
    result_.x.setZero();
    result_.objective = std::numeric_limits<double>::quiet_NaN();
    result_.primal_residual = result_.dual_residual = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  if (status != QpStatus::kOptimal) {
    // x and the row values from the current multipliers (the optimal path formed them already).
    primal_from_multipliers();
  }
  result_.x = x_;
  // Stationarity, fresh: Hx + f + E'y + A'z over the active rows only (z is zero elsewhere).
  hx_.noalias() = problem_.H * x_;
  result_.objective = 0.5 * x_.dot(hx_) + problem_.f.dot(x_);
  tmp_.head(n) = hx_ + problem_.f;
  for (int j = 0; j < q_; ++j) {
    const int c = active_[size_t(j)];
    const int r = row_of(c);
    if (c < me) {
      result_.y_equality(c) = -eq_sign_[size_t(c)] * u_(j);
      result_.active_set.push_back({ActiveConstraint::Kind::kEquality, c});
      tmp_.head(n).noalias() += result_.y_equality(c) * C_.row(r).transpose();
    } else {
      const int i = (c - me) / 2;
      const bool lower = (c - me) % 2 == 0;
      result_.z_inequality(i) = lower ? -u_(j) : u_(j);
      result_.active_set.push_back({lower ? ActiveConstraint::Kind::kLower : ActiveConstraint::Kind::kUpper, i});
      tmp_.head(n).noalias() += result_.z_inequality(i) * C_.row(r).transpose();
    }
  }
  result_.dual_residual = n > 0 ? tmp_.head(n).cwiseAbs().maxCoeff() : 0.0;
  // Primal violation from the fresh row values val_ = C x, absolute (reported) and relative to
  // max(1, |bound|) (the KKT gate).
  double primal = 0.0, relative = 0.0;
  for (int c = 0; c < me; ++c) {
    const double v = std::abs(val_(c) - problem_.e(c));
    primal = std::max(primal, v);
    relative = std::max(relative, v / std::max(1.0, std::abs(problem_.e(c))));
  }
  for (int i = 0; i < mi_; ++i) {
    const double ax = val_(me + i), lo = problem_.l(i), hi = problem_.u(i);
    primal = std::max({primal, lo - ax, ax - hi});
    if (std::isfinite(lo)) relative = std::max(relative, (lo - ax) / std::max(1.0, std::abs(lo)));
    if (std::isfinite(hi)) relative = std::max(relative, (ax - hi) / std::max(1.0, std::abs(hi)));
  }
  result_.primal_residual = primal;
  relative_primal_ = relative;
}

}  // namespace tubempc
