// model: exact ZOH against the closed-form LIP (DESIGN §3) and against a fine RK4 integration.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <random>

#include "tubempc/common/errors.hpp"
#include "tubempc/model/lti_system.hpp"

using namespace tubempc;

namespace {
// RK4 of xdot = A x + B u + D w with u, w held over dt, `steps` sub-steps.
Eigen::VectorXd integrate_rk4(const LtiSystem& c, const Eigen::VectorXd& x0, const Eigen::VectorXd& u,
                              const Eigen::VectorXd& w, double dt, int steps) {
  auto f = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return c.A() * x + c.B() * u + c.D() * w; };
  Eigen::VectorXd x = x0;
  const double h = dt / steps;
  for (int i = 0; i < steps; ++i) {
    const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}
}  // namespace

RC_GTEST_PROP(Model, ZohOfLipEqualsClosedForm, (std::uint32_t seed)) {
  std::mt19937 rng(seed);
  const double h = std::uniform_real_distribution<double>(0.3, 1.2)(rng);
  const double dt = std::uniform_real_distribution<double>(0.001, 0.2)(rng);
  const double omega = lip_omega(9.81, h);
  Eigen::MatrixXd Dc(3, 2);
  Dc << 0, 0, 1, 0, 0, 1;  // paper eq. 18 style: disturbance on xdot_c and on x_z
  const LtiSystem zoh = discretize_zoh(lip_continuous(omega, Dc), dt);
  const LtiSystem closed = lip_discrete_closed_form(omega, dt, zoh.D());
  RC_LOG() << "omega=" << omega << " dt=" << dt;
  const double scale = std::max(1.0, closed.A().cwiseAbs().maxCoeff());
  RC_ASSERT((zoh.A() - closed.A()).cwiseAbs().maxCoeff() <= 1e-12 * scale);
  RC_ASSERT((zoh.B() - closed.B()).cwiseAbs().maxCoeff() <= 1e-12 * scale);
  RC_ASSERT(zoh.sample_time() == dt);
}

TEST(Model, LipDisturbanceDiscretisationMatchesIntegral) {
  // D_d = int_0^dt e^{A tau} d tau D for D = [0;1;0]: closed form [ (ch-1)/w^2 ; sh/w ; 0 ].
  const double omega = lip_omega(9.81, 0.8), dt = 0.05;
  const LtiSystem zoh = discretize_zoh(lip_continuous(omega, Eigen::Vector3d(0, 1, 0)), dt);
  const double ch = std::cosh(omega * dt), sh = std::sinh(omega * dt);
  EXPECT_NEAR(zoh.D()(0, 0), (ch - 1) / (omega * omega), 1e-14);
  EXPECT_NEAR(zoh.D()(1, 0), sh / omega, 1e-14);
  EXPECT_NEAR(zoh.D()(2, 0), 0.0, 1e-15);
}

RC_GTEST_PROP(Model, ZohMatchesFineIntegration, (std::uint32_t seed)) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n = 1 + static_cast<int>(seed % 6), m = 1 + static_cast<int>(seed % 2), p = 1 + static_cast<int>(seed % 3);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) M(i, j) = u(rng);
    return M;
  };
  const LtiSystem c(rnd(n, n), rnd(n, m), rnd(1, n), rnd(n, p), TimeDomain::kContinuous);
  const double dt = 0.05 + 0.2 * (u(rng) + 1);
  const LtiSystem d = discretize_zoh(c, dt);
  const Eigen::VectorXd x0 = rnd(n, 1), uu = rnd(m, 1), ww = rnd(p, 1);
  const Eigen::VectorXd exact = d.A() * x0 + d.B() * uu + d.D() * ww;
  const Eigen::VectorXd rk = integrate_rk4(c, x0, uu, ww, dt, 2000);
  RC_LOG() << "A=\n" << c.A() << "\ndt=" << dt;
  RC_ASSERT((exact - rk).norm() <= 1e-10 * std::max(1.0, exact.norm()));
}

TEST(Model, BadInputIsATypedErrorNamingTheArgument) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2), B = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd C = Eigen::MatrixXd::Ones(1, 2), D = Eigen::MatrixXd::Identity(2, 2);
  try {
    LtiSystem(A, Eigen::MatrixXd::Ones(3, 1), C, D, TimeDomain::kDiscrete, 1.0);
    FAIL() << "no throw";
  } catch (const DimensionError& e) {
    EXPECT_NE(std::string(e.what()).find("B (3x1)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LtiSystem(Eigen::MatrixXd::Ones(2, 3), B, C, D, TimeDomain::kDiscrete), DimensionError);
  EXPECT_THROW(LtiSystem(A, B, Eigen::MatrixXd::Ones(1, 3), D, TimeDomain::kDiscrete), DimensionError);
  EXPECT_THROW(LtiSystem(A, B, C, Eigen::MatrixXd::Ones(3, 1), TimeDomain::kDiscrete), DimensionError);
  Eigen::MatrixXd An = A;
  An(1, 0) = std::nan("");
  try {
    LtiSystem(An, B, C, D, TimeDomain::kDiscrete);
    FAIL() << "no throw";
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("A(1,0)"), std::string::npos) << e.what();
  }
  const LtiSystem c(A, B, C, D, TimeDomain::kContinuous);
  EXPECT_THROW(discretize_zoh(c, 0.0), InvalidValueError);
  EXPECT_THROW(discretize_zoh(c, -1.0), InvalidValueError);
  EXPECT_THROW(discretize_zoh(discretize_zoh(c, 0.1), 0.1), InvalidValueError);
  EXPECT_THROW(lip_omega(9.81, 0.0), InvalidValueError);
  EXPECT_THROW(lip_omega(-1.0, 0.8), InvalidValueError);
  EXPECT_THROW(lip_discrete_closed_form(3.0, std::numeric_limits<double>::infinity(), Eigen::Vector3d(0, 1, 0)),
               InvalidValueError);
}
