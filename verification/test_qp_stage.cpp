// StageQpSolver (the restricted MPC in stage form, dual active set) against independent answers:
//  - its condensed rows equal the RestrictedConstraintMpc's prediction-matrix rows (two
//    derivations: adjoint recursion vs T/S matrices);
//  - on the hard generator (n up to 6, several inputs, rank-deficient D, off-centre W, output,
//    input and state rows, targets, the terminal tail) and on random initial states, both
//    inside and far outside the feasible set: the status agrees with the exact CGAL oracle on
//    the condensed QP, the objective equals the oracle's to 1e-9 and the minimiser the dense
//    solver's to 1e-7;
//  - time-varying bounds (the gait's case) with an infeasible row pair planted.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <random>

#include "random_systems.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/mpc/examples.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/stage_qp.hpp"

using namespace tubempc;

namespace {

std::optional<RestrictedConstraintMpc> build_mpc(const verify::RandomMpcCase& c, bool terminal) {
  const LtiSystem sys(c.A, c.B, c.C, c.D, TimeDomain::kDiscrete, 1.0);
  try {
    const LqrSolution lqr = solve_lqr(c.A, c.B, c.Q, c.R);
    std::optional<Equilibrium> target;
    if (c.with_target) target = equilibrium_for_output(sys, c.target_output);
    RestrictedMpcOptions o;
    o.horizon = c.horizon;
    o.terminal_constraint = terminal;
    o.max_terminal_index = 60;
    return RestrictedConstraintMpc(sys, lqr, {c.y_lower, c.y_upper}, {c.u_lower, c.u_upper}, {c.x_lower, c.x_upper}, c.W,
                                   o, target);
  } catch (const Error&) {
    return std::nullopt;
  }
}

double rel_gap(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// Rows that are dependent by construction are parallel only up to rounding, and the exact
// oracle then finds a "feasible" point of size ~1/eps (|c| ~ 1e14 on unit data): the rounding
// of an infeasible problem, where a floating-point INFEASIBLE with a checked Farkas combination
// (residual ~1e-14) is the right answer. Such draws accept either status.
bool numerically_infeasible(const ExactQpSolution& exact) {
  return exact.status == QpStatus::kOptimal && exact.x.size() > 0 && exact.x.cwiseAbs().maxCoeff() > 1e8;
}

// A random stage problem: n 1..4, m 1..3, N 1..8, 1..24 rows at random stages with random
// state and input coefficients (none at stage N), Psi random SPD, bounds around the free
// response (one side infinite in a quarter of the rows): many rows active, some dropped.
struct StageCase {
  StageQpProblem problem;
  Eigen::VectorXd e0, lower, upper;
};
StageCase random_stage_case(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  StageCase c;
  const int n = pick(1, 4), m = pick(1, 3), N = pick(1, 8), rows = std::min(pick(1, 24), n + N * (n + m));
  StageQpProblem& p = c.problem;
  p.Phi = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return U(rng); });
  p.Phi *= 0.95 / std::max(1e-9, p.Phi.cwiseAbs().rowwise().sum().maxCoeff()) * (0.5 + std::abs(U(rng)));
  p.B = Eigen::MatrixXd::NullaryExpr(n, m, [&] { return U(rng); });
  const Eigen::MatrixXd G = Eigen::MatrixXd::NullaryExpr(m, m, [&] { return U(rng); });
  p.Psi = G * G.transpose() + 0.1 * Eigen::MatrixXd::Identity(m, m);
  p.horizon = N;
  p.row_state = Eigen::MatrixXd::NullaryExpr(rows, n, [&] { return U(rng); });
  p.row_input = Eigen::MatrixXd::NullaryExpr(rows, m, [&] { return U(rng); });
  // At most n rows at stage N and n + m at the others: more would be linearly dependent by
  // construction and parallel only up to rounding, where the exact oracle finds a feasible
  // point of norm ~1e16 that no floating-point solver should report (the planted duplicate-row
  // test covers exact dependence).
  std::vector<int> per_stage(size_t(N) + 1, 0);
  for (int r = 0; r < rows; ++r) {
    int s = pick(0, N);
    for (int tries = 0; per_stage[size_t(s)] >= (s == N ? n : n + m) && tries < 100; ++tries) s = pick(0, N);
    ++per_stage[size_t(s)];
    p.row_stage.push_back(s);
    if (s == N) p.row_input.row(r).setZero();
  }
  c.e0 = Eigen::VectorXd::NullaryExpr(n, [&] { return 2.0 * U(rng); });
  StageQpSolver probe(p);
  const Eigen::VectorXd free = probe.row_values(c.e0, Eigen::VectorXd::Zero(N * m));
  c.lower.resize(rows);
  c.upper.resize(rows);
  for (int r = 0; r < rows; ++r) {
    // An interval of width 0.1..1 placed so that the free response violates it about half the time.
    const double width = 0.1 + 0.9 * std::abs(U(rng)), shift = 0.8 * U(rng);
    c.lower(r) = free(r) + shift - width / 2;
    c.upper(r) = free(r) + shift + width / 2;
    const int side = pick(0, 7);
    if (side == 0) c.lower(r) = -std::numeric_limits<double>::infinity();
    if (side == 1) c.upper(r) = std::numeric_limits<double>::infinity();
  }
  return c;
}

}  // namespace

RC_GTEST_PROP(StageQp, CondensedRowsEqualThePredictionMatrices, (std::uint32_t seed)) {
  const verify::RandomMpcCase c = verify::random_mpc_case(seed);
  RC_LOG() << c;
  const bool terminal = seed % 3 == 0;
  std::optional<RestrictedConstraintMpc> mpc = build_mpc(c, terminal);
  RC_PRE(mpc.has_value());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::VectorXd x0(c.A.rows());
  for (Eigen::Index i = 0; i < x0.size(); ++i) x0(i) = U(rng);
  const QpProblem dense = mpc->qp_at(x0);
  const Eigen::VectorXd xi = x0 - mpc->target().state;
  const QpProblem staged = mpc->stage_solver().condensed(xi, mpc->stage_lower(), mpc->stage_upper());
  RC_ASSERT(staged.A.rows() == dense.A.rows());
  const double scale = std::max(1.0, dense.A.cwiseAbs().maxCoeff());
  RC_ASSERT((staged.A - dense.A).cwiseAbs().maxCoeff() <= 1e-10 * scale);
  RC_ASSERT((staged.H - dense.H).cwiseAbs().maxCoeff() <= 1e-12 * std::max(1.0, dense.H.cwiseAbs().maxCoeff()));
  for (Eigen::Index r = 0; r < dense.A.rows(); ++r) {
    if (std::isfinite(dense.u(r))) RC_ASSERT(rel_gap(staged.u(r), dense.u(r)) <= 1e-10);
    if (std::isfinite(dense.l(r))) RC_ASSERT(rel_gap(staged.l(r), dense.l(r)) <= 1e-10);
  }
}

RC_GTEST_PROP(StageQp, AgreesWithTheExactOracleAndTheDenseSolver, (std::uint32_t seed)) {
  const verify::RandomMpcCase c = verify::random_mpc_case(seed);
  RC_LOG() << c;
  const bool terminal = seed % 4 == 0;
  std::optional<RestrictedConstraintMpc> mpc = build_mpc(c, terminal);
  RC_PRE(mpc.has_value());
  std::mt19937 rng(seed ^ 0x9e3779b9u);
  // An initial state along a random direction: the largest of the scales 0.1 * 1.6^j that the
  // dense solver finds feasible with some active row (the hard case), or, in a third of the
  // draws, the first scale beyond it (infeasible, or feasible with many active rows).
  std::normal_distribution<double> G(0, 1);
  Eigen::VectorXd dir(c.A.rows());
  for (Eigen::Index i = 0; i < dir.size(); ++i) dir(i) = G(rng);
  dir.normalize();
  double chosen = 0.1;
  for (int j = 0; j < 14; ++j) {
    const double s = 0.1 * std::pow(1.6, j);
    DenseQpSolver probe;
    probe.setup(mpc->qp_at(mpc->target().state + s * dir));
    const QpResult& pr = probe.solve();
    if (pr.status != QpStatus::kOptimal) {
      if (seed % 3 == 0) chosen = s;
      break;
    }
    chosen = s;
  }
  const Eigen::VectorXd x0 = mpc->target().state + chosen * dir;
  const Eigen::VectorXd xi = x0 - mpc->target().state;
  StageQpSolver solver(StageQpProblem(mpc->stage_solver().problem()));
  const QpResult& r = solver.solve(xi, mpc->stage_lower(), mpc->stage_upper());
  const QpProblem qp = mpc->qp_at(x0);
  const ExactQpSolution exact = solve_qp_exact(qp);
  RC_LOG() << "stage " << to_string(r.status) << " (" << r.message << "), oracle " << to_string(exact.status) << " "
           << exact.message;
  RC_CLASSIFY(true, to_string(exact.status));
  RC_CLASSIFY(r.active_set.size() > 0, "active rows");
  RC_CLASSIFY(r.iterations > int(r.active_set.size()), "rows dropped");
  RC_ASSERT(exact.status == QpStatus::kOptimal || exact.status == QpStatus::kInfeasible);
  RC_ASSERT(r.status == exact.status);
  if (exact.status != QpStatus::kOptimal) return;
  RC_LOG() << "objective " << r.objective << " vs exact " << exact.objective;
  RC_ASSERT(rel_gap(r.objective, exact.objective) <= 1e-9);
  RC_ASSERT((r.x - exact.x).cwiseAbs().maxCoeff() <= 1e-7 * std::max(1.0, exact.x.cwiseAbs().maxCoeff()));
  // The KKT residuals of the returned (c, z) on the condensed QP, computed independently.
  const KktResiduals k = kkt_residuals(qp, r.x, Eigen::VectorXd(), r.z_inequality);
  RC_LOG() << "kkt " << k.max();
  RC_ASSERT(k.max() <= 1e-7);
  // Through the controller: both backends give the same c.
  RestrictedConstraintMpc& ctl = *mpc;
  const Eigen::VectorXd c_stage = ctl.solve(x0, false).c;
  RC_ASSERT(ctl.solve(x0, false).status == MpcStatus::kOptimal);
  DenseQpSolver dense;
  dense.setup(qp);
  const QpResult& d = dense.solve();
  if (d.status == QpStatus::kOptimal) RC_ASSERT((c_stage - d.x).cwiseAbs().maxCoeff() <= 1e-7 * std::max(1.0, d.x.cwiseAbs().maxCoeff()));
}

RC_GTEST_PROP(StageQp, RandomStageProblemsMatchTheOracle, (std::uint32_t seed)) {
  const StageCase c = random_stage_case(seed);
  StageQpSolver solver(c.problem);
  const QpResult& r = solver.solve(c.e0, c.lower, c.upper);
  const ExactQpSolution exact = solve_qp_exact(solver.condensed(c.e0, c.lower, c.upper));
  RC_LOG() << "seed " << seed << ": stage " << to_string(r.status) << " " << r.message << "; oracle " << to_string(exact.status);
  RC_CLASSIFY(r.iterations > int(r.active_set.size()), "rows dropped");
  if (numerically_infeasible(exact)) {
    RC_CLASSIFY(true, "exact optimum beyond 1e8");
    RC_ASSERT(r.status == QpStatus::kInfeasible || r.status == QpStatus::kOptimal);
    return;
  }
  RC_ASSERT(r.status == exact.status);
  if (exact.status == QpStatus::kOptimal) RC_ASSERT(rel_gap(r.objective, exact.objective) <= 1e-9);
}

TEST(StageQp, TheDropPathIsExercisedAndExact) {
  // 300 seeded random stage problems: every status and objective equals the oracle's, and the
  // working set drops rows in a good share of them (the Givens downdate of the Gram factor).
  int drops = 0, infeasible = 0;
  for (std::uint32_t seed = 1; seed <= 300; ++seed) {
    const StageCase c = random_stage_case(seed);
    StageQpSolver solver(c.problem);
    const QpResult& r = solver.solve(c.e0, c.lower, c.upper);
    const ExactQpSolution exact = solve_qp_exact(solver.condensed(c.e0, c.lower, c.upper));
    if (numerically_infeasible(exact)) continue;
    ASSERT_EQ(r.status, exact.status) << "seed " << seed << ": " << r.message;
    infeasible += exact.status == QpStatus::kInfeasible;
    if (exact.status != QpStatus::kOptimal) continue;
    drops += r.iterations > int(r.active_set.size());
    EXPECT_LE(rel_gap(r.objective, exact.objective), 1e-9) << "seed " << seed;
  }
  EXPECT_GE(drops, 15);
  EXPECT_GE(infeasible, 15);
}

TEST(StageQp, TimeVaryingBoundsMatchTheOracleAndAnEmptyRowIsInfeasible) {
  // The LIP's error dynamics under an LQR gain, ZMP rows at stages 1..N with moving bounds.
  const double omega = std::sqrt(9.81 / 0.8), dt = 0.1;
  const LtiSystem lip = lip_discrete_closed_form(omega, dt, Eigen::MatrixXd::Zero(3, 1));
  const LqrSolution lqr = solve_lqr(lip.A(), lip.B(), Eigen::MatrixXd::Identity(3, 3), Eigen::MatrixXd::Constant(1, 1, 0.01));
  const int N = 16;
  StageQpProblem p;
  p.Phi = lqr.Phi;
  p.B = lip.B();
  p.Psi = Eigen::MatrixXd::Constant(1, 1, 10.0);
  p.horizon = N;
  p.row_state.setZero(N, 3);
  p.row_input.setZero(N, 1);
  for (int k = 0; k < N; ++k) {
    p.row_stage.push_back(k + 1);
    p.row_state(k, 2) = 1.0;
  }
  StageQpSolver solver(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int optimal = 0, with_active = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd lo(N), hi(N), e0(3);
    for (int k = 0; k < N; ++k) {
      const double centre = 0.05 * std::sin(0.3 * k + trial), half = 0.02 + 0.03 * std::abs(std::cos(0.2 * k));
      lo(k) = centre - half;
      hi(k) = centre + half;
    }
    e0 << 0.05 * U(rng), 0.3 * U(rng), 0.05 * U(rng);
    const QpResult& r = solver.solve(e0, lo, hi);
    const QpProblem qp = solver.condensed(e0, lo, hi);
    const ExactQpSolution exact = solve_qp_exact(qp);
    ASSERT_EQ(r.status, exact.status) << trial << ": " << r.message;
    if (exact.status != QpStatus::kOptimal) continue;
    ++optimal;
    with_active += !r.active_set.empty();
    EXPECT_LE(rel_gap(r.objective, exact.objective), 1e-9) << trial;
    EXPECT_LE((r.x - exact.x).cwiseAbs().maxCoeff(), 1e-8) << trial;
  }
  EXPECT_GE(optimal, 20);
  EXPECT_GE(with_active, 10);
  // Two rows on the same quantity (x_z at stage 1) with disjoint bounds: their gradients are
  // dependent, so the solver must find the Farkas combination, not a division by ~0.
  {
    StageQpProblem q = p;
    q.row_stage.push_back(1);
    q.row_state.conservativeResize(N + 1, 3);
    q.row_input.conservativeResize(N + 1, 1);
    q.row_state.row(N) << 0, 0, 1;
    q.row_input(N, 0) = 0.0;
    StageQpSolver s1(q);
    Eigen::VectorXd lo1 = Eigen::VectorXd::Constant(N + 1, -1.0), hi1 = Eigen::VectorXd::Constant(N + 1, 1.0);
    hi1(0) = 0.0;   // x_z,1 <= 0
    lo1(N) = 0.5;   // x_z,1 >= 0.5
    const QpResult& r1 = s1.solve(Eigen::VectorXd::Zero(3), lo1, hi1);
    EXPECT_EQ(r1.status, QpStatus::kInfeasible) << r1.message;
    EXPECT_EQ(solve_qp_exact(s1.condensed(Eigen::VectorXd::Zero(3), lo1, hi1)).status, QpStatus::kInfeasible);
    lo1(N) = -0.5;  // now compatible: x_z,1 in [-0.5, 0]
    EXPECT_EQ(s1.solve(Eigen::VectorXd::Zero(3), lo1, hi1).status, QpStatus::kOptimal);
  }
  // A row that does not depend on c: a stage-0 row with no input coefficient, violated.
  StageQpProblem q = p;
  q.row_stage.push_back(0);
  q.row_state.conservativeResize(N + 1, 3);
  q.row_input.conservativeResize(N + 1, 1);
  q.row_state.row(N) << 0, 0, 1;
  q.row_input(N, 0) = 0.0;
  StageQpSolver s2(q);
  Eigen::VectorXd lo2 = Eigen::VectorXd::Constant(N + 1, -1.0), hi2 = Eigen::VectorXd::Constant(N + 1, 1.0);
  Eigen::VectorXd e2(3);
  e2 << 0, 0, 2.0;  // x_z,0 = 2 outside [-1, 1]
  const QpResult& r2 = s2.solve(e2, lo2, hi2);
  EXPECT_EQ(r2.status, QpStatus::kInfeasible) << r2.message;
  EXPECT_NE(r2.message.find("row 16"), std::string::npos) << r2.message;
}

TEST(StageQp, Section23BackendsAgreeAlongAClosedLoop) {
  RestrictedConstraintMpc stage = examples::section23_mpc(30);
  RestrictedMpcOptions o = stage.options();
  o.backend = MpcBackend::kCondensedDense;
  RestrictedConstraintMpc dense(stage.system(), stage.lqr(), {Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 2.0)},
                                {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)}, Bounds{},
                                Box::symmetric(2, 0.2), o);
  Eigen::VectorXd x(2);
  x << 1.0, -0.5;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.2, 0.2);
  int active = 0;
  for (int k = 0; k < 60; ++k) {
    const MpcSolution a = stage.solve(x);
    const MpcSolution b = dense.solve(x);
    ASSERT_EQ(a.status, b.status) << k;
    if (a.status != MpcStatus::kOptimal) break;
    EXPECT_FALSE(a.dense_fallback);
    active += !a.qp.active_set.empty();
    EXPECT_LE((a.c - b.c).cwiseAbs().maxCoeff(), 1e-8) << k;
    EXPECT_LE(rel_gap(a.qp.objective, b.qp.objective), 1e-9) << k;
    Eigen::VectorXd w(2);
    w << U(rng), U(rng);
    x = stage.system().A() * x + stage.system().B() * a.input + w;
  }
  EXPECT_GE(active, 3);
  // Section 2.3 sits on a vertex (y >= 0.05 excludes the origin: every c is fixed by a row), so
  // the vertex warm start answers most steps; each answer above was checked against the dense
  // solver, and here also against the exact oracle.
  EXPECT_GE(stage.stage_solver().vertex_warm_starts(), 20);
}

TEST(StageQp, VertexWarmStartAgreesWithTheOracle) {
  RestrictedConstraintMpc mpc = examples::section23_mpc(12);
  Eigen::VectorXd x(2);
  x << 1.0, -0.5;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-0.2, 0.2);
  int compared = 0;
  for (int k = 0; k < 40; ++k) {
    const MpcSolution s = mpc.solve(x);
    ASSERT_EQ(s.status, MpcStatus::kOptimal) << k;
    const ExactQpSolution exact = solve_qp_exact(mpc.qp_at(x));
    ASSERT_EQ(exact.status, QpStatus::kOptimal);
    EXPECT_LE(rel_gap(s.qp.objective, exact.objective), 1e-9) << k;
    EXPECT_LE((s.c - exact.x).cwiseAbs().maxCoeff(), 1e-8) << k;
    ++compared;
    Eigen::VectorXd w(2);
    w << U(rng), U(rng);
    x = mpc.system().A() * x + mpc.system().B() * s.input + w;
  }
  EXPECT_GE(mpc.stage_solver().vertex_warm_starts(), 20);
  EXPECT_EQ(compared, 40);
}

TEST(StageQp, BadProblemsAreRefusedNamingTheField) {
  StageQpProblem p;
  p.Phi = Eigen::MatrixXd::Identity(2, 2) * 0.5;
  p.B = Eigen::MatrixXd::Ones(2, 1);
  p.Psi = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.horizon = 3;
  p.row_stage = {3};
  p.row_state = Eigen::MatrixXd::Ones(1, 2);
  p.row_input = Eigen::MatrixXd::Ones(1, 1);
  try {
    StageQpSolver s(p);
    FAIL() << "an input coefficient at stage N was accepted";
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("row 0 at stage N = 3"), std::string::npos) << e.what();
  }
  p.row_input.setZero();
  p.row_stage = {4};
  EXPECT_THROW(StageQpSolver s(p), InvalidValueError);
  p.row_stage = {1};
  p.Psi(0, 0) = -1.0;
  EXPECT_THROW(StageQpSolver s(p), InvalidValueError);
  p.Psi(0, 0) = 1.0;
  StageQpSolver s(p);
  Eigen::VectorXd lo(1), hi(1);
  lo << 1.0;
  hi << 0.0;
  EXPECT_THROW(s.solve(Eigen::VectorXd::Zero(2), lo, hi), InvalidValueError);
  EXPECT_THROW(s.solve(Eigen::VectorXd::Zero(3), hi, hi), DimensionError);
}
