// qp: the Goldfarb-Idnani solver against the exact CGAL oracle on seeded random QPs with
// degenerate rows and planted infeasibilities; KKT residuals; warm starts; bad input.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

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
