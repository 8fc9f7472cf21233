#include "tubempc/qp/stage_qp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "tubempc/common/checks.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"

namespace tubempc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

bool StageQpOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (!(primal_tolerance > 0) || !std::isfinite(primal_tolerance))
    return fail("primal_tolerance = " + number_text(primal_tolerance) + " must be positive and finite");
  if (!(dual_tolerance > 0) || !std::isfinite(dual_tolerance))
    return fail("dual_tolerance = " + number_text(dual_tolerance) + " must be positive and finite");
  if (!(infeasibility_radius > 0))
    return fail("infeasibility_radius = " + number_text(infeasibility_radius) + " must be > 0");
  if (!(dependency_tolerance > 0) || !(dependency_tolerance < 1))
    return fail("dependency_tolerance = " + number_text(dependency_tolerance) + " must lie in (0, 1)");
  if (max_iterations < 0) return fail("max_iterations = " + std::to_string(max_iterations) + " must be >= 0");
  return true;
}

StageQpSolver::StageQpSolver(StageQpProblem problem, StageQpOptions options) : p_(std::move(problem)), options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidValueError("StageQpOptions: " + why);
  require_square("Phi", p_.Phi);
  n_ = p_.Phi.rows();
  require_size("B", p_.B, n_, p_.B.cols());
  m_ = p_.B.cols();
  if (m_ < 1) throw DimensionError("StageQpProblem: B has no columns (no input)");
  require_size("Psi", p_.Psi, m_, m_);
  require_finite("Phi", p_.Phi);
  require_finite("B", p_.B);
  require_finite("Psi", p_.Psi);
  if (p_.horizon < 1) throw InvalidValueError("StageQpProblem: horizon = " + std::to_string(p_.horizon) + " must be >= 1");
  N_ = p_.horizon;
  rows_ = p_.row_state.rows();
  require_size("row_state", p_.row_state, rows_, n_);
  require_size("row_input", p_.row_input, rows_, m_);
  require_finite("row_state", p_.row_state);
  require_finite("row_input", p_.row_input);
  if (static_cast<Eigen::Index>(p_.row_stage.size()) != rows_) {
    throw DimensionError("StageQpProblem: row_stage has " + std::to_string(p_.row_stage.size()) + " entries, row_state " +
                         std::to_string(rows_) + " rows");
  }
  for (Eigen::Index r = 0; r < rows_; ++r) {
    const int s = p_.row_stage[size_t(r)];
    if (s < 0 || s > N_) {
      throw InvalidValueError("StageQpProblem: row_stage[" + std::to_string(r) + "] = " + std::to_string(s) +
                              " is outside 0.." + std::to_string(N_));
    }
    if (s == N_ && p_.row_input.row(r).cwiseAbs().maxCoeff() != 0.0) {
      throw InvalidValueError("StageQpProblem: row " + std::to_string(r) + " at stage N = " + std::to_string(N_) +
                              " has an input coefficient (no c_N exists)");
    }
  }
  if ((p_.Psi - p_.Psi.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, p_.Psi.cwiseAbs().maxCoeff()))
    throw InvalidValueError("StageQpProblem: Psi is not symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(2.0 * p_.Psi);
  if (llt.info() != Eigen::Success) throw InvalidValueError("StageQpProblem: Psi is not positive definite");
  L_ = llt.matrixL();
  Linv_ = L_.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(m_, m_));
  nv_ = Eigen::Index(N_) * m_;
  order_.resize(size_t(rows_));
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) { return p_.row_stage[size_t(a)] < p_.row_stage[size_t(b)]; });
  stage_begin_.assign(size_t(N_) + 2, 0);
  for (Eigen::Index r = 0; r < rows_; ++r) ++stage_begin_[size_t(p_.row_stage[size_t(r)]) + 1];
  for (int k = 0; k <= N_; ++k) stage_begin_[size_t(k) + 1] += stage_begin_[size_t(k)];
  lam_.resize(n_);
  lam2_.resize(n_);
  dc_.resize(nv_);
  grad_norm_.resize(rows_);
  grad_len_.resize(rows_);
  Eigen::VectorXd g(nv_);
  for (Eigen::Index r = 0; r < rows_; ++r) {
    const int s = p_.row_stage[size_t(r)];
    grad_len_(r) = int(std::min(s + 1, N_) * m_);
    gradient_v(r, 1.0, g.data());
    grad_norm_(r) = g.head(grad_len_(r)).norm();
  }
  // The vertex warm start's maps (m = 1).
  fixes_.assign(size_t(rows_), -1);
  prev_row_.assign(size_t(rows_), -1);
  fix_coef_ = Eigen::VectorXd::Zero(rows_);
  if (m_ == 1) {
    for (Eigen::Index r = 0; r < rows_; ++r) {
      const int st = p_.row_stage[size_t(r)];
      const double b = st < N_ ? p_.row_input(r, 0) : 0.0;
      const double aB = p_.row_state.row(r).dot(p_.B.col(0));
      const double scale = p_.row_state.row(r).cwiseAbs().sum() * p_.B.cwiseAbs().maxCoeff() + std::abs(b);
      if (b != 0.0 && std::abs(b) > 1e-12 * scale) {
        fixes_[size_t(r)] = st;
        fix_coef_(r) = b;
      } else if (b == 0.0 && st >= 1 && std::abs(aB) > 1e-12 * scale) {
        fixes_[size_t(r)] = st - 1;
        fix_coef_(r) = aB;
      }
      for (int o = stage_begin_[size_t(std::max(st - 1, 0))]; st >= 1 && o < stage_begin_[size_t(st)]; ++o) {
        const int q = order_[size_t(o)];
        if (p_.row_state.row(q) == p_.row_state.row(r) && p_.row_input.row(q) == p_.row_input.row(r)) prev_row_[size_t(r)] = q;
      }
    }
  }
  vertex_row_.assign(size_t(N_), -1);
  vertex_sign_.assign(size_t(N_), 0);
  vertex_c_.setZero(N_);
  vertex_z_.setZero(rows_);
  lam_a_.setZero(n_);
  lam_b_.setZero(n_);
  warm_.reserve(size_t(N_) + 1);
  cap_ = int(std::max<Eigen::Index>(1, std::min<Eigen::Index>(nv_, 2 * rows_)));
  max_iterations_ = options_.max_iterations > 0 ? options_.max_iterations : int(10 * (rows_ + nv_) + 50);
  act_.setZero(nv_, cap_);
  chol_.setZero(cap_, cap_);
  mu_.setZero(cap_);
  rvec_.setZero(cap_);
  wvec_.setZero(cap_);
  act_row_.assign(size_t(cap_), 0);
  act_len_.assign(size_t(cap_), 0);
  act_sign_.assign(size_t(cap_), 0);
  is_active_.assign(size_t(2 * rows_), 0);
  v_.setZero(nv_);
  z_.setZero(nv_);
  ap_.setZero(nv_);
  hc_.setZero(nv_);
  free_.setZero(rows_);
  values_.setZero(rows_);
  dvalues_.setZero(rows_);
  traj_.setZero(2 * n_);
  result_.x.setZero(nv_);
  result_.y_equality.resize(0);
  result_.z_inequality.setZero(rows_);
  result_.active_set.reserve(size_t(cap_));
  result_.message.reserve(256);
}

void StageQpSolver::gradient_v(Eigen::Index r, double sign, double* out) const {
  // d(a' e_s + b' c_s)/dc_j = B' (Phi')^{s-1-j} a (j < s), b (j = s); then out_j = L^{-1} of it.
  const int s = p_.row_stage[size_t(r)];
  const Eigen::Index n = n_, m = m_;
  std::fill(out, out + nv_, 0.0);
  double* lam = lam_.data();
  double* lam2 = lam2_.data();
  double* g = dc_.data();  // scratch for the c-space blocks
  for (Eigen::Index i = 0; i < n; ++i) lam[i] = p_.row_state(r, i);
  if (s < N_) {
    for (Eigen::Index i = 0; i < m; ++i) g[s * m + i] = p_.row_input(r, i);
  }
  for (int j = s - 1; j >= 0; --j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      double acc = 0.0;
      for (Eigen::Index q = 0; q < n; ++q) acc += p_.B(q, i) * lam[q];
      g[j * m + i] = acc;
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      double acc = 0.0;
      for (Eigen::Index q = 0; q < n; ++q) acc += p_.Phi(q, i) * lam[q];
      lam2[i] = acc;
    }
    std::swap(lam, lam2);
  }
  const int blocks = std::min(s + 1, N_);
  for (int j = 0; j < blocks; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      double acc = 0.0;
      for (Eigen::Index q = 0; q <= i; ++q) acc += Linv_(i, q) * g[j * m + q];
      out[j * m + i] = sign * acc;
    }
  }
}

void StageQpSolver::simulate_rows(const double* e0, const double* c, double* values) const {
  const Eigen::Index n = n_, m = m_;
  double* e = traj_.data();
  double* next = e + n;
  for (Eigen::Index i = 0; i < n; ++i) e[i] = e0 ? e0[i] : 0.0;
  for (int k = 0; k <= N_; ++k) {
    const double* ck = (c && k < N_) ? c + k * m : nullptr;
    for (int o = stage_begin_[size_t(k)]; o < stage_begin_[size_t(k) + 1]; ++o) {
      const int r = order_[size_t(o)];
      double acc = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) acc += p_.row_state(r, i) * e[i];
      if (ck)
        for (Eigen::Index i = 0; i < m; ++i) acc += p_.row_input(r, i) * ck[i];
      values[r] = acc;
    }
    if (k == N_) break;
    for (Eigen::Index i = 0; i < n; ++i) {
      double acc = 0.0;
      for (Eigen::Index q = 0; q < n; ++q) acc += p_.Phi(i, q) * e[q];
      if (ck)
        for (Eigen::Index q = 0; q < m; ++q) acc += p_.B(i, q) * ck[q];
      next[i] = acc;
    }
    std::swap(e, next);
  }
}

void StageQpSolver::v_to_c(const double* v, double* c) const {
  // c_k = L^{-T} v_k.
  const Eigen::Index m = m_;
  for (int k = 0; k < N_; ++k) {
    for (Eigen::Index i = 0; i < m; ++i) {
      double acc = 0.0;
      for (Eigen::Index q = i; q < m; ++q) acc += Linv_(q, i) * v[k * m + q];
      c[k * m + i] = acc;
    }
  }
}

double StageQpSolver::dot_active(int i, const double* a, int len) const {
  const int l = std::min(len, act_len_[size_t(i)]);
  const double* col = act_.data() + Eigen::Index(i) * nv_;
  double acc = 0.0;
  for (int j = 0; j < l; ++j) acc += col[j] * a[j];
  return acc;
}

void StageQpSolver::drop_active(int k) {
  const int na = nact_;
  is_active_[size_t(2 * act_row_[size_t(k)] + (act_sign_[size_t(k)] > 0 ? 0 : 1))] = 0;
  for (int i = k; i + 1 < na; ++i) {
    act_.col(i) = act_.col(i + 1);
    mu_(i) = mu_(i + 1);
    act_row_[size_t(i)] = act_row_[size_t(i + 1)];
    act_len_[size_t(i)] = act_len_[size_t(i + 1)];
    act_sign_[size_t(i)] = act_sign_[size_t(i + 1)];
  }
  // Cholesky factor without row k: shift the rows up, then restore the lower-triangular form by
  // Givens rotations from the right on the columns (i, i + 1) (M M' is unchanged).
  for (int i = k; i + 1 < na; ++i)
    for (int col = 0; col <= i + 1; ++col) chol_(i, col) = chol_(i + 1, col);
  for (int i = k; i + 1 < na; ++i) {
    const double a = chol_(i, i), b = chol_(i, i + 1);
    const double rr = std::hypot(a, b);
    if (rr == 0.0) continue;
    const double cs = a / rr, sn = b / rr;
    for (int j = i; j + 1 < na; ++j) {
      const double x = chol_(j, i), y = chol_(j, i + 1);
      chol_(j, i) = cs * x + sn * y;
      chol_(j, i + 1) = -sn * x + cs * y;
    }
    chol_(i, i + 1) = 0.0;
  }
  for (int col = 0; col < na; ++col) chol_(na - 1, col) = 0.0;
  for (int row = 0; row < na; ++row) chol_(row, na - 1) = 0.0;
  act_.col(na - 1).setZero();
  mu_(na - 1) = 0.0;
  --nact_;
}

Eigen::VectorXd StageQpSolver::row_values(const Eigen::VectorXd& e0, const Eigen::VectorXd& c) const {
  require_size("e0", e0, n_, 1);
  require_size("c", c, nv_, 1);
  Eigen::VectorXd out(rows_);
  simulate_rows(e0.data(), c.data(), out.data());
  return out;
}

Eigen::VectorXd StageQpSolver::row_gradient(Eigen::Index r) const {
  if (r < 0 || r >= rows_) throw DimensionError("row_gradient: row " + std::to_string(r) + " of " + std::to_string(rows_));
  Eigen::VectorXd gv(nv_), g(nv_);
  gradient_v(r, 1.0, gv.data());
  for (int k = 0; k < N_; ++k) g.segment(k * m_, m_) = L_ * gv.segment(k * m_, m_);  // undo L^{-1}
  return g;
}

QpProblem StageQpSolver::condensed(const Eigen::VectorXd& e0, const Eigen::VectorXd& lower,
                                   const Eigen::VectorXd& upper) const {
  require_size("e0", e0, n_, 1);
  require_size("lower", lower, rows_, 1);
  require_size("upper", upper, rows_, 1);
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Zero(nv_, nv_);
  for (int k = 0; k < N_; ++k) qp.H.block(k * m_, k * m_, m_, m_) = 2.0 * p_.Psi;
  qp.f = Eigen::VectorXd::Zero(nv_);
  qp.E.resize(0, nv_);
  qp.e.resize(0);
  qp.A.resize(rows_, nv_);
  for (Eigen::Index r = 0; r < rows_; ++r) qp.A.row(r) = row_gradient(r).transpose();
  const Eigen::VectorXd free = row_values(e0, Eigen::VectorXd::Zero(nv_));
  qp.l = lower - free;
  qp.u = upper - free;
  return qp;
}

const QpResult& StageQpSolver::solve(const Eigen::VectorXd& e0, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper) {
  const auto t0 = Clock::now();
  require_size("e0", e0, n_, 1);
  require_size("lower", lower, rows_, 1);
  require_size("upper", upper, rows_, 1);
  require_finite("e0", e0);
  for (Eigen::Index r = 0; r < rows_; ++r) {
    if (std::isnan(lower(r)) || std::isnan(upper(r)) || lower(r) > upper(r) || lower(r) == kInf || upper(r) == -kInf) {
      std::ostringstream os;
      os << "StageQpSolver: row " << r << " bounds [" << lower(r) << ", " << upper(r) << "] are not an interval";
      throw InvalidValueError(os.str());
    }
  }
  QpResult& res = result_;
  res.status = QpStatus::kNotRun;
  res.message.clear();
  res.iterations = 0;
  res.setup_time = 0.0;
  if (options_.vertex_warm_start && m_ == 1 && Eigen::Index(warm_.size()) == Eigen::Index(N_) && try_vertex(e0, lower, upper)) {
    ++vertex_hits_;
    warm_ = res.active_set;
    res.solve_time = seconds_since(t0);
    return res;
  }
  // Start at the unconstrained optimum c = 0 (v = 0) with an empty working set: dual feasible.
  for (int i = 0; i < nact_; ++i) is_active_[size_t(2 * act_row_[size_t(i)] + (act_sign_[size_t(i)] > 0 ? 0 : 1))] = 0;
  nact_ = 0;
  v_.setZero();
  mu_.setZero();
  simulate_rows(e0.data(), nullptr, values_.data());
  free_ = values_;
  const double tol = options_.primal_tolerance;
  for (int attempt = 0; attempt < 4; ++attempt) {
    while (true) {
      // The most violated constraint, scaled by its gradient's norm.
      int p = -1;
      double psign = 0.0, best = 0.0;
      for (Eigen::Index r = 0; r < rows_; ++r) {
        const double scale = grad_norm_(r) > 0 ? grad_norm_(r) : 1e-300;
        if (upper(r) < kInf && !is_active_[size_t(2 * r)]) {
          const double viol = values_(r) - upper(r);
          if (viol > tol && viol / scale > best) {
            best = viol / scale;
            p = int(r);
            psign = 1.0;
          }
        }
        if (lower(r) > -kInf && !is_active_[size_t(2 * r + 1)]) {
          const double viol = lower(r) - values_(r);
          if (viol > tol && viol / scale > best) {
            best = viol / scale;
            p = int(r);
            psign = -1.0;
          }
        }
      }
      if (p < 0) break;
      gradient_v(p, psign, ap_.data());
      const int plen = grad_len_(p);
      const double ap2 = ap_.head(plen).squaredNorm();
      double mup = 0.0;
      while (true) {
        if (++res.iterations > max_iterations_) {
          res.status = QpStatus::kMaxIterations;
          res.message = "StageQpSolver: " + std::to_string(max_iterations_) + " iterations without convergence";
          goto done;
        }
        const int na = nact_;
        // w = A_A a_p; L w' = w; L' r = w'.
        for (int i = 0; i < na; ++i) wvec_(i) = dot_active(i, ap_.data(), plen);
        for (int i = 0; i < na; ++i) {
          double acc = wvec_(i);
          for (int j = 0; j < i; ++j) acc -= chol_(i, j) * wvec_(j);
          wvec_(i) = acc / chol_(i, i);
        }
        for (int i = na - 1; i >= 0; --i) {
          double acc = wvec_(i);
          for (int j = i + 1; j < na; ++j) acc -= chol_(j, i) * rvec_(j);
          rvec_(i) = acc / chol_(i, i);
        }
        // z = a_p - A_A' r: a_p's component orthogonal to the working set's rows.
        z_ = ap_;
        for (int i = 0; i < na; ++i) {
          const double ri = rvec_(i);
          const double* col = act_.data() + Eigen::Index(i) * nv_;
          for (int j = 0; j < act_len_[size_t(i)]; ++j) z_(j) -= ri * col[j];
        }
        const double zz = z_.squaredNorm();
        double t1 = kInf;
        int block = -1;
        for (int i = 0; i < na; ++i) {
          if (rvec_(i) > 0) {
            const double ratio = mu_(i) / rvec_(i);
            if (ratio < t1) {
              t1 = ratio;
              block = i;
            }
          }
        }
        const double viol = psign > 0 ? values_(p) - upper(p) : lower(p) - values_(p);
        // With N m rows in the working set every gradient lies in its span (z is rounding).
        bool dependent = na >= nv_ || zz <= options_.dependency_tolerance * std::max(ap2, 1e-300);
        if (dependent && block < 0) {
          // Farkas: y = (1 at p, -r_i >= 0 on the working set), y' A = z ~ 0, y' b = -viol +
          // sum r_i slack_i + z' v < 0. Every feasible v satisfies z'v >= -y'b + z'v_now..., so
          // the combination excludes exactly the v with |v| < -y'b / |z| (Cauchy-Schwarz): a
          // certificate when that radius reaches infeasibility_radius.
          double yb = -viol + z_.dot(v_);
          for (int i = 0; i < na; ++i) {
            const int r = act_row_[size_t(i)];
            const double slack = act_sign_[size_t(i)] > 0 ? upper(r) - values_(r) : values_(r) - lower(r);
            yb -= rvec_(i) * slack;
          }
          const double znorm = std::sqrt(zz);
          const double radius = znorm > 0 ? -yb / znorm : kInf;
          const bool certified = std::isfinite(yb) && yb < -tol && radius >= options_.infeasibility_radius;
          if (certified || na >= nv_ || !(zz > 0) || !std::isfinite(zz)) {
            std::ostringstream os;
            os << "StageQpSolver: row " << p << (psign > 0 ? " upper" : " lower") << " (stage " << p_.row_stage[size_t(p)]
               << ") is violated by " << viol << " and is a nonnegative combination of the working set's rows: ";
            if (certified) {
              os << "Farkas combination checked (y'b = " << yb << ", |y'A| = " << znorm
                 << "): no c with |L'c| < " << radius << " is feasible";
              res.status = QpStatus::kInfeasible;
            } else {
              os << "Farkas combination not confirmed (y'b = " << yb << ", |y'A| = " << znorm << ": it excludes only |L'c| < "
                 << radius << ", below infeasibility_radius " << options_.infeasibility_radius << ")";
              res.status = QpStatus::kInaccurate;
            }
            res.message = os.str();
            goto done;
          }
          dependent = false;  // not dependent after all: a (long) primal step adds the row
        }
        const double t2 = dependent ? kInf : viol / zz;
        const bool full = t2 <= t1;
        const double t = full ? t2 : t1;
        if (!std::isfinite(t) || !std::isfinite(zz) || (!full && block < 0)) {
          // Rounding has broken the factor (a NaN step, or no blocking row for a partial step):
          // stop with a status (this was the SIGSEGV of drop_active(-1) at N = 600).
          std::ostringstream os;
          os << "StageQpSolver: numerical breakdown at iteration " << res.iterations << " (step " << t << ", |z|^2 " << zz
             << ", working set " << na << "): the rows are too nearly dependent for double precision";
          res.status = QpStatus::kIllConditioned;
          res.message = os.str();
          goto done;
        }
        if (!dependent) {
          // v -= t z, and the row values move by the simulation of that step.
          for (Eigen::Index j = 0; j < nv_; ++j) v_(j) -= t * z_(j);
          for (Eigen::Index j = 0; j < nv_; ++j) z_(j) *= -t;
          v_to_c(z_.data(), hc_.data());
          simulate_rows(nullptr, hc_.data(), dvalues_.data());
          values_ += dvalues_;
        }
        for (int i = 0; i < na; ++i) mu_(i) -= t * rvec_(i);
        mup += t;
        if (full) {
          if (nact_ >= cap_) {
            res.status = QpStatus::kMaxIterations;
            res.message = "StageQpSolver: working set capacity " + std::to_string(cap_) + " reached";
            goto done;
          }
          const int k = nact_;
          act_.col(k) = ap_;
          for (int j = 0; j < k; ++j) chol_(k, j) = wvec_(j);  // L^{-1} w
          chol_(k, k) = std::sqrt(zz);
          mu_(k) = mup;
          act_row_[size_t(k)] = p;
          act_len_[size_t(k)] = plen;
          act_sign_[size_t(k)] = psign > 0 ? 1 : -1;
          is_active_[size_t(2 * p + (psign > 0 ? 0 : 1))] = 1;
          ++nact_;
          break;
        }
        mu_(block) = 0.0;
        drop_active(block);
        ++res.iterations;
      }
    }
    if (check_and_finish(e0, lower, upper)) {
      res.status = QpStatus::kOptimal;
      res.message.clear();
      break;
    }
    // Recovery: a multiplier the polish made negative (a degenerate row, mu ~ 0) leaves the
    // working set, which is polished again; the fresh row values feed one more pass.
    res.status = QpStatus::kInaccurate;
    while (nact_ > 0) {
      int worst = -1;
      double most = 0.0;
      for (int i = 0; i < nact_; ++i)
        if (mu_(i) < most) {
          most = mu_(i);
          worst = i;
        }
      if (worst < 0) break;
      drop_active(worst);
      ++res.iterations;
      polish(lower, upper, free_.data());
    }
    v_to_c(v_.data(), res.x.data());
    simulate_rows(e0.data(), res.x.data(), values_.data());
  }
done:
  warm_.clear();
  if (res.status == QpStatus::kOptimal) warm_ = res.active_set;
  if (res.status != QpStatus::kOptimal) {
    v_to_c(v_.data(), res.x.data());
    res.objective = 0.5 * v_.squaredNorm();
    if (res.status == QpStatus::kInaccurate && res.message.empty()) res.message = "StageQpSolver: KKT check failed after recovery";
  }
  res.solve_time = seconds_since(t0);
  return res;
}

bool StageQpSolver::try_vertex(const Eigen::VectorXd& e0, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  // The previous vertex's rows, one stage earlier; the row that fixed the last c keeps its stage.
  std::fill(vertex_row_.begin(), vertex_row_.end(), -1);
  for (const ActiveConstraint& a : warm_) {
    const int r = a.index;
    const signed char sg = a.kind == ActiveConstraint::Kind::kUpper ? 1 : -1;
    const int q = prev_row_[size_t(r)];
    if (q >= 0 && fixes_[size_t(q)] >= 0) {
      if (vertex_row_[size_t(fixes_[size_t(q)])] >= 0) return false;
      vertex_row_[size_t(fixes_[size_t(q)])] = q;
      vertex_sign_[size_t(fixes_[size_t(q)])] = sg;
    }
    if (fixes_[size_t(r)] == N_ - 1 && vertex_row_[size_t(N_ - 1)] < 0) {
      vertex_row_[size_t(N_ - 1)] = r;
      vertex_sign_[size_t(N_ - 1)] = sg;
    }
  }
  for (int k = 0; k < N_; ++k)
    if (vertex_row_[size_t(k)] < 0) return false;
  const Eigen::Index n = n_;
  const double H = 2.0 * p_.Psi(0, 0);
  // Forward: each row fixes its c_k exactly at its bound.
  double* e = traj_.data();
  double* nx = e + n;
  for (Eigen::Index i = 0; i < n; ++i) e[i] = e0(i);
  for (int k = 0; k < N_; ++k) {
    const int r = vertex_row_[size_t(k)];
    const double bound = vertex_sign_[size_t(k)] > 0 ? upper(r) : lower(r);
    if (!std::isfinite(bound)) return false;
    double free_part = 0.0;  // the row's value with c_k = 0
    if (p_.row_stage[size_t(r)] == k) {
      for (Eigen::Index i = 0; i < n; ++i) free_part += p_.row_state(r, i) * e[i];
    } else {
      for (Eigen::Index i = 0; i < n; ++i) {
        double acc = 0.0;
        for (Eigen::Index q = 0; q < n; ++q) acc += p_.Phi(i, q) * e[q];
        free_part += p_.row_state(r, i) * acc;
      }
    }
    const double ck = (bound - free_part) / fix_coef_(r);
    vertex_c_(k) = ck;
    for (Eigen::Index i = 0; i < n; ++i) {
      double acc = p_.B(i, 0) * ck;
      for (Eigen::Index q = 0; q < n; ++q) acc += p_.Phi(i, q) * e[q];
      nx[i] = acc;
    }
    std::swap(e, nx);
  }
  // Every row must hold.
  QpResult& res = result_;
  for (int k = 0; k < N_; ++k) res.x(k) = vertex_c_(k);
  simulate_rows(e0.data(), res.x.data(), values_.data());
  const double tol = options_.primal_tolerance;
  double primal = 0.0;
  for (Eigen::Index r = 0; r < rows_; ++r) primal = std::max({primal, lower(r) - values_(r), values_(r) - upper(r)});
  if (primal > tol) return false;
  // Backward: H c_j + sum_r z_r d(row_r)/dc_j = 0 fixes the multiplier of the row fixing c_j;
  // lam_{s} = Phi' lam_{s+1} + sum_{rows at s} z_r a_r carries the later rows' sensitivities.
  vertex_z_.setZero();
  double* lam = lam_a_.data();
  double* tmp = lam_b_.data();
  for (Eigen::Index i = 0; i < n; ++i) lam[i] = 0.0;  // lam_{N+1}
  for (int j = N_ - 1; j >= 0; --j) {
    const int st = j + 1;
    // lam0_{j+1} = Phi' lam_{j+2} + input-type rows at stage j+1 (their z known).
    for (Eigen::Index i = 0; i < n; ++i) {
      double acc = 0.0;
      for (Eigen::Index q = 0; q < n; ++q) acc += p_.Phi(q, i) * lam[q];
      tmp[i] = acc;
    }
    if (st < N_) {
      const int rin = vertex_row_[size_t(st)];
      if (p_.row_stage[size_t(rin)] == st)
        for (Eigen::Index i = 0; i < n; ++i) tmp[i] += vertex_z_(rin) * p_.row_state(rin, i);
    }
    const int r = vertex_row_[size_t(j)];
    double Blam = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) Blam += p_.B(i, 0) * tmp[i];
    if (p_.row_stage[size_t(r)] == st) {  // output-type: its z enters lam_{j+1}
      const double z = -(H * vertex_c_(j) + Blam) / fix_coef_(r);
      vertex_z_(r) = z;
      for (Eigen::Index i = 0; i < n; ++i) tmp[i] += z * p_.row_state(r, i);
    } else {  // input-type at stage j
      vertex_z_(r) = -(H * vertex_c_(j) + Blam) / fix_coef_(r);
    }
    std::swap(lam, tmp);
  }
  // Signs (> 0 at an upper, < 0 at a lower bound) and complementarity.
  double zmax = 0.0;
  for (int k = 0; k < N_; ++k) zmax = std::max(zmax, std::abs(vertex_z_(vertex_row_[size_t(k)])));
  for (int k = 0; k < N_; ++k) {
    const int r = vertex_row_[size_t(k)];
    const double z = vertex_z_(r);
    if (vertex_sign_[size_t(k)] * z < -options_.dual_tolerance * std::max(1.0, zmax)) return false;
    const double slack = vertex_sign_[size_t(k)] > 0 ? upper(r) - values_(r) : values_(r) - lower(r);
    if (std::abs(slack) > tol) return false;
  }
  // Stationarity, recomputed by a second route: the adjoint recursion over every row with a
  // multiplier (by stage, not by the rows' roles above): (A'z)_j = B' lam_{j+1} + sum_{rows at j} z b,
  // lam_s = Phi' lam_{s+1} + sum_{rows at s} z a, in O(N n^2 + rows n).
  for (Eigen::Index i = 0; i < n; ++i) lam[i] = 0.0;
  double stat = 0.0, hcmax = 0.0;
  for (int st = N_; st >= 0; --st) {
    // lam_st = Phi' lam_{st+1} + sum_{rows at st} z_r a_r
    for (Eigen::Index i = 0; i < n; ++i) {
      double acc = 0.0;
      for (Eigen::Index q = 0; q < n; ++q) acc += p_.Phi(q, i) * lam[q];
      tmp[i] = acc;
    }
    double zb = 0.0;
    for (int o = stage_begin_[size_t(st)]; o < stage_begin_[size_t(st) + 1]; ++o) {
      const int r = order_[size_t(o)];
      const double z = vertex_z_(r);
      if (z == 0.0) continue;
      for (Eigen::Index i = 0; i < n; ++i) tmp[i] += z * p_.row_state(r, i);
      if (st < N_) zb += z * p_.row_input(r, 0);
    }
    if (st < N_) {
      // (A'z)_st uses lam_{st+1} (held in `lam` before the swap below) and the stage's b terms.
      double Blam = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) Blam += p_.B(i, 0) * lam[i];
      const double g = Blam + zb + H * vertex_c_(st);
      stat = std::max(stat, std::abs(g));
      hcmax = std::max(hcmax, std::abs(H * vertex_c_(st)));
    }
    std::swap(lam, tmp);
  }
  const double L = L_(0, 0);
  if (stat > options_.dual_tolerance * std::max({1.0, hcmax, zmax * L * L})) return false;
  // Accepted: the result.
  res.status = QpStatus::kOptimal;
  res.iterations = 0;
  res.primal_residual = primal > 0 ? primal : 0.0;
  res.dual_residual = stat;
  res.objective = 0.5 * H * vertex_c_.squaredNorm();
  res.z_inequality.setZero();
  res.active_set.clear();
  for (int k = 0; k < N_; ++k) {
    const int r = vertex_row_[size_t(k)];
    res.z_inequality(r) = vertex_z_(r);
    res.active_set.push_back({vertex_sign_[size_t(k)] > 0 ? ActiveConstraint::Kind::kUpper : ActiveConstraint::Kind::kLower, r});
  }
  return true;
}

void StageQpSolver::cholesky_solve(Eigen::VectorXd* x) const {
  const int na = nact_;
  for (int i = 0; i < na; ++i) {
    double acc = (*x)(i);
    for (int j = 0; j < i; ++j) acc -= chol_(i, j) * (*x)(j);
    (*x)(i) = acc / chol_(i, i);
  }
  for (int i = na - 1; i >= 0; --i) {
    double acc = (*x)(i);
    for (int j = i + 1; j < na; ++j) acc -= chol_(j, i) * (*x)(j);
    (*x)(i) = acc / chol_(i, i);
  }
}

void StageQpSolver::polish(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, const double* ref) {
  // On the final working set the optimum solves A_A v = beta_A with v = -A_A' mu, i.e.
  // S mu = -beta_A. With ref = the free response: mu from scratch (the incremental updates of
  // v and mu drift apart over many adds and drops); with ref = the values at v: one step of
  // iterative refinement, mu -= S^{-1} (slack of the working set). Then v = -A_A' mu exactly.
  const int na = nact_;
  if (na == 0) {
    v_.setZero();
    return;
  }
  for (int i = 0; i < na; ++i) {
    const int r = act_row_[size_t(i)];
    const bool up = act_sign_[size_t(i)] > 0;
    rvec_(i) = up ? upper(r) - ref[r] : ref[r] - lower(r);  // beta_i (free) or the slack (refinement)
  }
  cholesky_solve(&rvec_);
  if (ref == free_.data()) {
    for (int i = 0; i < na; ++i) mu_(i) = -rvec_(i);
  } else {
    for (int i = 0; i < na; ++i) mu_(i) -= rvec_(i);
  }
  v_.setZero();
  for (int i = 0; i < na; ++i) {
    const double* col = act_.data() + Eigen::Index(i) * nv_;
    for (int j = 0; j < act_len_[size_t(i)]; ++j) v_(j) -= mu_(i) * col[j];
  }
}

bool StageQpSolver::check_and_finish(const Eigen::VectorXd& e0, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper) {
  QpResult& res = result_;
  const double tol = options_.primal_tolerance;
  if (nact_ == 0) {
    v_.setZero();  // c = 0: the free response (values_ was just simulated) is the answer
    res.x.setZero();
    values_ = free_;
  } else {
    polish(lower, upper, free_.data());
    v_to_c(v_.data(), res.x.data());
    simulate_rows(e0.data(), res.x.data(), values_.data());  // fresh, not the accumulated values
    double comp0 = 0.0;
    for (int i = 0; i < nact_; ++i) {
      const int r = act_row_[size_t(i)];
      comp0 = std::max(comp0, std::abs(act_sign_[size_t(i)] > 0 ? upper(r) - values_(r) : values_(r) - lower(r)));
    }
    if (comp0 > 0.1 * tol) {  // one step of iterative refinement
      polish(lower, upper, values_.data());
      v_to_c(v_.data(), res.x.data());
      simulate_rows(e0.data(), res.x.data(), values_.data());
    }
  }
  double primal = 0.0;
  for (Eigen::Index r = 0; r < rows_; ++r) primal = std::max({primal, lower(r) - values_(r), values_(r) - upper(r)});
  // Stationarity: H c + A' z = L (v + sum mu_i a_i) per stage.
  z_ = v_;
  double comp = 0.0, sign_err = 0.0, mu_max = 0.0;
  res.z_inequality.setZero();
  res.active_set.clear();
  double atz = 0.0;  // the scale of A' z: sum_i mu_i |a_i|_inf
  for (int i = 0; i < nact_; ++i) {
    const double* col = act_.data() + Eigen::Index(i) * nv_;
    double cmax = 0.0;
    for (int j = 0; j < act_len_[size_t(i)]; ++j) {
      z_(j) += mu_(i) * col[j];
      cmax = std::max(cmax, std::abs(col[j]));
    }
    atz += std::abs(mu_(i)) * cmax;
    const int r = act_row_[size_t(i)];
    const bool up = act_sign_[size_t(i)] > 0;
    comp = std::max(comp, std::abs(up ? upper(r) - values_(r) : values_(r) - lower(r)));
    sign_err = std::max(sign_err, -mu_(i));
    mu_max = std::max(mu_max, mu_(i));
    res.z_inequality(r) = up ? mu_(i) : -mu_(i);
    res.active_set.push_back({up ? ActiveConstraint::Kind::kUpper : ActiveConstraint::Kind::kLower, r});
  }
  double stat = 0.0, hc = 0.0;
  for (int k = 0; k < N_; ++k) {
    for (Eigen::Index i = 0; i < m_; ++i) {
      double a = 0.0, b = 0.0;
      for (Eigen::Index q = 0; q <= i; ++q) {
        a += L_(i, q) * z_(k * m_ + q);
        b += L_(i, q) * v_(k * m_ + q);
      }
      stat = std::max(stat, std::abs(a));
      hc = std::max(hc, std::abs(b));
    }
  }
  res.primal_residual = primal;
  res.dual_residual = stat;
  res.objective = 0.5 * v_.squaredNorm();
  res.message.clear();
  const bool ok = primal <= tol && comp <= tol && sign_err <= options_.dual_tolerance * std::max(1.0, mu_max) &&
                  stat <= options_.dual_tolerance * std::max({1.0, hc, atz * std::abs(L_(0, 0))});
  if (!ok) {
    std::ostringstream os;
    os << "StageQpSolver: KKT check failed (primal " << primal << ", complementarity " << comp << ", multiplier sign "
       << sign_err << ", stationarity " << stat << " at scale " << std::max({1.0, hc, atz * std::abs(L_(0, 0))})
       << ", working set " << nact_ << ")";
    res.message = os.str();
  }
  return ok;
}

}  // namespace tubempc
