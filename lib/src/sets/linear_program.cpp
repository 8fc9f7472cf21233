#include "tubempc/sets/linear_program.hpp"

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <vector>

#include "tubempc/common/checks.hpp"

namespace tubempc {

namespace {

enum class SimplexOutcome { kOptimal, kUnbounded };

// Tableau T: rows 0..r-1 constraints [A | b], row r the reduced costs [c' | -z].
// Minimises with Bland's rule over the columns allowed by `allowed`.
SimplexOutcome run_simplex(Eigen::MatrixXd& T, std::vector<int>& basis, Eigen::Index allowed,
                           double tol) {
  const Eigen::Index r = T.rows() - 1, rhs = T.cols() - 1;
  for (int guard = 0; guard < 100000; ++guard) {
    Eigen::Index enter = -1;
    for (Eigen::Index j = 0; j < allowed; ++j) {
      if (T(r, j) < -tol) {
        enter = j;
        break;
      }
    }
    if (enter < 0) return SimplexOutcome::kOptimal;
    Eigen::Index leave = -1;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < r; ++i) {
      if (T(i, enter) > tol) {
        const double ratio = T(i, rhs) / T(i, enter);
        // Minimum ratio; ties broken by the smallest basic index (Bland).
        if (leave < 0 || ratio < best - tol ||
            (std::abs(ratio - best) <= tol && basis[i] < basis[leave])) {
          best = ratio;
          leave = i;
        }
      }
    }
    if (leave < 0) return SimplexOutcome::kUnbounded;
    T.row(leave) /= T(leave, enter);
    for (Eigen::Index i = 0; i <= r; ++i) {
      if (i != leave && T(i, enter) != 0.0) T.row(i) -= T(i, enter) * T.row(leave);
    }
    basis[leave] = static_cast<int>(enter);
  }
  throw ConvergenceError("linear program: simplex iteration limit reached");
}

}  // namespace

namespace {
// The dual min c'y s.t. A y = b, y >= 0 in a tableau, with its basis re-solved from the data
// at the end: y_B = B^{-1} b and the reduced costs c - A' pi (B' pi = c_B). The tableau drifts
// over many pivots (a thin set's nearly parallel facets); when the fresh solve shows the basis
// infeasible or not optimal, the tableau is rebuilt from it and the simplex resumes (at most 3
// times). `value` is c_B' y_B of the fresh solve when `fresh` holds, else the tableau's.
struct PhaseResult {
  SimplexOutcome outcome;
  double value;
  bool fresh;
};
PhaseResult solve_phase(Eigen::MatrixXd& T, std::vector<int>& basis, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                        const Eigen::VectorXd& cost, Eigen::Index allowed, double tol, bool bounded) {
  const Eigen::Index n = A.rows(), cols = A.cols();
  PhaseResult r{run_simplex(T, basis, allowed, tol), -T(n, cols), false};
  // A bounded phase (phase 1, objective >= 0) that reads as unbounded has drifted too.
  for (int attempt = 0; attempt < 4 && (r.outcome == SimplexOutcome::kOptimal || bounded); ++attempt) {
    Eigen::MatrixXd Bm(n, n);
    Eigen::VectorXd cB(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      Bm.col(i) = A.col(basis[static_cast<size_t>(i)]);
      cB(i) = cost(basis[static_cast<size_t>(i)]);
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(Bm);
    if (!lu.isInvertible()) break;
    const Eigen::VectorXd yB = lu.solve(b);
    const Eigen::VectorXd pi = lu.transpose().solve(cB);
    const Eigen::VectorXd reduced = cost - A.transpose() * pi;
    r.value = cB.dot(yB);
    r.fresh = yB.minCoeff() >= -tol && (allowed == 0 || reduced.head(allowed).minCoeff() >= -tol);
    if (r.fresh) r.outcome = SimplexOutcome::kOptimal;
    if (r.fresh || attempt == 3) break;
    T.topLeftCorner(n, cols) = lu.solve(A);
    T.block(0, cols, n, 1) = yB;
    T.block(n, 0, 1, cols) = reduced.transpose();
    T(n, cols) = -r.value;
    r.outcome = run_simplex(T, basis, allowed, tol);
    r.value = -T(n, cols);
  }
  return r;
}

LpResult maximize_linear_once(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::VectorXd& a,
                              bool widened) {
  const Eigen::Index m = G.rows(), n = G.cols();
  // Dual: min g'y s.t. G'y = a, y >= 0. Rows n, columns m + n artificials + rhs.
  const double scale = std::max({1.0, G.cwiseAbs().maxCoeff(), g.cwiseAbs().maxCoeff(),
                                 a.cwiseAbs().maxCoeff()});
  const double tol = 1e-11 * scale;
  Eigen::MatrixXd A(n, m + n);  // [diag(sgn) G' | I]: rows signed so that b >= 0
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sgn = a(i) < 0 ? -1.0 : 1.0;
    A.block(i, 0, 1, m) = sgn * G.col(i).transpose();
    b(i) = sgn * a(i);
  }
  A.rightCols(n).setIdentity();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n + 1, m + n + 1);
  T.topLeftCorner(n, m + n) = A;
  T.block(0, m + n, n, 1) = b;
  std::vector<int> basis(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) basis[static_cast<size_t>(i)] = static_cast<int>(m + i);
  // Phase 1 cost: sum of artificials, expressed in non-basic terms.
  Eigen::VectorXd cost1 = Eigen::VectorXd::Zero(m + n);
  cost1.tail(n).setOnes();
  for (Eigen::Index i = 0; i < n; ++i) T.row(n) -= T.row(i);
  for (Eigen::Index i = 0; i < n; ++i) T(n, m + i) = 0.0;
  const PhaseResult p1 = solve_phase(T, basis, A, b, cost1, m + n, tol, /*bounded=*/true);
  LpResult res;
  if (p1.value > 1e-9 * scale) {
    // The dual is infeasible: the primal is unbounded or empty.
    res.status = polyhedron_is_empty(G, g) ? LpStatus::kInfeasible : LpStatus::kUnbounded;
    res.value = res.status == LpStatus::kUnbounded ? std::numeric_limits<double>::infinity() : 0.0;
    return res;
  }
  // Drive remaining artificials out of the basis (degenerate rows), or leave redundant rows.
  for (Eigen::Index i = 0; i < n; ++i) {
    if (basis[static_cast<size_t>(i)] < m) continue;
    for (Eigen::Index j = 0; j < m; ++j) {
      if (std::abs(T(i, j)) > tol) {
        T.row(i) /= T(i, j);
        for (Eigen::Index k = 0; k <= n; ++k) {
          if (k != i && T(k, j) != 0.0) T.row(k) -= T(k, j) * T.row(i);
        }
        basis[static_cast<size_t>(i)] = static_cast<int>(j);
        break;
      }
    }
  }
  // Phase 2: cost g on the y columns.
  T.row(n).setZero();
  T.block(n, 0, 1, m) = g.transpose();
  for (Eigen::Index i = 0; i < n; ++i) {
    const int bi = basis[static_cast<size_t>(i)];
    if (bi < m) T.row(n) -= g(bi) * T.row(i);
  }
  Eigen::VectorXd cost2 = Eigen::VectorXd::Zero(m + n);
  cost2.head(m) = g;
  // Artificials still basic sit at zero on redundant rows; keep them out of entering.
  const PhaseResult p2 = solve_phase(T, basis, A, b, cost2, m, tol, /*bounded=*/false);
  if (p2.outcome == SimplexOutcome::kUnbounded) {
    // Dual unbounded: the primal is empty in exact arithmetic. If it is not, the dual was
    // degenerate (facet pairs of a thin set form cycles of cost ~0 that rounding makes
    // negative): solved once more with g widened by 1e-10 scale, whose value bounds the true
    // maximum from above within 1e-10 scale |y|_1 (found by the nightly seed 20261213).
    if (!widened && !polyhedron_is_empty(G, g)) {
      return maximize_linear_once(G, (g.array() + 1e-10 * scale).matrix(), a, true);
    }
    res.status = LpStatus::kInfeasible;
    return res;
  }
  res.status = LpStatus::kOptimal;
  res.value = p2.value;
  return res;
}
}  // namespace

LpResult maximize_linear(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::VectorXd& a) {
  require_size("g", g, G.rows(), 1);
  require_size("a", a, G.cols(), 1);
  return maximize_linear_once(G, g, a, false);
}

bool polyhedron_is_empty(const Eigen::MatrixXd& G, const Eigen::VectorXd& g) {
  // Farkas: empty iff exists y >= 0 with G'y = 0 and g'y < 0, i.e. the dual with a = 0 is
  // unbounded. Solve min g'y over {G'y = 0, y >= 0, sum y <= 1} via the primal with one extra
  // free variable: equivalent to checking max over the normalised dual.
  const Eigen::Index m = G.rows(), n = G.cols();
  // Normalised dual as a tableau: rows G'y = 0 (n rows), sum y + slack = 1; minimise g'y.
  const double scale = std::max({1.0, G.size() ? G.cwiseAbs().maxCoeff() : 0.0,
                                 g.size() ? g.cwiseAbs().maxCoeff() : 0.0});
  const double tol = 1e-11 * scale;
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n + 2, m + 1 + n + 1);
  std::vector<int> basis(static_cast<size_t>(n + 1));
  for (Eigen::Index i = 0; i < n; ++i) {
    T.block(i, 0, 1, m) = G.col(i).transpose();
    T(i, m + 1 + i) = 1.0;  // artificial, rhs 0
    basis[static_cast<size_t>(i)] = static_cast<int>(m + 1 + i);
  }
  T.block(n, 0, 1, m).setOnes();
  T(n, m) = 1.0;  // slack of sum y <= 1
  T(n, m + 1 + n) = 1.0;
  basis[static_cast<size_t>(n)] = static_cast<int>(m);
  // Phase 1 on artificials (all rhs 0: feasible at once, but they must leave the basis).
  for (Eigen::Index i = 0; i < n; ++i) T.row(n + 1) -= T.row(i);
  for (Eigen::Index i = 0; i < n; ++i) T(n + 1, m + 1 + i) = 0.0;
  run_simplex(T, basis, m + 1 + n, tol);
  for (Eigen::Index i = 0; i < n + 1; ++i) {
    if (basis[static_cast<size_t>(i)] <= m) continue;
    for (Eigen::Index j = 0; j <= m; ++j) {
      if (std::abs(T(i, j)) > tol) {
        T.row(i) /= T(i, j);
        for (Eigen::Index k = 0; k <= n + 1; ++k) {
          if (k != i && T(k, j) != 0.0) T.row(k) -= T(k, j) * T.row(i);
        }
        basis[static_cast<size_t>(i)] = static_cast<int>(j);
        break;
      }
    }
  }
  T.row(n + 1).setZero();
  T.block(n + 1, 0, 1, m) = g.transpose();
  for (Eigen::Index i = 0; i < n + 1; ++i) {
    const int b = basis[static_cast<size_t>(i)];
    if (b < m) T.row(n + 1) -= g(b) * T.row(i);
  }
  run_simplex(T, basis, m + 1, tol);
  const double min_value = -T(n + 1, m + 1 + n);
  return min_value < -1e-9 * scale;
}

}  // namespace tubempc
