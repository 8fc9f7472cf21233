// The disturbance observer and the compensated formulations (DESIGN §9, issue 33), each checked
// against an independent computation: the gain against the filter's Riccati recursion iterated
// to its fixed point, the settling time and the error bound against direct simulations of the
// LIP, the state shift against the closed form of a continuous push and the exact one-step model,
// and the claim (a compensated tube holds a constant push where the uncompensated restriction is
// empty) by direct closed loops.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "observer_fixtures.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/push.hpp"
#include "tubempc/gait/balance.hpp"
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

}  // namespace

// K from the DARE on the dual pair equals the gain of the filter's Riccati recursion
// P+ = A P A' - A P C'(C P C' + V)^{-1} C P A' + Q iterated from P = Q until it stops moving.
TEST(Observer, TheGainIsTheFixedPointOfTheFilterRiccatiRecursion) {
  for (const char* dir : {"eq17", "eq18", "eq19"}) {
    for (bool velocity : {true, false}) {
      const Lip m = lip(3.5, 0.01, dir);
      ObserverOptions o;
      o.measure_velocity = velocity;
      const DisturbanceObserverModel obs(m.A, m.B, m.D, 0.01, o);
      Eigen::Matrix4d Aa = Eigen::Matrix4d::Zero();
      Aa.topLeftCorner<3, 3>() = m.A;
      Aa.block<3, 1>(0, 3) = m.D;
      Aa(3, 3) = 1;
      const int rows = velocity ? 3 : 2;
      Eigen::MatrixXd C = Eigen::MatrixXd::Zero(rows, 4), V = Eigen::MatrixXd::Zero(rows, rows);
      C(0, 0) = 1;
      V(0, 0) = o.position_std * o.position_std;
      if (velocity) {
        C(1, 1) = 1;
        V(1, 1) = o.velocity_std * o.velocity_std;
      }
      C(rows - 1, 2) = 1;
      V(rows - 1, rows - 1) = o.zmp_std * o.zmp_std;
      const Eigen::Vector4d q(o.position_process_std, o.velocity_process_std, o.zmp_process_std, o.disturbance_rate_std);
      const Eigen::Matrix4d Q = q.cwiseProduct(q).asDiagonal();
      Eigen::Matrix4d P = Q;
      int it = 0;
      for (; it < 2000000; ++it) {
        const Eigen::MatrixXd S = C * P * C.transpose() + V;
        const Eigen::Matrix4d next = Aa * P * Aa.transpose() - Aa * P * C.transpose() * S.inverse() * C * P * Aa.transpose() + Q;
        const double change = (next - P).norm() / next.norm();
        P = next;
        if (change < 1e-15) break;
      }
      const Eigen::MatrixXd K = P * C.transpose() * (C * P * C.transpose() + V).inverse();
      EXPECT_LT((K - obs.gain()).norm(), 1e-8 * K.norm()) << dir << (velocity ? " with" : " without") << " the velocity, "
                                                          << it << " iterations";
      EXPECT_LT(obs.spectral_radius(), 1.0);
    }
  }
}

// On the LIP under a constant push on both axes, the estimate of the compensated MPC's observer
// is within 5 % of the push from the stated settling time on, and not yet one sample before it.
TEST(Observer, TheEstimateOfAConstantPushSettlesAtTheStatedTime) {
  for (const char* dir : {"eq19", "eq17"}) {
    const double push = 0.5;
    GaitScenario s = with_push(section3(), dir, "constant+", push);
    s.formulation = "compensated-mpc";
    GaitExperiment g = build_gait_experiment(s);
    auto& cx = dynamic_cast<CompensatedAxis&>(*g.x);
    const double settle = cx.observer_model().settling_time(0.05);
    const int ks = int(std::lround(settle / s.delta));
    ASSERT_GT(ks, 1);
    ASSERT_LT(ks + 50, g.plan.samples);
    const Lip m = lip(g.plant.omega, s.delta, dir);
    Eigen::Vector3d x = g.x->reference_states().row(0).transpose();
    double worst_after = 0.0, before = 0.0;
    for (int k = 0; k < ks + 50; ++k) {
      const double u = cx.step(k, x).input;
      const double err = std::abs(cx.estimate() - push) / push;
      if (k >= ks) worst_after = std::max(worst_after, err);
      if (k == ks - 1) before = err;
      x = m.A * x + m.B * u + m.D * push;
    }
    EXPECT_LE(worst_after, 0.05) << dir << ": settling " << settle << " s";
    EXPECT_GT(before, 0.05) << dir << ": the stated time is not the first one";
    // The estimate of a constant push: what the default design gives (DESIGN §9).
    EXPECT_LT(settle, 0.5) << dir;
  }
}

// The error bound: for any disturbance whose rate is within rbar, an exactly initialised observer's
// error never exceeds ebar(rbar); a rate sequence chosen from the error dynamics comes within 1 %.
RC_GTEST_PROP(Observer, TheErrorStaysWithinTheDerivedBoundForAnyBoundedRate, ()) {
  const double h = *rc::gen::inRange(500, 1200) / 1000.0;
  const double omega = std::sqrt(9.81 / h);
  const std::string dir = *rc::gen::element<std::string>("eq17", "eq18", "eq19");
  ObserverOptions o;
  o.disturbance_rate_std = std::pow(10.0, *rc::gen::inRange(-300, 100) / 100.0);
  o.position_std = std::pow(10.0, *rc::gen::inRange(-400, -200) / 100.0);
  o.zmp_std = std::pow(10.0, *rc::gen::inRange(-400, -200) / 100.0);
  o.measure_velocity = *rc::gen::arbitrary<bool>();
  const double rbar = *rc::gen::inRange(1, 1000) / 1000.0;
  const Lip m = lip(omega, 0.01, dir);
  const DisturbanceObserverModel model(m.A, m.B, m.D, 0.01, o);
  const double ebar = model.steady_error_bound(rbar);
  // The hard cases: the rate at its bound with the sign that builds the error up (the worst
  // sequence for the last sample), a bang-bang rate, a random rate, a constant disturbance.
  const int kind = *rc::gen::inRange(0, 4);
  const int K = 600;
  std::vector<double> rate(K, 0.0);
  const Eigen::Vector4d G = Eigen::Vector4d::UnitW();
  Eigen::Matrix4d power = Eigen::Matrix4d::Identity();
  for (int n = 0; n < K; ++n) {
    if (kind == 0) rate[size_t(K - 1 - n)] = (power * G)(3) >= 0 ? rbar : -rbar;  // r_{K-1-n} meets M^n at sample K
    if (kind == 1) rate[size_t(n)] = (n / 7) % 2 == 0 ? rbar : -rbar;
    if (kind == 2) rate[size_t(n)] = rbar * (2.0 * *rc::gen::inRange(0, 1001) / 1000.0 - 1.0);
    power = model.error_dynamics() * power;
  }
  // The plant held near the origin by an LQR (the open-loop LIP diverges, and with it the rounding
  // of the measured state).
  const LqrSolution lqr = solve_lqr(m.A, m.B, Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Constant(1, 1, 0.01));
  DisturbanceObserver obs(model);
  Eigen::Vector3d x(0.01, -0.02, 0.005);
  double d = *rc::gen::inRange(-100, 100) / 100.0;
  obs.reset(x, d);
  double worst = 0.0, last = 0.0;
  for (int k = 0; k < K; ++k) {
    const double u = lqr.F.row(0).dot(x) + 0.1 * std::sin(0.05 * k);
    x = m.A * x + m.B * u + m.D * d;
    d += rate[size_t(k)];
    const double est = obs.update(u, x);
    last = std::abs(d - est);
    worst = std::max(worst, last);
  }
  RC_ASSERT(worst <= ebar * (1 + 1e-9) + 1e-12);
  if (kind == 0) RC_ASSERT(last >= 0.99 * ebar);
  if (kind == 3) RC_ASSERT(worst <= 1e-9);
}

// The compensation's shift: (A - I) s = D - B alpha makes x~ = x + s d obey the nominal model
// exactly under a constant d, for every push direction; for a continuous push on xdot_c it is the
// closed form s = (1 / omega^2, 0, 0) (the CoM leans by d / omega^2).
TEST(Compensation, TheShiftedStateObeysTheNominalModelUnderAConstantPush) {
  const double omega = 3.5;
  for (const char* dir : {"eq17", "eq18", "eq19"}) {
    const Lip m = lip(omega, 0.01, dir);
    std::unique_ptr<GaitAxisController> inner;
    GaitScenario s = with_push(section3(), dir, "constant+", 0.1);
    s.formulation = "nominal-mpc";
    GaitExperiment g = build_gait_experiment(s);
    const CompensatedAxis c(std::move(g.x), m.A, m.B, m.D, 0.01, ObserverOptions{});
    const Eigen::Vector3d x(0.03, 0.2, -0.01);
    const double d = 0.7, u_inner = -0.4;
    const Eigen::Vector3d next = m.A * x + m.B * (u_inner - c.input_offset() * d) + m.D * d;
    const Eigen::Vector3d predicted = m.A * (x + c.state_shift() * d) + m.B * u_inner;
    EXPECT_LT((next + c.state_shift() * d - predicted).norm(), 1e-14) << dir;
    EXPECT_EQ(c.state_shift()(2), 0.0) << dir;
    if (std::string(dir) == "eq17") {
      EXPECT_NEAR(c.state_shift()(0), 1.0 / (omega * omega), 1e-12);
      EXPECT_NEAR(c.state_shift()(1), 0.0, 1e-12);
      EXPECT_NEAR(c.input_offset(), 0.0, 1e-15);
    }
  }
}

// The claim of issue 33 on the LIP (the paper's Section 3 scenario, an eq. 19 push on both axes,
// constant from the first sample): at 0.5 (four times the paper's bound 0.12) the LQR tube's
// restriction for W = [-0.5, 0.5] is empty and the nominal MPC falls, while the compensated LQR
// tube, its tube built for the stated deviation W~ = [-0.05, 0.05], walks; the restricted IS-MPC
// falls (its hold rule keeps a restriction) and the compensated restricted IS-MPC walks.
TEST(Compensation, ACompensatedTubeHoldsAConstantPushWhereTheUncompensatedRestrictionIsEmpty) {
  GaitScenario s = with_push(section3(), "eq19", "constant+", 0.5);
  for (auto& d : s.tube_deviation) d = std::make_pair(-0.05, 0.05);
  auto judged = [&](const char* formulation) {
    s.formulation = formulation;
    return judge_run(s);
  };
  const JudgedRun tube = judged("lqr-tube");
  EXPECT_FALSE(tube.built) << tube.failure;
  EXPECT_NE(tube.failure.find("restriction empty"), std::string::npos) << tube.failure;
  const JudgedRun nominal = judged("nominal-mpc");
  EXPECT_TRUE(nominal.built && !nominal.balanced()) << "the nominal MPC keeps balance: no case for the compensation";
  const JudgedRun compensated = judged("compensated-lqr-tube");
  EXPECT_TRUE(compensated.balanced()) << compensated.failure;
  const JudgedRun restricted_is = judged("restricted-is-mpc");
  EXPECT_TRUE(restricted_is.built && !restricted_is.balanced()) << restricted_is.failure;
  const JudgedRun compensated_is = judged("compensated-restricted-is-mpc");
  EXPECT_TRUE(compensated_is.balanced()) << compensated_is.failure;
}

// W~ when the scenario does not state it: b = min((N - 1) rbar, width W) + ebar(rbar), rbar the
// stated rate bound or, unstated, the width of W; tube.deviation replaces it.
TEST(Compensation, TheDerivedDeviationBoundFollowsTheRateAssumption) {
  GaitScenario s = with_push(section3(), "eq19", "constant+", 0.12);
  s.observer.rate_bound = -1;  // not stated
  const GaitExperiment g = build_gait_experiment(s);
  const Lip m = lip(s.omega(), s.delta, "eq19");
  const DisturbanceObserverModel model(m.A, m.B, m.D, s.delta, s.observer);
  EXPECT_NEAR(g.tube_deviation[0].upper, 0.24 + model.steady_error_bound(0.24), 1e-12);
  EXPECT_EQ(g.tube_deviation[0].lower, -g.tube_deviation[0].upper);
  s.observer.rate_bound = 0.001;
  const GaitExperiment slow = build_gait_experiment(s);
  EXPECT_NEAR(slow.tube_deviation[1].upper, 0.099 + model.steady_error_bound(0.001), 1e-12);
  s.tube_deviation[0] = std::make_pair(-0.01, 0.02);
  const GaitExperiment stated = build_gait_experiment(s);
  EXPECT_EQ(stated.tube_deviation[0].lower, -0.01);
  EXPECT_EQ(stated.tube_deviation[0].upper, 0.02);
}

// Bad observer input: one error naming the field and the value.
TEST(Compensation, BadObserverFieldsAreRefusedByName) {
  const std::string base = "kind: gait\nplan: {standard: straight_10}\n";
  auto refused = [&](const std::string& extra, const std::string& field) {
    try {
      parse_gait_scenario(base + extra);
      ADD_FAILURE() << extra << " was accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused("observer: {zmp_std: 0}\n", "observer.zmp_std");
  refused("observer: {rate_bound: -1}\n", "observer.rate_bound");
  refused("observer: {gain: 3}\n", "gain");
  refused("observer: {measure: zmp}\n", "observer.measure");
  EXPECT_TRUE(parse_gait_scenario(base + "observer: {measure: plant}\n").observer.measure_plant);
  EXPECT_FALSE(parse_gait_scenario(base + "observer: {measure: controller}\n").observer.measure_plant);
  EXPECT_FALSE(parse_gait_scenario(base).observer.measure_plant);
  refused("tube: {deviation: {x: {lower: 0.1, upper: 0.2}, y: {lower: -1, upper: 1}}}\n", "tube.deviation.x");
  refused("tube: {deviation: {x: {lower: -0.1, upper: 0.2}}}\n", "tube.deviation.y");
}

// Compensating nothing changes nothing: with no disturbance the LIP's residual is zero, the
// estimate stays at 0, and every compensated formulation steps exactly as its uncompensated
// counterpart (the restricted ones with W = {0}: W~ = {0} too).
TEST(Compensation, WithoutADisturbanceEveryCompensatedFormulationWalksAsItsUncompensatedCounterpart) {
  const FormulationRegistry& reg = default_formulations();
  int checked = 0;
  for (const Formulation& f : reg.all()) {
    if (!f.compensated) continue;
    const Formulation& u = reg.at(f.uncompensated);
    EXPECT_FALSE(u.compensated) << f.key;
    EXPECT_EQ(u.restricted, f.restricted) << f.key;
    GaitScenario s = section3();
    for (auto& a : s.axis) a.lower = a.upper = 0.0;
    s.observer.rate_bound = -1;  // no rate assumption: W~ = {0} with W
    s.formulation = f.key;
    const GaitRunResult rc = build_gait_experiment(s).run();
    s.formulation = u.key;
    const GaitRunResult ru = build_gait_experiment(s).run();
    ASSERT_EQ(rc.log.size(), ru.log.size()) << f.key;
    for (size_t k = 0; k < rc.log.size(); ++k)
      for (int a = 0; a < 2; ++a) ASSERT_EQ(rc.log[k].u[a], ru.log[k].u[a]) << f.key << " at sample " << k;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// The compensation is exact for a known constant push: with the observer started at the push
// (observer.initial_estimate = d) it stays there, and x~ = x + s d walks exactly as the unpushed
// closed loop of the inner controller. So a pushed LIP started leaning, x_0 = x_ref,0 - s d, under
// the compensated controller has the ZMP of the unpushed LIP under the inner controller, sample
// for sample, and its CoM offset by -s d (for eq. 17 the lean -d / omega^2). Two direct
// simulations per case, every push direction, both MPC families, both axes.
TEST(Compensation, AKnownConstantPushIsCompensatedExactly) {
  const double push = 0.3;
  for (const char* dir : {"eq17", "eq18", "eq19"}) {
    for (const char* inner : {"nominal-mpc", "nominal-is-mpc"}) {
      const std::string compensated = std::string(inner) == "nominal-mpc" ? "compensated-mpc" : "compensated-is-mpc";
      GaitScenario sc = with_push(section3(), dir, "constant+", push);
      sc.observer.initial_estimate = push;
      sc.formulation = compensated;
      GaitExperiment gp = build_gait_experiment(sc);
      sc.formulation = inner;
      GaitExperiment gn = build_gait_experiment(sc);
      const Lip m = lip(gp.plant.omega, sc.delta, dir);
      for (int a = 0; a < 2; ++a) {
        auto& c = dynamic_cast<CompensatedAxis&>(gp.axis(a));
        const Eigen::Vector3d shift = c.state_shift();
        Eigen::Vector3d xp = gn.axis(a).reference_states().row(0).transpose() - shift * push;
        Eigen::Vector3d xn = gn.axis(a).reference_states().row(0).transpose();
        double zmp = 0.0, com = 0.0, estimate = 0.0;
        for (int k = 0; k + 1 < gp.plan.samples; ++k) {
          const double up = c.step(k, xp).input, un = gn.axis(a).step(k, xn).input;
          estimate = std::max(estimate, std::abs(c.estimate() - push));
          xp = m.A * xp + m.B * up + m.D * push;
          xn = m.A * xn + m.B * un;
          zmp = std::max(zmp, std::abs(xp(2) - xn(2)));
          com = std::max(com, (xp.head<2>() + shift.head<2>() * push - xn.head<2>()).cwiseAbs().maxCoeff());
        }
        EXPECT_LT(estimate, 1e-9) << dir << " " << inner << " axis " << a;
        EXPECT_LT(zmp, 1e-9) << dir << " " << inner << " axis " << a;
        EXPECT_LT(com, 1e-9) << dir << " " << inner << " axis " << a;
      }
    }
  }
}

namespace {
// The logged states and applied inputs of one axis of a LIP run.
void axis_log(const GaitRunResult& run, int a, std::vector<Eigen::Vector3d>* states, std::vector<double>* inputs) {
  for (size_t k = 0; k < run.log.size(); ++k) {
    states->push_back(run.log[k].x[a]);
    if (k + 1 < run.log.size()) inputs->push_back(run.log[k].u[a]);
  }
}
}  // namespace

// W~ from a log (held_estimate_deviation): on the LIP the residual's disturbance is the plant's
// own w (the loop's record, an independent computation); a constant push is the predictable
// part, so after the observer's settling W~ shrinks to nothing while W is the push; a push that
// flips sign every sample is not, and W~ is wider than W.
TEST(Compensation, TheDeviationOfALogShrinksForAConstantPushAndNotForAFlippingOne) {
  for (const char* gen : {"constant+", "flip"}) {
    GaitScenario s = with_push(section3(), "eq19", gen, 0.3);
    s.formulation = "compensated-mpc";
    GaitExperiment g = build_gait_experiment(s);
    const GaitRunResult run = g.run();
    ASSERT_TRUE(is_balanced(run.summary)) << gen << ": " << balance_failure(run.summary);
    const Lip m = lip(g.plant.omega, s.delta, "eq19");
    const DisturbanceObserverModel model(m.A, m.B, m.D, s.delta, s.observer);
    for (int a = 0; a < 2; ++a) {
      std::vector<Eigen::Vector3d> states;
      std::vector<double> inputs;
      axis_log(run, a, &states, &inputs);
      const HeldEstimateDeviation d = held_estimate_deviation(model, states, inputs, s.horizon);
      double lo = INFINITY, hi = -INFINITY;
      for (size_t k = size_t(d.skipped); k + 1 < run.log.size(); ++k) {
        lo = std::min(lo, run.log[k].w[a]);
        hi = std::max(hi, run.log[k].w[a]);
      }
      EXPECT_NEAR(d.w_lower, lo, 1e-9) << gen;
      EXPECT_NEAR(d.w_upper, hi, 1e-9) << gen;
      if (std::string(gen) == "constant+") {
        EXPECT_LT(std::max(-d.lower, d.upper), 0.05 * 0.3) << "W~ of a constant push after the settling";
      } else {
        EXPECT_GT(d.upper - d.lower, hi - lo) << "W~ of a flipping push";
      }
    }
  }
  // Too short a log for the settling plus the horizon: refused, naming the counts.
  std::vector<Eigen::Vector3d> few(20, Eigen::Vector3d::Zero());
  const Lip m = lip(3.5, 0.01, "eq19");
  const DisturbanceObserverModel model(m.A, m.B, m.D, 0.01, ObserverOptions{});
  EXPECT_THROW(held_estimate_deviation(model, few, std::vector<double>(19, 0.0), 100), InvalidValueError);
}

// DESIGN §9 "Stateful steps": a step at k other than the previous call's k + 1 (a search over
// states, compare's feasibility grid) restarts the observer at the given state with
// observer.initial_estimate. So a controller that has walked samples 0..39 of a pushed LIP and is
// then asked at sample 70 answers exactly as a fresh one asked there first; asked at sample 40
// instead (in sequence) it answers from its estimate of the push, which a fresh one has not made.
// Every compensated formulation, under a constant eq. 19 push that the estimate has learnt.
TEST(Compensation, AStepOutOfSequenceRestartsTheObserverAtTheGivenState) {
  const FormulationRegistry& reg = default_formulations();
  int checked = 0;
  for (const Formulation& f : reg.all()) {
    if (!f.compensated) continue;
    GaitScenario s = with_push(section3(), "eq19", "constant+", 0.2);
    s.formulation = f.key;
    const GaitRunResult walk = build_gait_experiment(s).run();
    ASSERT_GT(walk.log.size(), size_t(80)) << f.key;
    auto walked_to_40 = [&]() {
      GaitExperiment g = build_gait_experiment(s);
      for (int k = 0; k < 40; ++k) g.x->step(k, walk.log[size_t(k)].seen[0]);
      return g;
    };
    const Eigen::Vector3d x70 = walk.log[70].seen[0], x40 = walk.log[40].seen[0];
    GaitExperiment a = walked_to_40();
    const double out_of_sequence = a.x->step(70, x70).input;
    GaitExperiment fresh = build_gait_experiment(s);
    EXPECT_EQ(out_of_sequence, fresh.x->step(70, x70).input) << f.key;
    GaitExperiment b = walked_to_40();
    const double in_sequence = b.x->step(40, x40).input;
    GaitExperiment fresh40 = build_gait_experiment(s);
    EXPECT_GT(std::abs(in_sequence - fresh40.x->step(40, x40).input), 1e-3) << f.key << ": the learnt estimate made no difference";
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

// The log's d^ (GaitStepLog::disturbance_estimate, trajectory.csv's d_hat_x / d_hat_y) is the
// estimate the controller compensated at that sample: on the LIP under a constant eq. 19 push the
// logged input equals a fresh nominal MPC's input at the logged state shifted by s d^, minus
// alpha d^ (the compensation's own equation, with the logged d^), at every sample; from the
// observer's settling time on d^ is within 5 % of the plant's logged w; the CSV carries the same
// numbers; and an uncompensated formulation logs NaN (it has no observer).
TEST(Compensation, TheLoggedEstimateIsTheOneTheControllerCompensated) {
  const double push = 0.3;
  GaitScenario s = with_push(section3(), "eq19", "constant+", push);
  s.formulation = "compensated-mpc";
  GaitExperiment g = build_gait_experiment(s);
  const auto& cx = dynamic_cast<const CompensatedAxis&>(*g.x);
  const Eigen::Vector3d shift = cx.state_shift();
  const double alpha = cx.input_offset();
  const int settled = int(std::lround(cx.observer_model().settling_time(0.05) / s.delta));
  const GaitRunResult run = g.run();
  ASSERT_TRUE(is_balanced(run.summary)) << balance_failure(run.summary);
  s.formulation = "nominal-mpc";
  GaitExperiment inner = build_gait_experiment(s);
  double worst_input = 0.0, worst_after = 0.0;
  for (size_t k = 0; k < run.log.size(); ++k) {
    const GaitStepLog& L = run.log[k];
    for (int a = 0; a < 2; ++a) {
      const double d = L.disturbance_estimate[a];
      ASSERT_TRUE(std::isfinite(d)) << "sample " << k;
      const double u = inner.axis(a).step(int(k), L.seen[a] + shift * d).input - alpha * d;
      worst_input = std::max(worst_input, std::abs(u - L.u[a]));
      if (int(k) >= settled) worst_after = std::max(worst_after, std::abs(d - L.w[a]) / push);
    }
  }
  EXPECT_LT(worst_input, 1e-7) << "the logged estimate is not the compensated one";
  EXPECT_LE(worst_after, 0.05);
  EXPECT_GT(std::abs(run.log[0].disturbance_estimate[0] - push), 0.5 * push) << "the estimate starts at the push";
  const CsvTable csv = run.to_csv();
  const size_t col = size_t(std::find(csv.header.begin(), csv.header.end(), "d_hat_y") - csv.header.begin());
  ASSERT_LT(col, csv.header.size());
  EXPECT_EQ(csv.header[col - 1], "d_hat_x");
  EXPECT_EQ(csv.rows[100][col], run.log[100].disturbance_estimate[1]);
  const GaitRunResult plain = build_gait_experiment(s).run();
  EXPECT_TRUE(std::isnan(plain.log[100].disturbance_estimate[0]) && std::isnan(plain.log[100].disturbance_estimate[1]));
}
