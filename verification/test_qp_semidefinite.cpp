// The dense method on convex QPs whose H is only positive semidefinite (issue 37): the proximal
// loop of qp/proximal_qp_solver.hpp, reached through solve_dense_qp (what `qp-solve` and
// Python's solve_qp(p, "dense") call). References: the exact oracle (CGAL, rational arithmetic)
// on small problems, a perturbed strictly convex solve on larger ones, closed forms, and the
// constructed ray of the unbounded ones checked on the data.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "random_semidefinite_qp.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/proximal_qp_solver.hpp"
#include "tubempc/qp/random_qp.hpp"

using namespace tubempc;
using namespace tubempc::verify;

namespace {

double rel_gap(double a, double b) { return std::abs(a - b) / std::max(1.0, std::max(std::abs(a), std::abs(b))); }

double objective(const QpProblem& qp, const Eigen::VectorXd& x) { return 0.5 * x.dot(qp.H * x) + qp.f.dot(x); }

// d certifies unboundedness on the data, checked here independently of the solver's own check.
bool is_unbounded_ray(const QpProblem& qp, const Eigen::VectorXd& d, std::string* why) {
  const double tol = 1e-7;
  const double size = d.cwiseAbs().maxCoeff();
  if (!(size > 0)) return *why = "empty direction", false;
  const Eigen::VectorXd u = d / size;
  if ((qp.H * u).cwiseAbs().maxCoeff() > tol * std::max(1.0, qp.H.cwiseAbs().maxCoeff())) return *why = "H d != 0", false;
  if (!(qp.f.dot(u) < 0)) return *why = "f'd >= 0", false;
  if (qp.E.rows() && (qp.E * u).cwiseAbs().maxCoeff() > tol * std::max(1.0, qp.E.cwiseAbs().maxCoeff())) return *why = "E d != 0", false;
  for (Eigen::Index i = 0; i < qp.A.rows(); ++i) {
    const double ad = qp.A.row(i).dot(u);
    if (std::isfinite(qp.l(i)) && ad < -tol * std::max(1.0, qp.A.row(i).cwiseAbs().maxCoeff())) return *why = "row " + std::to_string(i) + " lower", false;
    if (std::isfinite(qp.u(i)) && ad > tol * std::max(1.0, qp.A.row(i).cwiseAbs().maxCoeff())) return *why = "row " + std::to_string(i) + " upper", false;
  }
  return true;
}

}  // namespace

// Closed form: min 1/2 x1^2 - x1 - x2 s.t. x2 <= 2 (H = diag(1, 0)): x* = (1, 2), f* = -2.5.
// A regularisation left in H (H + eps I at the end) gives x1 = 1 / (1 + eps) and fails here.
TEST(SemidefiniteQp, ClosedFormOptimum) {
  QpProblem qp;
  qp.H = Eigen::Vector2d(1.0, 0.0).asDiagonal();
  qp.f = Eigen::Vector2d(-1.0, -1.0);
  qp.A = Eigen::RowVector2d(0.0, 1.0);
  qp.l = Eigen::VectorXd::Constant(1, -std::numeric_limits<double>::infinity());
  qp.u = Eigen::VectorXd::Constant(1, 2.0);
  DenseQpSolver dense;
  dense.setup(qp);
  EXPECT_EQ(dense.solve().status, QpStatus::kSingularHessian);
  const QpResult r = solve_dense_qp(qp);
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.BriefReport();
  EXPECT_NEAR(r.x(0), 1.0, 1e-12);
  EXPECT_NEAR(r.x(1), 2.0, 1e-12);
  EXPECT_NEAR(r.objective, -2.5, 1e-12);
  EXPECT_NEAR(r.z_inequality(0), 1.0, 1e-10);  // -1 + z = 0 on x2
  // The LP (H = 0) of the same rows plus x1 <= 3: x* = (3, 2).
  QpProblem lp = qp;
  lp.H.setZero();
  lp.A = Eigen::Matrix2d::Identity();
  lp.l = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  lp.u = Eigen::Vector2d(3.0, 2.0);
  const QpResult q = solve_dense_qp(lp);
  ASSERT_EQ(q.status, QpStatus::kOptimal) << q.BriefReport();
  EXPECT_NEAR(q.x(0), 3.0, 1e-12);
  EXPECT_NEAR(q.x(1), 2.0, 1e-12);
}

// Unbounded: min -x2 + 1/2 x1^2 with x1 in [-1, 1] only: the ray d = (0, 1).
TEST(SemidefiniteQp, UnboundedBelowIsReportedWithItsDirection) {
  QpProblem qp;
  qp.H = Eigen::Vector2d(1.0, 0.0).asDiagonal();
  qp.f = Eigen::Vector2d(0.3, -1.0);
  qp.A = Eigen::RowVector2d(1.0, 0.0);
  qp.l = Eigen::VectorXd::Constant(1, -1.0);
  qp.u = Eigen::VectorXd::Constant(1, 1.0);
  const QpResult r = solve_dense_qp(qp);
  ASSERT_EQ(r.status, QpStatus::kUnbounded) << r.BriefReport();
  ASSERT_EQ(r.unbounded_direction.size(), 2);
  EXPECT_NEAR(r.unbounded_direction(0), 0.0, 1e-9);
  EXPECT_NEAR(r.unbounded_direction(1), 1.0, 1e-9);
  EXPECT_EQ(solve_qp_exact(qp).status, QpStatus::kUnbounded);
  // Not convex stays refused.
  QpProblem bad = qp;
  bad.H(1, 1) = -1.0;
  EXPECT_EQ(solve_dense_qp(bad).status, QpStatus::kNotConvex);
}

// Small random semidefinite QPs (rank 0 .. n - 1, equalities, one- and two-sided rows, a box):
// OPTIMAL after the KKT gate, with the exact oracle's objective to 1e-9.
RC_GTEST_PROP(SemidefiniteQp, MatchesTheExactOracleOnSmallProblems, ()) {
  const std::uint32_t seed = *rc::gen::noShrink(rc::gen::arbitrary<std::uint32_t>());  // a seed: nothing to shrink
  const SemidefiniteQpCase c = random_semidefinite_qp(seed, 2, 6, false);
  RC_LOG() << "seed " << seed << ": " << c.description;
  RC_CLASSIFY(c.rank == 0, "LP");
  RC_CLASSIFY(c.problem.num_equalities() > 0, "equalities");
  const QpResult r = solve_dense_qp(c.problem);
  RC_LOG() << r.BriefReport();
  const ExactQpSolution ex = solve_qp_exact(c.problem);
  RC_LOG() << "oracle: " << to_string(ex.status) << " " << ex.message;
  RC_ASSERT(ex.status == QpStatus::kOptimal);
  RC_ASSERT(r.status == QpStatus::kOptimal);
  RC_ASSERT(kkt_residuals(c.problem, r.x, r.y_equality, r.z_inequality).max() <= 1e-8);
  RC_LOG() << "objectives: dense " << r.objective << ", oracle " << ex.objective << " (" << ex.objective_exact << ")";
  RC_ASSERT(rel_gap(r.objective, ex.objective) <= 1e-9);
  RC_ASSERT(rel_gap(objective(c.problem, r.x), ex.objective) <= 1e-9);
}

namespace {
// "" when r is OPTIMAL, passes the KKT gate (1e-8) and lies in the bracket of a strictly convex
// solve of H + delta I (delta = 1e-2 |H|, well conditioned): its optimum x_d bounds the
// objective, f(x*) <= f(x_d) and f(x_d) <= f(x*) + delta/2 |x*|^2; else what failed.
std::string not_within_perturbed_bracket(const QpProblem& problem, const QpResult& r) {
  if (r.status != QpStatus::kOptimal) return "not OPTIMAL: " + r.BriefReport();
  const double kkt = kkt_residuals(problem, r.x, r.y_equality, r.z_inequality).max();
  if (!(kkt <= 1e-8)) return "KKT residual " + std::to_string(kkt) + " above 1e-8";
  QpProblem perturbed = problem;
  const double delta = 1e-2 * std::max(1.0, problem.H.cwiseAbs().maxCoeff());
  perturbed.H.diagonal().array() += delta;
  DenseQpSolver strict;
  strict.setup(perturbed);
  const QpResult& s = strict.solve();
  if (s.status != QpStatus::kOptimal) return "the perturbed solve: " + s.BriefReport();
  const double fx = objective(problem, r.x), fd = objective(problem, s.x);
  const double slack = 1e-9 * std::max(1.0, std::abs(fx));
  if (!(fx <= fd + slack)) return "f(x*) " + std::to_string(fx) + " above the perturbed optimum's " + std::to_string(fd);
  if (!(fd <= fx + 0.5 * delta * r.x.squaredNorm() + slack)) return "the perturbed optimum's f " + std::to_string(fd) + " beyond the bracket";
  return "";
}
}  // namespace

// Larger ones (n 15 .. 40): against a strictly convex solve of H + delta I (delta = 1e-2 |H|, well conditioned):
// its optimum x_d bounds the objective, f(x*) <= f(x_d) and f(x_d) <= f(x*) + delta/2 |x*|^2.
RC_GTEST_PROP(SemidefiniteQp, MatchesAPerturbedStrictlyConvexSolveOnLargerProblems, ()) {
  const std::uint32_t seed = *rc::gen::noShrink(rc::gen::arbitrary<std::uint32_t>());  // a seed: nothing to shrink
  const SemidefiniteQpCase c = random_semidefinite_qp(seed, 15, 40, false);
  RC_LOG() << "seed " << seed << ": " << c.description;
  const QpResult r = solve_dense_qp(c.problem);
  RC_LOG() << r.BriefReport();
  const std::string wrong = not_within_perturbed_bracket(c.problem, r);
  RC_LOG() << wrong;
  RC_ASSERT(wrong.empty());
}

// Unbounded random ones: UNBOUNDED, the direction a certificate on the data (checked here), and
// the oracle agrees on the small ones.
RC_GTEST_PROP(SemidefiniteQp, UnboundedProblemsAreReportedWithACertifiedDirection, ()) {
  const std::uint32_t seed = *rc::gen::noShrink(rc::gen::arbitrary<std::uint32_t>());  // a seed: nothing to shrink
  const SemidefiniteQpCase c = random_semidefinite_qp(seed, 2, 12, true);
  RC_LOG() << "seed " << seed << ": " << c.description;
  std::string why;
  RC_ASSERT(is_unbounded_ray(c.problem, c.ray, &why));  // the generator's own claim
  const QpResult r = solve_dense_qp(c.problem);
  RC_LOG() << r.BriefReport();
  RC_ASSERT(r.status == QpStatus::kUnbounded);
  RC_ASSERT(is_unbounded_ray(c.problem, r.unbounded_direction, &why));
  if (c.problem.num_variables() <= 6) {
    const ExactQpSolution ex = solve_qp_exact(c.problem);
    RC_LOG() << "oracle: " << to_string(ex.status) << " " << ex.message;
    RC_ASSERT(ex.status == QpStatus::kUnbounded);
  }
}

// Draws found hard by the two properties above (seeds 1..30): MAX_ITERATIONS, ILL_CONDITIONED or
// INACCURATE after Goldfarb-Idnani gave up half way from a start |f| / eps ~ 1e7 away. With the
// continuation in eps every one is answered; with eps fixed at its floor 9 of the 16 are not
// (339056, 9782191, 84418039, 5808145, 23939029, 1395, 837271, 28932111, 2143).
TEST(SemidefiniteQp, TheFarStartDrawsTheFixedEpsilonLoopLostAreAnswered) {
  for (const std::uint32_t seed : {339056u, 9782191u, 84418039u, 5808145u, 23939029u, 1395u}) {
    const SemidefiniteQpCase c = random_semidefinite_qp(seed, 2, 12, true);
    const QpResult r = solve_dense_qp(c.problem);
    std::string why;
    EXPECT_EQ(r.status, QpStatus::kUnbounded) << "unbounded seed " << seed << ": " << c.description << "; " << r.BriefReport();
    if (r.status == QpStatus::kUnbounded) EXPECT_TRUE(is_unbounded_ray(c.problem, r.unbounded_direction, &why)) << why;
  }
  for (const std::uint32_t seed : {837271u, 28932111u, 2143u, 32360u, 932280u, 893986u, 58864873u, 40422187u, 33476248u, 24727981u}) {
    const SemidefiniteQpCase c = random_semidefinite_qp(seed, 15, 40, false);
    const QpResult r = solve_dense_qp(c.problem);
    EXPECT_EQ(r.status, QpStatus::kOptimal) << "bounded seed " << seed << ": " << c.description << "; " << r.BriefReport();
    if (r.status == QpStatus::kOptimal) EXPECT_LE(kkt_residuals(c.problem, r.x, r.y_equality, r.z_inequality).max(), 1e-8);
  }
}

// Draws of the two properties that ended in MAX_ITERATIONS or ILL_CONDITIONED (seeds 1..30000
// bounded, 1..20000 unbounded; 37 and 33 draws, 0.14 % and 0.17 %), each now answered:
//  - bounded: at eps = 1e-4 |H| a step's Goldfarb-Idnani run ended INACCURATE far from its own KKT
//    point (|x| 7.7e9 in a box), the loop took it and ran away (objective 7.7e132); such a step is
//    now retried with eps ten times larger (ProximalQpSolver::eps_raises);
//  - unbounded: the steps drifted (about 2.9 per step at eps 14.4) without ever passing the
//    projection certificate: they keep rows active that the ray leaves, so the projection onto
//    null(H, E, active rows) was {0}; the nearest ray of the recession cone is now tried as well;
//  - bounded, slow (13755, 22896; unbounded 10512): with the working set repeated the steps drift
//    along a flat direction at |g| / eps per step (0.00114 for 200 steps, the KKT residual stuck
//    at 8.6e-5); the centre now jumps to the segment's minimiser within the rows (drift_jumps).
// Over seeds 1..70000 bounded and 1..60000 unbounded, none is left unanswered.
// Checked as the properties check them: the KKT gate and the bracket of a perturbed strictly convex
// solve, or a ray certified on the data.
TEST(SemidefiniteQp, TheRunawayAndDriftingDrawsAreAnswered) {
  for (const std::uint32_t seed : {1621u, 23095u, 23315u, 25887u, 26537u, 26848u, 27800u, 27829u, 28942u, 29398u, 29487u, 13755u, 22896u}) {
    const SemidefiniteQpCase c = random_semidefinite_qp(seed, 15, 40, false);
    const QpResult r = solve_dense_qp(c.problem);
    EXPECT_EQ(not_within_perturbed_bracket(c.problem, r), "") << "bounded seed " << seed << ": " << c.description;
  }
  {  // the runaway draw's retry is counted
    const SemidefiniteQpCase c = random_semidefinite_qp(23095u, 15, 40, false);
    ProximalQpSolver p;
    p.setup(c.problem);
    EXPECT_EQ(p.solve().status, QpStatus::kOptimal);
    EXPECT_GE(p.eps_raises(), 1);
    const SemidefiniteQpCase slow = random_semidefinite_qp(22896u, 15, 40, false);
    ProximalQpSolver q;
    q.setup(slow.problem);
    EXPECT_EQ(q.solve().status, QpStatus::kOptimal);
    EXPECT_GE(q.drift_jumps(), 1);
  }
  for (const std::uint32_t seed : {15593u, 15772u, 16176u, 16242u, 17129u, 17718u, 18870u, 10512u}) {
    const SemidefiniteQpCase c = random_semidefinite_qp(seed, 2, 12, true);
    const QpResult r = solve_dense_qp(c.problem);
    std::string why;
    ASSERT_EQ(r.status, QpStatus::kUnbounded) << "unbounded seed " << seed << ": " << c.description << "; " << r.BriefReport();
    EXPECT_TRUE(is_unbounded_ray(c.problem, r.unbounded_direction, &why)) << "unbounded seed " << seed << ": " << why;
  }
}

// The quadruped's centroidal MPC QP with unweighted contact forces: DenseQpSolver alone refuses
// it (SINGULAR_HESSIAN); solve_dense_qp answers it, checked against the oracle (2 steps) and the
// KKT gate (10 steps, 180 variables).
TEST(SemidefiniteQp, TheCentroidalMpcQpOfAQuadrupedWithUnweightedForcesIsAnswered) {
  for (const int horizon : {2, 10}) {
    const QpProblem qp = centroidal_quadruped_qp(horizon);
    DenseQpSolver dense;
    dense.setup(qp);
    EXPECT_EQ(dense.solve().status, QpStatus::kSingularHessian);
    const QpResult r = solve_dense_qp(qp);
    ASSERT_EQ(r.status, QpStatus::kOptimal) << horizon << ": " << r.BriefReport();
    EXPECT_LE(kkt_residuals(qp, r.x, r.y_equality, r.z_inequality).max(), 1e-8);
    std::printf("horizon %d: %ld variables, objective %.12g, %d iterations\n", horizon, long(qp.num_variables()), r.objective,
                r.iterations);
    if (horizon == 2) {
      const ExactQpSolution ex = solve_qp_exact(qp);
      ASSERT_EQ(ex.status, QpStatus::kOptimal) << ex.message;
      EXPECT_LE(rel_gap(r.objective, ex.objective), 1e-9);
    }
  }
}

// Strictly convex problems take DenseQpSolver's path unchanged (the same numbers).
TEST(SemidefiniteQp, StrictlyConvexProblemsAreSolvedAsBefore) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    RandomQpOptions o;
    o.infeasible_probability = 0.0;
    const RandomQp inst = random_qp(seed, o);
    DenseQpSolver dense;
    dense.setup(inst.problem);
    const QpResult& a = dense.solve();
    const QpResult b = solve_dense_qp(inst.problem);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.x, b.x) << seed;
  }
}

// The residuals and objective a semidefinite solve reports are those of the x it returns,
// recomputed here from their definitions with the same row products (so they agree to the bit):
// primal = max(0, |E_i x - e_i|, l_i - a_i x, a_i x - u_i), dual = |Hx + f + E'y + A'z|_inf. The
// solver's iterates are primal feasible, so the violations are rounding-sized, and a residual
// that skipped the lower side (or the equalities) would show only where that side decides the
// maximum: the seeds are counted where it does, and both kinds must occur.
TEST(SemidefiniteQp, TheReportedResidualsAreThoseOfTheReturnedPoint) {
  int optimal = 0, decided_by_lower = 0, decided_by_equality = 0;
  for (std::uint32_t seed = 1; seed <= 400; ++seed) {
    const SemidefiniteQpCase c = random_semidefinite_qp(seed, 2, 12, false);
    const QpProblem& p = c.problem;
    const QpResult r = solve_dense_qp(p);
    if (r.status != QpStatus::kOptimal) continue;
    ++optimal;
    double primal = 0.0, lower = 0.0, upper = 0.0, equality = 0.0;
    for (Eigen::Index i = 0; i < p.E.rows(); ++i) equality = std::max(equality, std::abs(p.E.row(i).dot(r.x) - p.e(i)));
    for (Eigen::Index i = 0; i < p.A.rows(); ++i) {
      const double ax = p.A.row(i).dot(r.x);
      lower = std::max(lower, p.l(i) - ax);
      upper = std::max(upper, ax - p.u(i));
    }
    primal = std::max({equality, lower, upper});
    if (lower > std::max(equality, upper)) ++decided_by_lower;
    if (equality > std::max(lower, upper)) ++decided_by_equality;
    EXPECT_EQ(r.primal_residual, primal) << "seed " << seed << ": " << c.description;
    Eigen::VectorXd g = p.H * r.x + p.f;
    if (p.E.rows()) g += p.E.transpose() * r.y_equality;
    if (p.A.rows()) g += p.A.transpose() * r.z_inequality;
    EXPECT_EQ(r.dual_residual, g.size() ? g.cwiseAbs().maxCoeff() : 0.0) << "seed " << seed;
    EXPECT_EQ(r.objective, 0.5 * r.x.dot(p.H * r.x) + p.f.dot(r.x)) << "seed " << seed;
  }
  EXPECT_GE(optimal, 390);
  EXPECT_GT(decided_by_lower, 0) << "no seed where the lower side decides the primal residual: the test cannot tell";
  EXPECT_GT(decided_by_equality, 0) << "no seed where an equality decides the primal residual: the test cannot tell";
}

// An infeasible semidefinite QP (x2 <= 1 and x2 >= 2, H = diag(1, 0)): not OPTIMAL, and the point
// it returns is reported with its own residuals. Any x violates one of the two rows by at least
// 0.5, so a primal residual of 0 (a failed step's defaults) would read as a feasible point.
TEST(SemidefiniteQp, AnInfeasibleProblemReportsItsPointsViolation) {
  QpProblem qp;
  qp.H = Eigen::Vector2d(1.0, 0.0).asDiagonal();
  qp.f = Eigen::Vector2d(0.0, -1.0);
  qp.A.resize(2, 2);
  qp.A << 0.0, 1.0, 0.0, 1.0;
  const double inf = std::numeric_limits<double>::infinity();
  qp.l = Eigen::Vector2d(-inf, 2.0);
  qp.u = Eigen::Vector2d(1.0, inf);
  const QpResult r = solve_dense_qp(qp);
  std::printf("%s\n", r.BriefReport().c_str());
  EXPECT_NE(r.status, QpStatus::kOptimal);
  ASSERT_TRUE(r.x.allFinite()) << r.BriefReport();
  const double x2 = r.x(1);
  EXPECT_EQ(r.primal_residual, std::max({0.0, x2 - 1.0, 2.0 - x2})) << r.BriefReport();
  EXPECT_GE(r.primal_residual, 0.5) << r.BriefReport();
}

// kkt_residuals, the gate of the proximal loop (and of every solver's report), reports each kind
// of violation at its true size (issue 34 item 11): points that violate an equality, a lower-only,
// an upper-only and a two-sided row, a wrong-signed multiplier and a complementarity gap, each
// against its closed form.
TEST(KktResiduals, EachViolationIsReportedAtItsTrueSize) {
  const double inf = std::numeric_limits<double>::infinity();
  QpProblem qp;
  qp.H = Eigen::Matrix2d::Identity();
  qp.f = Eigen::Vector2d::Zero();
  qp.E = Eigen::RowVector2d(1.0, 0.0);
  qp.e = Eigen::VectorXd::Constant(1, 0.5);
  qp.A.resize(3, 2);
  qp.A << 0, 1,   // x2 >= -1 (lower only)
      1, 1,       // x1 + x2 <= 2 (upper only)
      1, -1;      // -3 <= x1 - x2 <= 3
  qp.l = Eigen::Vector3d(-1.0, -inf, -3.0);
  qp.u = Eigen::Vector3d(inf, 2.0, 3.0);
  const Eigen::VectorXd y0 = Eigen::VectorXd::Zero(1), z0 = Eigen::VectorXd::Zero(3);
  auto at = [&](double x1, double x2) { return Eigen::Vector2d(x1, x2); };
  // Feasible, stationary only where Hx + f = 0: x = (0.5, 0) with y = -0.5 is; primal 0.
  EXPECT_NEAR(kkt_residuals(qp, at(0.5, 0.0), Eigen::VectorXd::Constant(1, -0.5), z0).max(), 0.0, 1e-15);
  // Each primal violation, relative to max(1, |bound|).
  EXPECT_NEAR(kkt_residuals(qp, at(0.8, 0.0), y0, z0).primal, 0.3, 1e-12);      // equality by 0.3 (|e| = 0.5)
  EXPECT_NEAR(kkt_residuals(qp, at(0.5, -1.25), y0, z0).primal, 0.25, 1e-12);  // lower by 0.25
  EXPECT_NEAR(kkt_residuals(qp, at(0.5, 1.9), y0, z0).primal, 0.2, 1e-12);     // upper: 2.4 - 2 = 0.4, over 2
  {  // two-sided, on each side: relative to max(1, |bound|) = 3
    QpProblem box;
    box.H = Eigen::MatrixXd::Identity(1, 1);
    box.f = Eigen::VectorXd::Zero(1);
    box.A = Eigen::MatrixXd::Ones(1, 1);
    box.l = Eigen::VectorXd::Constant(1, -3.0);
    box.u = Eigen::VectorXd::Constant(1, 3.0);
    const Eigen::VectorXd none = Eigen::VectorXd::Zero(0), z = Eigen::VectorXd::Zero(1);
    EXPECT_NEAR(kkt_residuals(box, Eigen::VectorXd::Constant(1, 3.6), none, z).primal, 0.2, 1e-12);
    EXPECT_NEAR(kkt_residuals(box, Eigen::VectorXd::Constant(1, -3.9), none, z).primal, 0.3, 1e-12);
  }
  // Stationarity: |Hx + f + E'y + A'z|_inf / max(1, |f|, |Hx|) at x = (0.5, 0), y = 0: 0.5.
  EXPECT_NEAR(kkt_residuals(qp, at(0.5, 0.0), y0, z0).stationarity, 0.5, 1e-12);
  // A multiplier of the side that has no bound: z > 0 on the lower-only row (dual_sign 0.5 / max(1, 0.5)).
  EXPECT_NEAR(kkt_residuals(qp, at(0.5, 0.0), y0, Eigen::Vector3d(0.5, 0, 0)).dual_sign, 0.5, 1e-12);
  EXPECT_NEAR(kkt_residuals(qp, at(0.5, 0.0), y0, Eigen::Vector3d(0, -2.0, 0)).dual_sign, 1.0, 1e-12);  // z < 0, no lower bound: 2 / 2
  // Complementarity: z = -1 at the lower-only row while its slack is 1 (x2 = 0 > -1): 1 * 1 / (1 * 1).
  EXPECT_NEAR(kkt_residuals(qp, at(0.5, 0.0), y0, Eigen::Vector3d(-1.0, 0, 0)).complementarity, 1.0, 1e-12);
  // Two-sided: z = 0.5 at the upper side with slack 3 - 0.5 = 2.5: 0.5 * 2.5 / (1 * 3).
  EXPECT_NEAR(kkt_residuals(qp, at(0.5, 0.0), y0, Eigen::Vector3d(0, 0, 0.5)).complementarity, 0.5 * 2.5 / 3.0, 1e-12);
}
