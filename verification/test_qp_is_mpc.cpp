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
