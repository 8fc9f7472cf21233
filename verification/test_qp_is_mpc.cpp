// The IS-MPC QPs of DESIGN §4 along a straight walk: the dense solver against the exact oracle,
// the structured ZMP-position solver against the dense one, and the closed loop's ZMP bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tubempc/common/errors.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/gait/footstep_plan.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/mpc/is_mpc.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"

using namespace tubempc;

namespace {
struct Case {
  double delta;
  int horizon;
  double beta;
  IsMpcTail tail;
};

IsMpcQp make_qp(const Case& c) {
  const FootstepPlan plan = straight_walk();
  const Eigen::Index K = static_cast<Eigen::Index>(std::ceil(plan.duration() / c.delta)) + 1;
  IsMpcOptions o;
  o.omega = lip_omega(9.81, 0.8);
  o.delta = c.delta;
  o.horizon = c.horizon;
  o.input_weight = 10.0;
  o.zmp_tracking_weight = c.beta;
  o.tail = c.tail;
  return IsMpcQp(o, sample_zmp_bounds(plan, c.delta, K));
}

double rel(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

class IsMpcQpSequence : public ::testing::TestWithParam<Case> {};
}  // namespace

TEST_P(IsMpcQpSequence, DenseMatchesOracleAndStructuredMatchesDense) {
  const Case c = GetParam();
  const IsMpcQp qp = make_qp(c);
  const Eigen::Index K = qp.schedule().size() - 1;
  const IsMpcWalk walk = simulate_is_mpc_nominal(qp, Eigen::Vector3d::Zero(), K);
  DenseQpSolver dense;
  dense.setup(qp.dense_template());
  TridiagonalQpSolver structured;
  int oracle_checks = 0;
  const Eigen::Index oracle_stride = c.horizon <= 30 ? 7 : 0;
  for (Eigen::Index k = 0; k < K; ++k) {
    const Eigen::Vector3d& x = walk.states[size_t(k)];
    ASSERT_EQ(walk.steps[size_t(k)].status, QpStatus::kOptimal) << "step " << k;
    const QpProblem d = qp.dense(x, k);
    dense.update_vectors(d.f, d.e, d.l, d.u);
    const QpResult& rd = dense.solve();
    ASSERT_EQ(rd.status, QpStatus::kOptimal) << "step " << k << ": " << rd.BriefReport();
    const KktResiduals kkt = kkt_residuals(d, rd.x, rd.y_equality, rd.z_inequality);
    EXPECT_LE(kkt.max(), 1e-9) << "step " << k;
    const TridiagonalQpResult& rs = structured.solve(qp.zmp_form(x, k));
    ASSERT_EQ(rs.status, QpStatus::kOptimal) << "step " << k << ": " << rs.BriefReport();
    const double Jd = qp.cost(rd.x, x, k);
    const double Js = qp.cost(qp.inputs_from_zmp(rs.z, x(2)), x, k);
    EXPECT_LE(rel(Js, Jd), 1e-9) << "step " << k << ": structured " << Js << " dense " << Jd;
    const KktResiduals skkt = kkt_residuals(qp.zmp_form(x, k).to_dense(), rs.z,
                                            Eigen::VectorXd::Constant(1, rs.equality_multiplier), rs.bound_multipliers);
    EXPECT_LE(skkt.max(), 1e-9) << "step " << k;
    if (oracle_stride > 0 && k % oracle_stride == 0) {
      const ExactQpSolution ex = solve_qp_exact(d);
      ASSERT_EQ(ex.status, QpStatus::kOptimal);
      EXPECT_LE(rel(rd.objective, ex.objective), 1e-9) << "step " << k << " exact " << ex.objective_exact;
      ++oracle_checks;
    }
    // The applied ZMP stays inside the support polygon of the next sample.
    const double z1 = walk.states[size_t(k + 1)](2);
    EXPECT_GE(z1, qp.schedule().lower(k + 1) - 1e-9);
    EXPECT_LE(z1, qp.schedule().upper(k + 1) + 1e-9);
  }
  if (oracle_stride > 0) {
    EXPECT_GT(oracle_checks, 10);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Walk, IsMpcQpSequence,
    ::testing::Values(Case{0.05, 20, 0.0, IsMpcTail::kAnticipative}, Case{0.05, 20, 100.0, IsMpcTail::kAnticipative},
                      Case{0.05, 20, 100.0, IsMpcTail::kTruncated}, Case{0.05, 20, 0.0, IsMpcTail::kPeriodic},
                      Case{0.01, 100, 100.0, IsMpcTail::kAnticipative}, Case{0.01, 100, 0.0, IsMpcTail::kAnticipative}));

TEST(IsMpcQp, BadOptionsNameTheField) {
  IsMpcOptions o;
  o.omega = 3.5;
  o.delta = 0.05;
  o.horizon = 0;
  try {
    IsMpcQp(o, sample_zmp_bounds(straight_walk(), 0.05, 10));
    FAIL();
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("horizon = 0"), std::string::npos) << e.what();
  }
  StraightWalkOptions w;
  w.single_support = -0.4;
  EXPECT_THROW(straight_walk(w), InvalidValueError);
}

TEST(Gait, StraightWalkScheduleHasTheRightShape) {
  const FootstepPlan plan = straight_walk();
  EXPECT_NEAR(plan.duration(), 0.5 + 20 * 0.5 + 1.0, 1e-12);
  const ZmpSchedule s = sample_zmp_bounds(plan, 0.01, 1151);
  EXPECT_NEAR(s.reference(0), 0.0, 1e-15);
  EXPECT_NEAR(s.reference(1150), 4.0, 1e-12);  // 20 steps of 0.2 m
  EXPECT_NEAR(s.upper(60) - s.lower(60), 0.1, 1e-15);
  // Single support on foot 0 during [0.5, 0.9), double support to 0.2 m during [0.9, 1.0).
  EXPECT_NEAR(s.reference(70), 0.0, 1e-15);
  EXPECT_NEAR(s.reference(95), 0.1, 1e-9);
  EXPECT_NEAR(s.reference(110), 0.2, 1e-12);
}

// The right side of the stability equality for each tail against an explicit long sum: any u
// meeting the equality, extended past the horizon as the tail says (zeros; the horizon
// repeated; the reference ZMP's velocities), satisfies the bounded-solution condition
// ((1 - lambda)/omega) sum_{i=0}^{M} lambda^i u~_i = x_u - x_z with M so large that lambda^M < 1e-16.
TEST(IsMpcTails, RightSidesEqualTheExplicitInfiniteSum) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (IsMpcTail tail : {IsMpcTail::kTruncated, IsMpcTail::kPeriodic, IsMpcTail::kAnticipative}) {
    for (const Case c : {Case{0.05, 20, 0.0, tail}, Case{0.01, 37, 0.0, tail}}) {
      const IsMpcQp qp = make_qp(c);
      const double lambda = qp.lambda(), omega = qp.options().omega, coef = (1.0 - lambda) / omega;
      const int N = c.horizon;
      const int M = N + static_cast<int>(std::ceil(std::log(1e-17) / std::log(lambda)));
      const Eigen::Index last = qp.schedule().size() - 1;
      for (Eigen::Index k : {Eigen::Index(0), Eigen::Index(7), last / 2, last - 3}) {
        const Eigen::Vector3d x(U(rng), U(rng), U(rng));
        // u with coef * sum lambda^i u_i = rhs: a random u corrected along u_0.
        Eigen::VectorXd u(N);
        for (int i = 0; i < N; ++i) u(i) = U(rng);
        double s = 0.0;
        for (int i = 0; i < N; ++i) s += std::pow(lambda, i) * u(i);
        u(0) += qp.stability_rhs(x, k) / coef - s;
        long double sum = 0.0L;
        for (int i = 0; i < M; ++i) {
          double ui = 0.0;
          if (i < N) ui = u(i);
          else if (tail == IsMpcTail::kPeriodic) ui = u(i % N);
          else if (tail == IsMpcTail::kAnticipative && k + i < last)
            ui = (qp.schedule().reference(k + i + 1) - qp.schedule().reference(k + i)) / c.delta;
          sum += static_cast<long double>(std::pow(lambda, i)) * ui;
        }
        const double xu = x(0) + x(1) / omega;
        EXPECT_NEAR(double(coef * sum), xu - x(2), 1e-11) << "tail " << int(tail) << ", delta " << c.delta << ", k " << k;
      }
    }
  }
}

namespace {
// The closed loop of IsMpcController on the exact LIP with a disturbance on the CoM velocity,
// w_k uniform in [-wbar, wbar] (seeded) or +wbar constant, plus state noise of the size a state
// estimator leaves (1 mm on x_c and x_z, 1 cm/s on the velocity); returns the per-step records.
std::vector<IsMpcController::Step> disturbed_walk(const IsMpcQp& qp, double wbar, bool constant, std::uint32_t seed,
                                                  Eigen::Vector3d x, std::vector<Eigen::Vector3d>* states = nullptr) {
  const LtiSystem lip = lip_discrete_closed_form(qp.options().omega, qp.options().delta, Eigen::Vector3d::Zero());
  IsMpcController controller(qp);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-wbar, wbar);
  std::vector<IsMpcController::Step> steps;
  const Eigen::Index K = qp.schedule().size() - 1;
  for (Eigen::Index k = 0; k < K; ++k) {
    if (states) states->push_back(x);
    steps.push_back(controller.step(x, k));
    x = lip.A() * x + lip.B() * steps.back().input;
    x(1) += qp.options().delta * (constant ? wbar : U(rng));
    std::uniform_real_distribution<double> noise(-1.0, 1.0);
    x += Eigen::Vector3d(1e-3 * noise(rng), 1e-2 * noise(rng), 1e-3 * noise(rng));
  }
  return steps;
}
}  // namespace

// Issue 8: on disturbed states the shifted warm set used to fix every variable (0 iterations,
// NOT_CONVEX) and the controller fell back to the dense solver. Now no step falls back, and the
// structured answer equals the dense solver's.
TEST(StructuredWarmStart, NeverFallsBackOnDisturbedWalks) {
  for (const Case c : {Case{0.05, 20, 100.0, IsMpcTail::kAnticipative}, Case{0.01, 100, 100.0, IsMpcTail::kAnticipative},
                       Case{0.01, 100, 0.0, IsMpcTail::kPeriodic}}) {
    const IsMpcQp qp = make_qp(c);
    for (const auto& [wbar, constant] : {std::pair{0.05, false}, std::pair{0.2, false}, std::pair{0.03, true}}) {
      std::vector<Eigen::Vector3d> states;
      const auto steps = disturbed_walk(qp, wbar, constant, 3, Eigen::Vector3d::Zero(), &states);
      int fallbacks = 0, optimal = 0, infeasible = 0;
      DenseQpSolver dense;
      dense.setup(qp.dense_template());
      for (size_t k = 0; k < steps.size(); ++k) {
        fallbacks += steps[k].used_fallback;
        optimal += steps[k].status == QpStatus::kOptimal;
        infeasible += steps[k].status == QpStatus::kInfeasible;
        if (k % 9 != 0) continue;
        const QpProblem d = qp.dense(states[k], Eigen::Index(k));
        dense.update_vectors(d.f, d.e, d.l, d.u);
        const QpResult& r = dense.solve();
        EXPECT_EQ(r.status == QpStatus::kOptimal, steps[k].status == QpStatus::kOptimal)
            << "k " << k << ": dense " << to_string(r.status) << ", structured " << to_string(steps[k].status);
        if (r.status == QpStatus::kOptimal && steps[k].status == QpStatus::kOptimal) {
          EXPECT_LE(rel(steps[k].cost, qp.cost(r.x, states[k], Eigen::Index(k))), 1e-9) << "k " << k;
        }
      }
      EXPECT_EQ(fallbacks, 0) << "delta " << c.delta << " N " << c.horizon << " wbar " << wbar << ": " << optimal
                              << " optimal, " << infeasible << " infeasible";
      EXPECT_GT(optimal, 0);
    }
  }
}

// Issue 8 item 4: the dense solver's shifted warm start (the previous QP's working set, one
// row earlier) on nominal and disturbed walks gives the cold start's status and optimum, and
// saves iterations (a warm row joins the factor without an iteration of its own).
TEST(DenseWarmStart, ShiftedWarmStartEqualsColdStartOnDisturbedWalks) {
  for (const Case c : {Case{0.05, 40, 100.0, IsMpcTail::kAnticipative}, Case{0.01, 100, 100.0, IsMpcTail::kAnticipative},
                       Case{0.05, 20, 0.0, IsMpcTail::kPeriodic}}) {
    const IsMpcQp qp = make_qp(c);
    for (const double wbar : {0.0, 0.2}) {
      std::vector<Eigen::Vector3d> states;
      disturbed_walk(qp, wbar, false, 5, Eigen::Vector3d::Zero(), &states);
      DenseQpSolver cold, warm;
      cold.setup(qp.dense_template());
      warm.setup(qp.dense_template());
      std::vector<ActiveConstraint> shifted;
      long cold_iterations = 0, warm_iterations = 0;
      int optimal = 0;
      for (size_t k = 0; k < states.size(); ++k) {
        const QpProblem d = qp.dense(states[k], Eigen::Index(k));
        cold.update_vectors(d.f, d.e, d.l, d.u);
        warm.update_vectors(d.f, d.e, d.l, d.u);
        const QpResult& rc = cold.solve();
        const QpResult& rw = warm.solve(shifted);
        ASSERT_EQ(rw.status, rc.status) << "k " << k << ": warm " << rw.BriefReport() << "\ncold " << rc.BriefReport();
        if (rc.status == QpStatus::kOptimal) {
          ++optimal;
          EXPECT_LE(rel(rw.objective, rc.objective), 1e-9) << "k " << k;
          EXPECT_LE(kkt_residuals(d, rw.x, rw.y_equality, rw.z_inequality).max(), 1e-9) << "k " << k;
        }
        cold_iterations += rc.iterations;
        warm_iterations += rw.iterations;
        shifted.clear();
        for (const ActiveConstraint& a : rw.active_set)
          if (a.kind != ActiveConstraint::Kind::kEquality && a.index > 0) shifted.push_back({a.kind, a.index - 1});
      }
      EXPECT_GT(optimal, int(states.size()) / 2) << "delta " << c.delta << " N " << c.horizon << " wbar " << wbar;
      EXPECT_LT(warm_iterations, cold_iterations) << "delta " << c.delta << " N " << c.horizon << " wbar " << wbar;
    }
  }
}

TEST(StructuredWarmStart, AWarmSetFixingEveryVariableIsRepaired) {
  const IsMpcQp qp = make_qp({0.05, 20, 100.0, IsMpcTail::kAnticipative});
  const TridiagonalQp t = qp.zmp_form(Eigen::Vector3d(0.01, 0.05, 0.0), 3);
  TridiagonalQpSolver cold, warm;
  const TridiagonalQpResult rc = cold.solve(t);
  ASSERT_EQ(rc.status, QpStatus::kOptimal) << rc.BriefReport();
  for (signed char side : {-1, +1}) {
    const TridiagonalQpResult& rw = warm.solve(t, std::vector<signed char>(size_t(t.size()), side));
    ASSERT_EQ(rw.status, QpStatus::kOptimal) << rw.BriefReport();
    EXPECT_LE(rel(rw.objective, rc.objective), 1e-12);
    EXPECT_LE((rw.z - rc.z).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(StructuredWarmStart, InfeasibilityIsItsOwnStatus) {
  const IsMpcQp qp = make_qp({0.05, 20, 100.0, IsMpcTail::kTruncated});
  // A CoM running away at 3 m/s: the stability equality cannot be met inside the bounds.
  const Eigen::Vector3d x(0.0, 3.0, 0.0);
  TridiagonalQp t = qp.zmp_form(x, 0);
  TridiagonalQpSolver solver;
  EXPECT_EQ(solver.solve(t).status, QpStatus::kInfeasible);
  EXPECT_EQ(solver.solve(t, std::vector<signed char>(size_t(t.size()), 1)).status, QpStatus::kInfeasible);
  DenseQpSolver dense;
  dense.setup(qp.dense(x, 0));
  EXPECT_EQ(dense.solve().status, QpStatus::kInfeasible);
  EXPECT_EQ(solve_qp_exact(qp.dense(x, 0)).status, QpStatus::kInfeasible);
}

// is_mpc.on_infeasible: nearest-bounded. From a CoM running away at 3 m/s no ZMP plan inside the
// bounds meets the stability equality. The reference is a second algorithm: the equality moved
// into the cost with a large weight, mu (E u - e)^2 added to the dense QP (bounds only, the dense
// solver), whose minimiser tends to the plan nearest to the equality as mu grows; that plan puts
// every ZMP on its upper bound. The default rule applies the (empty) previous plan: 0.
TEST(IsMpcInfeasibleRule, TheNearestBoundedPlanIsTheHeavilyPenalisedQpsAndPutsEveryZmpOnItsBound) {
  const Case c{0.05, 20, 100.0, IsMpcTail::kTruncated};
  const Eigen::Vector3d x(0.0, 3.0, 0.0);
  const IsMpcQp previous = make_qp(c);
  IsMpcController by_previous(previous);
  const IsMpcController::Step p = by_previous.step(x, 0);
  EXPECT_EQ(p.status, QpStatus::kInfeasible);
  EXPECT_FALSE(p.nearest_bounded);
  EXPECT_EQ(p.input, 0.0);

  IsMpcOptions o = previous.options();
  o.on_infeasible = IsMpcInfeasibleRule::kNearestBounded;
  const IsMpcQp qp(o, previous.schedule());
  IsMpcController controller(qp);
  const IsMpcController::Step s = controller.step(x, 0);
  EXPECT_EQ(s.status, QpStatus::kInfeasible);  // the QP stays infeasible: the rule is not a solution
  ASSERT_TRUE(s.nearest_bounded);

  const QpProblem d = qp.dense(x, 0);
  QpProblem penalised = d;
  const double mu = 1e6 * d.H.diagonal().mean() / d.E.row(0).squaredNorm();
  penalised.H += mu * d.E.row(0).transpose() * d.E.row(0);
  penalised.f -= mu * d.e(0) * d.E.row(0).transpose();
  penalised.E.resize(0, c.horizon);
  penalised.e.resize(0);
  DenseQpSolver solver;
  solver.setup(penalised);
  const QpResult& r = solver.solve();
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  const int N = c.horizon;
  double z = x(2), zr = x(2);
  for (int i = 0; i < N; ++i) {
    z += c.delta * controller.plan()(i);
    zr += c.delta * r.x(i);
    EXPECT_NEAR(z, zr, 1e-9) << "prediction step " << i + 1;  // a nanometre
    EXPECT_NEAR(z, qp.upper_bound(0, i + 1), 1e-12) << "prediction step " << i + 1;
  }
  EXPECT_NEAR(s.input, r.x(0), 1e-8);
  EXPECT_NEAR(s.equality_miss, d.E.row(0).dot(controller.plan()) - d.e(0), 1e-12);
  EXPECT_LT(s.equality_miss, 0.0);  // short of the equality: the CoM still runs away
}

// The walk shifted by 100 m along x gives the same iterations and plans: the tolerances do not
// grow with the distance from the origin.
TEST(StructuredWarmStart, AWalkShiftedBy100mGivesTheSameIterationsAndPlans) {
  for (const Case c : {Case{0.01, 100, 100.0, IsMpcTail::kAnticipative}, Case{0.05, 20, 0.0, IsMpcTail::kPeriodic}}) {
    const IsMpcQp qp = make_qp(c);
    ZmpSchedule far = qp.schedule();
    const double s = 100.0;
    far.lower.array() += s;
    far.upper.array() += s;
    far.reference.array() += s;
    const IsMpcQp shifted(qp.options(), far);
    std::vector<Eigen::Vector3d> a, b;
    const auto sa = disturbed_walk(qp, 0.1, false, 5, Eigen::Vector3d::Zero(), &a);
    const auto sb = disturbed_walk(shifted, 0.1, false, 5, Eigen::Vector3d(s, 0.0, s), &b);
    int differing_iterations = 0;
    for (size_t k = 0; k < sa.size(); ++k) {
      differing_iterations += sa[k].iterations != sb[k].iterations;
      ASSERT_EQ(sa[k].status, sb[k].status) << "k " << k;
      EXPECT_NEAR(sa[k].input, sb[k].input, 1e-7) << "k " << k;
      EXPECT_NEAR(a[k](1), b[k](1), 1e-7) << "k " << k;
      EXPECT_NEAR(a[k](2) + s, b[k](2), 1e-7) << "k " << k;
    }
    EXPECT_EQ(differing_iterations, 0);
  }
}

// The pivot table (issue 8 item 2) is an exact cache: with it, without it (max_pivot_table_size
// = 0), and after H changed under it (two sequences of different delta through one solver), the
// structured solver gives bit-identical plans and iterations.
TEST(StructuredSolver, PivotTableIsAnExactCache) {
  const IsMpcQp qa = make_qp(Case{0.05, 40, 100.0, IsMpcTail::kAnticipative});
  const IsMpcQp qb = make_qp(Case{0.05, 40, 0.0, IsMpcTail::kAnticipative});  // another H, same N
  std::vector<Eigen::Vector3d> sa, sb;
  disturbed_walk(qa, 0.1, false, 7, Eigen::Vector3d::Zero(), &sa);
  disturbed_walk(qb, 0.1, false, 7, Eigen::Vector3d::Zero(), &sb);
  TridiagonalQpSolver::Settings no_table;
  no_table.max_pivot_table_size = 0;
  TridiagonalQpSolver shared, plain_a(no_table), plain_b(no_table);
  int solved = 0;
  for (size_t k = 0; k < std::min(sa.size(), sb.size()); k += 3) {
    for (int which = 0; which < 2; ++which) {
      const IsMpcQp& qp = which == 0 ? qa : qb;
      const TridiagonalQp z = qp.zmp_form((which == 0 ? sa : sb)[k], Eigen::Index(k));
      const TridiagonalQpResult r = shared.solve(z);
      const TridiagonalQpResult& p = (which == 0 ? plain_a : plain_b).solve(z);
      ASSERT_EQ(r.status, p.status) << "k " << k << " sequence " << which;
      EXPECT_EQ(r.iterations, p.iterations) << "k " << k;
      EXPECT_EQ((r.z - p.z).cwiseAbs().maxCoeff(), 0.0) << "k " << k << " sequence " << which;
      solved += r.status == QpStatus::kOptimal;
    }
  }
  EXPECT_GT(solved, 50);
}
