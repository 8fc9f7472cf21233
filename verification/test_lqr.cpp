// lqr: the doubling DARE solver against its residual, against plain Riccati value iteration
// (a second algorithm), and its error cases.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "random_systems.hpp"
#include "tubempc/common/checks.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/examples.hpp"

using namespace tubempc;

namespace {
// Riccati value iteration P_{k+1} = A'P_kA - A'P_kB (R + B'P_kB)^{-1} B'P_kA + Q from P_0 = Q.
// Sets *converged (when given) to whether it reached a fixed point within the iteration budget.
Eigen::MatrixXd riccati_value_iteration(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                                        bool* converged = nullptr) {
  if (converged) *converged = true;
  Eigen::MatrixXd P = Q;
  for (int k = 0; k < 20000; ++k) {
    // Joseph form: a sum of positive semidefinite terms, numerically robust.
    const Eigen::MatrixXd K = -(R + B.transpose() * P * B).ldlt().solve(B.transpose() * P * A);
    const Eigen::MatrixXd AK = A + B * K;
    Eigen::MatrixXd Pn = AK.transpose() * P * AK + K.transpose() * R * K + Q;
    Pn = 0.5 * (Pn + Pn.transpose());
    if ((Pn - P).norm() <= 1e-14 * Pn.norm()) return Pn;
    P = Pn;
  }
  if (converged) *converged = false;
  return P;
}
struct Weights {
  Eigen::MatrixXd A, B, Q, R;
};
// The paper's Section 2.3 pair with Q = I, R = 0.01.
Weights section23() {
  const LtiSystem sys = examples::section23_system();
  return {sys.A(), sys.B(), Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Constant(1, 1, 0.01)};
}
}  // namespace

RC_GTEST_PROP(Lqr, DareResidualIsTinyAndAgreesWithValueIteration, (std::uint32_t seed)) {
  const int n = 1 + static_cast<int>(seed % 6), m = 1 + static_cast<int>((seed / 7) % 2);
  const auto sys = verify::random_open_loop(seed, n, m);
  RC_LOG() << "A=\n" << sys.A << "\nB=\n" << sys.B;
  const LqrSolution sol = solve_lqr(sys.A, sys.B, sys.Q, sys.R);
  RC_ASSERT(dare_relative_residual(sys.A, sys.B, sys.Q, sys.R, sol.P) <= 1e-9);
  RC_ASSERT(spectral_radius(sol.Phi) < 1.0);
  RC_ASSERT((sol.Phi - (sys.A + sys.B * sol.F)).norm() <= 1e-12 * std::max(1.0, sol.Phi.norm()));
  // The stabilising solution is unique, so residual + Schur Phi determine it; value iteration is
  // a second algorithm where it converges in its budget (it is slow when rho(Phi) is near 1).
  bool converged = false;
  const Eigen::MatrixXd Pv = riccati_value_iteration(sys.A, sys.B, sys.Q, sys.R, &converged);
  RC_CLASSIFY(converged, "value iteration converged");
  if (converged) RC_ASSERT((Pv - sol.P).norm() <= 1e-7 * std::max(1.0, sol.P.norm()));
}

// The nightly property's counterexample of seeds 20261223-25 (rapidcheck's seed 710674 of the
// generator): an unstable mode that B nearly misses makes |P| ~ 1.3e8. The doubling stops at a
// relative residual of 1.6e-8, and the refinement that re-solved P = Phi'P Phi + Q + F'RF did not
// improve it (SciPy's solve_discrete_are: 2.1e-8), so solve_lqr refused a solvable system; the
// exact P rounded to double has a residual of 2.1e-11. The defect-correction Newton step reaches
// the floor. Its P against the exact one (Newton in 60-digit arithmetic, mpmath, below): 7.4e-9
// in norm (the doubling's P: 5.1e-10, SciPy's: 2.5e-8; the residual is a backward error).
TEST(Lqr, ANearlyUncontrollableUnstableModeIsSolvedToTheResidualTolerance) {
  const auto sys = verify::random_open_loop(710674, 5, 1);
  const LqrSolution sol = solve_lqr(sys.A, sys.B, sys.Q, sys.R);
  Eigen::MatrixXd exact(5, 5);
  exact << 10579602.517175175, -1492748.6558260366, -14374206.131830195, 20235551.725136682, -25760929.640241295,
      -1492748.6558260366, 210653.2429261897, 2028184.1199669305, -2855178.278468984, 3634816.675998402,
      -14374206.131830195, 2028184.1199669305, 19529866.019227084, -27493473.342782594, 35000689.49188946,
      20235551.725136682, -2855178.278468984, -27493473.342782594, 38704446.706200264, -49272805.23248691,
      -25760929.640241295, 3634816.675998402, 35000689.49188946, -49272805.23248691, 62726940.15589986;
  EXPECT_GT(sol.P.norm(), 1e8);  // the hard case
  // The residual by this test's own formula (the DARE as written, the gain by a full solve).
  const Eigen::MatrixXd& A = sys.A;
  const Eigen::MatrixXd& B = sys.B;
  const Eigen::MatrixXd G = (sys.R + B.transpose() * sol.P * B).fullPivLu().solve(B.transpose() * sol.P * A);
  const Eigen::MatrixXd res = A.transpose() * sol.P * A - A.transpose() * sol.P * B * G + sys.Q - sol.P;
  EXPECT_LE(res.norm() / sol.P.norm(), 1e-9);
  EXPECT_LE(sol.relative_residual, 1e-9);
  EXPECT_LT(sol.spectral_radius, 1.0);
  EXPECT_LE((sol.P - exact).norm() / exact.norm(), 1e-8);
}

TEST(Lqr, PaperSection23Example) {
  const auto [A, B, Q, R] = section23();
  const LqrSolution sol = solve_lqr(A, B, Q, R);
  const Eigen::MatrixXd Pv = riccati_value_iteration(A, B, Q, R);
  EXPECT_LE((sol.P - Pv).norm(), 1e-9 * sol.P.norm());
  // F and Psi from the independent P by their defining formulas.
  const Eigen::MatrixXd Psi = R + B.transpose() * Pv * B;
  const Eigen::MatrixXd F = -Psi.inverse() * B.transpose() * Pv * A;
  EXPECT_LE((sol.F - F).norm(), 1e-8 * F.norm());
  EXPECT_NEAR(sol.Psi(0, 0), Psi(0, 0), 1e-8 * Psi(0, 0));
  EXPECT_LT(sol.spectral_radius, 1.0);
  EXPECT_LE(sol.relative_residual, 1e-9);
}

TEST(Lqr, ErrorsAreTypedAndNamed) {
  Eigen::MatrixXd A(2, 2), B(2, 1);
  A << 2, 0, 0, 0.5;  // the mode 2 is not reached by B
  B << 0, 1;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Ones(1, 1);
  try {
    solve_lqr(A, B, Q, R);
    FAIL() << "no throw";
  } catch (const NotStabilizableError& e) {
    EXPECT_NE(std::string(e.what()).find("lambda"), std::string::npos) << e.what();
  }
  B << 1, 1;
  EXPECT_THROW(solve_lqr(A, B, Q, Eigen::MatrixXd::Zero(1, 1)), InvalidValueError);
  EXPECT_THROW(solve_lqr(A, B, Q, -Eigen::MatrixXd::Ones(1, 1)), InvalidValueError);
  EXPECT_THROW(solve_lqr(A, B, -Q, R), InvalidValueError);
  EXPECT_THROW(solve_lqr(A, B, Eigen::MatrixXd::Identity(3, 3), R), DimensionError);
  EXPECT_THROW(solve_lqr(A, Eigen::MatrixXd::Ones(3, 1), Q, R), DimensionError);
  // A given gain whose closed loop is not Schur.
  try {
    closed_loop_from_gain(A, B, Eigen::MatrixXd::Zero(1, 2), Q, R);
    FAIL() << "no throw";
  } catch (const NotSchurError& e) {
    EXPECT_NE(std::string(e.what()).find("spectral radius 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(require_schur("Phi", A), NotSchurError);
}

TEST(Lqr, ClosedLoopFromGainReproducesLqrForTheLqrGain) {
  const auto [A, B, Q, R] = section23();
  const LqrSolution lqr = solve_lqr(A, B, Q, R);
  const LqrSolution given = closed_loop_from_gain(A, B, lqr.F, Q, R);
  // For the optimal gain the closed-loop cost matrix is the DARE solution.
  EXPECT_LE((given.P - lqr.P).norm(), 1e-8 * lqr.P.norm());
}
