// Recursive feasibility of the restricted MPC with the terminal tail (Chisci 2001) under
// worst-case vertex disturbances, on random systems: from random feasible initial states near
// the boundary of the feasible region, every vertex sequence up to length L (exhaustive), long
// adversarial and random runs keep the QP feasible and y in Y, u in U on the true system.
// With the restriction switched off the same search must find a counterexample.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <random>

#include "tubempc/common/errors.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"
#include "tubempc/sim/closed_loop.hpp"
#include "random_systems.hpp"

using namespace tubempc;

namespace {
struct Case {
  LtiSystem sys{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                Eigen::MatrixXd::Zero(1, 1), TimeDomain::kDiscrete};
  LqrSolution lqr;
  Bounds Y, U;
  Box W{Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)};
  Eigen::VectorXd direction;
};

// 2 states, 1 input, 1 output, 2 disturbances; A with one unstable mode a.s.
Case random_case(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Case c;
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 1.0 + 0.3 * u(rng), 0.5 * u(rng), 0.5 * u(rng), 0.6 + 0.4 * u(rng);
  B << u(rng), 1.0;
  C << 1.0, 0.5 * u(rng);
  c.sys = LtiSystem(A, B, C, Eigen::MatrixXd::Identity(2, 2), TimeDomain::kDiscrete, 1.0);
  c.lqr = solve_lqr(A, B, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Constant(1, 1, 1.0));
  c.Y = {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
  c.U = {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)};
  c.W = Box::symmetric(2, 0.02 + 0.03 * (u(rng) + 1));
  c.direction = Eigen::Vector2d(u(rng), u(rng)).normalized();
  return c;
}

RestrictedConstraintMpc make(const Case& c, bool restriction) {
  RestrictedMpcOptions o;
  o.horizon = 6;
  o.restriction = restriction;
  o.terminal_constraint = true;
  return RestrictedConstraintMpc(c.sys, c.lqr, c.Y, c.U, Bounds{}, c.W, o);
}

// Largest s in [0, 20] with s * direction in the feasible region (QP feasible and the current
// output inside Y), by bisection, times `shrink`.
Eigen::VectorXd near_boundary_state(RestrictedConstraintMpc& mpc, const Eigen::VectorXd& d, double shrink) {
  auto feasible = [&](double s) {
    const MpcSolution sol = mpc.solve(d * s, false);
    return sol.status == MpcStatus::kOptimal && sol.current_margin >= 0.0;
  };
  double lo = 0.0, hi = 20.0;
  if (!feasible(lo)) return Eigen::VectorXd();
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (feasible(mid) ? lo : hi) = mid;
  }
  return d * (lo * shrink);
}

struct Outcome {
  bool ok = true;
  std::string what;
};

// One closed-loop step on the true system; checks the QP and the original constraints.
Outcome check_step(RestrictedConstraintMpc& mpc, const Case& c, const Eigen::VectorXd& x, Eigen::VectorXd* u) {
  const MpcSolution s = mpc.solve(x, false);
  if (s.status != MpcStatus::kOptimal) return {false, std::string("QP ") + to_string(s.status) + ": " + s.message};
  *u = s.input;
  const double y = (c.sys.C() * x)(0);
  if (y < c.Y.lower(0) - 1e-9 || y > c.Y.upper(0) + 1e-9) return {false, "y = " + std::to_string(y) + " outside Y"};
  if ((*u)(0) < c.U.lower(0) - 1e-9 || (*u)(0) > c.U.upper(0) + 1e-9) return {false, "u = " + std::to_string((*u)(0)) + " outside U"};
  return {};
}

// Every vertex sequence of length L from x (depth-first, 4 vertices per step).
Outcome exhaustive(RestrictedConstraintMpc& mpc, const Case& c, const Eigen::VectorXd& x, int L, std::string path = "") {
  Eigen::VectorXd u;
  Outcome o = check_step(mpc, c, x, &u);
  if (!o.ok) return {false, "after vertices [" + path + "]: " + o.what};
  if (L == 0) return {};
  const DisturbanceGenerator vertices(c.W, {DisturbanceKind::kZero, 0, 0});
  for (int v = 0; v < 4; ++v) {
    const Eigen::VectorXd xn = c.sys.A() * x + c.sys.B() * u + c.sys.D() * vertices.vertex(v);
    Outcome r = exhaustive(mpc, c, xn, L - 1, path + std::to_string(v));
    if (!r.ok) return r;
  }
  return {};
}

Outcome long_run(RestrictedConstraintMpc& mpc, const Case& c, const Eigen::VectorXd& x0, DisturbanceKind kind, int steps) {
  DisturbanceGenerator gen(c.W, {kind, 7, 0});
  Eigen::VectorXd x = x0, u;
  for (int k = 0; k < steps; ++k) {
    Outcome o = check_step(mpc, c, x, &u);
    if (!o.ok) return {false, std::string(to_string(kind)) + " step " + std::to_string(k) + ": " + o.what};
    x = c.sys.A() * x + c.sys.B() * u + c.sys.D() * gen.next(k, lti_badness(c.sys, x, u, c.Y, Bounds{}));
  }
  return {};
}
}  // namespace

RC_GTEST_PROP(RecursiveFeasibility, RestrictedMpcStaysFeasibleUnderEveryVertexSequence, (std::uint32_t seed)) {
  std::optional<Case> drawn;
  try {
    drawn.emplace(random_case(seed));
  } catch (const ConvergenceError&) {
    // A near-uncontrollable draw whose DARE residual cannot reach 1e-9 (typed error, tested
    // in test_lqr); this property is about the MPC, so the draw is discarded.
    RC_DISCARD("LQR of this draw does not meet the residual tolerance");
  }
  const Case& c = *drawn;
  RC_LOG() << "seed " << seed << " A=\n" << c.sys.A() << "\nW radius " << c.W.radius().transpose();
  std::optional<RestrictedConstraintMpc> built;
  try {
    built.emplace(make(c, true));
  } catch (const DegenerateSetError& e) {
    RC_DISCARD("R_inf does not fit in the constraints for this draw");
  }
  RestrictedConstraintMpc& mpc = *built;
  const Eigen::VectorXd x0 = near_boundary_state(mpc, c.direction, 0.999);
  RC_PRE(x0.size() == 2);  // the origin is always feasible here; guards a degenerate draw
  RC_LOG() << "x0 = " << x0.transpose() << " terminal index " << mpc.terminal_index();
  const Outcome ex = exhaustive(mpc, c, x0, 4);
  RC_LOG() << ex.what;
  RC_ASSERT(ex.ok);
  for (DisturbanceKind kind : {DisturbanceKind::kAdversarial, DisturbanceKind::kRandom, DisturbanceKind::kFlip}) {
    const Outcome r = long_run(mpc, c, x0, kind, 100);
    RC_LOG() << r.what;
    RC_ASSERT(r.ok);
  }
}

TEST(RecursiveFeasibility, WithoutRestrictionACounterexampleIsFound) {
  int found = 0;
  std::string example;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Case c = random_case(seed);
    RestrictedConstraintMpc nominal = make(c, false);
    const Eigen::VectorXd x0 = near_boundary_state(nominal, c.direction, 0.999);
    if (x0.size() != 2) continue;
    Outcome o = exhaustive(nominal, c, x0, 4);
    if (o.ok) o = long_run(nominal, c, x0, DisturbanceKind::kAdversarial, 100);
    if (!o.ok) {
      ++found;
      if (example.empty()) example = "seed " + std::to_string(seed) + ": " + o.what;
    }
  }
  EXPECT_GT(found, 0) << "the nominal MPC survived every search: the property test could not fail";
  std::cout << "counterexamples without restriction: " << found << "/20, e.g. " << example << "\n";
}

namespace {
// The restricted (or nominal) MPC of a hard-generator case with disturbance set W.
RestrictedConstraintMpc build_hard(const verify::RandomMpcCase& c, const Box& W, bool restriction) {
  const LtiSystem sys(c.A, c.B, c.C, c.D, TimeDomain::kDiscrete, 1.0);
  const LqrSolution lqr = solve_lqr(c.A, c.B, c.Q, c.R);
  std::optional<Equilibrium> target;
  if (c.with_target) target = equilibrium_for_output(sys, c.target_output);
  RestrictedMpcOptions o;
  o.horizon = std::min(c.horizon, 5);
  o.terminal_constraint = true;
  o.max_terminal_index = 80;
  o.restriction = restriction;
  return RestrictedConstraintMpc(sys, lqr, Bounds{c.y_lower, c.y_upper}, Bounds{c.u_lower, c.u_upper},
                                 Bounds{c.x_lower, c.x_upper}, W, o, target);
}
}  // namespace

// The same guarantee on the hard generator: n up to 6, several inputs and outputs, rank-deficient
// D, off-centre W, output + input + state constraints at once, the terminal tail on (and a
// target when drawn). Every vertex sequence of length 2 and 60 adversarial / alternating steps
// from a state at 0.999 of the feasible region's boundary keep the QP feasible and y, u, x in
// their original sets on the true system.
RC_GTEST_PROP(RecursiveFeasibility, HoldsOnTheHardGenerator, (std::uint32_t seed)) {
  const verify::RandomMpcCase c = verify::random_mpc_case(seed);
  RC_LOG() << c;
  std::optional<RestrictedConstraintMpc> built;
  try {
    built.emplace(build_hard(c, c.W, true));
  } catch (const DegenerateSetError& e) {  // only the expected refusals: any other error fails
    RC_DISCARD(std::string("the tightened sets are empty: ") + e.what());
  } catch (const ConvergenceError& e) {
    RC_DISCARD(std::string("no LQR within tolerance for this draw: ") + e.what());
  } catch (const NotStabilizableError& e) {
    RC_DISCARD(std::string("not stabilisable: ") + e.what());
  }
  RestrictedConstraintMpc& mpc = *built;
  const LtiSystem& sys = mpc.system();
  const Bounds Y{c.y_lower, c.y_upper}, U{c.u_lower, c.u_upper}, X{c.x_lower, c.x_upper};
  const Eigen::Index n = c.A.rows();
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  Eigen::VectorXd dir(n);
  for (Eigen::Index i = 0; i < n; ++i) dir(i) = nd(rng);
  dir.normalize();
  const Eigen::VectorXd origin = mpc.target().state;
  auto feasible = [&](double s) {
    const MpcSolution& sol = mpc.solve(origin + dir * s, false);
    return sol.status == MpcStatus::kOptimal && sol.current_margin >= 0.0;
  };
  RC_PRE(feasible(0.0));
  double lo = 0.0, hi = 200.0;
  for (int i = 0; i < 40; ++i) (feasible(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  const Eigen::VectorXd x0 = origin + dir * (0.999 * lo);
  auto step = [&](const Eigen::VectorXd& x, Eigen::VectorXd* u) -> std::string {
    const MpcSolution& s = mpc.solve(x, false);
    if (s.status != MpcStatus::kOptimal) return std::string("QP ") + to_string(s.status) + ": " + s.message;
    *u = s.input;
    if (bounds_margin(Y, c.C * x) < -1e-9) return "y outside Y";
    if (bounds_margin(U, *u) < -1e-9) return "u outside U";
    if (bounds_margin(X, x) < -1e-9) return "x outside X";
    return "";
  };
  const DisturbanceGenerator vertices(c.W, {DisturbanceKind::kZero, 0, 0});
  const int nv = 1 << c.W.dimension();
  std::function<std::string(const Eigen::VectorXd&, int, const std::string&)> search = [&](const Eigen::VectorXd& x, int L,
                                                                                           const std::string& path) {
    Eigen::VectorXd u;
    const std::string err = step(x, &u);
    if (!err.empty()) return "after vertices [" + path + "]: " + err;
    if (L == 0) return std::string();
    for (int v = 0; v < nv; ++v) {
      const std::string r = search(c.A * x + c.B * u + c.D * vertices.vertex(v), L - 1, path + std::to_string(v) + " ");
      if (!r.empty()) return r;
    }
    return std::string();
  };
  RC_CLASSIFY(true, "n " + std::to_string(n) + ", terminal index " + std::to_string(mpc.terminal_index()));
  const std::string ex = search(x0, 2, "");
  RC_LOG() << ex;
  RC_ASSERT(ex.empty());
  for (DisturbanceKind kind : {DisturbanceKind::kAdversarial, DisturbanceKind::kFlip}) {
    DisturbanceGenerator gen(c.W, {kind, 7, 0});
    Eigen::VectorXd x = x0, u;
    for (int k = 0; k < 60; ++k) {
      const std::string err = step(x, &u);
      RC_LOG() << to_string(kind) << " step " << k << ": " << err;
      RC_ASSERT(err.empty());
      x = c.A * x + c.B * u + c.D * gen.next(k, lti_badness(sys, x, u, Y, X));
    }
  }
}

// Recursive feasibility with teeth (issue 18 item 4). On the hard generator W's radius is
// 0.002-0.022 against bounds of +-20..60: a tightening of ~0.1 %, which no controller can fail.
// Here W is scaled (about the origin, so the tightening scales with it) until the largest
// tightening of a constrained row at the horizon is a drawn 5-20 % of that row's width, and the
// induction itself is checked: from many sampled feasible states (random directions, random
// depths up to the region's boundary), the closed-loop step under every vertex of W lands in a
// state where the QP is feasible again and y, x hold. Only the expected refusals are discarded
// (DegenerateSetError: the tightened sets are empty; ConvergenceError / NotStabilizableError:
// no LQR for the draw), and their rate is asserted. The same search with the restriction off
// must find failures, or the test could not fail.
namespace {

struct TubeCase {
  verify::RandomMpcCase c;
  double target_fraction = 0.0, achieved_fraction = 0.0;
};

// Largest tightening / width over the rows of one restricted-bounds table at step N.
double tightening_fraction(const RestrictedBounds& rb, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  double worst = 0.0;
  const Eigen::Index N = rb.lower.rows() - 1;
  for (Eigen::Index r = 0; r < lo.size(); ++r) {
    if (!std::isfinite(lo(r)) || !std::isfinite(hi(r))) continue;
    const double shrink = (rb.lower(N, r) - lo(r)) + (hi(r) - rb.upper(N, r));
    worst = std::max(worst, shrink / (hi(r) - lo(r)));
  }
  return worst;
}

double mpc_tightening_fraction(const RestrictedConstraintMpc& mpc, const verify::RandomMpcCase& c) {
  return std::max({tightening_fraction(mpc.output_bounds(), c.y_lower, c.y_upper),
                   tightening_fraction(mpc.input_bounds(), c.u_lower, c.u_upper),
                   tightening_fraction(mpc.state_bounds(), c.x_lower, c.x_upper)});
}


struct InductionOutcome {
  int states = 0, steps = 0;
  std::string failure;  // empty: every step from every sampled state stayed feasible
};

// From `samples` feasible states, one step under each vertex of W.
InductionOutcome check_induction(RestrictedConstraintMpc& mpc, const verify::RandomMpcCase& c, const Box& W,
                                 std::uint32_t seed, int samples) {
  const Bounds Y{c.y_lower, c.y_upper}, X{c.x_lower, c.x_upper}, U{c.u_lower, c.u_upper};
  const Eigen::Index n = c.A.rows();
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> depth(0.0, 1.0);
  const Eigen::VectorXd origin = mpc.target().state;
  auto feasible_at = [&](const Eigen::VectorXd& x) {
    const MpcSolution& sol = mpc.solve(x, false);
    return sol.status == MpcStatus::kOptimal && sol.current_margin >= 0.0;
  };
  const DisturbanceGenerator vertices(W, {DisturbanceKind::kZero, 0, 0});
  const int nv = 1 << W.dimension();
  InductionOutcome out;
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd dir(n);
    for (Eigen::Index i = 0; i < n; ++i) dir(i) = nd(rng);
    dir.normalize();
    if (!feasible_at(origin)) return out;
    double lo = 0.0, hi = 200.0;
    for (int i = 0; i < 30; ++i) (feasible_at(origin + dir * (0.5 * (lo + hi))) ? lo : hi) = 0.5 * (lo + hi);
    // A third of the states at 0.999 of the boundary, the others at a random depth.
    const double f = s % 3 == 0 ? 0.999 : depth(rng);
    const Eigen::VectorXd x = origin + dir * (f * lo);
    const MpcSolution sol = mpc.solve(x, false);
    if (sol.status != MpcStatus::kOptimal || sol.current_margin < 0.0) continue;  // not a feasible state
    ++out.states;
    if (bounds_margin(U, sol.input) < -1e-9) {
      out.failure = "u outside U at a feasible state";
      return out;
    }
    for (int v = 0; v < nv; ++v) {
      const Eigen::VectorXd xn = c.A * x + c.B * sol.input + c.D * vertices.vertex(v);
      ++out.steps;
      const MpcSolution& next = mpc.solve(xn, false);
      std::string err;
      if (next.status != MpcStatus::kOptimal) err = std::string("QP ") + to_string(next.status);
      else if (bounds_margin(Y, c.C * xn) < -1e-9) err = "y outside Y";
      else if (bounds_margin(X, xn) < -1e-9) err = "x outside X";
      if (!err.empty()) {
        out.failure = "sample " + std::to_string(s) + " (depth " + std::to_string(f) + "), vertex " + std::to_string(v) + ": " + err;
        return out;
      }
    }
  }
  return out;
}

std::uint32_t induction_base_seed() {
  if (const char* s = std::getenv("TUBEMPC_NIGHTLY_SEED")) return std::uint32_t(std::strtoul(s, nullptr, 10));
  return 18004;
}

}  // namespace

TEST(RecursiveFeasibility, InductionHoldsOnTheHardGeneratorWithATubeOf5To20Percent) {
  const std::uint32_t base = induction_base_seed();
  const int cases = std::getenv("TUBEMPC_NIGHTLY_SEED") ? 1000 : 100;
  std::printf("induction base seed %u (replay: TUBEMPC_NIGHTLY_SEED=%u)\n", base, base);
  int discarded = 0, checked = 0, nominal_failures = 0, nominal_checked = 0, states = 0;
  std::uniform_real_distribution<double> fraction(0.05, 0.20);
  for (int k = 0; k < cases; ++k) {
    const std::uint32_t seed = base + std::uint32_t(k) * 7919u;
    const verify::RandomMpcCase c = verify::random_mpc_case(seed);
    std::mt19937 rng(seed);
    const double target = fraction(rng);
    std::optional<RestrictedConstraintMpc> tube;
    Box W = c.W;
    try {
      const RestrictedConstraintMpc probe = build_hard(c, c.W, true);
      const double t0 = mpc_tightening_fraction(probe, c);
      ASSERT_GT(t0, 0.0) << c;
      const double s = target / t0;
      W = Box(c.W.lower() * s, c.W.upper() * s);
      tube.emplace(build_hard(c, W, true));
      EXPECT_NEAR(mpc_tightening_fraction(*tube, c), target, 1e-6 * target) << c;
    } catch (const DegenerateSetError&) {
      ++discarded;
      continue;
    } catch (const ConvergenceError&) {
      ++discarded;
      continue;
    } catch (const NotStabilizableError&) {
      ++discarded;
      continue;
    }
    ++checked;
    const InductionOutcome r = check_induction(*tube, c, W, seed, 12);
    EXPECT_TRUE(r.failure.empty()) << "seed " << seed << ", tube of " << target << ": " << r.failure << "\n" << c;
    EXPECT_GE(r.states, 6) << "seed " << seed << ": too few feasible sampled states";
    states += r.states;
    RestrictedConstraintMpc nominal = build_hard(c, W, false);
    const InductionOutcome rn = check_induction(nominal, c, W, seed, 12);
    ++nominal_checked;
    nominal_failures += !rn.failure.empty();
  }
  std::printf("induction: %d cases checked (%d sampled feasible states), %d discarded; without restriction %d of %d fail\n",
              checked, states, discarded, nominal_failures, nominal_checked);
  EXPECT_LT(discarded, cases / 10 + (cases % 10 != 0)) << "discard rate above 10 %";
  EXPECT_GE(nominal_failures, std::max(1, nominal_checked / 4)) << "the nominal MPC survives: the check has no teeth";
}
