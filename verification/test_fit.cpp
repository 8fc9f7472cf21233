// Identification (DESIGN §6): the log reader's errors; the omega interval's coverage over
// seeded logs with a known omega* (the simulator's plant); the robust loss against outliers where
// plain least squares fails; and the whole path log -> fit -> bounds.yaml -> scenario -> tube on
// the true plant, checked against the true support polygon.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <unistd.h>

#include "tubempc/common/errors.hpp"
#include "tubempc/experiment/synthetic_log.hpp"
#include "tubempc/fit/gait_log.hpp"
#include "tubempc/fit/lip_fit.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/model/lti_system.hpp"

using namespace tubempc;

namespace {

std::string log_error(const std::string& text, const GaitLogOptions& o = {}) {
  try {
    parse_gait_log(text, o);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string rows(int n, double dt = 0.01) {
  std::string s;
  for (int k = 0; k < n; ++k) s += std::to_string(k * dt) + ",0,0,0,0\n";
  return s;
}

// The closed loop whose logs are fitted: the LQR tube on straight_10, plant h* (model 0.8 m).
const GaitRunResult& walk(double h_star) {
  static std::map<double, GaitRunResult> cache;
  auto it = cache.find(h_star);
  if (it != cache.end()) return it->second;
  GaitScenario s;
  s.plan = standard_plans()[0];
  s.com_height = 0.8;
  s.plant_omega_scale = std::sqrt(0.8 / h_star);
  GaitExperiment g = build_gait_experiment(s);
  return cache.emplace(h_star, simulate_gait(g.plan, *g.x, *g.y, g.plant)).first->second;
}

struct Coverage {
  int covered = 0, n = 0;
  double rate() const { return double(covered) / n; }
  // The stated confidence minus three binomial standard deviations (a one-sided check that can
  // fail: an interval half as wide would cover ~66 %).
  double floor(double c) const { return c - 3.0 * std::sqrt(c * (1 - c) / n); }
};

Coverage coverage(double h_star, LogNoise noise, int logs, LipFitOptions o = {}) {
  const double omega = std::sqrt(9.81 / h_star);
  Coverage c;
  for (int seed = 1; seed <= logs; ++seed) {
    noise.seed = std::uint32_t(seed);
    const LipFitResult r = fit_lip(make_gait_log(walk(h_star), noise), o);
    EXPECT_EQ(r.status, LipFitResult::Status::kConverged) << r.message;
    c.covered += omega >= r.omega_lower && omega <= r.omega_upper;
    ++c.n;
  }
  return c;
}

// The largest |push| on xdot_c over the windows of L intervals of a velocity log, at each omega
// of `omegas`, with the ZMP offset b, plus omega^2 b (lip_fit.hpp), recomputed with the closed-form
// discrete LIP, not the fit's own step.
double direct_push_bound(const GaitLog& log, int a, const std::vector<double>& omegas, double b, int L) {
  double worst = 0.0;
  for (double om : omegas) {
    for (Eigen::Index s = 0; s + L < log.size(); s += L) {
      Eigen::Vector3d x(log.com(s, a), log.com_velocity(s, a), log.zmp(s, a) - b);
      Eigen::Vector3d unit = Eigen::Vector3d::Zero();  // the state's response to a unit push
      for (Eigen::Index k = s; k < s + L; ++k) {
        const double dt = log.t(k + 1) - log.t(k);
        const Eigen::Vector3d Dd = discretize_lip_disturbance(om, dt, Eigen::Vector3d(0, 1, 0));
        const LtiSystem m = lip_discrete_closed_form(om, dt, Eigen::MatrixXd(Dd));
        x = m.A() * x + m.B().col(0) * ((log.zmp(k + 1, a) - log.zmp(k, a)) / dt);
        unit = m.A() * unit + Dd;
      }
      worst = std::max(worst, std::abs((log.com_velocity(s + L, a) - x(1)) / unit(1) + om * om * b));
    }
  }
  return worst;
}

// The LQR tube's walk at h* = 0.72 m with negligible noise and the ZMP sensors drifting slowly
// (3 cm, a 3 s period): a log that only the lag-1 rule refuses.
GaitLog slow_drift_log() {
  LogNoise n;
  n.position_sigma = 1e-6;
  n.velocity_sigma = 1e-5;
  GaitLog g = make_gait_log(walk(0.72), n);
  for (Eigen::Index k = 0; k < g.size(); ++k)
    for (int axis = 0; axis < 2; ++axis) g.zmp(k, axis) += 0.03 * std::sin(2 * M_PI * g.t(k) / 3.0);
  return g;
}

}  // namespace

TEST(GaitLog, BadRowsNameTheLine) {
  const std::string head = "t,com_x,com_y,zmp_x,zmp_y\n";
  EXPECT_NE(log_error(head + rows(12) + "0.2,1,2,3\n").find("line 14: 4 fields"), std::string::npos);
  EXPECT_NE(log_error(head + rows(12) + "0.2,nan,0,0,0\n").find("line 14: column 'com_x'"), std::string::npos);
  EXPECT_NE(log_error(head + rows(12) + "0.05,0,0,0,0\n").find("line 14: time 0.05 does not increase"), std::string::npos);
  EXPECT_NE(log_error(head + rows(12) + "0.2,1e999,0,0,0\n").find("line 14"), std::string::npos);
  EXPECT_NE(log_error("t,com_x,com_y,zmp_x\n" + rows(12)).find("no column 'zmp_y'"), std::string::npos);
  EXPECT_NE(log_error(head + rows(3)).find("at least 10"), std::string::npos);
  EXPECT_NE(log_error("t,com_x,com_y,zmp_x,zmp_y,com_vx\n").find("com_vy"), std::string::npos);
  // A column mapping reads other names.
  GaitLogOptions o;
  o.columns = GaitLogColumns::parse_mapping("t=time,com_x=cx");
  const GaitLog g = parse_gait_log("time,cx,com_y,zmp_x,zmp_y\n" + rows(12), o);
  EXPECT_EQ(g.size(), 12);
  EXPECT_THROW(GaitLogColumns::parse_mapping("tt=time"), ScenarioError);
  // Non-uniform sampling is accepted; a gap is reported.
  std::string nu = head;
  double t = 0;
  for (int k = 0; k < 40; ++k) {
    t += k == 20 ? 0.5 : (k % 2 ? 0.01 : 0.012);
    nu += std::to_string(t) + ",0,0,0,0\n";
  }
  const GaitLog n = parse_gait_log(nu);
  ASSERT_EQ(n.gaps.size(), 1u);
  EXPECT_EQ(n.gaps[0], 19);
}

TEST(LipFit, RecoversOmegaWithVelocityAndWithout) {
  for (double h : {0.72, 0.8}) {
    const double omega = std::sqrt(9.81 / h);
    for (bool vel : {true, false}) {
      LogNoise n;
      n.velocity = vel;
      n.position_sigma = 0.0005;
      n.velocity_sigma = 0.005;
      const LipFitResult r = fit_lip(make_gait_log(walk(h), n));
      ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << r.message;
      EXPECT_LE(r.omega_lower, omega) << r.BriefReport();
      EXPECT_GE(r.omega_upper, omega) << r.BriefReport();
      EXPECT_LT(r.omega_relative_error, 0.1) << r.BriefReport();
      EXPECT_NEAR(r.com_height, h, 0.1 * h);
    }
  }
  // Without noise the fit is exact (the model is the plant's).
  LogNoise none;
  none.position_sigma = 0;
  none.velocity_sigma = 0;
  const LipFitResult exact = fit_lip(make_gait_log(walk(0.72), none));
  EXPECT_NEAR(exact.omega, std::sqrt(9.81 / 0.72), 1e-6) << exact.BriefReport();
}

TEST(LipFit, IntervalCoverageOverSeededLogs) {
  // 200 logs per noise level (velocity logged) and 100 position-only logs.
  for (const auto& [ps, vs] : std::vector<std::pair<double, double>>{{0.0005, 0.005}, {0.002, 0.02}}) {
    LogNoise n;
    n.position_sigma = ps;
    n.velocity_sigma = vs;
    const Coverage c = coverage(0.72, n, 200);
    std::cout << "coverage, velocity logged, noise " << ps << " m / " << vs << " m/s: " << c.rate() << " over " << c.n << "\n";
    RecordProperty("coverage_velocity_" + std::to_string(ps), std::to_string(c.rate()));
    EXPECT_GE(c.rate(), c.floor(0.95));
  }
  LogNoise p;
  p.velocity = false;
  p.position_sigma = 0.001;
  const Coverage c = coverage(0.8, p, 100);
  std::cout << "coverage, position only, noise 0.001 m: " << c.rate() << " over " << c.n << "\n";
  EXPECT_GE(c.rate(), c.floor(0.95));
}

TEST(LipFit, RobustLossHoldsWithOutliersWherePlainLeastSquaresDoesNot) {
  LogNoise n;
  n.outlier_fraction = 0.05;
  n.outlier_size = 0.1;
  LipFitOptions plain;
  plain.loss = LipFitOptions::Loss::kNone;
  const Coverage robust = coverage(0.72, n, 40), ls = coverage(0.72, n, 40, plain);
  std::cout << "5 % outliers of 0.1 m: robust coverage " << robust.rate() << ", plain least squares " << ls.rate() << "\n";
  EXPECT_GE(robust.rate(), robust.floor(0.95));
  EXPECT_LE(ls.rate(), 0.5);
}

// The closed loop of the LQR tube on straight_10 under a push on xdot_c (D = [0; 1; 0],
// continuous) of amplitude 0.3 m/s^2 drawn by `kind` (the plant of `tubempc simulate-log`).
GaitRunResult pushed_walk(DisturbanceKind kind, int vertex, double wbar = 0.3, std::uint32_t seed = 1,
                          const std::string& formulation = "lqr-tube") {
  GaitScenario s;
  s.formulation = formulation;
  s.plan = standard_plans()[0];
  s.com_height = 0.8;
  s.D = Eigen::Vector3d(0, 1, 0);
  s.continuous_disturbance = true;
  for (int a = 0; a < 2; ++a) {
    s.axis[a].lower = -wbar;
    s.axis[a].upper = wbar;
    s.axis[a].generator.kind = kind;
    s.axis[a].generator.vertex = vertex;
    s.axis[a].generator.seed = seed * 2 + std::uint32_t(a) - 1;  // seed 1: x seed 1, y seed 2
  }
  GaitExperiment g = build_gait_experiment(s);
  return simulate_gait(g.plan, *g.x, *g.y, g.plant);
}

TEST(LipFit, TheFittedPushBoundCoversTheInjectedPush) {
  // Constant (both signs), flip (every sample), random and adversarial pushes of 0.3 m/s^2, noise-free
  // logs: the fragment's bound (the default, shortest window) covers the largest injected push
  // on both axes and is tight (within 15 % of 0.3: it holds over the whole omega interval); without velocity only pushes steady over two
  // samples are covered (constant, adversarial). A constant push is what the ZMP offset absorbs (0.3 / omega^2 =
  // 0.0245 m): before the fix it came out as 5e-13.
  struct Case {
    const char* name;
    DisturbanceKind kind;
    int vertex;
    bool position_only_visible;  // a position-only log can show it (2 intervals)
  };
  const Case cases[] = {{"constant+", DisturbanceKind::kConstantVertex, 1, true},
                        {"constant-", DisturbanceKind::kConstantVertex, 0, true},
                        {"flip", DisturbanceKind::kFlip, 1, false},
                        {"random", DisturbanceKind::kRandom, 0, false},
                        {"adversarial", DisturbanceKind::kAdversarial, 0, true}};
  LogNoise none;
  none.position_sigma = 0;
  none.velocity_sigma = 0;
  for (const Case& c : cases) {
    const GaitRunResult run = pushed_walk(c.kind, c.vertex);
    for (bool vel : {true, false}) {
      none.velocity = vel;
      const LipFitResult r = fit_lip(make_gait_log(run, none));
      std::cout << c.name << (vel ? ", velocity logged" : ", position only") << ": bound " << r.w_max.transpose()
                << " over " << r.push_window << " intervals, offsets absorbed " << r.offset_push.transpose() << "\n";
      ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << c.name << "\n" << r.BriefReport();
      // The push actually injected: the largest |w| of the run on each axis.
      Eigen::Vector2d injected = Eigen::Vector2d::Zero();
      for (const GaitStepLog& l : run.log)
        for (int a = 0; a < 2; ++a) injected(a) = std::max(injected(a), std::abs(l.w[a]));
      if (!vel && !c.position_only_visible) {
        // A finding, not a pass: without velocity the shortest window (2 intervals) averages two
        // samples' pushes, so a push that changes every sample is seen smaller (random) or not at
        // all (flip: O(delta^3) per pair of samples).
        std::cout << "  position only cannot cover it: " << r.w_max.transpose() << " vs injected " << injected.transpose() << "\n";
        continue;
      }
      for (int a = 0; a < 2; ++a) {
        EXPECT_GE(r.w_max(a), injected(a) * (1 - 1e-6)) << c.name << " axis " << a << "\n" << r.BriefReport();
        // Tight: the estimates at both ends of the omega interval widen it (flip: 10 %).
        EXPECT_LE(r.w_max(a), 0.3 * 1.15) << c.name << " axis " << a << "\n" << r.BriefReport();
      }
    }
  }
}

// Coverage over many logs with a known bound: each log a walk under a push drawn at random (the
// generator among constant+, constant-, random and adversarial, the amplitude in [0.05, 0.5] m/s^2,
// the generator's seed), logged with the default noise of simulate-log (1 mm, 0.01 m/s) and its
// velocity; the fragment's bound (the default window) must cover the largest push injected on
// each axis. 24 logs on fixed seeds in CI, 200 on the night's seed (TUBEMPC_NIGHTLY_SEED).
TEST(LipFit, TheFittedPushBoundCoversTheInjectedPushOverManyLogs) {
  const char* night = std::getenv("TUBEMPC_NIGHTLY_SEED");
  const std::uint32_t base = night ? std::uint32_t(std::strtoul(night, nullptr, 10)) : 18006u;
  const int logs = night ? 200 : 24;
  std::printf("coverage base seed %u, %d logs (replay: TUBEMPC_NIGHTLY_SEED=%u)\n", base, logs, base);
  std::mt19937 rng(base);
  const DisturbanceKind kinds[4] = {DisturbanceKind::kConstantVertex, DisturbanceKind::kConstantVertex,
                                    DisturbanceKind::kRandom, DisturbanceKind::kAdversarial};
  int covered = 0, fitted = 0;
  double worst_ratio = INFINITY;
  for (int i = 0; i < logs; ++i) {
    const int which = int(rng() % 4);
    const double wbar = std::uniform_real_distribution<double>(0.05, 0.5)(rng);
    const std::uint32_t seed = rng() % 100000 + 1;
    // The nominal MPC walks under any of these amplitudes (the tube's restriction empties near 0.48).
    const GaitRunResult run = pushed_walk(kinds[which], which == 0 ? 1 : 0, wbar, seed, "nominal-mpc");
    Eigen::Vector2d injected = Eigen::Vector2d::Zero();
    for (const GaitStepLog& l : run.log)
      for (int a = 0; a < 2; ++a) injected(a) = std::max(injected(a), std::abs(l.w[a]));
    // Noise-free (the bound must cover and be tight: within 15 %, the omega interval's widening)
    // and with the default noise (it must cover; the noise only adds to it).
    for (const bool noisy : {false, true}) {
      LogNoise noise;
      noise.seed = seed;
      if (!noisy) noise.position_sigma = noise.velocity_sigma = 0.0;
      const LipFitResult r = fit_lip(make_gait_log(run, noise));
      ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << "log " << i << "\n" << r.BriefReport();
      ++fitted;
      bool ok = true;
      for (int a = 0; a < 2; ++a) {
        ok = ok && r.w_max(a) >= injected(a) * (1 - 1e-6);
        if (!noisy) {
          worst_ratio = std::min(worst_ratio, r.w_max(a) / injected(a));
          EXPECT_LE(r.w_max(a), 1.15 * injected(a)) << "log " << i << " axis " << a << ": a loose bound";
        }
      }
      if (!ok) std::printf("  log %d (generator %d, wbar %.3f, %s): bound %s vs injected %s\n", i, which, wbar, noisy ? "noisy" : "noise-free",
                           format_double(r.w_max.minCoeff()).c_str(), format_double(injected.maxCoeff()).c_str());
      covered += ok;
    }
  }
  std::printf("covered %d of %d fits; noise-free, the smallest bound / injected ratio %.4f\n", covered, fitted, worst_ratio);
  EXPECT_EQ(covered, fitted);
}

TEST(LipFit, ANoisyLogStillCoversTheInjectedPushByDefault) {
  // With the default noise of simulate-log (1 mm, 0.01 m/s) the shortest window's bound covers
  // a random push (the noise adds to it), while the longest window averages it away.
  const GaitRunResult run = pushed_walk(DisturbanceKind::kRandom, 0);
  const LipFitResult r = fit_lip(make_gait_log(run, LogNoise{}));
  ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << r.BriefReport();
  EXPECT_GE(r.w_max.minCoeff(), 0.3) << r.BriefReport();
  LipFitOptions longest;
  longest.push_window = longest.window - 1;
  const LipFitResult avg = fit_lip(make_gait_log(run, LogNoise{}), longest);
  EXPECT_LT(avg.w_max.maxCoeff(), 0.3) << "the averaging window was expected to under-cover a random push";
}

TEST(LipFit, AZmpSensorBiasIsRecoveredAndCoveredAsAPush) {
  // A log whose ZMP reads 1 cm high on x and -5 mm on y (no push): the offsets are recovered,
  // and the bound covers omega^2 b (a bias and a steady push are the same in the LIP).
  LogNoise none;
  none.position_sigma = 0;
  none.velocity_sigma = 0;
  GaitLog log = make_gait_log(walk(0.8), none);
  log.zmp.col(0).array() += 0.01;
  log.zmp.col(1).array() -= 0.005;
  const LipFitResult r = fit_lip(log);
  ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << r.BriefReport();
  EXPECT_NEAR(r.zmp_offset(0), 0.01, 1e-8) << r.BriefReport();
  EXPECT_NEAR(r.zmp_offset(1), -0.005, 1e-8) << r.BriefReport();
  const double w2 = r.omega * r.omega;
  EXPECT_GE(r.w_max(0), w2 * 0.01 * (1 - 1e-6));
  EXPECT_GE(r.w_max(1), w2 * 0.005 * (1 - 1e-6));
}

TEST(LipFit, NonsenseIsRefusedNotConverged) {
  LogNoise n;
  const GaitLog good = make_gait_log(walk(0.8), n);
  // Times in milliseconds: omega runs to its search bound.
  GaitLog ms = good;
  ms.t *= 1000.0;
  ms.median_interval *= 1000.0;
  const LipFitResult a = fit_lip(ms);
  EXPECT_EQ(a.status, LipFitResult::Status::kRefused) << a.BriefReport();
  EXPECT_NE(a.message.find("search bound"), std::string::npos) << a.message;
  // The two velocity columns swapped.
  GaitLog swapped = good;
  swapped.com_velocity.col(0).swap(swapped.com_velocity.col(1));
  const LipFitResult b = fit_lip(swapped);
  EXPECT_EQ(b.status, LipFitResult::Status::kRefused) << b.BriefReport();
  // A 3-sample multiple-shooting window on a position-only log: the interval leaves the range.
  n.velocity = false;
  LipFitOptions w3;
  w3.window = 3;
  const LipFitResult c = fit_lip(make_gait_log(walk(0.8), n), w3);
  EXPECT_EQ(c.status, LipFitResult::Status::kRefused) << c.BriefReport();
  // The velocity in other units (cm/s read as 2x m/s would give h = 0.4 m, CONVERGED, before).
  GaitLog scaled = good;
  scaled.com_velocity *= 2.0;
  const LipFitResult d = fit_lip(scaled);
  EXPECT_EQ(d.status, LipFitResult::Status::kRefused) << d.BriefReport();
  EXPECT_NE(d.message.find("velocity disagrees"), std::string::npos) << d.message;
  // The good log itself is a result.
  EXPECT_EQ(fit_lip(good).status, LipFitResult::Status::kConverged);
}

TEST(LipFit, FromALogToATubeThatHoldsOnTheTruePlant) {
  // Fit a position-only log of the h* = 0.72 plant, write bounds.yaml, include it in a scenario
  // with the true plant, and run the tube: the true ZMP stays in the true polygon, no QP fails.
  // The push bound over the longest window (24 intervals): the plant has no push, and the
  // shortest window's bound would be the 1 mm noise over 2 intervals (tens of m/s^2).
  LogNoise n;
  n.velocity = false;
  LipFitOptions o;
  o.push_window = o.window - 1;
  const LipFitResult r = fit_lip(make_gait_log(walk(0.72), n), o);
  ASSERT_EQ(r.status, LipFitResult::Status::kConverged);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("tubempc_fit_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "bounds.yaml", r.to_yaml("test"));
  const std::string scenario = "kind: gait\ninclude: bounds.yaml\nplan: {standard: straight_10}\nplant: {com_height: 0.72}\n";
  const GaitScenario s = parse_gait_scenario(scenario, dir);
  EXPECT_NEAR(s.com_height, r.com_height, 1e-12);
  ASSERT_TRUE(s.tube_omega_error.has_value());
  GaitExperiment g = build_gait_experiment(s);
  // The tube's W: the fitted push plus the omega interval's equivalent bound (DESIGN §5).
  EXPECT_GT(g.tube_disturbance[0].upper, r.w_max(0));
  const GaitSummary m = simulate_gait(g.plan, *g.x, *g.y, g.plant).summary;
  EXPECT_EQ(m.polygon_violations, 0) << m.to_json();
  EXPECT_EQ(m.infeasible_steps[0] + m.infeasible_steps[1], 0);
  EXPECT_TRUE(is_balanced(m)) << m.to_json();
  // A key both in the fragment and in the scenario is refused, naming the key.
  try {
    parse_gait_scenario(scenario + "tube: {omega_error: 0.1}\n", dir);
    FAIL() << "a duplicate key was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'tube'"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// Issue 18 item 6: omega's error is checked against a tolerance derived from the noise, not a
// fixed 10 %. Over 60 seeded logs per noise level (positions sigma_p, velocities 10 sigma_p):
// the fits are unbiased (|mean - omega*| within 4 standard errors), every fit lies within 5
// empirical spreads of omega*, the spread grows with the noise (x 4 noise: x 2.5 .. 6), and the
// reported sigma is as conservative as recorded. Finding (left open): it overstates it about four
// times (spread / reported sigma = 0.23 at 0.5 mm, 0.24 at 2 mm): the interval is conservative,
// which is why the coverage tests pass at ~100 %, not at the stated 95 %.
TEST(LipFit, OmegaErrorScalesWithTheNoiseAndItsSigmaIsConservative) {
  const double h = 0.72, omega = std::sqrt(9.81 / h);
  const int logs = 60;
  std::vector<double> spread;
  for (double sp : {0.0005, 0.002}) {
    LogNoise n;
    n.position_sigma = sp;
    n.velocity_sigma = 10 * sp;
    std::vector<double> fits;
    double sigma = 0.0;
    for (int seed = 1; seed <= logs; ++seed) {
      n.seed = std::uint32_t(1000 + seed);
      const LipFitResult r = fit_lip(make_gait_log(walk(h), n));
      ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << r.message;
      fits.push_back(r.omega);
      sigma += r.omega_sigma;
    }
    double mean = 0.0, var = 0.0;
    for (double f : fits) mean += f / logs;
    for (double f : fits) var += (f - mean) * (f - mean) / (logs - 1);
    const double sd = std::sqrt(var);
    sigma /= logs;
    std::cout << "noise " << sp << " m: omega mean " << mean << " (true " << omega << "), spread " << sd << ", reported sigma "
              << sigma << " (spread / sigma " << sd / sigma << ")\n";
    EXPECT_LE(std::abs(mean - omega), 4 * sd / std::sqrt(double(logs))) << "noise " << sp;
    for (double f : fits) EXPECT_LE(std::abs(f - omega), 5 * sd) << "noise " << sp;
    // The recorded finding, within +-50 %: a change either way (an understating sigma, or a fix
    // that makes it honest, ratio ~1) turns this red and must update the comment above.
    EXPECT_LE(sd / sigma, 0.35) << "noise " << sp << ": the reported sigma's conservatism changed";
    EXPECT_GE(sd / sigma, 0.15) << "noise " << sp << ": the reported sigma is even more conservative than recorded";
    spread.push_back(sd);
  }
  EXPECT_GE(spread[1] / spread[0], 2.5);
  EXPECT_LE(spread[1] / spread[0], 6.0);
}

// `fit --push-window L` for window lengths off the ladder the fit reports by default (1, 2, 4,
// ..., window - 1): the fragment's bound is, for each L, the largest |w| over the L-interval
// windows s = 0, L, 2L, ... at omega-hat and both ends of its interval, recomputed here through
// the exact discrete LIP (model/lti_system.hpp: the ZMP as the third state, u its difference
// quotient, the push through D_d of [0; 1; 0]): w = (v_{s+L} - v-hat_{s+L}) / (the velocity
// response to a unit push over L intervals) + omega^2 b.
TEST(LipFit, EveryPushWindowLengthsBoundEqualsADirectRecomputation) {
  LogNoise none;
  none.position_sigma = 0;
  none.velocity_sigma = 0;
  const GaitLog log = make_gait_log(pushed_walk(DisturbanceKind::kRandom, 0), none);
  ASSERT_TRUE(log.has_velocity());
  for (int L : {1, 3, 5, 6, 7, 11, 13, 17, 24}) {
    LipFitOptions o;
    o.push_window = L;
    const LipFitResult r = fit_lip(log, o);
    ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << L << ": " << r.BriefReport();
    ASSERT_EQ(r.push_window, L);
    for (int a = 0; a < 2; ++a) {
      std::vector<double> omegas;
      for (double om : {r.omega, r.omega_lower, r.omega_upper})
        if (om >= std::sqrt(o.gravity / o.max_com_height) && om <= std::sqrt(o.gravity / o.min_com_height)) omegas.push_back(om);
      const double worst = direct_push_bound(log, a, omegas, r.zmp_offset(a), L);
      EXPECT_NEAR(r.w_max(a), worst, 1e-9 * std::max(1.0, worst)) << "L = " << L << ", axis " << a;
    }
  }
}

// The omega interval's level (issue 34 item 13). The sigma of the normal approximation assumes
// independent residuals; the one-step residuals are differenced measurement noise (lag-1
// correlation -0.5), which carries less noise into omega than independent residuals would, so
// sigma overstates the estimate's spread over seeded logs: 5.0x with velocity logged, 2.3x
// without (100 logs each, measured here). The stated 95 % interval is therefore conservative
// (coverage ~100 %; header lip_fit.hpp). The test pins that factor: a sigma halved or doubled by
// a change to the covariance turns it red, and so would a calibrated sigma, which must then
// update the header's statement.
TEST(LipFit, TheOmegaSigmaOverstatesTheSpreadByTheStatedFactor) {
  for (bool vel : {true, false}) {
    LogNoise n;
    n.velocity = vel;
    n.position_sigma = 0.0005;
    n.velocity_sigma = 0.005;
    std::vector<double> w;
    double mean_sigma = 0.0;
    const int logs = 100;
    for (int seed = 1; seed <= logs; ++seed) {
      n.seed = std::uint32_t(seed);
      const LipFitResult r = fit_lip(make_gait_log(walk(0.72), n));
      ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << r.message;
      w.push_back(r.omega);
      mean_sigma += r.omega_sigma / logs;
    }
    double m = 0.0, v = 0.0;
    for (double x : w) m += x / logs;
    for (double x : w) v += (x - m) * (x - m) / (logs - 1);
    const double ratio = mean_sigma / std::sqrt(v);
    std::cout << (vel ? "velocity logged" : "position only") << ": mean sigma " << mean_sigma << ", spread " << std::sqrt(v)
              << ", ratio " << ratio << ", bias " << m - std::sqrt(9.81 / 0.72) << "\n";
    RecordProperty(vel ? "sigma_over_spread_velocity" : "sigma_over_spread_position", std::to_string(ratio));
    // The spread's own sampling error over 100 logs is ~7 %: the bands are +-30 % of the factors.
    if (vel) {
      EXPECT_GT(ratio, 3.5);
      EXPECT_LT(ratio, 6.5);
    } else {
      EXPECT_GT(ratio, 1.6);
      EXPECT_LT(ratio, 3.0);
    }
  }
}

// A log that only the lag-1 rule refuses (issue 34 item 13): the ZMP sensors drift slowly
// (3 cm, a 3 s period) on a log with negligible noise. Every other rule passes (omega off its
// bound, h = 0.93 m physical, the interval narrow); the residuals are one slow misfit (lag-1
// correlation 0.98). Without the rule the fit is accepted with omega 12 % off and an interval
// that excludes the true one.
TEST(LipFit, ASlowSensorDriftIsRefusedByTheLagOneRuleAlone) {
  const GaitLog g = slow_drift_log();
  const LipFitResult r = fit_lip(g);
  EXPECT_EQ(r.status, LipFitResult::Status::kRefused);
  EXPECT_NE(r.message.find("lag-1 correlation"), std::string::npos) << r.message;
  EXPECT_GT(r.residual_lag1, 0.95);
  LipFitOptions no_rule;
  no_rule.max_residual_correlation = 1.0;
  const LipFitResult accepted = fit_lip(g, no_rule);
  ASSERT_EQ(accepted.status, LipFitResult::Status::kConverged) << accepted.message;
  const double omega = std::sqrt(9.81 / 0.72);
  EXPECT_GT(std::abs(accepted.omega / omega - 1.0), 0.1);
  EXPECT_FALSE(omega >= accepted.omega_lower && omega <= accepted.omega_upper);  // silently wrong
}

// omega given (`fit --omega`, lip_fit.hpp): the slow-drift log above, which the free fit refuses
// by the lag-1 rule, with the true omega given. omega is held exactly (interval of zero width),
// the fit converges, the lag-1 correlation is still reported, and the push bound is the direct
// recomputation at that omega alone; the drift (3 cm on the ZMP, omega^2 * 0.03 = 0.41 m/s^2 as
// a push) is inside it. A given omega whose CoM height is not physical is refused naming --omega.
TEST(LipFit, AGivenOmegaIsHeldAndTheBoundIsTheDirectRecomputationAtIt) {
  const GaitLog g = slow_drift_log();
  ASSERT_EQ(fit_lip(g).status, LipFitResult::Status::kRefused);
  const double omega = std::sqrt(9.81 / 0.72);
  LipFitOptions o;
  o.known_omega = omega;
  const LipFitResult r = fit_lip(g, o);
  ASSERT_EQ(r.status, LipFitResult::Status::kConverged) << r.BriefReport();
  EXPECT_TRUE(r.omega_given);
  EXPECT_EQ(r.omega, omega);
  EXPECT_EQ(r.omega_lower, omega);
  EXPECT_EQ(r.omega_upper, omega);
  EXPECT_EQ(r.omega_relative_error, 0.0);
  EXPECT_NEAR(r.com_height, 0.72, 1e-12);
  EXPECT_GT(r.residual_lag1, 0.9);
  for (int a = 0; a < 2; ++a) {
    const double direct = direct_push_bound(g, a, {omega}, r.zmp_offset(a), 1);
    EXPECT_NEAR(r.w_max(a), direct, 1e-9 * std::max(1.0, direct)) << "axis " << a;
    EXPECT_GT(r.w_max(a), omega * omega * 0.03 * 0.9) << "axis " << a;  // the drift's push, nearly all of it
  }
  EXPECT_NE(r.to_yaml("test").find("omega_error: 0"), std::string::npos);
  LipFitOptions bad;
  bad.known_omega = 100.0;  // h = 0.001 m
  try {
    fit_lip(g, bad);
    ADD_FAILURE() << "an unphysical --omega was accepted";
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("--omega = 100"), std::string::npos) << e.what();
  }
}
