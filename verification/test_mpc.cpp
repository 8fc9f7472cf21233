// mpc: the restricted-constraint MPC of DESIGN §2 and the reproduction of the paper's
// Section 2.3 (Figures 1-3) from the scenario file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"
#include "tubempc/sim/closed_loop.hpp"

using namespace tubempc;

namespace {
Scenario section23() { return load_scenario(TUBEMPC_SOURCE_DIR "/datasets/scenarios/section2_3.yaml"); }

Eigen::MatrixXd power(const Eigen::MatrixXd& A, int k) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  for (int i = 0; i < k; ++i) P = A * P;
  return P;
}
}  // namespace

TEST(RestrictedMpc, PaperEq41RouteThroughOpenLoopGivesTheSameRows) {
  const Scenario s = section23();
  RestrictedConstraintMpc mpc = scenario_mpc(s);
  const Eigen::MatrixXd &A = s.system.A(), &B = s.system.B(), &C = s.system.C();
  const int N = s.mpc.horizon;
  // Eq. 35/41 corrected: y_n = C A^n x0 + sum_{i<n} C A^{n-1-i} B u_i with u = Tu x0 + Su c.
  Eigen::MatrixXd SC = Eigen::MatrixXd::Zero(N, N), TC(N, 2);
  for (int r = 0; r < N; ++r) {
    TC.row(r) = C * power(A, r + 1);
    for (int i = 0; i <= r; ++i) SC(r, i) = (C * power(A, r - i) * B)(0, 0);
  }
  const Eigen::MatrixXd rows_c = SC * mpc.Su(), rows_x = TC + SC * mpc.Tu();
  Eigen::MatrixXd CS(N, N), CT(N, 2);
  for (int r = 0; r < N; ++r) {
    CS.row(r) = C * mpc.S().middleRows(r * 2, 2);
    CT.row(r) = C * mpc.T().middleRows(r * 2, 2);
  }
  EXPECT_LE((rows_c - CS).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, CS.cwiseAbs().maxCoeff()));
  EXPECT_LE((rows_x - CT).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, CT.cwiseAbs().maxCoeff()));
}

TEST(RestrictedMpc, RestrictedBoundsMatchTheExplicitReachableSets) {
  const Scenario s = section23();
  RestrictedConstraintMpc mpc = scenario_mpc(s);
  const Eigen::VectorXd c = s.system.C().row(0).transpose(), f = mpc.lqr().F.row(0).transpose();
  for (int n = 0; n <= s.mpc.horizon; ++n) {
    const Zonotope Rn = mpc.reachable_sets().set(n);  // generators Phi^k D_i wbar_i
    EXPECT_NEAR(mpc.output_bounds().upper(n, 0), 2.0 - Rn.support(c), 1e-12);
    EXPECT_NEAR(mpc.output_bounds().lower(n, 0), 0.05 + Rn.support(-c), 1e-12);
    EXPECT_NEAR(mpc.input_bounds().upper(n, 0), 1.0 - Rn.support(f), 1e-12);
  }
}

TEST(Reproduction, Figure1NominalMpcViolatesTheOutputConstraint) {
  const Scenario s = section23();
  for (DisturbanceKind kind : {DisturbanceKind::kRandom, DisturbanceKind::kAdversarial, DisturbanceKind::kConstantVertex}) {
    RestrictedConstraintMpc mpc = scenario_mpc(s, false);
    DisturbanceGenerator gen(s.disturbance, {kind, 1, 0});
    const ClosedLoopResult r = simulate_closed_loop(mpc, s.x0, 200, gen);
    EXPECT_GT(r.summary.output_violations, 10) << to_string(kind);
    EXPECT_LT(r.summary.worst_output_margin, -0.1) << to_string(kind);
  }
}

TEST(Reproduction, Figure2RestrictedMpcNeverViolatesUnderEveryGenerator) {
  const Scenario s = section23();
  int cases = 0;
  for (DisturbanceKind kind : {DisturbanceKind::kZero, DisturbanceKind::kConstantVertex, DisturbanceKind::kFlip,
                               DisturbanceKind::kRandom, DisturbanceKind::kAdversarial}) {
    for (int v = 0; v < 4; ++v) {
      for (std::uint32_t seed : {1u, 2u, 3u}) {
        RestrictedConstraintMpc mpc = scenario_mpc(s, true);
        DisturbanceGenerator gen(s.disturbance, {kind, seed, v});
        const ClosedLoopResult r = simulate_closed_loop(mpc, s.x0, 200, gen);
        EXPECT_EQ(r.summary.output_violations, 0) << to_string(kind) << " vertex " << v << " seed " << seed;
        EXPECT_EQ(r.summary.input_violations, 0) << to_string(kind) << " vertex " << v;
        EXPECT_EQ(r.summary.infeasible_steps, 0) << to_string(kind) << " vertex " << v << ": " << r.summary.first_infeasibility;
        // Settles inside [0.05, 2]: the last 100 outputs all inside.
        for (size_t k = 100; k < r.log.size(); ++k) {
          EXPECT_GE(r.log[k].y(0), 0.05 - 1e-9);
          EXPECT_LE(r.log[k].y(0), 2.0 + 1e-9);
        }
        ++cases;
        if (kind == DisturbanceKind::kZero || kind == DisturbanceKind::kAdversarial) break;
      }
    }
  }
  EXPECT_GT(cases, 20);
}

TEST(Reproduction, Figure3RestrictionIsLimitedByRinf) {
  const Scenario s = section23();
  for (double r : {0.01, 0.1, 1.0}) {
    const LqrSolution l = solve_lqr(s.system.A(), s.system.B(), Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Constant(1, 1, r));
    const ReachableSetSequence R(l.Phi, s.system.D(), s.disturbance);
    const RestrictedBounds b = restricted_bounds(R, s.system.C(), s.output.lower, s.output.upper, 60);
    const RinfApproximation F = approximate_minimal_rpi(l.Phi, s.system.D(), s.disturbance, {1e-8});
    const double limit = 2.0 - F.set.support(s.system.C().row(0).transpose());
    for (int n = 0; n < 60; ++n) EXPECT_GE(b.upper(n, 0), b.upper(n + 1, 0));  // shrinking
    EXPECT_GE(b.upper(60, 0), limit - 1e-12);          // never below the R_inf limit
    EXPECT_LE(b.upper(60, 0) - limit, 1e-7);           // and converging to it
  }
}

TEST(RestrictedMpc, TerminalTailNeedsAnInteriorTargetAndIsComputedWithOne) {
  Scenario s = section23();
  // Y = [0.05, 2] excludes the origin: the c = 0 tail about the origin is rejected, naming the row.
  try {
    scenario_mpc(s, true, true);
    FAIL();
  } catch (const DegenerateSetError& e) {
    EXPECT_NE(std::string(e.what()).find("output 0 lower"), std::string::npos) << e.what();
  }
  // With a target output inside Y (-) C R_inf the determination index is found.
  s.target_output = Eigen::VectorXd::Constant(1, 1.0);
  RestrictedConstraintMpc mpc = scenario_mpc(s, true, true);
  EXPECT_GE(mpc.terminal_index(), 0);
  DisturbanceGenerator gen(s.disturbance, {DisturbanceKind::kAdversarial, 1, 0});
  const ClosedLoopResult r = simulate_closed_loop(mpc, s.x0, 200, gen);
  EXPECT_EQ(r.summary.infeasible_steps, 0) << r.summary.first_infeasibility;
  EXPECT_EQ(r.summary.output_violations, 0);
}

TEST(RestrictedMpc, BadInputIsReportedNotCrashed) {
  Scenario s = section23();
  // An initial state from which the QP is infeasible: a status naming the constraint.
  {
    RestrictedConstraintMpc mpc = scenario_mpc(s);
    DisturbanceGenerator gen(s.disturbance, {DisturbanceKind::kZero, 1, 0});
    const ClosedLoopResult r = simulate_closed_loop(mpc, Eigen::Vector2d(5.0, 5.0), 3, gen);
    EXPECT_TRUE(r.summary.infeasible_initial_state);
    EXPECT_EQ(r.log[0].status, MpcStatus::kInfeasibleInitialState);
    EXPECT_NE(r.summary.first_infeasibility.find("constraint row"), std::string::npos) << r.summary.first_infeasibility;
  }
  // A given gain whose Phi is not Schur.
  s.feedback = Eigen::RowVector2d(0.0, 0.0);
  EXPECT_THROW(scenario_mpc(s), NotSchurError);
  // A restriction that empties the output set inside the horizon: the step index is named.
  s = section23();
  s.disturbance = Box::symmetric(2, 0.9);
  try {
    scenario_mpc(s);
    FAIL();
  } catch (const DegenerateSetError& e) {
    EXPECT_NE(std::string(e.what()).find("prediction step"), std::string::npos) << e.what();
  }
}

TEST(ClosedLoop, StateConstraintsAreCountedOnTheTrueSystem) {
  Scenario s = section23();
  // x2 <= -0.4 is violated at x0 = [1, -0.5] + one step of any input: the summary must see it.
  s.state = Bounds{Eigen::Vector2d(-10, -10), Eigen::Vector2d(10, -0.4)};
  RestrictedConstraintMpc mpc = scenario_mpc(s, false);
  DisturbanceGenerator gen(s.disturbance, {DisturbanceKind::kZero, 1, 0});
  const ClosedLoopResult r = simulate_closed_loop(mpc, s.x0, 20, gen);
  EXPECT_GT(r.summary.state_violations, 0);
  EXPECT_LT(r.summary.worst_state_margin, 0.0);
  // Without state constraints the margin stays unbounded and nothing is counted.
  RestrictedConstraintMpc free = scenario_mpc(section23(), false);
  DisturbanceGenerator gen2(s.disturbance, {DisturbanceKind::kZero, 1, 0});
  const ClosedLoopResult r2 = simulate_closed_loop(free, s.x0, 20, gen2);
  EXPECT_EQ(r2.summary.state_violations, 0);
  EXPECT_TRUE(std::isinf(r2.summary.worst_state_margin));
}

// The generators by name and by value: flip changes sign every sample, square every half period
// (from the vertex given), and the old name 'alternating' is refused with the way out.
TEST(Disturbance, FlipAndSquareAreWhatTheyAreNamedAndAlternatingIsRefused) {
  const Box W(Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5));
  DisturbanceOptions flip{DisturbanceKind::kFlip, 1, 1};
  DisturbanceOptions square{DisturbanceKind::kSquare, 1, 1};
  square.square_period = 6;
  DisturbanceGenerator f(W, flip), q(W, square);
  const auto none = [](const Eigen::VectorXd&) { return 0.0; };
  const double want_square[12] = {0.5, 0.5, 0.5, -0.5, -0.5, -0.5, 0.5, 0.5, 0.5, -0.5, -0.5, -0.5};
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(f.next(k, none)(0), k % 2 == 0 ? 0.5 : -0.5) << "flip, sample " << k;
    EXPECT_EQ(q.next(k, none)(0), want_square[k]) << "square, sample " << k;
  }
  EXPECT_EQ(parse_disturbance_kind("flip"), DisturbanceKind::kFlip);
  EXPECT_EQ(parse_disturbance_kind("square"), DisturbanceKind::kSquare);
  try {
    parse_disturbance_kind("alternating");
    ADD_FAILURE() << "'alternating' was accepted";
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("now 'flip'"), std::string::npos) << e.what();
  }
  square.square_period = 5;
  EXPECT_THROW(DisturbanceGenerator(W, square), InvalidValueError);
}

// Two cells of the Section 2.3 claim map of `reproduce`, by direct closed loops: under the
// adversary at the paper's |w| <= 0.2 (N = 20) the restricted MPC keeps Y and U and the nominal
// one violates Y; at three times that W the restriction is empty (the map's "only the nominal").
TEST(Reproduction, Section23ClaimHoldsUnderTheAdversaryAndTheRestrictionEmptiesAtThreeTimesW) {
  Scenario s = section23();
  s.mpc.horizon = 20;
  for (int restricted = 0; restricted < 2; ++restricted) {
    RestrictedConstraintMpc mpc = scenario_mpc(s, restricted == 1);
    DisturbanceGenerator gen(s.disturbance, {DisturbanceKind::kAdversarial, 1, 3});
    const ClosedLoopSummary m = simulate_closed_loop(mpc, s.x0, 200, gen).summary;
    if (restricted) {
      EXPECT_EQ(m.output_violations + m.input_violations + m.infeasible_steps, 0);
    } else {
      EXPECT_GT(m.output_violations, 0);
    }
  }
  Scenario big = s;
  big.disturbance = Box(s.disturbance.lower() * 3.0, s.disturbance.upper() * 3.0);
  EXPECT_THROW(scenario_mpc(big, true), DegenerateSetError);
  EXPECT_NO_THROW(scenario_mpc(big, false));
}

// The closed loop's violation counts against an independent recount from the logged trajectory,
// on runs that violate by a little: the nominal MPC under the constant lower vertex of W scaled
// by f, f found by bisection so that the worst output violation lies between 1e-6 and 1e-3 (a
// count with a looser threshold, 1e-3 say, would miss every one of these).
TEST(ClosedLoop, ViolationCountsEqualARecountFromTheLogForViolationsOf1e6To1e3) {
  const Scenario base = section23();
  auto run = [&](double f) {
    Scenario s = base;
    s.disturbance = Box(f * base.disturbance.lower(), f * base.disturbance.upper());
    RestrictedConstraintMpc mpc = scenario_mpc(s, false);
    DisturbanceGenerator gen(s.disturbance, {DisturbanceKind::kConstantVertex, 1, 0});
    return simulate_closed_loop(mpc, s.x0, 200, gen);
  };
  // The recount: every logged sample against the scenario's own Y, U, X (not the MPC's copies).
  auto outside = [](const Bounds& b, const Eigen::VectorXd& v) {
    if (b.empty()) return 0.0;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < v.size(); ++i) worst = std::max({worst, b.lower(i) - v(i), v(i) - b.upper(i)});
    return worst;
  };
  double lo = 0.0, hi = 1.0;
  ASSERT_LT(run(hi).summary.worst_output_margin, -1e-3) << "the full W must violate";
  ASSERT_GE(run(lo).summary.worst_output_margin, 0.0);
  for (int targets = 0; targets < 3; ++targets) {
    const double goal = targets == 0 ? 1e-6 * 3 : targets == 1 ? 3e-5 : 5e-4;  // worst violation sought
    double a = lo, b = hi;
    for (int it = 0; it < 60; ++it) {
      const double m = 0.5 * (a + b);
      (-run(m).summary.worst_output_margin < goal ? a : b) = m;
    }
    const ClosedLoopResult r = run(b);
    int out = 0, in = 0, st = 0;
    double worst = 0.0;
    for (const ClosedLoopStep& s : r.log) {
      const double vy = outside(base.output, s.y), vu = outside(base.input, s.u), vx = outside(base.state, s.x);
      worst = std::max(worst, vy);
      out += vy > 1e-9;
      in += vu > 1e-9;
      st += vx > 1e-9;
    }
    std::printf("f = %.9f: worst output violation %.3g, %d output / %d input / %d state violations\n", b, worst, out, in, st);
    ASSERT_GT(worst, 1e-6);
    ASSERT_LT(worst, 1e-3);
    EXPECT_GE(out, 1);
    EXPECT_EQ(r.summary.output_violations, out);
    EXPECT_EQ(r.summary.input_violations, in);
    EXPECT_EQ(r.summary.state_violations, st);
    EXPECT_NEAR(-r.summary.worst_output_margin, worst, 1e-12);
  }
}
