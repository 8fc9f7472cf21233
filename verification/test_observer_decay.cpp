// The decaying disturbance model of the observer and the compensation (DESIGN §9,
// `observer.decay_time`): d_{k+1} = a d_k with a = exp(-delta / tau_d). Each part against an
// independent computation: the state shift against the one-step model and the continuous closed
// form, the compensation against two direct simulations (exact for a decaying push, and not for
// the held model on the same push), the derived W~ against direct simulations of rate-bounded
// disturbances, the log's W~ against a simulated decaying push, and the refusals by name.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "observer_fixtures.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/push.hpp"
#include "tubempc/gait/compensated_axis.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/observer/disturbance_observer.hpp"

using namespace tubempc;
using verify::Lip;
using verify::lip;
using verify::section3;

namespace {

ObserverOptions decaying(double tau) {
  ObserverOptions o;
  o.decay_time = tau;
  return o;
}

// A compensated nominal MPC of the Section 3 scenario's x axis around the model (A, B, D).
CompensatedAxis compensated(const Lip& m, const std::string& direction, const ObserverOptions& o) {
  GaitScenario s = with_push(section3(), direction, "constant+", 0.1);
  s.formulation = "nominal-mpc";
  GaitExperiment g = build_gait_experiment(s);
  return CompensatedAxis(std::move(g.x), m.A, m.B, m.D, 0.01, o);
}

}  // namespace

// (A - a I) s = D - B alpha makes x~ = x + s d obey the nominal model exactly while d decays by a
// per sample: x+ + s (a d) = A (x + s d) + B u_inner, for every push direction and decay time. For
// a continuous push on xdot_c the continuous model (A_c + lambda I) s = D_c, lambda = 1 / tau_d,
// gives s = (1, -lambda) / (omega^2 - lambda^2): the discrete shift agrees to O(lambda delta), and
// the DCM's shift s_c + s_v / omega = 1 / (omega (omega + lambda)) is smaller than the held 1/omega^2.
// An infinite tau_d is the held model, bit for bit.
TEST(ObserverDecay, TheShiftedStateObeysTheDecayingModelExactly) {
  const double omega = 3.5;
  for (const char* dir : {"eq17", "eq18", "eq19"}) {
    const Lip m = lip(omega, 0.01, dir);
    for (const double tau : {0.1, 0.5, 1.0, 5.0}) {
      const CompensatedAxis c = compensated(m, dir, decaying(tau));
      const double a = std::exp(-0.01 / tau);
      EXPECT_EQ(c.observer_model().decay(), a);
      const Eigen::Vector3d x(0.03, 0.2, -0.01);
      const double d = 0.7, u_inner = -0.4;
      const Eigen::Vector3d next = m.A * x + m.B * (u_inner - c.input_offset() * d) + m.D * d;
      const Eigen::Vector3d predicted = m.A * (x + c.state_shift() * d) + m.B * u_inner;
      EXPECT_LT((next + c.state_shift() * (a * d) - predicted).norm(), 1e-13) << dir << " tau " << tau;
      EXPECT_EQ(c.state_shift()(2), 0.0) << dir;
      if (std::string(dir) == "eq17") {
        const double lambda = 1.0 / tau, den = omega * omega - lambda * lambda;
        const double tol = 2.0 * lambda * 0.01;  // relative, O(lambda delta)
        EXPECT_NEAR(c.state_shift()(0) * den, 1.0, tol) << tau;
        EXPECT_NEAR(c.state_shift()(1) * den / -lambda, 1.0, tol) << tau;
        const double dcm = c.state_shift()(0) + c.state_shift()(1) / omega;
        EXPECT_NEAR(dcm * omega * (omega + lambda), 1.0, tol) << tau;
        EXPECT_LT(dcm, 1.0 / (omega * omega));
      }
    }
    const CompensatedAxis held = compensated(m, dir, ObserverOptions{});
    const CompensatedAxis infinite = compensated(m, dir, decaying(INFINITY));
    EXPECT_EQ(held.observer_model().decay(), 1.0);
    EXPECT_EQ(held.state_shift(), infinite.state_shift()) << dir;
    EXPECT_EQ(held.observer_model().gain(), infinite.observer_model().gain()) << dir;
    // `tubempc sets` states the decay where there is one.
    EXPECT_EQ(held.describe_restriction(0).find("tau_d"), std::string::npos);
    EXPECT_NE(compensated(m, dir, decaying(0.5)).describe_restriction(0).find("tau_d = 0.5 s"), std::string::npos);
  }
}

// Where a is the CoM's stable eigenvalue exp(-omega delta) (tau_d = 1 / omega) the shift does not
// exist: refused by name. Bad decay times in a scenario: one error naming the field and value.
TEST(ObserverDecay, ADecayTimeWithoutAShiftOrOutOfRangeIsRefusedByName) {
  const double omega = 3.5;
  const Lip m = lip(omega, 0.01, "eq19");
  try {
    compensated(m, "eq19", decaying(1.0 / omega));
    ADD_FAILURE() << "tau_d = 1/omega was accepted";
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("observer.decay_time"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(compensated(m, "eq19", decaying(1.2 / omega)));
  const std::string base = "kind: gait\nplan: {standard: straight_10}\n";
  for (const char* bad : {"0", "-1", "abc"}) {
    try {
      parse_gait_scenario(base + "observer: {decay_time: " + bad + "}\n");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("observer.decay_time"), std::string::npos) << e.what();
      if (std::string(bad) != "abc") {
        EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_EQ(parse_gait_scenario(base + "observer: {decay_time: 0.75}\n").observer.decay_time, 0.75);
  EXPECT_EQ(parse_gait_scenario(base + "observer: {decay_time: .inf}\n").observer.decay_time, INFINITY);
  EXPECT_EQ(parse_gait_scenario(base).observer.decay_time, INFINITY);
}

// The compensation is exact for a known decaying push: with the observer started at the push
// (observer.initial_estimate = d_0) and the plant's push d_k = a^k d_0, the estimate follows it,
// and the pushed LIP started leaning, x_0 = x_ref,0 - s d_0, has the ZMP of the unpushed LIP under
// the inner controller, sample for sample. The held model on the same push does not: the
// comparison discriminates. Two direct simulations per case, every push direction, both MPC
// families.
TEST(ObserverDecay, AKnownDecayingPushIsCompensatedExactlyAndTheHeldModelIsNot) {
  const double push = 0.3, tau = 0.5;
  for (const char* dir : {"eq17", "eq18", "eq19"}) {
    for (const char* inner : {"nominal-mpc", "nominal-is-mpc"}) {
      const std::string compensated_key = std::string(inner) == "nominal-mpc" ? "compensated-mpc" : "compensated-is-mpc";
      double zmp_error[2] = {0, 0};
      for (const bool held : {false, true}) {
        GaitScenario sc = with_push(section3(), dir, "constant+", push);
        sc.observer.initial_estimate = push;
        if (!held) sc.observer.decay_time = tau;
        sc.formulation = compensated_key;
        GaitExperiment gp = build_gait_experiment(sc);
        sc.formulation = inner;
        GaitExperiment gn = build_gait_experiment(sc);
        const Lip m = lip(gp.plant.omega, sc.delta, dir);
        const double a = std::exp(-sc.delta / tau);
        auto& c = dynamic_cast<CompensatedAxis&>(gp.axis(1));
        const Eigen::Vector3d shift = c.state_shift();
        Eigen::Vector3d xp = gn.axis(1).reference_states().row(0).transpose() - shift * push;
        Eigen::Vector3d xn = gn.axis(1).reference_states().row(0).transpose();
        double d = push, zmp = 0.0, estimate = 0.0;
        for (int k = 0; k + 1 < gp.plan.samples; ++k) {
          const double up = c.step(k, xp).input, un = gn.axis(1).step(k, xn).input;
          estimate = std::max(estimate, std::abs(c.estimate() - d));
          xp = m.A * xp + m.B * up + m.D * d;
          xn = m.A * xn + m.B * un;
          d *= a;
          zmp = std::max(zmp, std::abs(xp(2) - xn(2)));
        }
        zmp_error[held] = zmp;
        if (!held) {
          EXPECT_LT(estimate, 1e-9) << dir << " " << inner;
        }
      }
      EXPECT_LT(zmp_error[0], 1e-9) << dir << " " << inner;
      EXPECT_GT(zmp_error[1], 1e-4) << dir << " " << inner << ": the held model compensates a decaying push as well";
    }
  }
}

// The derived W~ (no tube.deviation stated): b = max over i < N of a^i (min(i rbar, width W) + ebar)
// + (1 - a^i) |w|max, ebar = ebar(a rbar + (1 - a) |w|max). Against direct simulations: the LIP held by an LQR, pushed by a
// disturbance with |w| <= |w|max and |w_{k+1} - w_k| <= rbar, the observer started exactly; every
// deviation w_{k+i} - a^i d^_k of the prediction, i < N, lies within b. The hard cases: the
// disturbance constant at the bound (the decayed prediction falls short of it by (1 - a^i) |w|max,
// the term a held model has not), ramps at the rate bound between the bounds, a random walk.
RC_GTEST_PROP(ObserverDecay, TheDerivedDeviationBoundHoldsForEveryRateBoundedDisturbance, ()) {
  GaitScenario s = section3();
  s.formulation = "compensated-lqr-tube";
  s.observer.decay_time = *rc::gen::element(0.15, 0.5, 1.0, 3.0, 20.0);
  s.observer.rate_bound = std::pow(10.0, *rc::gen::inRange(-500, -150) / 100.0);
  const GaitExperiment g = build_gait_experiment(s);
  const double b = g.tube_deviation[1].upper, wmax = s.axis[1].upper, rbar = s.observer.rate_bound;
  RC_ASSERT(g.tube_deviation[1].lower == -b);
  const Lip m = lip(s.omega(), s.delta, "eq19");
  const DisturbanceObserverModel model(m.A, m.B, g.tube_disturbance[1].D, s.delta, s.observer);
  const double a = model.decay();
  const int N = s.horizon, K = 6 * N;
  const int kind = *rc::gen::inRange(0, 3);
  const double sign = *rc::gen::element(-1.0, 1.0);
  std::vector<double> w(size_t(K + N));
  double v = kind == 0 ? sign * wmax : sign * wmax * *rc::gen::inRange(-100, 101) / 100.0;
  double direction = sign;
  for (size_t k = 0; k < w.size(); ++k) {
    w[k] = v;
    if (kind == 1) {
      if (std::abs(v + direction * rbar) > wmax) direction = -direction;
      v += direction * rbar;
    } else if (kind == 2) {
      v = std::clamp(v + rbar * (2.0 * *rc::gen::inRange(0, 1001) / 1000.0 - 1.0), -wmax, wmax);
    }
  }
  const LqrSolution lqr = solve_lqr(m.A, m.B, Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Constant(1, 1, 0.01));
  DisturbanceObserver obs(model);
  Eigen::Vector3d x(0.01, -0.02, 0.005);
  obs.reset(x, w[0]);
  double worst = 0.0, estimate = w[0];
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < N; ++i) worst = std::max(worst, std::abs(w[size_t(k + i)] - std::pow(a, i) * estimate));
    const double u = lqr.F.row(0).dot(x);
    x = m.A * x + m.B * u + model.D() * w[size_t(k)];
    estimate = obs.update(u, x);
  }
  RC_ASSERT(worst <= b * (1 + 1e-9));
  // The closed form, term by term (the same numbers the tube is built for).
  const double ebar = model.steady_error_bound(a * rbar + (1 - a) * wmax);
  double expected = 0.0;
  for (int i = 0; i < N; ++i)
    expected = std::max(expected, std::pow(a, i) * (std::min(i * rbar, s.axis[1].upper - s.axis[1].lower) + ebar) +
                                      (1 - std::pow(a, i)) * wmax);
  RC_ASSERT(std::abs(b - expected) <= 1e-12);
}

// W~ from a log with the decaying model: under a push that decays as the model says, the
// prediction a^i d^_k is the push itself once the observer has settled, so W~ shrinks to within
// 5 % of the push, while the disturbance's own range W is most of the push.
TEST(ObserverDecay, TheDeviationOfALogShrinksForAPushThatDecaysAsTheModelSays) {
  const double push = 0.3, tau = 1.0, dt = 0.01;
  const Lip m = lip(3.5, dt, "eq19");
  const DisturbanceObserverModel model(m.A, m.B, m.D, dt, decaying(tau));
  const LqrSolution lqr = solve_lqr(m.A, m.B, Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Constant(1, 1, 0.01));
  std::vector<Eigen::Vector3d> states{Eigen::Vector3d(0.01, 0.0, 0.0)};
  std::vector<double> inputs;
  double d = push;
  for (int k = 0; k < 300; ++k) {
    const double u = lqr.F.row(0).dot(states.back());
    inputs.push_back(u);
    states.push_back(m.A * states.back() + m.B * u + m.D * d);
    d *= model.decay();
  }
  const HeldEstimateDeviation r = held_estimate_deviation(model, states, inputs, 100);
  EXPECT_GT(r.w_upper - r.w_lower, 0.5 * push);
  EXPECT_LT(std::max(-r.lower, r.upper), 0.05 * push) << "W~ [" << r.lower << ", " << r.upper << "]";
}
