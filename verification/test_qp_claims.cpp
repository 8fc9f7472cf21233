// The solvers' two promises, each tested where it can break (issue 18 item 5):
//   INFEASIBLE only with a checked certificate: feasible problems whose rows are nearly
//   dependent and overlap by 1e-13 are never INFEASIBLE; infeasible combinations of three or
//   more rows with mixed signs (no two of them infeasible together) are certified;
//   OPTIMAL only after the KKT check: a tolerance no floating-point answer meets gives
//   INACCURATE, for the dense, the stage and the structured (tridiagonal) solver.
// The exact oracle (CGAL over rationals) decides what the truth is.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/stage_qp.hpp"
#include "tubempc/qp/tridiagonal_qp.hpp"

namespace tubempc {
namespace {

std::string g(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Two variables c = (c0, c1) as the stage problem of an integrator with e0 = 0 (Phi = 1, B = 1,
// N = 2): a row at stage 1 with state coefficient a and input coefficient b reads a c0 + b c1,
// so any row of the plane is a stage row and the same problem goes to every solver.
StageQpProblem plane_as_stages(const std::vector<Eigen::Vector2d>& rows) {
  StageQpProblem p;
  p.Phi = Eigen::MatrixXd::Identity(1, 1);
  p.B = Eigen::MatrixXd::Identity(1, 1);
  p.Psi = Eigen::MatrixXd::Constant(1, 1, 0.5);  // 2 Psi = I: the objective 1/2 |c|^2
  p.horizon = 2;
  const Eigen::Index m = Eigen::Index(rows.size());
  p.row_stage.assign(rows.size(), 1);
  p.row_state.resize(m, 1);
  p.row_input.resize(m, 1);
  for (Eigen::Index r = 0; r < m; ++r) {
    p.row_state(r, 0) = rows[size_t(r)](0);
    p.row_input(r, 0) = rows[size_t(r)](1);
  }
  return p;
}

// The sliver  c1 >= 1,  c1 - delta c0 <= 1 - delta D + overlap: nearly parallel rows facing
// each other, feasible only for c0 >= D - overlap / delta. The unconstrained optimum c = 0
// violates the first row; once it is active, the second is violated by delta D - overlap
// (well above the tolerances) and its normal differs from the first's by delta only: the
// dependency test fires and the Farkas branch decides. The oracle confirms feasibility.
struct Sliver {
  double delta, D, overlap;
};
std::vector<Eigen::Vector2d> sliver_rows(const Sliver& s) { return {{0.0, 1.0}, {-s.delta, 1.0}}; }
Eigen::Vector2d sliver_lower(const Sliver&) { return {1.0, -INFINITY}; }
Eigen::Vector2d sliver_upper(const Sliver& s) { return {INFINITY, 1.0 - s.delta * s.D + s.overlap}; }

std::vector<Sliver> feasible_slivers() {
  std::vector<Sliver> out;
  for (double delta : {1e-13, 1e-12, 1e-11, 1e-10, 1e-9})
    for (double D : {1e2, 1e3, 1e4, 1e5})
      for (double overlap : {1e-13, 1e-11})
        if (delta * D >= 1e-8 && D > overlap / delta) out.push_back({delta, D, overlap});
  return out;
}

void expect_not_infeasible(const QpResult& r, const ExactQpSolution& truth, const std::string& what) {
  ASSERT_EQ(truth.status, QpStatus::kOptimal) << what << ": the case is meant to be feasible";
  EXPECT_NE(r.status, QpStatus::kInfeasible) << what << ": " << r.BriefReport() << " " << r.message;
  if (r.status == QpStatus::kOptimal) {
    EXPECT_LE(std::abs(r.objective - truth.objective), 1e-9 * std::max(1.0, std::abs(truth.objective))) << what;
  }
}

TEST(SolverClaims, NearDependentFeasibleRowsAreNeverInfeasibleForTheDenseAndStageSolvers) {
  // Solvers that accept every combination (radius 0): they must call most slivers infeasible,
  // which shows that the cases reach the branch under test.
  QpSettings credulous_dense;
  credulous_dense.infeasibility_radius = 1e-300;
  StageQpOptions credulous_stage;
  credulous_stage.infeasibility_radius = 1e-300;
  int reach_dense = 0, reach_stage = 0, cases = 0, optimal_dense = 0, optimal_stage = 0;
  for (const Sliver& s : feasible_slivers()) {
    const std::string what = "delta " + g(s.delta) + " D " + g(s.D) + " overlap " + g(s.overlap);
    StageQpSolver stage(plane_as_stages(sliver_rows(s)));
    const Eigen::VectorXd e0 = Eigen::VectorXd::Zero(1);
    const Eigen::VectorXd lo = sliver_lower(s), hi = sliver_upper(s);
    const QpProblem dense_qp = stage.condensed(e0, lo, hi);
    const ExactQpSolution truth = solve_qp_exact(dense_qp);
    const QpResult& rs = stage.solve(e0, lo, hi);
    expect_not_infeasible(rs, truth, "stage, " + what);
    optimal_stage += rs.status == QpStatus::kOptimal;
    DenseQpSolver dense;
    dense.setup(dense_qp);
    const QpResult& rd = dense.solve();
    expect_not_infeasible(rd, truth, "dense, " + what);
    optimal_dense += rd.status == QpStatus::kOptimal;
    StageQpSolver stage_c(plane_as_stages(sliver_rows(s)), credulous_stage);
    reach_stage += stage_c.solve(e0, lo, hi).status == QpStatus::kInfeasible;
    DenseQpSolver dense_c(credulous_dense);
    dense_c.setup(dense_qp);
    reach_dense += dense_c.solve().status == QpStatus::kInfeasible;
    ++cases;
  }
  EXPECT_EQ(cases, 28);
  EXPECT_GE(reach_stage, 20);
  EXPECT_GE(reach_dense, 5);  // its dependency test is tighter: |z| <= 1e-12 |m|
  // The rest are INACCURATE (the KKT check fails at normals that differ by 1e-13 .. 1e-12 and
  // a feasible point 1e4 .. 1e5 away), never INFEASIBLE. Counted so that a change is seen.
  std::printf("slivers: %d cases, optimal dense %d, stage %d; reach the branch dense %d, stage %d\n", cases,
              optimal_dense, optimal_stage, reach_dense, reach_stage);
  EXPECT_GE(optimal_dense, 20);
  EXPECT_GE(optimal_stage, 20);
}

// The slivers turned infeasible: c1 >= 1 and c1 - delta c0 <= 1 - gap. With delta = 0 no
// point is feasible; with delta > 0 the feasible points have c0 >= gap / delta, and where that
// is beyond the certificate's radius (QpSettings / StageQpOptions::infeasibility_radius) the
// answer is INFEASIBLE with that radius stated, which the oracle's minimiser confirms.
TEST(SolverClaims, NearDependentInfeasibleRowsAreCertifiedWithTheirRadius) {
  for (double delta : {0.0, 1e-16, 1e-15})
    for (double gap : {1e-6, 1e-3, 1.0}) {
      const Sliver s{delta, 0.0, -gap};  // c0 >= gap / delta
      const std::string what = "delta " + g(delta) + " gap " + g(gap);
      StageQpSolver stage(plane_as_stages(sliver_rows(s)));
      const Eigen::VectorXd e0 = Eigen::VectorXd::Zero(1);
      const Eigen::VectorXd lo = sliver_lower(s), hi = sliver_upper(s);
      const QpProblem dense_qp = stage.condensed(e0, lo, hi);
      const ExactQpSolution truth = solve_qp_exact(dense_qp);
      if (delta == 0.0) {
        ASSERT_EQ(truth.status, QpStatus::kInfeasible) << what;
      } else {
        ASSERT_EQ(truth.status, QpStatus::kOptimal) << what;
        ASSERT_GE(truth.x(0), 0.99 * gap / delta) << what;
      }
      const QpResult& rs = stage.solve(e0, lo, hi);
      EXPECT_EQ(rs.status, QpStatus::kInfeasible) << "stage, " << what << ": " << rs.message;
      DenseQpSolver dense;
      dense.setup(dense_qp);
      const QpResult& rd = dense.solve();
      EXPECT_EQ(rd.status, QpStatus::kInfeasible) << "dense, " << what << ": " << rd.message;
    }
}

// k >= 3 rows, no k - 1 of them infeasible: c_i >= 1 (i < k - 1) in random rotated and scaled
// coordinates, and sum_i c_i <= k - 1 - gap. A Farkas combination needs all k rows.
TEST(SolverClaims, InfeasibleMixedSignCombinationsOfThreeOrMoreRowsAreCertified) {
  std::mt19937 rng(18005);
  std::uniform_real_distribution<double> scale(0.1, 10.0);
  int cases = 0;
  for (int dim = 2; dim <= 6; ++dim) {
    for (double gap : {1e-6, 1e-3, 0.5}) {
      for (int rep = 0; rep < 4; ++rep) {
        const int k = dim + 1;  // dim lower rows on the coordinates, one upper row on their sum
        Eigen::MatrixXd Q = Eigen::MatrixXd::Random(dim, dim);
        Q = Eigen::HouseholderQR<Eigen::MatrixXd>(Q).householderQ();
        // Rows in the coordinates y = Q x: y_i >= 1 is (Q row i) x >= 1.
        QpProblem qp;
        qp.H = Eigen::MatrixXd::Identity(dim, dim);
        qp.f = Eigen::VectorXd::Random(dim);
        qp.E.resize(0, dim);
        qp.e.resize(0);
        qp.A.resize(k, dim);
        qp.l.resize(k);
        qp.u.resize(k);
        for (int i = 0; i < dim; ++i) {
          const double si = scale(rng);
          qp.A.row(i) = si * Q.row(i);
          // Mixed signs: half the coordinate rows are stated as upper bounds of the negated row.
          if (i % 2 == 0) {
            qp.l(i) = si;
            qp.u(i) = INFINITY;
          } else {
            qp.A.row(i) *= -1.0;
            qp.l(i) = -INFINITY;
            qp.u(i) = -si;
          }
        }
        const double sk = scale(rng);
        qp.A.row(dim) = sk * Q.colwise().sum();
        qp.l(dim) = -INFINITY;
        qp.u(dim) = sk * (dim - gap);
        const std::string what = "dim " + std::to_string(dim) + " gap " + std::to_string(gap) + " rep " + std::to_string(rep);
        const ExactQpSolution truth = solve_qp_exact(qp);
        ASSERT_EQ(truth.status, QpStatus::kInfeasible) << what;
        // No k - 1 rows are infeasible: dropping any one row leaves a feasible problem.
        for (int drop = 0; drop < k; ++drop) {
          QpProblem sub = qp;
          sub.l(drop) = -INFINITY;
          sub.u(drop) = INFINITY;
          ASSERT_EQ(solve_qp_exact(sub).status, QpStatus::kOptimal) << what << " without row " << drop;
        }
        DenseQpSolver dense;
        dense.setup(qp);
        const QpResult& r = dense.solve();
        EXPECT_EQ(r.status, QpStatus::kInfeasible) << "dense, " << what << ": " << r.message;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 60);
}

// The stage form of the same claim: c_0 >= 1 (stage 0), ..., c_{k-2} >= 1 (stage k - 2) and
// e_{k-1} = sum c_i <= k - 1 - gap (stage k - 1) for the integrator e+ = e + b c.
TEST(SolverClaims, StageSolverCertifiesACombinationAcrossStages) {
  for (int k = 3; k <= 8; ++k) {
    for (double gap : {1e-6, 1e-2, 0.5}) {
      StageQpProblem p;
      p.Phi = Eigen::MatrixXd::Identity(1, 1);
      p.B = Eigen::MatrixXd::Constant(1, 1, 0.7);
      p.Psi = Eigen::MatrixXd::Constant(1, 1, 1.3);
      p.horizon = k;
      p.row_state = Eigen::MatrixXd::Zero(k, 1);
      p.row_input = Eigen::MatrixXd::Zero(k, 1);
      Eigen::VectorXd lo(k), hi(k);
      for (int i = 0; i + 1 < k; ++i) {
        p.row_stage.push_back(i);
        const double s = (i % 2 == 0) ? 1.0 : -1.0;  // mixed: upper bounds of the negated row too
        p.row_input(i, 0) = s;
        lo(i) = s > 0 ? 1.0 : -INFINITY;
        hi(i) = s > 0 ? INFINITY : -1.0;
      }
      p.row_stage.push_back(k - 1);
      p.row_state(k - 1, 0) = 1.0;
      lo(k - 1) = -INFINITY;
      hi(k - 1) = 0.7 * (k - 1 - gap);
      StageQpSolver stage(p);
      const Eigen::VectorXd e0 = Eigen::VectorXd::Zero(1);
      ASSERT_EQ(solve_qp_exact(stage.condensed(e0, lo, hi)).status, QpStatus::kInfeasible);
      const QpResult& r = stage.solve(e0, lo, hi);
      EXPECT_EQ(r.status, QpStatus::kInfeasible) << "k " << k << " gap " << gap << ": " << r.message;
      EXPECT_NE(r.message.find("checked"), std::string::npos) << r.message;
    }
  }
}

// The structured solver's certificate is the range of a'z over the box: b just inside the range
// (by 1e-13 of the terms) is feasible, b outside by 1e-6 is infeasible. Mixed signs of a.
TEST(SolverClaims, StructuredSolverRangeCertificateAtItsEdge) {
  int optimal = 0;
  for (int n : {3, 7, 20}) {
    TridiagonalQp qp;
    qp.diagonal = Eigen::VectorXd::Constant(n, 2.0);
    qp.off_diagonal = Eigen::VectorXd::Constant(n - 1, -0.5);
    qp.f = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
    qp.lower = Eigen::VectorXd::Constant(n, -0.125);  // binary fractions: the range is exact
    qp.upper = Eigen::VectorXd::Constant(n, 0.375);
    qp.has_equality = true;
    qp.equality_row.resize(n);
    double hi = 0.0;
    for (int i = 0; i < n; ++i) {
      qp.equality_row(i) = (i % 3 == 1) ? -1.0 : 1.0;
      hi += std::max(qp.equality_row(i) * qp.lower(i), qp.equality_row(i) * qp.upper(i));
    }
    TridiagonalQpSolver solver;
    for (double past : {-1e-13, 0.0}) {
      qp.equality_rhs = hi + past;
      const ExactQpSolution truth = solve_qp_exact(qp.to_dense());
      ASSERT_EQ(truth.status, QpStatus::kOptimal) << "n " << n << " past " << past;
      const TridiagonalQpResult& r = solver.solve(qp);
      EXPECT_NE(r.status, QpStatus::kInfeasible) << "n " << n << " past " << past;
      // At the range's edge the only feasible points are (nearly) a vertex of the box; the
      // primal-dual active-set iteration may not settle there (MAX_ITERATIONS at n = 3: the
      // caller falls back to the dense solver). When it answers OPTIMAL, the answer is right.
      optimal += r.status == QpStatus::kOptimal;
      if (r.status == QpStatus::kOptimal) {
        EXPECT_NEAR(r.objective, truth.objective, 1e-9) << "n " << n << " past " << past;
      }
    }
    for (double past : {1e-6, 1e-3}) {
      qp.equality_rhs = hi + past;
      ASSERT_EQ(solve_qp_exact(qp.to_dense()).status, QpStatus::kInfeasible);
      EXPECT_EQ(solver.solve(qp).status, QpStatus::kInfeasible) << "n " << n << " past " << past;
    }
  }
  EXPECT_GE(optimal, 4);
}

// OPTIMAL only after the KKT check, in each solver: a tolerance no floating-point answer can meet
// turns the check on (the residuals of these problems are rounding, never exactly 0); with
// the default tolerance the same problem is OPTIMAL and equals the oracle.
StageQpProblem double_integrator_stages(int N) {
  StageQpProblem p;
  p.Phi.resize(2, 2);
  p.Phi << 1.0, 0.1, 0.0, 1.0;
  p.B.resize(2, 1);
  p.B << 0.005, 0.1;
  p.Psi = Eigen::MatrixXd::Constant(1, 1, 0.7);
  p.horizon = N;
  const int rows = 2 * N + 1;
  p.row_state = Eigen::MatrixXd::Zero(rows, 2);
  p.row_input = Eigen::MatrixXd::Zero(rows, 1);
  for (int k = 0; k < N; ++k) {  // rows 0..N-1: |c_k| <= 0.6 at stage k
    p.row_stage.push_back(k);
    p.row_input(k, 0) = 1.0;
  }
  for (int k = 0; k < N; ++k) {  // rows N..2N-1: position e_{k+1}(0) <= 0.1 (the start runs beyond it)
    p.row_stage.push_back(k + 1);
    p.row_state(N + k, 0) = 1.0;
  }
  p.row_stage.push_back(N);  // terminal velocity e_N(1) in [-0.05, 0.05]
  p.row_state(2 * N, 1) = 1.0;
  return p;
}

TEST(SolverClaims, OptimalIsReportedOnlyAfterTheKktCheckInEverySolver) {
  const int N = 30;
  const StageQpProblem p = double_integrator_stages(N);
  Eigen::VectorXd lo(2 * N + 1), hi(2 * N + 1);
  for (int k = 0; k < N; ++k) {
    lo(k) = -0.6;
    hi(k) = 0.6;
    lo(N + k) = -INFINITY;
    hi(N + k) = 0.1;
  }
  lo(2 * N) = -0.05;
  hi(2 * N) = 0.05;
  const Eigen::VectorXd e0 = Eigen::Vector2d(0.05, 0.2);
  StageQpSolver stage(p);
  const QpResult rs = stage.solve(e0, lo, hi);
  const QpProblem dense_qp = stage.condensed(e0, lo, hi);
  const ExactQpSolution truth = solve_qp_exact(dense_qp);
  ASSERT_EQ(truth.status, QpStatus::kOptimal);
  ASSERT_EQ(rs.status, QpStatus::kOptimal) << rs.message;
  EXPECT_NEAR(rs.objective, truth.objective, 1e-9 * std::max(1.0, truth.objective));
  EXPECT_GE(rs.active_set.size(), 2u);  // the check has multipliers to look at
  StageQpOptions strict_stage;
  strict_stage.dual_tolerance = 1e-300;
  strict_stage.vertex_warm_start = false;
  StageQpSolver strict(p, strict_stage);
  const QpResult& rss = strict.solve(e0, lo, hi);
  EXPECT_EQ(rss.status, QpStatus::kInaccurate) << rss.BriefReport();
  EXPECT_NE(rss.message.find("KKT check failed"), std::string::npos) << rss.message;

  QpSettings strict_dense;
  strict_dense.optimality_tolerance = 1e-300;
  DenseQpSolver dense(strict_dense);
  dense.setup(dense_qp);
  EXPECT_EQ(dense.solve().status, QpStatus::kInaccurate);
  DenseQpSolver dense_default;
  dense_default.setup(dense_qp);
  EXPECT_EQ(dense_default.solve().status, QpStatus::kOptimal);

  // The structured solver on a box-constrained tridiagonal QP with an equality.
  TridiagonalQp tq;
  const int n = 40;
  tq.diagonal = Eigen::VectorXd::LinSpaced(n, 2.0, 3.0);
  tq.off_diagonal = Eigen::VectorXd::Constant(n - 1, -0.7);
  tq.f = Eigen::VectorXd::LinSpaced(n, -2.0, 1.5);
  tq.lower = Eigen::VectorXd::Constant(n, -0.3);
  tq.upper = Eigen::VectorXd::Constant(n, 0.45);
  tq.has_equality = true;
  tq.equality_row = Eigen::VectorXd::LinSpaced(n, 0.5, 1.5);
  tq.equality_rhs = 2.0;
  const ExactQpSolution ttruth = solve_qp_exact(tq.to_dense());
  ASSERT_EQ(ttruth.status, QpStatus::kOptimal);
  TridiagonalQpSolver structured;
  const TridiagonalQpResult rt = structured.solve(tq);
  ASSERT_EQ(rt.status, QpStatus::kOptimal) << rt.BriefReport();
  EXPECT_NEAR(rt.objective, ttruth.objective, 1e-10);
  int bounded = 0;
  for (signed char b : rt.bound_state) bounded += b != 0;
  EXPECT_GE(bounded, 3);
  TridiagonalQpSolver::Settings strict_settings;
  strict_settings.optimality_tolerance = 1e-300;
  TridiagonalQpSolver strict_structured(strict_settings);
  const TridiagonalQpResult& rts = strict_structured.solve(tq);
  EXPECT_EQ(rts.status, QpStatus::kInaccurate) << rts.BriefReport();
  EXPECT_NE(rts.message.find("KKT check failed"), std::string::npos) << rts.message;
}

// The pivot table is an exact cache (issue 18 item 5): many calls on one H reuse it (each call
// extends the runs it meets), and a solver with the table must give bit-identical answers and
// iterations to one without, also for n above the default table limit of 512 (with the limit
// raised) and when H changes in its last entry only, between calls that share the table.
TEST(StructuredSolver, PivotTableReusedAcrossManyCallsIsExactAlsoAboveN512) {
  std::mt19937 rng(18512);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n : {40, 600}) {
    TridiagonalQp qp;
    qp.diagonal = Eigen::VectorXd::LinSpaced(n, 2.0, 2.5);
    qp.off_diagonal = Eigen::VectorXd::Constant(n - 1, -0.9);
    qp.has_equality = true;
    qp.equality_row = Eigen::VectorXd::Constant(n, 1.0);
    TridiagonalQpSolver::Settings with_table, without_table;
    with_table.max_pivot_table_size = 1000;
    without_table.max_pivot_table_size = 0;
    TridiagonalQpSolver cached(with_table), plain(without_table);
    int optimal = 0, distinct_sets = 0;
    std::vector<signed char> last;
    for (int call = 0; call < 120; ++call) {
      // Every 10th call the last off-diagonal entry changes (and changes back at the next call).
      qp.off_diagonal(n - 2) = (call % 10 == 5) ? -0.5 : -0.9;
      qp.f = Eigen::VectorXd::NullaryExpr(n, [&] { return 2.0 * u(rng); });
      qp.lower = Eigen::VectorXd::NullaryExpr(n, [&] { return -0.2 - 0.3 * std::abs(u(rng)); });
      qp.upper = Eigen::VectorXd::NullaryExpr(n, [&] { return 0.2 + 0.3 * std::abs(u(rng)); });
      qp.equality_rhs = 0.05 * n * u(rng);
      const TridiagonalQpResult a = cached.solve(qp);
      const TridiagonalQpResult& b = plain.solve(qp);
      ASSERT_EQ(a.status, b.status) << "n " << n << " call " << call;
      ASSERT_EQ(a.iterations, b.iterations) << "n " << n << " call " << call;
      ASSERT_EQ((a.z - b.z).cwiseAbs().maxCoeff(), 0.0) << "n " << n << " call " << call;
      optimal += a.status == QpStatus::kOptimal;
      distinct_sets += a.bound_state != last;
      last = a.bound_state;
    }
    EXPECT_GE(optimal, 110) << "n " << n;
    EXPECT_GE(distinct_sets, 100) << "n " << n;  // the calls meet different blocks
  }
}

}  // namespace
}  // namespace tubempc
