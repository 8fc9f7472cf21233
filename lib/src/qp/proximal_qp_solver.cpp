#include "tubempc/qp/proximal_qp_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "tubempc/common/errors.hpp"

namespace tubempc {

namespace {
using Clock = std::chrono::steady_clock;
// A step that missed its own KKT gate (INACCURATE) is still taken when its relative KKT residual
// is below this (a narrow miss: the next step starts from it); above, it is retried (solve()).
constexpr double kStepAcceptance = 1e-6;
// eps is raised at most to this multiple of its start.
constexpr double kMaxEpsRaise = 1e6;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double max_abs(const Eigen::MatrixXd& M) { return M.size() ? M.cwiseAbs().maxCoeff() : 0.0; }
}  // namespace

bool ProximalSettings::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(regularization > 0 && regularization <= 1)) {
    std::ostringstream os;
    os << "regularization = " << regularization << " must lie in (0, 1]";
    return fail(os.str());
  }
  if (max_outer_iterations < 1) return fail("max_outer_iterations = " + std::to_string(max_outer_iterations) + " must be >= 1");
  return true;
}

ProximalQpSolver::ProximalQpSolver(QpSettings settings, ProximalSettings proximal)
    : settings_(settings), proximal_(proximal), step_(settings) {
  std::string why;
  if (!proximal_.IsValid(&why)) throw InvalidValueError("ProximalSettings: " + why);
}

void ProximalQpSolver::setup(const QpProblem& problem) {
  const auto t0 = Clock::now();
  problem.Validate();
  problem_ = problem;
  const Eigen::Index n = problem_.num_variables();
  if (problem_.E.rows() == 0) problem_.E.resize(0, n);
  if (problem_.A.rows() == 0) problem_.A.resize(0, n);
  refused_ = QpStatus::kNotRun;
  refused_message_.clear();
  std::string why;
  if (n > 0 && classify_hessian(problem_.H, &why) == QpStatus::kNotConvex) {
    refused_ = QpStatus::kNotConvex;
    refused_message_ = why;
  }
  regularized_ = problem_;
  recession_basis_ready_ = false;
  eps_floor_ = proximal_.regularization * std::max(1.0, max_abs(problem_.H));
  eps_start_ = std::max(eps_floor_, 1e-2 * std::max({1.0, max_abs(problem_.H), problem_.f.size() ? problem_.f.cwiseAbs().maxCoeff() : 0.0}));
  set_eps(eps_start_);
  center_.setZero(n);
  shifted_f_.resize(n);
  result_ = QpResult{};
  result_.x.setZero(n);
  result_.y_equality.setZero(problem_.num_equalities());
  result_.z_inequality.setZero(problem_.num_inequalities());
  result_.setup_time = seconds_since(t0);
}

void ProximalQpSolver::set_eps(double eps) {
  eps_ = eps;
  regularized_.H = problem_.H;
  regularized_.H.diagonal().array() += eps_;
  step_.setup(regularized_);
}

bool ProximalQpSolver::unbounded_certificate(const Eigen::VectorXd& step, const std::vector<ActiveConstraint>& working,
                                             Eigen::VectorXd* ray) const {
  const double size = step.size() ? step.cwiseAbs().maxCoeff() : 0.0;
  if (!(size > 0) || !std::isfinite(size)) return false;
  const Eigen::VectorXd d = step / size;
  const Eigen::Index n = d.size();
  // Clean the step of the steps' rounding: project it onto the null space of H, E and the rows it
  // nearly runs along (|a'd| <= 1e-6 |a|), then check the certificate tightly on the result.
  const double hscale = std::max(1.0, max_abs(problem_.H));
  std::vector<Eigen::Index> along;
  std::vector<char> in_working(size_t(problem_.A.rows()), 0);
  for (const ActiveConstraint& c : working)
    if (c.kind != ActiveConstraint::Kind::kEquality) in_working[size_t(c.index)] = 1;
  for (Eigen::Index i = 0; i < problem_.A.rows(); ++i) {
    const double an = problem_.A.row(i).cwiseAbs().maxCoeff();
    if (an > 0 && (in_working[size_t(i)] || std::abs(problem_.A.row(i).dot(d)) <= 1e-6 * an)) along.push_back(i);
  }
  Eigen::MatrixXd M(n + problem_.E.rows() + Eigen::Index(along.size()), n);
  M.topRows(n) = problem_.H / hscale;
  for (Eigen::Index i = 0; i < problem_.E.rows(); ++i) M.row(n + i) = problem_.E.row(i) / std::max(1e-300, problem_.E.row(i).cwiseAbs().maxCoeff());
  for (size_t k = 0; k < along.size(); ++k) {
    const Eigen::Index i = along[k];
    M.row(n + problem_.E.rows() + Eigen::Index(k)) = problem_.A.row(i) / problem_.A.row(i).cwiseAbs().maxCoeff();
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const double smax = sv.size() ? sv(0) : 0.0;
  Eigen::Index rank = 0;
  while (rank < sv.size() && sv(rank) > 1e-10 * std::max(1.0, smax)) ++rank;
  const Eigen::MatrixXd N = svd.matrixV().rightCols(n - rank);  // the null space of M
  Eigen::VectorXd r = N * (N.transpose() * d);
  const double rsize = r.size() ? r.cwiseAbs().maxCoeff() : 0.0;
  if (rsize >= 0.5) {
    r /= rsize;
    if (is_certified_ray(r)) {
      *ray = r;
      return true;
    }
  }
  // The step still curves (its H-part decays slowly at a large eps, and it keeps rows active that
  // the ray leaves): the nearest ray of the recession cone instead, min |r - d|^2 over r in
  // null(H) and null(E) with every row's recession sign and f'r <= f'd / 2, a strictly convex QP
  // in the coordinates of an orthonormal basis of null(H) and null(E); then the same checks.
  if (!(problem_.f.dot(d) < 0)) return false;
  const Eigen::MatrixXd& B = recession_basis();
  const Eigen::Index m = B.cols();
  if (m == 0) return false;
  QpProblem cone;
  cone.H = Eigen::MatrixXd::Identity(m, m);
  cone.f = -B.transpose() * d;
  cone.E.resize(0, m);
  cone.e.resize(0);
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < problem_.A.rows(); ++i)
    if (std::isfinite(problem_.l(i)) || std::isfinite(problem_.u(i))) rows.push_back(i);
  const Eigen::Index k = Eigen::Index(rows.size());
  cone.A.resize(k + 1, m);
  cone.l.resize(k + 1);
  cone.u.resize(k + 1);
  const double inf = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < k; ++j) {
    const Eigen::Index i = rows[size_t(j)];
    const double an = std::max(1e-300, problem_.A.row(i).cwiseAbs().maxCoeff());
    cone.A.row(j) = (problem_.A.row(i) / an) * B;
    cone.l(j) = std::isfinite(problem_.l(i)) ? 0.0 : -inf;
    cone.u(j) = std::isfinite(problem_.u(i)) ? 0.0 : inf;
  }
  const double fn = std::max(1.0, problem_.f.cwiseAbs().maxCoeff());
  cone.A.row(k) = (problem_.f / fn).transpose() * B;
  cone.l(k) = -inf;
  cone.u(k) = 0.5 * problem_.f.dot(d) / fn;
  DenseQpSolver nearest(settings_);
  nearest.setup(cone);
  const QpResult& c = nearest.solve();
  if (c.status != QpStatus::kOptimal) return false;
  r = B * c.x;
  const double csize = r.size() ? r.cwiseAbs().maxCoeff() : 0.0;
  if (!(csize > 0) || !std::isfinite(csize)) return false;
  r /= csize;
  if (!is_certified_ray(r)) return false;
  *ray = r;
  return true;
}

const Eigen::MatrixXd& ProximalQpSolver::recession_basis() const {
  if (recession_basis_ready_) return recession_basis_;
  const Eigen::Index n = problem_.num_variables();
  Eigen::MatrixXd Z(n + problem_.E.rows(), n);
  Z.topRows(n) = problem_.H / std::max(1.0, max_abs(problem_.H));
  for (Eigen::Index i = 0; i < problem_.E.rows(); ++i) Z.row(n + i) = problem_.E.row(i) / std::max(1e-300, problem_.E.row(i).cwiseAbs().maxCoeff());
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(Z, Eigen::ComputeFullV);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::Index rank = 0;
  while (rank < sv.size() && sv(rank) > 1e-10 * std::max(1.0, sv.size() ? sv(0) : 0.0)) ++rank;
  recession_basis_ = svd.matrixV().rightCols(n - rank);
  recession_basis_ready_ = true;
  return recession_basis_;
}

double ProximalQpSolver::drift_jump(const Eigen::VectorXd& x, const Eigen::VectorXd& d) const {
  const Eigen::VectorXd g = problem_.H * x + problem_.f;
  const double slope = g.dot(d), curvature = d.dot(problem_.H * d);
  if (!(slope < 0)) return 0.0;
  double t = curvature > 0 ? -slope / curvature : std::numeric_limits<double>::infinity();
  const double dn = d.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < problem_.A.rows(); ++i) {
    const double ad = problem_.A.row(i).dot(d), ax = problem_.A.row(i).dot(x);
    if (!(std::abs(ad) > 1e-9 * problem_.A.row(i).cwiseAbs().maxCoeff() * dn)) continue;  // along the row (rounding)
    if (ad > 0 && std::isfinite(problem_.u(i))) t = std::min(t, (problem_.u(i) - ax) / ad);
    if (ad < 0 && std::isfinite(problem_.l(i))) t = std::min(t, (problem_.l(i) - ax) / ad);
  }
  return std::isfinite(t) ? std::max(0.0, t) : 0.0;
}

bool ProximalQpSolver::is_certified_ray(const Eigen::VectorXd& r) const {
  const double hscale = std::max(1.0, max_abs(problem_.H));
  const double tol = 1e-9;
  if (!((problem_.H * r).cwiseAbs().maxCoeff() <= tol * hscale)) return false;
  if (!(problem_.f.dot(r) < -tol * std::max(1.0, problem_.f.cwiseAbs().maxCoeff()))) return false;
  if (problem_.E.rows() && !((problem_.E * r).cwiseAbs().maxCoeff() <= tol * std::max(1.0, max_abs(problem_.E)))) return false;
  const double atol = tol * std::max(1.0, max_abs(problem_.A));
  for (Eigen::Index i = 0; i < problem_.A.rows(); ++i) {
    const double ar = problem_.A.row(i).dot(r);
    if (std::isfinite(problem_.l(i)) && ar < -atol) return false;
    if (std::isfinite(problem_.u(i)) && ar > atol) return false;
  }
  return true;
}

bool ProximalQpSolver::polish(const std::vector<ActiveConstraint>& working) {
  const Eigen::Index n = problem_.num_variables(), q = Eigen::Index(working.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + q, n + q);
  Eigen::VectorXd rhs(n + q);
  K.topLeftCorner(n, n) = problem_.H;
  rhs.head(n) = -problem_.f;
  for (Eigen::Index j = 0; j < q; ++j) {
    const ActiveConstraint& c = working[size_t(j)];
    const bool eq = c.kind == ActiveConstraint::Kind::kEquality;
    const Eigen::RowVectorXd a = eq ? Eigen::RowVectorXd(problem_.E.row(c.index)) : Eigen::RowVectorXd(problem_.A.row(c.index));
    K.block(n + j, 0, 1, n) = a;
    K.block(0, n + j, n, 1) = a.transpose();
    rhs(n + j) = eq ? problem_.e(c.index) : c.kind == ActiveConstraint::Kind::kLower ? problem_.l(c.index) : problem_.u(c.index);
  }
  // The working set's KKT system of the original problem, solved exactly when it is singular
  // (a face of minimisers, dependent rows): the minimum-norm solution.
  const Eigen::VectorXd sol = Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(K).solve(rhs);
  if (!sol.allFinite() || !((K * sol - rhs).cwiseAbs().maxCoeff() <= 1e-9 * std::max(1.0, rhs.cwiseAbs().maxCoeff()))) return false;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(problem_.num_equalities()), z = Eigen::VectorXd::Zero(problem_.num_inequalities());
  for (Eigen::Index j = 0; j < q; ++j) {
    const ActiveConstraint& c = working[size_t(j)];
    (c.kind == ActiveConstraint::Kind::kEquality ? y(c.index) : z(c.index)) += sol(n + j);
  }
  const Eigen::VectorXd x = sol.head(n);
  if (!(kkt_residuals(problem_, x, y, z).max() <= 1e-3 * settings_.optimality_tolerance)) return false;
  result_.x = x;
  result_.y_equality = y;
  result_.z_inequality = z;
  return true;
}

const QpResult& ProximalQpSolver::solve() {
  const auto t0 = Clock::now();
  const double setup_time = result_.setup_time;
  result_ = QpResult{};
  result_.setup_time = setup_time;
  const Eigen::Index n = problem_.num_variables();
  result_.x.setZero(n);
  result_.y_equality.setZero(problem_.num_equalities());
  result_.z_inequality.setZero(problem_.num_inequalities());
  auto done = [&](QpStatus status, const std::string& message) -> const QpResult& {
    result_.status = status;
    result_.message = message;
    result_.solve_time = seconds_since(t0);
    return result_;
  };
  if (refused_ != QpStatus::kNotRun) {
    result_.objective = result_.primal_residual = result_.dual_residual = std::numeric_limits<double>::quiet_NaN();
    return done(refused_, refused_message_);
  }
  if (eps_ != eps_start_) set_eps(eps_start_);
  center_.setZero();
  std::vector<ActiveConstraint> working;
  double floor = eps_floor_;  // raised by a step that failed (below)
  eps_raises_ = 0;
  drift_jumps_ = 0;
  outer_ = 0;
  int iterations = 0;
  double last_moved = 0.0;
  std::ostringstream why;
  for (outer_ = 1; outer_ <= proximal_.max_outer_iterations; ++outer_) {
    // Continuation: eps from eps_start down to its floor by 10 per step, so that the first
    // steps' unconstrained minimisers stay near the centre (a far start costs GI its digits).
    if (outer_ > 1 && eps_ > floor) set_eps(std::max(floor, 0.1 * eps_));
    shifted_f_ = problem_.f - eps_ * center_;
    regularized_.f = shifted_f_;  // the step's own problem, for its KKT check below
    step_.update_vectors(shifted_f_, problem_.e, problem_.l, problem_.u);
    // Cold: warm-started from the previous step's working set, DenseQpSolver diverged on a
    // degenerate vertex (the seeded generator's n 37, 37 active rows, 12 equalities: objective
    // 3e142); cold steps cost iterations, not answers (a finding noted on issue 37).
    const QpResult& r = step_.solve();
    iterations += r.iterations;
    result_.iterations = iterations;
    result_.x = r.x;
    result_.y_equality = r.y_equality;
    result_.z_inequality = r.z_inequality;
    result_.active_set = r.active_set;
    // A step that missed its own KKT gate (INACCURATE) is still a step: the next one starts from
    // it, and only the original problem's gate below decides OPTIMAL; a step that is not finite
    // is not (seed 15 of the unbounded property walked INACCURATE iterates to 1e306, where
    // DenseQpSolver now stops with ILL_CONDITIONED instead of overrunning its working set).
    bool failed = (r.status != QpStatus::kOptimal && r.status != QpStatus::kInaccurate) || !r.x.allFinite();
    // An INACCURATE step far from its own KKT point is no step: from a far unconstrained start
    // (|f| / eps away at a small eps) Goldfarb-Idnani can end on a wrong working set with iterates
    // of 1e9 and more, and the loop then ran away (objective 1e132, seed 23095 of the bounded
    // property). Such a step, or a failed one, is retried from the same centre with eps ten times
    // larger, which stays the floor of the continuation from then on (a larger eps puts the
    // step's minimiser nearer the centre); the polish still ends the loop at the original optimum.
    if (!failed && r.status == QpStatus::kInaccurate)
      failed = !(kkt_residuals(regularized_, r.x, r.y_equality, r.z_inequality).max() <= kStepAcceptance);
    if (failed && eps_ < kMaxEpsRaise * eps_start_ && outer_ < proximal_.max_outer_iterations) {
      floor = 10.0 * eps_;
      set_eps(floor);
      ++eps_raises_;
      continue;
    }
    if (failed) {
      why << "proximal step " << outer_ << " (H + " << eps_ << " I): " << to_string(r.status)
          << (r.message.empty() ? "" : ": " + r.message);
      report_point();  // the failed step's point: an infeasible problem's shows its violation
      return done(r.status, why.str());
    }
    const Eigen::VectorXd step = r.x - center_;
    const double moved = step.size() ? step.cwiseAbs().maxCoeff() : 0.0;
    // A step that does not shrink (a bounded problem's steps shrink geometrically) is tested as a ray.
    Eigen::VectorXd ray;
    if (outer_ > 1 && moved >= 0.5 * last_moved && unbounded_certificate(step, r.active_set, &ray)) {
      result_.unbounded_direction = ray;
      result_.objective = -std::numeric_limits<double>::infinity();
      why << "unbounded below along d (|d|_inf = 1, H d = 0, f'd = " << problem_.f.dot(result_.unbounded_direction)
          << " < 0, E d = 0, d in every row's recession cone), certified after " << outer_ << " proximal steps";
      return done(QpStatus::kUnbounded, why.str());
    }
    // The working set repeated: its KKT system of the original problem, solved directly, is
    // the optimum when it passes the gate (tightly: it is exact up to rounding).
    if (outer_ > 1 && r.active_set == working && polish(working)) {
      break;
    }
    // The working set repeated and the step did not shrink: the iterates drift along a flat
    // direction at |g| / eps per step (seed 22896 of the bounded property: 0.00114 per step for
    // 200 steps, the KKT residual stuck at 8.6e-5). Jump along it: the exact minimiser of the
    // objective on the segment x + t d that stays feasible, when that is more than one step.
    if (outer_ > 1 && r.active_set == working && moved >= 0.5 * last_moved && moved > 0) {
      const double t = drift_jump(r.x, step);
      if (t > 1.0) {
        center_ = r.x + t * step;
        working = r.active_set;
        last_moved = moved;
        ++drift_jumps_;
        continue;
      }
    }
    center_ = r.x;
    working = r.active_set;
    last_moved = moved;
    // Settled: the step's size is below what the original stationarity can tell (eps |d| is its
    // contribution) and the original KKT gate holds; else one more step from here.
    const Eigen::VectorXd hx = problem_.H * r.x;
    const double gscale = std::max({1.0, problem_.f.size() ? problem_.f.cwiseAbs().maxCoeff() : 0.0,
                                    hx.size() ? hx.cwiseAbs().maxCoeff() : 0.0});
    if (eps_ * moved <= 1e-3 * settings_.optimality_tolerance * gscale &&
        kkt_residuals(problem_, r.x, r.y_equality, r.z_inequality).max() <= settings_.optimality_tolerance)
      break;
  }
  // The KKT gate on the original problem (eps not in it).
  const Eigen::VectorXd& x = result_.x;
  const KktResiduals kkt = kkt_residuals(problem_, x, result_.y_equality, result_.z_inequality);
  report_point();
  if (outer_ > proximal_.max_outer_iterations) {
    why << "the proximal loop did not settle in " << proximal_.max_outer_iterations << " steps (eps " << eps_
        << "; KKT residual " << kkt.max() << ")";
    return done(QpStatus::kMaxIterations, why.str());
  }
  const double tol = settings_.optimality_tolerance;
  const char* worst = nullptr;
  double value = 0.0;
  if (!(kkt.primal <= tol)) worst = "relative primal violation", value = kkt.primal;
  else if (!(kkt.stationarity <= tol)) worst = "relative stationarity residual", value = kkt.stationarity;
  else if (!(kkt.dual_sign <= tol)) worst = "wrong-signed multiplier (relative)", value = kkt.dual_sign;
  else if (!(kkt.complementarity <= tol)) worst = "complementarity (relative)", value = kkt.complementarity;
  if (worst != nullptr) {
    why << "KKT check failed after " << outer_ << " proximal steps: " << worst << " " << value << " > optimality_tolerance " << tol;
    return done(QpStatus::kInaccurate, why.str());
  }
  return done(QpStatus::kOptimal, "");
}

void ProximalQpSolver::report_point() {
  const Eigen::VectorXd& x = result_.x;
  if (!x.allFinite()) {
    result_.objective = result_.primal_residual = result_.dual_residual = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  Eigen::VectorXd g = problem_.H * x + problem_.f;
  if (problem_.E.rows()) g += problem_.E.transpose() * result_.y_equality;
  if (problem_.A.rows()) g += problem_.A.transpose() * result_.z_inequality;
  result_.dual_residual = g.size() ? g.cwiseAbs().maxCoeff() : 0.0;
  double primal = 0.0;
  for (Eigen::Index i = 0; i < problem_.E.rows(); ++i) primal = std::max(primal, std::abs(problem_.E.row(i).dot(x) - problem_.e(i)));
  for (Eigen::Index i = 0; i < problem_.A.rows(); ++i) {
    const double ax = problem_.A.row(i).dot(x);
    primal = std::max({primal, problem_.l(i) - ax, ax - problem_.u(i)});
  }
  result_.primal_residual = primal;
  result_.objective = 0.5 * x.dot(problem_.H * x) + problem_.f.dot(x);
}

QpResult solve_dense_qp(const QpProblem& problem, const QpSettings& settings, const ProximalSettings& proximal) {
  DenseQpSolver dense(settings);
  dense.setup(problem);
  const QpResult& r = dense.solve();
  if (r.status != QpStatus::kSingularHessian) return r;
  ProximalQpSolver semidefinite(settings, proximal);
  semidefinite.setup(problem);
  QpResult out = semidefinite.solve();
  out.setup_time += r.setup_time + r.solve_time;  // the refused factorisation counts
  return out;
}

}  // namespace tubempc
