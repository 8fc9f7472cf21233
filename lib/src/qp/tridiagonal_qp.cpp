#include "tubempc/qp/tridiagonal_qp.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

namespace {
using Clock = std::chrono::steady_clock;
}

bool TridiagonalQp::IsValid(std::string* why) const {
  const Eigen::Index n = size();
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  if (n == 0) return fail("diagonal is empty");
  if (off_diagonal.size() != n - 1) return fail("off_diagonal has size " + std::to_string(off_diagonal.size()) + ", expected " + std::to_string(n - 1));
  if (f.size() != n || lower.size() != n || upper.size() != n)
    return fail("f, lower, upper must have size " + std::to_string(n));
  if (has_equality && equality_row.size() != n) return fail("equality_row must have size " + std::to_string(n));
  if (!diagonal.allFinite() || !off_diagonal.allFinite() || !f.allFinite()) return fail("H or f has a non-finite entry");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::isnan(lower(i)) || std::isnan(upper(i)) || lower(i) > upper(i)) {
      std::ostringstream os;
      os << "bounds of z(" << i << "): lower = " << lower(i) << ", upper = " << upper(i);
      return fail(os.str());
    }
  }
  return true;
}

double TridiagonalQp::objective(const Eigen::VectorXd& z) const {
  // 1/2 z'Hz + f'z as three vectorised reductions (one serial chain of additions was a fifth
  // of a warm solve).
  const Eigen::Index n = size();
  if (n == 0) return 0.0;
  const double quad = (diagonal.array() * z.array().square()).sum();
  const double cross = n > 1 ? (off_diagonal.head(n - 1).array() * z.head(n - 1).array() * z.tail(n - 1).array()).sum() : 0.0;
  return 0.5 * quad + cross + f.dot(z);
}

QpProblem TridiagonalQp::to_dense() const {
  const Eigen::Index n = size();
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    qp.H(i, i) = diagonal(i);
    if (i + 1 < n) qp.H(i, i + 1) = qp.H(i + 1, i) = off_diagonal(i);
  }
  qp.f = f;
  if (has_equality) {
    qp.E = equality_row.transpose();
    qp.e = Eigen::VectorXd::Constant(1, equality_rhs);
  } else {
    qp.E.resize(0, n);
    qp.e.resize(0);
  }
  qp.A = Eigen::MatrixXd::Identity(n, n);
  qp.l = lower;
  qp.u = upper;
  return qp;
}

std::string TridiagonalQpResult::BriefReport() const {
  std::ostringstream os;
  os << "tridiagonal QP " << to_string(status) << ": objective " << objective << ", " << iterations
     << " iterations, primal residual " << primal_residual << ", dual residual " << dual_residual
     << ", solve " << solve_time * 1e6 << " us";
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

void TridiagonalQpSolver::reserve(Eigen::Index n) {
  for (Eigen::VectorXd* v : {&z_, &g_, &w1_, &w2_, &cp_, &d1_, &d2_, &f_, &lo_, &hi_, &lo_tol_, &hi_tol_}) {
    if (v->size() < n) v->resize(n);
  }
  state_.reserve(size_t(n));
  if (scratch_pivots_.size() < n) scratch_pivots_.resize(n);
  if (n <= settings_.max_pivot_table_size) {
    const size_t cells = size_t(n) * size_t(n + 1) / 2;
    if (pivot_table_.size() < cells) pivot_table_.resize(cells);
    pivot_rows_.reserve(size_t(n));
    table_diagonal_.resize(n);
    table_off_diagonal_.resize(std::max<Eigen::Index>(n - 1, 0));
  }
  result_.z.resize(n);
  result_.bound_multipliers.resize(n);
  result_.bound_state.reserve(size_t(n));
}

// The reciprocal pivots of the block [s, e) of H; nullptr if a pivot is not positive. From the
// table (row s holds the pivots of runs starting at s, extended on demand) when n fits it,
// otherwise computed into a scratch vector for this run only.
const double* TridiagonalQpSolver::run_pivots(Eigen::Index s, Eigen::Index e) {
  const TridiagonalQp& qp = *qp_;
  const auto& D = qp.diagonal;
  const auto& O = qp.off_diagonal;
  const Eigen::Index n = qp.size();
  double* row;
  Eigen::Index have;
  if (table_valid_) {
    row = pivot_table_.data() + size_t(s) * size_t(n) - size_t(s) * size_t(s - 1) / 2;  // n - s cells
    have = pivot_rows_[size_t(s)];
  } else {
    row = scratch_pivots_.data() + s;
    have = 0;
  }
  for (Eigen::Index k = s + have; k < e; ++k) {
    const double denom = k == s ? D(k) : D(k) - O(k - 1) * O(k - 1) * row[k - s - 1];
    if (!(denom > 0.0)) return nullptr;
    row[k - s] = 1.0 / denom;
  }
  if (table_valid_ && e - s > have) pivot_rows_[size_t(s)] = int(e - s);
  return row;
}

// Keeps the pivot table when H is the one it was filled for (2 n comparisons), else resets it.
void TridiagonalQpSolver::prepare_pivots(const TridiagonalQp& qp) {
  const Eigen::Index n = qp.size();
  table_valid_ = false;
  if (n > settings_.max_pivot_table_size || Eigen::Index(pivot_table_.size()) < n * (n + 1) / 2) {
    if (scratch_pivots_.size() < n) scratch_pivots_.resize(n);
    table_n_ = -1;
    return;
  }
  // Bitwise comparison (memcmp): a -0 for a 0 only costs a refill, never a stale table.
  const bool same = table_n_ == n &&
                    std::memcmp(table_diagonal_.data(), qp.diagonal.data(), sizeof(double) * size_t(n)) == 0 &&
                    (n < 2 || std::memcmp(table_off_diagonal_.data(), qp.off_diagonal.data(), sizeof(double) * size_t(n - 1)) == 0);
  if (!same) {
    table_diagonal_.head(n) = qp.diagonal.head(n);
    if (n > 1) table_off_diagonal_.head(n - 1) = qp.off_diagonal.head(n - 1);
    pivot_rows_.assign(size_t(n), 0);
    table_n_ = n;
  }
  table_valid_ = true;
}

// With the bounded variables fixed, solves H_FF z_F = -f_F - H_FA z_A - mu a_F and a'z = b.
// H_FF is block diagonal with one tridiagonal block per run of free indices: Thomas sweeps
// for the two right-hand sides w1 (data) and w2 (equality row), then mu from the equality.
bool TridiagonalQpSolver::solve_free(Eigen::Index n) {
  const TridiagonalQp& qp = *qp_;
  const auto& D = qp.diagonal;
  const auto& O = qp.off_diagonal;
  const bool eq = qp.has_equality;
  double aw1 = 0.0, aw2 = 0.0, az = 0.0;  // a'w1, a'w2 over the free, a'z over the fixed variables
  for (Eigen::Index i = 0; i < n; ++i) {
    if (state_[size_t(i)] != 0) {
      z_(i) = state_[size_t(i)] > 0 ? hi_(i) : lo_(i);
      if (eq) az += qp.equality_row(i) * z_(i);
    }
  }
  Eigen::Index i = 0;
  while (i < n) {
    if (state_[size_t(i)] != 0) {
      ++i;
      continue;
    }
    const Eigen::Index s = i;
    while (i < n && state_[size_t(i)] == 0) ++i;
    const Eigen::Index e = i;  // free run [s, e)
    // 1 / pivot of the block's LDL' (denom_k = D_k - O_{k-1}^2 / denom_{k-1}): they depend on
    // the run and H only, so they come from the table (filled once per H) when there is one.
    const double* inv = run_pivots(s, e);
    if (inv == nullptr) return false;  // H not positive definite on this block
    // The sweeps carry their last value in a register (raw pointers: the vectors cannot alias,
    // which the compiler cannot see), so each step waits for one multiply-add, not a reload.
    const double* Op = O.data();
    const double* fp = f_.data();
    const double* ap = eq ? qp.equality_row.data() : nullptr;
    double* cp = cp_.data();
    double* d1 = d1_.data();
    double* d2 = d2_.data();
    double p1 = 0.0, p2 = 0.0;  // d1, d2 of the previous k
    for (Eigen::Index k = s; k < e; ++k) {
      double r1 = -fp[k];
      if (k == s && k > 0) r1 -= Op[k - 1] * z_(k - 1);
      if (k + 1 == e && k + 1 < n) r1 -= Op[k] * z_(k + 1);
      const double r2 = ap != nullptr ? ap[k] : 0.0;
      const double ik = inv[k - s];
      cp[k] = (k + 1 < e) ? Op[k] * ik : 0.0;
      if (k == s) {
        p1 = r1 * ik;
        p2 = r2 * ik;
      } else {
        p1 = (r1 - Op[k - 1] * p1) * ik;
        p2 = (r2 - Op[k - 1] * p2) * ik;
      }
      d1[k] = p1;
      d2[k] = p2;
    }
    double* w1 = w1_.data();
    double* w2 = w2_.data();
    double n1 = d1[e - 1], n2 = d2[e - 1];  // w1, w2 of the next k
    w1[e - 1] = n1;
    w2[e - 1] = n2;
    for (Eigen::Index k = e - 2; k >= s; --k) {
      n1 = d1[k] - cp[k] * n1;
      n2 = d2[k] - cp[k] * n2;
      w1[k] = n1;
      w2[k] = n2;
    }
    if (eq) {
      for (Eigen::Index k = s; k < e; ++k) {
        aw1 += ap[k] * w1[k];
        aw2 += ap[k] * w2[k];
      }
    }
  }
  mu_ = 0.0;
  if (eq) {
    if (!(std::abs(aw2) > 1e-300)) return false;  // the equality has no free variable left
    mu_ = (aw1 + az - rhs_) / aw2;
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    if (state_[size_t(k)] == 0) z_(k) = w1_(k) - mu_ * w2_(k);
  }
  return true;
}

// One primal-dual active-set run from state_ (shifted problem). Returns the iterations.
int TridiagonalQpSolver::iterate(Eigen::Index n, int max_iter, QpStatus* status) {
  const TridiagonalQp& qp = *qp_;
  const auto& D = qp.diagonal;
  const auto& O = qp.off_diagonal;
  const double tol = settings_.feasibility_tolerance;
  *status = QpStatus::kMaxIterations;
  int it = 0;
  for (; it < max_iter; ++it) {
    if (!solve_free(n)) {
      // The equality lost its last free variable: release the bound with the largest |a_i|.
      Eigen::Index best = -1;
      if (qp.has_equality) {
        for (Eigen::Index k = 0; k < n; ++k) {
          if (state_[size_t(k)] != 0 && (best < 0 || std::abs(qp.equality_row(k)) > std::abs(qp.equality_row(best)))) best = k;
        }
      }
      if (best < 0 || qp.equality_row(best) == 0.0) {
        *status = QpStatus::kNotConvex;
        return it;
      }
      state_[size_t(best)] = 0;
      ++result_.repairs;
      if (!solve_free(n)) {
        *status = QpStatus::kNotConvex;
        return it;
      }
    }
    // g = H z + f + mu a; the multiplier of a bounded variable is -g.
    // The decision for k reads only state_[k], so the states are updated in place.
    bool changed = false;
    const double* Dp = D.data();
    const double* Op = O.data();
    const double* zp = z_.data();
    const double* fp = f_.data();
    const double* ap = qp.has_equality ? qp.equality_row.data() : nullptr;
    double* gp = g_.data();
    for (Eigen::Index k = 0; k < n; ++k) {
      const double zk = zp[k];
      double g = Dp[k] * zk + fp[k];
      if (k > 0) g += Op[k - 1] * zp[k - 1];
      if (k + 1 < n) g += Op[k] * zp[k + 1];
      if (ap != nullptr) g += mu_ * ap[k];
      gp[k] = g;
      signed char st = state_[size_t(k)];
      if (st == +1) {
        // Relative coordinates: these scales do not grow with the distance from the origin.
        if (g > tol * std::max(1.0, std::abs(fp[k]) + Dp[k] * std::abs(zk))) st = 0;  // wrong-signed multiplier: release
      } else if (st == -1) {
        if (g < -tol * std::max(1.0, std::abs(fp[k]) + Dp[k] * std::abs(zk))) st = 0;
      } else {
        if (zk > hi_tol_(k)) st = +1;
        else if (zk < lo_tol_(k)) st = -1;
      }
      if (st != state_[size_t(k)]) {
        changed = true;
        state_[size_t(k)] = st;
      }
    }
    if (!changed) {
      *status = QpStatus::kOptimal;
      return it + 1;
    }
  }
  return it;
}

const TridiagonalQpResult& TridiagonalQpSolver::solve(const TridiagonalQp& qp, const std::vector<signed char>& warm) {
  const auto t0 = Clock::now();
  const Eigen::Index n = qp.size();
  if (z_.size() < n) {
    std::string why;
    if (!qp.IsValid(&why)) throw InvalidValueError("TridiagonalQp: " + why);
    reserve(n);
  }
  qp_ = &qp;
  prepare_pivots(qp);
  const auto& D = qp.diagonal;
  const auto& O = qp.off_diagonal;
  // Relative coordinates z' = z - shift (shift: the midpoint of the first variable's bounds).
  shift_ = 0.0;
  if (std::isfinite(qp.lower(0)) && std::isfinite(qp.upper(0))) shift_ = 0.5 * (qp.lower(0) + qp.upper(0));
  else if (std::isfinite(qp.lower(0))) shift_ = qp.lower(0);
  else if (std::isfinite(qp.upper(0))) shift_ = qp.upper(0);
  // One pass: the shifted data and the range of a'z over the box (exact feasibility test of
  // a'z = b before any iteration).
  double a_sum = 0.0, range_lo = 0.0, range_hi = 0.0, mag = 0.0;
  const bool eq = qp.has_equality;
  for (Eigen::Index k = 0; k < n; ++k) {
    double h1 = D(k);  // (H 1)_k
    if (k > 0) h1 += O(k - 1);
    if (k + 1 < n) h1 += O(k);
    f_(k) = qp.f(k) + h1 * shift_;
    const double l = qp.lower(k) - shift_, u = qp.upper(k) - shift_;
    lo_(k) = l;
    hi_(k) = u;
    // The bounds a free variable must pass to become bounded (hoisted out of the iterations).
    lo_tol_(k) = l - settings_.feasibility_tolerance * std::max(1.0, std::abs(l));
    hi_tol_(k) = u + settings_.feasibility_tolerance * std::max(1.0, std::abs(u));
    if (eq) {
      const double a = qp.equality_row(k), p = a * l, q = a * u;
      a_sum += a;
      range_lo += std::min(p, q);
      range_hi += std::max(p, q);
      if (std::isfinite(p)) mag += std::abs(p);
      if (std::isfinite(q)) mag += std::abs(q);
    }
  }
  rhs_ = eq ? qp.equality_rhs - a_sum * shift_ : 0.0;
  TridiagonalQpResult& r = result_;
  r.cold_restarts = 0;
  r.repairs = 0;
  const int max_iter = settings_.max_iterations > 0 ? settings_.max_iterations : static_cast<int>(2 * n + 20);
  QpStatus status = QpStatus::kMaxIterations;
  int it = 0;
  const double feas_tol = settings_.feasibility_tolerance * std::max(1.0, mag + std::abs(rhs_));
  const bool infeasible = eq && (rhs_ < range_lo - feas_tol || rhs_ > range_hi + feas_tol);
  if (infeasible) {
    status = QpStatus::kInfeasible;
    state_.assign(size_t(n), 0);
    z_.head(n).setZero();
    g_.head(n).setZero();
    mu_ = 0.0;
  } else {
    const bool warm_given = static_cast<Eigen::Index>(warm.size()) == n;
    if (warm_given) state_.assign(warm.begin(), warm.end());
    else state_.assign(size_t(n), 0);
    it = iterate(n, max_iter, &status);
    if (status != QpStatus::kOptimal && warm_given) {
      ++r.cold_restarts;  // never fail from a warm start where a cold one may succeed
      state_.assign(size_t(n), 0);
      it += iterate(n, max_iter, &status);
    }
  }
  r.status = status;
  r.iterations = it;
  if (r.z.size() != n) r.z.resize(n);  // no allocation at the reserved size
  if (r.bound_multipliers.size() != n) r.bound_multipliers.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) r.z(k) = z_(k) + shift_;
  r.equality_multiplier = mu_;
  r.bound_state.assign(state_.begin(), state_.end());
  // Three independent max chains (one long chain of maxsd was a fifth of this function).
  double below = 0.0, above = 0.0, dual = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    r.bound_multipliers(k) = state_[size_t(k)] != 0 ? -g_(k) : 0.0;
    if (state_[size_t(k)] == 0) dual = std::max(dual, std::abs(g_(k)));
    below = std::max(below, lo_(k) - z_(k));
    above = std::max(above, z_(k) - hi_(k));
  }
  double primal = std::max(below, above);
  if (qp.has_equality) primal = std::max(primal, std::abs(qp.equality_row.head(n).dot(z_.head(n)) - rhs_));
  r.primal_residual = primal;
  r.dual_residual = dual;
  r.objective = qp.objective(r.z);
  r.message.clear();
  if (r.status == QpStatus::kOptimal) {
    // The KKT gate: the iteration stopped because the sets repeat; OPTIMAL only if the point
    // it stopped at meets the bounds and the equality, and the free variables' gradient
    // vanishes, each relative to its own scale.
    double gscale = 1.0, bscale = 1.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      gscale = std::max({gscale, std::abs(f_(k)), std::abs(D(k) * z_(k))});
      if (std::isfinite(lo_(k))) bscale = std::max(bscale, std::abs(lo_(k)));
      if (std::isfinite(hi_(k))) bscale = std::max(bscale, std::abs(hi_(k)));
    }
    if (qp.has_equality) bscale = std::max(bscale, std::abs(rhs_));
    const double tol = settings_.optimality_tolerance;
    if (!(primal <= tol * bscale) || !(dual <= tol * gscale)) {
      r.status = QpStatus::kInaccurate;
      std::ostringstream os;
      os << "TridiagonalQpSolver: KKT check failed (primal " << primal << " at scale " << bscale << ", stationarity "
         << dual << " at scale " << gscale << ", optimality_tolerance " << tol << ")";
      r.message = os.str();
    }
  }
  r.solve_time = std::chrono::duration<double>(Clock::now() - t0).count();
  qp_ = nullptr;
  return r;
}

}  // namespace tubempc
