// Properties of the restricted-constraint MPC on the hard generator (n up to 6, several inputs
// and outputs, rank-deficient D, off-centre W, output + input + state constraints, targets):
//  - the QP's rows are exactly the restricted constraints of DESIGN §2, recomputed here by an
//    independent route (prediction by simulation, supports of R_n by vertex enumeration of W);
//  - the adversarial generator's vertex is no better for the system than any other vertex.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>

#include "random_systems.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"
#include "tubempc/exact/qp_oracle.hpp"
#include "tubempc/sim/closed_loop.hpp"

using namespace tubempc;

namespace {

struct Built {
  LtiSystem sys{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                Eigen::MatrixXd::Zero(1, 1), TimeDomain::kDiscrete};
  LqrSolution lqr;
  Bounds Y, U, X;
  std::optional<Equilibrium> target;
};

// nullopt when the draw is outside the method's preconditions (LQR fails, empty restriction).
std::optional<Built> build(const verify::RandomMpcCase& c) {
  Built b;
  b.sys = LtiSystem(c.A, c.B, c.C, c.D, TimeDomain::kDiscrete, 1.0);
  try {
    b.lqr = solve_lqr(c.A, c.B, c.Q, c.R);
    if (c.with_target) b.target = equilibrium_for_output(b.sys, c.target_output);
  } catch (const Error&) {
    return std::nullopt;
  }
  b.Y = {c.y_lower, c.y_upper};
  b.U = {c.u_lower, c.u_upper};
  b.X = {c.x_lower, c.x_upper};
  return b;
}

// h_{R_n}(a) = sum_{k<n} max_{w vertex of W} a' Phi^k D w: a vertex enumeration, not the
// |a' Phi^k D_i| formula of the library.
double support_by_vertices(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D, const Box& W, const Eigen::VectorXd& a, int n) {
  const Eigen::MatrixXd V = W.vertices();
  double h = 0.0;
  Eigen::RowVectorXd aP = a.transpose();
  for (int k = 0; k < n; ++k) {
    h += (aP * D * V).maxCoeff();
    aP = aP * Phi;
  }
  return h;
}

}  // namespace

RC_GTEST_PROP(RestrictedMpcRows, AreTheRestrictedConstraintsComputedIndependently, (std::uint32_t seed)) {
  const verify::RandomMpcCase c = verify::random_mpc_case(seed);
  RC_LOG() << c;
  const std::optional<Built> b = build(c);
  RC_PRE(b.has_value());
  RestrictedMpcOptions o;
  o.horizon = c.horizon;
  std::optional<RestrictedConstraintMpc> mpc;
  try {
    mpc.emplace(b->sys, b->lqr, b->Y, b->U, b->X, c.W, o, b->target);
  } catch (const DegenerateSetError&) {
    RC_DISCARD("restriction empty");
  }
  const Eigen::Index n = c.A.rows(), m = c.B.cols();
  const int N = c.horizon;
  const Eigen::VectorXd xs = b->target ? b->target->state : Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd us = b->target ? b->target->input : Eigen::VectorXd::Zero(m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::VectorXd x0(n), cvec(N * m);
  for (Eigen::Index i = 0; i < n; ++i) x0(i) = U(rng);
  for (Eigen::Index i = 0; i < N * m; ++i) cvec(i) = U(rng);
  // The QP's slacks at (x0, c).
  const QpProblem qp = mpc->qp_at(x0);
  std::vector<double> mine;
  const Eigen::VectorXd Ac = qp.A * cvec;
  for (Eigen::Index r = 0; r < qp.A.rows(); ++r) {
    if (std::isfinite(qp.u(r))) mine.push_back(qp.u(r) - Ac(r));
    if (std::isfinite(qp.l(r))) mine.push_back(Ac(r) - qp.l(r));
  }
  // Independent: simulate e+ = Phi e + B c, u = F e + u_s + c and tighten by vertex supports.
  const Eigen::MatrixXd& Phi = b->lqr.Phi;
  std::vector<double> ref;
  auto push = [&](const Eigen::RowVectorXd& M, double v, double lo, double hi, int k) {
    ref.push_back(hi - support_by_vertices(Phi, c.D, c.W, M.transpose(), k) - v);
    ref.push_back(v - (lo + support_by_vertices(Phi, c.D, c.W, -M.transpose(), k)));
  };
  Eigen::VectorXd e = x0 - xs;
  for (int k = 0; k < N; ++k) {
    const Eigen::VectorXd ck = cvec.segment(k * m, m);
    const Eigen::VectorXd u = b->lqr.F * e + us + ck;
    for (Eigen::Index i = 0; i < m; ++i) push(b->lqr.F.row(i), u(i), c.u_lower(i), c.u_upper(i), k);
    e = Phi * e + c.B * ck;
    const Eigen::VectorXd x = e + xs, y = c.C * x;
    for (Eigen::Index i = 0; i < c.C.rows(); ++i) push(c.C.row(i), y(i), c.y_lower(i), c.y_upper(i), k + 1);
    for (Eigen::Index i = 0; i < n; ++i) push(Eigen::RowVectorXd::Unit(n, i), x(i), c.x_lower(i), c.x_upper(i), k + 1);
  }
  RC_CLASSIFY(true, "n " + std::to_string(n) + ", m " + std::to_string(m));
  RC_ASSERT(mine.size() == ref.size());
  std::sort(mine.begin(), mine.end());
  std::sort(ref.begin(), ref.end());
  double scale = 1.0;
  for (double v : ref) scale = std::max(scale, std::abs(v));
  for (size_t i = 0; i < ref.size(); ++i) {
    RC_LOG() << "slack " << i << ": QP " << mine[i] << ", independent " << ref[i];
    RC_ASSERT(std::abs(mine[i] - ref[i]) <= 1e-9 * scale);
  }
}

RC_GTEST_PROP(DisturbanceGenerators, TheAdversaryPicksTheWorstVertex, (std::uint32_t seed)) {
  const verify::RandomMpcCase c = verify::random_mpc_case(seed);
  RC_LOG() << c;
  const LtiSystem sys(c.A, c.B, c.C, c.D, TimeDomain::kDiscrete, 1.0);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  // Tight bounds around the current point so that both kinds of margin matter.
  Eigen::VectorXd x(c.A.rows()), u(c.B.cols());
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = U(rng);
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = U(rng);
  const Eigen::VectorXd nominal = c.A * x + c.B * u;
  Bounds Y{c.C * nominal - Eigen::VectorXd::Constant(c.C.rows(), 0.01), c.C * nominal + Eigen::VectorXd::Constant(c.C.rows(), 0.02)};
  Bounds X{nominal - Eigen::VectorXd::Constant(x.size(), 0.03), nominal + Eigen::VectorXd::Constant(x.size(), 0.015)};
  DisturbanceGenerator adversary(c.W, {DisturbanceKind::kAdversarial, 1, 0});
  const Eigen::VectorXd w = adversary.next(0, lti_badness(sys, x, u, Y, X));
  auto margin = [&](const Eigen::VectorXd& wv) {
    const Eigen::VectorXd xn = nominal + c.D * wv;
    return std::min(bounds_margin(Y, c.C * xn), bounds_margin(X, xn));
  };
  const Eigen::MatrixXd V = c.W.vertices();
  bool is_vertex = false;
  for (Eigen::Index v = 0; v < V.cols(); ++v) {
    is_vertex = is_vertex || (V.col(v) - w).cwiseAbs().maxCoeff() == 0.0;
    RC_ASSERT(margin(w) <= margin(V.col(v)) + 1e-15);
  }
  RC_ASSERT(is_vertex);
}

// The terminal tail (Gilbert-Tan, computed t*): over the whole feasible set of the QP at a
// random x0, the c = 0 continuation x_{N+j} = Phi^j x_N meets the constraints restricted by
// R_{N+j} for j = 0..t* and beyond (checked by LP, maximising each tail row over the feasible
// c), so no block of the tail may be missing and t* implies every later step.
TEST(RestrictedMpcTerminalTail, FeasibleSetImpliesEveryTailStep) {
  int checked = 0;
  for (std::uint32_t seed = 1; checked < 8 && seed < 400; ++seed) {
    verify::RandomMpcCase c = verify::random_mpc_case(seed);
    if (c.A.rows() > 4 || c.with_target) continue;
    const std::optional<Built> b = build(c);
    if (!b) continue;
    RestrictedMpcOptions o;
    o.horizon = std::min(c.horizon, 4);
    o.terminal_constraint = true;
    o.max_terminal_index = 60;
    std::optional<RestrictedConstraintMpc> mpc;
    try {
      mpc.emplace(b->sys, b->lqr, b->Y, b->U, b->X, c.W, o);
    } catch (const Error&) {  // no interior target, or the tail search's LP gave up
      continue;
    }
    const Eigen::Index n = c.A.rows();
    const int N = o.horizon, t = mpc->terminal_index();
    const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(n, 0.1);
    const QpProblem qp = mpc->qp_at(x0);
    // The exact CGAL solver (H = 0: a linear program) maximises each tail row: a second LP method.
    QpProblem lp;
    lp.H = Eigen::MatrixXd::Zero(qp.A.cols(), qp.A.cols());
    lp.E.resize(0, qp.A.cols());
    lp.e.resize(0);
    lp.A = qp.A;
    lp.l = qp.l;
    lp.u = qp.u;
    lp.f = Eigen::VectorXd::Zero(qp.A.cols());
    if (solve_qp_exact(lp).status != QpStatus::kOptimal) continue;  // infeasible at x0
    const Eigen::MatrixXd SN = mpc->S().bottomRows(n), TN = mpc->T().bottomRows(n);
    ++checked;
    std::vector<int> steps;
    for (int j = 0; j <= t; ++j) steps.push_back(j);
    for (int j : {t + 1, t + 10, t + 40}) steps.push_back(j);
    const Eigen::MatrixXd& Phi = b->lqr.Phi;
    Eigen::MatrixXd Pj = Eigen::MatrixXd::Identity(n, n);
    int at = 0;
    for (int j : steps) {
      for (; at < j; ++at) Pj = Phi * Pj;
      auto check = [&](const Eigen::RowVectorXd& M, double lo, double hi, const char* what, Eigen::Index i) {
        const int k = N + j;
        const double up = hi - support_by_vertices(Phi, c.D, c.W, M.transpose(), k);
        const double dn = lo + support_by_vertices(Phi, c.D, c.W, -M.transpose(), k);
        const Eigen::RowVectorXd row = M * Pj * SN;
        const double off = (M * Pj * TN * x0)(0);
        lp.f = -row.transpose();
        const ExactQpSolution mx = solve_qp_exact(lp);
        lp.f = row.transpose();
        const ExactQpSolution mn = solve_qp_exact(lp);
        ASSERT_EQ(mx.status, QpStatus::kOptimal) << mx.message;
        ASSERT_EQ(mn.status, QpStatus::kOptimal) << mn.message;
        EXPECT_LE(-mx.objective + off, up + 1e-9 * std::max(1.0, std::abs(up)))
            << "seed " << seed << ": " << what << i << " upper at tail step j = " << j << " (t* = " << t << ")";
        EXPECT_GE(mn.objective + off, dn - 1e-9 * std::max(1.0, std::abs(dn)))
            << "seed " << seed << ": " << what << i << " lower at tail step j = " << j << " (t* = " << t << ")";
      };
      for (Eigen::Index i = 0; i < c.C.rows(); ++i) check(c.C.row(i), c.y_lower(i), c.y_upper(i), "y", i);
      for (Eigen::Index i = 0; i < c.B.cols(); ++i) check(b->lqr.F.row(i), c.u_lower(i), c.u_upper(i), "u", i);
      for (Eigen::Index i = 0; i < n; ++i) check(Eigen::RowVectorXd::Unit(n, i), c.x_lower(i), c.x_upper(i), "x", i);
    }
  }
  EXPECT_GE(checked, 8);
}
