// qp: the Goldfarb-Idnani solver against the exact CGAL oracle on seeded random QPs with
// degenerate rows and planted infeasibilities; KKT residuals; warm starts; bad input.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <random>

#include "tubempc/common/errors.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/random_qp.hpp"

using namespace tubempc;

namespace {
double rel_gap(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }
}  // namespace

RC_GTEST_PROP(Qp, MatchesExactOracleOnRandomProblems, (std::uint32_t seed)) {
  const RandomQp inst = random_qp(seed);
  RC_LOG() << "seed " << seed << ": " << inst.description;
  DenseQpSolver solver;
  solver.setup(inst.problem);
  const QpResult& r = solver.solve();
  const ExactQpSolution ex = solve_qp_exact(inst.problem);
  RC_LOG() << r.BriefReport() << "\noracle: " << to_string(ex.status) << " " << ex.objective_exact;
  RC_ASSERT(r.status == ex.status);
  if (inst.constructed_infeasible) RC_ASSERT(ex.status == QpStatus::kInfeasible);
  RC_CLASSIFY(ex.status == QpStatus::kInfeasible, "infeasible");
  if (ex.status != QpStatus::kOptimal) return;
  RC_ASSERT(rel_gap(r.objective, ex.objective) <= 1e-9);
  const KktResiduals k = kkt_residuals(inst.problem, r.x, r.y_equality, r.z_inequality);
  RC_LOG() << "kkt primal " << k.primal << " stat " << k.stationarity << " sign " << k.dual_sign << " compl "
           << k.complementarity;
  RC_ASSERT(k.max() <= 1e-9);
}

RC_GTEST_PROP(Qp, WarmStartFromAnyWorkingSetGivesTheSameOptimum, (std::uint32_t seed)) {
  RandomQpOptions opt;
  opt.infeasible_probability = 0.0;
  const RandomQp inst = random_qp(seed, opt);
  DenseQpSolver solver;
  solver.setup(inst.problem);
  const QpResult cold = solver.solve();
  RC_ASSERT(cold.status == QpStatus::kOptimal);
  // From the optimal working set: no constraint needs to be added.
  const QpResult& hot = solver.solve(cold.active_set);
  RC_ASSERT(hot.status == QpStatus::kOptimal);
  RC_ASSERT(rel_gap(hot.objective, cold.objective) <= 1e-9);
  // From a random (wrong) working set: still the optimum.
  std::vector<ActiveConstraint> guess;
  std::mt19937 rng(seed);
  for (int i = 0; i < inst.problem.num_inequalities(); ++i) {
    const int k = static_cast<int>(rng() % 3);
    if (k == 1) guess.push_back({ActiveConstraint::Kind::kLower, i});
    if (k == 2) guess.push_back({ActiveConstraint::Kind::kUpper, i});
  }
  const QpResult& warm = solver.solve(guess);
  RC_ASSERT(warm.status == QpStatus::kOptimal);
  RC_ASSERT(rel_gap(warm.objective, cold.objective) <= 1e-9);
  const KktResiduals k = kkt_residuals(inst.problem, warm.x, warm.y_equality, warm.z_inequality);
  RC_ASSERT(k.max() <= 1e-9);
}

TEST(Qp, KnownSmallProblem) {
  // min 1/2 (x1^2 + x2^2) - x1 - x2 s.t. x1 + x2 <= 1: optimum x = (1/2, 1/2), value -3/4.
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Identity(2, 2);
  qp.f = Eigen::Vector2d(-1, -1);
  qp.A = Eigen::RowVector2d(1, 1);
  qp.l = Eigen::VectorXd::Constant(1, -INFINITY);
  qp.u = Eigen::VectorXd::Constant(1, 1.0);
  qp.E.resize(0, 2);
  qp.e.resize(0);
  DenseQpSolver s;
  QpResult none;
  EXPECT_EQ(none.status, QpStatus::kNotRun);
  s.setup(qp);
  const QpResult& r = s.solve();
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.BriefReport();
  EXPECT_NEAR(r.x(0), 0.5, 1e-15);
  EXPECT_NEAR(r.objective, -0.75, 1e-15);
  EXPECT_NEAR(r.z_inequality(0), 0.5, 1e-15);  // upper bound active: z > 0
  ASSERT_EQ(r.active_set.size(), 1u);
  EXPECT_EQ(r.active_set[0].kind, ActiveConstraint::Kind::kUpper);
}

TEST(Qp, InfeasibleAndNonConvexAreStatusesNotCrashes) {
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.f = Eigen::VectorXd::Zero(1);
  qp.A.resize(2, 1);
  qp.A << 1, 1;
  qp.l = Eigen::Vector2d(1, -INFINITY);
  qp.u = Eigen::Vector2d(INFINITY, 0);
  qp.E.resize(0, 1);
  qp.e.resize(0);
  DenseQpSolver s;
  s.setup(qp);
  EXPECT_EQ(s.solve().status, QpStatus::kInfeasible);
  EXPECT_EQ(solve_qp_exact(qp).status, QpStatus::kInfeasible);
  qp.H(0, 0) = -1.0;
  s.setup(qp);
  EXPECT_EQ(s.solve().status, QpStatus::kNotConvex);
}

// A row whose step length overflows: a = 1e-160, so |z|^2 = a'H^{-1}a = 1e-320 (subnormal, not
// dependent) and the primal step -s/|z|^2 = 1e140/1e-320 is inf with nothing to drop. Dropping
// "the blocking constraint" -1 overran the working set (ASan: heap-buffer-overflow in
// drop_from_factor); the answer is a status.
TEST(Qp, AStepThatOverflowsIsIllConditionedNotAnOverrun) {
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Identity(1, 1);
  qp.f = Eigen::VectorXd::Zero(1);
  qp.A = Eigen::MatrixXd::Constant(1, 1, 1e-160);
  qp.l = Eigen::VectorXd::Constant(1, 1e140);
  qp.u = Eigen::VectorXd::Constant(1, INFINITY);
  qp.E.resize(0, 1);
  qp.e.resize(0);
  DenseQpSolver s;
  s.setup(qp);
  const QpResult& r = s.solve();
  EXPECT_EQ(r.status, QpStatus::kIllConditioned) << r.BriefReport();
  EXPECT_NE(r.message.find("no finite step"), std::string::npos) << r.message;
}

TEST(Qp, BadInputIsATypedErrorNamingTheField) {
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Identity(2, 2);
  qp.f = Eigen::Vector3d(1, 2, 3);
  DenseQpSolver s;
  try {
    s.setup(qp);
    FAIL();
  } catch (const DimensionError& e) {
    EXPECT_NE(std::string(e.what()).find("f (3x1)"), std::string::npos) << e.what();
  }
  qp.f = Eigen::Vector2d(1, std::nan(""));
  EXPECT_THROW(s.setup(qp), InvalidValueError);
  qp.f = Eigen::Vector2d(1, 1);
  qp.A = Eigen::RowVector2d(1, 0);
  qp.l = Eigen::VectorXd::Constant(1, 2.0);
  qp.u = Eigen::VectorXd::Constant(1, 1.0);
  try {
    s.setup(qp);
    FAIL();
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("row 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DenseQpSolver(QpSettings{-1.0}), InvalidValueError);
}

RC_GTEST_PROP(Qp, MatchesExactOracleOnLargerProblems, (std::uint32_t seed)) {
  RandomQpOptions opt;
  opt.min_variables = 15;
  opt.max_variables = 25;
  const RandomQp inst = random_qp(seed, opt);
  RC_LOG() << "seed " << seed << ": " << inst.description;
  DenseQpSolver solver;
  solver.setup(inst.problem);
  const QpResult& r = solver.solve();
  const ExactQpSolution ex = solve_qp_exact(inst.problem);
  RC_ASSERT(r.status == ex.status);
  if (ex.status != QpStatus::kOptimal) return;
  RC_ASSERT(rel_gap(r.objective, ex.objective) <= 1e-9);
  RC_ASSERT(kkt_residuals(inst.problem, r.x, r.y_equality, r.z_inequality).max() <= 1e-9);
}

namespace {
// The box-constrained QP of the trust issue: tridiagonal H (diagonal 2 + (i mod 7)/10, off-diagonal
// `off`), f uniform in [-1, 1], -0.1 <= x <= 0.1.
QpProblem banded_box_qp(int n, double off, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    qp.H(i, i) = 2 + (i % 7) / 10.0;
    if (i + 1 < n) qp.H(i, i + 1) = qp.H(i + 1, i) = off;
  }
  qp.f.resize(n);
  for (int i = 0; i < n; ++i) qp.f(i) = U(rng);
  qp.A = Eigen::MatrixXd::Identity(n, n);
  qp.l = Eigen::VectorXd::Constant(n, -0.1);
  qp.u = Eigen::VectorXd::Constant(n, 0.1);
  qp.E.resize(0, n);
  qp.e.resize(0);
  return qp;
}

// Independent reference: projected cyclic coordinate descent (exact coordinate minimisation,
// H strictly diagonally dominant, so it converges linearly), run to a fixed point.
Eigen::VectorXd box_qp_by_coordinate_descent(const QpProblem& qp) {
  const Eigen::Index n = qp.H.rows();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double change = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double g = qp.H.row(i).dot(x) - qp.H(i, i) * x(i) + qp.f(i);
      const double xi = std::clamp(-g / qp.H(i, i), qp.l(i), qp.u(i));
      change = std::max(change, std::abs(xi - x(i)));
      x(i) = xi;
    }
    if (change < 1e-15) break;
  }
  return x;
}
}  // namespace

// Found by the trust review: OPTIMAL with a wrong objective from n ~ 260 on. The entries of J'n
// decay into the subnormal range along a banded H and the Givens rotations built from them were
// not orthogonal. Every size must now match an independent computation.
TEST(Qp, BandedBoxQpsOfEverySizeMatchCoordinateDescent) {
  for (int n : {50, 259, 300, 600}) {
    for (double off : {0.2, 0.5}) {
      const QpProblem qp = banded_box_qp(n, off, std::uint32_t(n));
      DenseQpSolver solver;
      solver.setup(qp);
      const QpResult& r = solver.solve();
      const Eigen::VectorXd ref = box_qp_by_coordinate_descent(qp);
      ASSERT_EQ(r.status, QpStatus::kOptimal) << "n " << n << " off " << off << ": " << r.BriefReport();
      EXPECT_LE(rel_gap(r.objective, qp.objective(ref)), 1e-12) << "n " << n << " off " << off;
      EXPECT_LE((r.x - ref).cwiseAbs().maxCoeff(), 1e-9) << "n " << n << " off " << off;
      const KktResiduals k = kkt_residuals(qp, r.x, r.y_equality, r.z_inequality);
      EXPECT_LE(k.max(), 1e-12) << "n " << n;
    }
  }
}

TEST(Qp, NumericallySingularHIsRefusedNotAnsweredWrong) {
  QpProblem qp;
  qp.H = Eigen::Vector2d(1.0, 1e-16).asDiagonal();
  qp.f = Eigen::Vector2d(0.0, -1.0);
  qp.A = Eigen::RowVector2d(1.0, 1.0);
  qp.l = Eigen::VectorXd::Constant(1, -INFINITY);
  qp.u = Eigen::VectorXd::Constant(1, 1.0);
  qp.E.resize(0, 2);
  qp.e.resize(0);
  DenseQpSolver solver;
  solver.setup(qp);
  const QpResult& r = solver.solve();
  // 1e-16 is within rounding of 0 for |H| = 1: semidefinite with a one-dimensional null space.
  EXPECT_EQ(r.status, QpStatus::kSingularHessian) << r.BriefReport();
  EXPECT_NE(r.message.find("null-space dimension 1 of 2"), std::string::npos) << r.message;
  // The oracle gets the true optimum (-1, 2), objective -1.5.
  const ExactQpSolution ex = solve_qp_exact(qp);
  ASSERT_EQ(ex.status, QpStatus::kOptimal);
  EXPECT_NEAR(ex.x(0), -1.0, 1e-12);
  EXPECT_NEAR(ex.x(1), 2.0, 1e-12);
  // Positive definite, but with a reciprocal condition below min_rcond: ILL_CONDITIONED.
  qp.H(1, 1) = 1e-13;
  solver.setup(qp);
  const QpResult& r2 = solver.solve();
  EXPECT_EQ(r2.status, QpStatus::kIllConditioned) << r2.BriefReport();
  EXPECT_NE(r2.message.find("min_rcond"), std::string::npos) << r2.message;
}

// A convex QP with a singular H, shaped like a multiple-shooting MPC (the quadruped benchmark
// of issue 18: states carry no cost, so H = P'P has a null space; dynamics as equalities):
// SINGULAR_HESSIAN with the null-space dimension, not NOT_CONVEX. The oracle solves it, and an
// indefinite H is still NOT_CONVEX with its negative eigenvalue.
TEST(Qp, SingularSemidefiniteHIsNamedWithItsNullSpace) {
  std::mt19937 rng(1807);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> small(-3, 3);
  const int n = 36, rank = 20, me = 10, mi = 36;
  // Integer P: H = P'P is exact in double, hence exactly semidefinite for the oracle too.
  const Eigen::MatrixXd P = Eigen::MatrixXd::NullaryExpr(rank, n, [&] { return double(small(rng)); });
  QpProblem qp;
  qp.H = P.transpose() * P;
  ASSERT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(qp.H).rank(), rank);
  qp.f = Eigen::VectorXd::NullaryExpr(n, [&] { return g(rng); });
  qp.E = Eigen::MatrixXd::NullaryExpr(me, n, [&] { return g(rng); });
  qp.e = Eigen::VectorXd::Zero(me);
  qp.A = Eigen::MatrixXd::Identity(mi, n);  // a box bounds the null space
  qp.l = Eigen::VectorXd::Constant(mi, -1.0);
  qp.u = Eigen::VectorXd::Constant(mi, 1.0);
  DenseQpSolver solver;
  solver.setup(qp);
  const QpResult& r = solver.solve();
  EXPECT_EQ(r.status, QpStatus::kSingularHessian) << r.BriefReport();
  EXPECT_NE(r.message.find("null-space dimension 16 of 36"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("solve_qp_exact"), std::string::npos) << r.message;
  EXPECT_EQ(solve_qp_exact(qp).status, QpStatus::kOptimal);
  qp.H(0, 0) -= 1e-3 * qp.H.norm();  // a negative direction
  solver.setup(qp);
  EXPECT_EQ(solver.solve().status, QpStatus::kNotConvex) << solver.solve().message;
}

// The oracle estimates its work and refuses beyond ExactQpOptions::max_work, naming the option.
TEST(QpOracle, RefusesWorkBeyondItsLimitNamingTheOption) {
  RandomQpOptions o;
  o.min_variables = o.max_variables = 40;
  o.infeasible_probability = 0.0;
  const QpProblem qp = random_qp(3, o).problem;
  const double work = exact_qp_work(qp);
  EXPECT_GT(work, 40.0);
  ExactQpOptions small;
  small.max_work = work - 1;
  try {
    solve_qp_exact(qp, small);
    ADD_FAILURE() << "no refusal";
  } catch (const ResourceLimitError& e) {
    EXPECT_NE(std::string(e.what()).find("ExactQpOptions::max_work"), std::string::npos) << e.what();
  }
  small.max_work = work;
  EXPECT_NO_THROW(solve_qp_exact(qp, small));
}

TEST(Qp, OptimalIsReportedOnlyAfterTheKktCheck) {
  // A tolerance no floating-point answer can meet turns the check on: the solver must refuse
  // to call its answer optimal rather than print it.
  QpSettings strict;
  strict.optimality_tolerance = 1e-300;
  const QpProblem qp = banded_box_qp(40, 0.5, 3);
  DenseQpSolver solver(strict);
  solver.setup(qp);
  const QpResult& r = solver.solve();
  EXPECT_EQ(r.status, QpStatus::kInaccurate) << r.BriefReport();
  EXPECT_NE(r.message.find("KKT check failed"), std::string::npos) << r.message;
  QpSettings small;
  small.max_variables = 39;
  DenseQpSolver refuses(small);
  EXPECT_THROW(refuses.setup(qp), ResourceLimitError);
}

// A warm-start constraint whose multiplier is slightly negative (-delta) must leave the working
// set: min 1/2 |x|^2 - (c - delta) x_1 s.t. x_1 <= c, warm-started with x_1 <= c active.
TEST(Qp, WarmStartDropsEveryWrongSignedMultiplierDownToTinyOnes) {
  const double c = 0.75;
  for (double delta : {1e-6, 1e-8, 1e-10, 1e-12}) {
    QpProblem qp;
    qp.H = Eigen::Matrix2d::Identity();
    qp.f = Eigen::Vector2d(-(c - delta), 0.3);
    qp.A = Eigen::RowVector2d(1.0, 0.0);
    qp.l = Eigen::VectorXd::Constant(1, -INFINITY);
    qp.u = Eigen::VectorXd::Constant(1, c);
    qp.E.resize(0, 2);
    qp.e.resize(0);
    DenseQpSolver solver;
    solver.setup(qp);
    const QpResult& r = solver.solve({{ActiveConstraint::Kind::kUpper, 0}});
    ASSERT_EQ(r.status, QpStatus::kOptimal) << r.BriefReport();
    EXPECT_EQ(r.x(0), c - delta) << "delta " << delta;  // exact: x_1 = -f_1
    EXPECT_TRUE(r.active_set.empty()) << "delta " << delta << ": the constraint stayed active";
    EXPECT_GE(r.z_inequality(0), 0.0);
  }
}

TEST(QpOracle, NonConvexUnboundedAndZeroRowsAreDiagnosed) {
  QpProblem qp;
  qp.H = Eigen::Vector2d(1.0, -1.0).asDiagonal();
  qp.f = Eigen::Vector2d::Zero();
  qp.E.resize(0, 2);
  qp.e.resize(0);
  qp.A.resize(0, 2);
  qp.l.resize(0);
  qp.u.resize(0);
  ExactQpSolution ex = solve_qp_exact(qp);
  EXPECT_EQ(ex.status, QpStatus::kNotConvex);
  EXPECT_NE(ex.message.find("not positive semidefinite"), std::string::npos) << ex.message;
  qp.H = Eigen::Vector2d(1.0, 0.0).asDiagonal();  // semidefinite, f pulls along the flat direction
  qp.f = Eigen::Vector2d(0.0, -1.0);
  ex = solve_qp_exact(qp);
  EXPECT_EQ(ex.status, QpStatus::kUnbounded) << ex.message;
  // A real walking QP row: all zero with an upper bound of -7e-18.
  qp.H = Eigen::Matrix2d::Identity();
  qp.A = Eigen::Matrix2d::Zero();
  qp.A(1, 0) = 1.0;
  qp.l = Eigen::Vector2d(-INFINITY, -1.0);
  qp.u = Eigen::Vector2d(-7e-18, 1.0);
  ex = solve_qp_exact(qp);
  EXPECT_EQ(ex.status, QpStatus::kInfeasible);
  EXPECT_NE(ex.message.find("row 0 of A is all zero"), std::string::npos) << ex.message;
  EXPECT_NE(ex.message.find("-6.9999999999999997e-18"), std::string::npos) << ex.message;
  ExactQpOptions tolerant;
  tolerant.zero_row_tolerance = 1e-10;  // the solvers' rule
  ex = solve_qp_exact(qp, tolerant);
  EXPECT_EQ(ex.status, QpStatus::kOptimal) << ex.message;
  EXPECT_EQ(ex.dropped_zero_rows, 1);
  // A zero row with one infinite side holds, exactly as well (0 * inf must not make its
  // tolerance NaN): tonight's seed 546 drew 0 in [-0.1875, inf] and the oracle said INFEASIBLE.
  for (double tol : {0.0, 1e-10}) {
    ExactQpOptions o;
    o.zero_row_tolerance = tol;
    qp.l = Eigen::Vector2d(-0.1875, -1.0);
    qp.u = Eigen::Vector2d(INFINITY, 1.0);
    ex = solve_qp_exact(qp, o);
    EXPECT_EQ(ex.status, QpStatus::kOptimal) << "tolerance " << tol << ": " << ex.message;
    qp.l = Eigen::Vector2d(-INFINITY, -1.0);
    qp.u = Eigen::Vector2d(0.25, 1.0);
    ex = solve_qp_exact(qp, o);
    EXPECT_EQ(ex.status, QpStatus::kOptimal) << "tolerance " << tol << ": " << ex.message;
    qp.l = Eigen::Vector2d(0.25, -1.0);
    qp.u = Eigen::Vector2d(INFINITY, 1.0);
    ex = solve_qp_exact(qp, o);
    EXPECT_EQ(ex.status, QpStatus::kInfeasible) << "tolerance " << tol;
  }
}

// Exact PSD test against matrices whose definiteness is known by construction: B B' with an
// integer B (PSD, singular when B has fewer columns) and B B' - e_k e_k' / (big) made indefinite
// by a rank-one term larger than the smallest eigenvalue.
RC_GTEST_PROP(QpOracle, ExactSemidefinitenessMatchesConstruction, ()) {
  const int n = *rc::gen::inRange(1, 7);
  const int k = *rc::gen::inRange(1, n + 1);
  Eigen::MatrixXd B(n, k);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) B(i, j) = *rc::gen::inRange(-4, 5);
  const Eigen::MatrixXd P = B * B.transpose();
  std::string why;
  RC_ASSERT(is_positive_semidefinite_exact(P, &why));
  // v orthogonal to range(B) exists when k < n or B is rank deficient; then P - v v' is indefinite.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(B, Eigen::ComputeFullU);
  const Eigen::Index rank = svd.rank();
  if (rank < n) {
    const Eigen::VectorXd v = svd.matrixU().col(n - 1);
    Eigen::MatrixXd M = P - 1e-3 * v * v.transpose();
    M = 0.5 * (M + M.transpose()).eval();
    RC_ASSERT(!is_positive_semidefinite_exact(M, &why));
    RC_ASSERT(why.find("not positive semidefinite") != std::string::npos);
  } else {
    Eigen::MatrixXd M = P;
    M(0, 0) -= svd.singularValues()(0) * svd.singularValues()(0) + 1.0;  // below -|P| on the diagonal
    RC_ASSERT(!is_positive_semidefinite_exact(M, &why));
  }
}

// kkt_residuals reports every violation at its true size (issue: a gate is only as good as its
// residuals): one row of each kind violated by a known amount, each alone, against the
// hand-computed relative violation; then the sign and complementarity of the multipliers.
TEST(KktResiduals, EachRowKindsViolationIsReportedAtItsTrueSize) {
  QpProblem qp;
  qp.H = Eigen::Matrix2d::Identity();
  qp.f = Eigen::Vector2d::Zero();
  qp.E.resize(1, 2);
  qp.E << 1, 1;
  qp.e.resize(1);
  qp.e << 3.0;
  qp.A.resize(3, 2);
  qp.A << 1, 0,   // lower only: x0 >= 1
      0, 1,       // upper only: x1 <= 5
      1, -1;      // two-sided: -2 <= x0 - x1 <= 4
  const double inf = std::numeric_limits<double>::infinity();
  qp.l.resize(3);
  qp.u.resize(3);
  qp.l << 1.0, -inf, -2.0;
  qp.u << inf, 5.0, 4.0;
  const Eigen::VectorXd y0 = Eigen::VectorXd::Zero(1), z0 = Eigen::VectorXd::Zero(3);
  auto primal = [&](double x0, double x1) { return kkt_residuals(qp, Eigen::Vector2d(x0, x1), y0, z0).primal; };
  EXPECT_DOUBLE_EQ(primal(1.0, 2.0), 0.0);               // feasible: on the lower bound, the equality met
  EXPECT_NEAR(primal(0.7, 2.3), 0.3, 1e-15);             // the lower row by 0.3 (|l| = 1)
  // The other rows without the equality, so that each is violated alone.
  {
    QpProblem q = qp;
    q.E.resize(0, 2);
    q.e.resize(0);
    auto p = [&](double x0, double x1) {
      return kkt_residuals(q, Eigen::Vector2d(x0, x1), Eigen::VectorXd(), z0).primal;
    };
    const double over = 5.0 + 5e-6, under = 1.0 - 1e-7;  // the violations as represented: over - 5, 1 - under
    EXPECT_DOUBLE_EQ(p(4.0, over), (over - 5.0) / 5.0);    // the upper row by 5e-6, relative to |u| = 5
    EXPECT_NEAR(p(9.0, 4.0), 1.0 / 4.0, 1e-15);           // the two-sided row's upper side by 1 (|u| = 4)
    EXPECT_NEAR(p(1.0, 3.5), 0.5 / 2.0, 1e-15);           // its lower side by 0.5 (|l| = 2)
    EXPECT_DOUBLE_EQ(p(under, 1.0), 1.0 - under);          // a tiny lower violation is not rounded away
  }
  EXPECT_NEAR(primal(1.0, 2.01), 0.01 / 3.0, 1e-15);     // the equality by 0.01 (|e| = 3)
  // Stationarity: H x + f + E'y + A'z at x = (1, 2), y = 0.5, z = 0: (1.5, 2.5), scaled by
  // max(1, |f|, |Hx|) = 2.
  {
    Eigen::VectorXd y(1);
    y << 0.5;
    EXPECT_NEAR(kkt_residuals(qp, Eigen::Vector2d(1, 2), y, z0).stationarity, 2.5 / 2.0, 1e-15);
  }
  // The multipliers: z < 0 belongs to a lower bound; on the upper-only row it is a sign error.
  {
    Eigen::VectorXd z = z0;
    z(1) = -0.25;
    EXPECT_NEAR(kkt_residuals(qp, Eigen::Vector2d(1, 2), y0, z).dual_sign, 0.25, 1e-15);
    // z > 0 belongs to an upper bound; on the lower-only row it is a sign error.
    z = z0;
    z(0) = 0.4;
    EXPECT_NEAR(kkt_residuals(qp, Eigen::Vector2d(1, 2), y0, z).dual_sign, 0.4, 1e-15);
    // A lower multiplier on the two-sided row with slack (x0 - x1 = -1, l = -2: slack 1) is a
    // complementarity error of |z| slack / (max(1, |z|) max(1, |l|)) = 0.5 * 1 / 2.
    z = z0;
    z(2) = -0.5;
    EXPECT_NEAR(kkt_residuals(qp, Eigen::Vector2d(1, 2), y0, z).complementarity, 0.25, 1e-15);
    EXPECT_DOUBLE_EQ(kkt_residuals(qp, Eigen::Vector2d(1, 2), y0, z).dual_sign, 0.0);
  }
}
