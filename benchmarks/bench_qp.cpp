// Receding-horizon sequences of IS-MPC QPs (DESIGN §4) along a straight walk: 0.5 s standing,
// 20 steps of 0.2 m (0.4 s single, 0.1 s double support), 1 s standing, 0.1 m ZMP box,
// h = 0.8 m, Psi = 10, and the tracking variant beta = 100 (z_ref = support-foot centre).
// Each benchmark iteration solves the whole sequence; every QP is timed alone and the
// counters report the median and 90th percentile per QP in microseconds.
//   build/release/benchmarks/bench_qp --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include "benchmark_main.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <map>
#include <memory>

#include "tubempc/gait/footstep_plan.hpp"
#include "tubempc/gait/lqr_tube_gait.hpp"
#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/model/examples.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/mpc/is_mpc.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/tridiagonal_qp.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/mpc/examples.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"
#include "tubempc/sim/closed_loop.hpp"

using namespace tubempc;
using Clock = std::chrono::steady_clock;

namespace {
struct Sequence {
  std::unique_ptr<IsMpcQp> qp;
  std::vector<Eigen::Vector3d> states;
};

// Built once per configuration: the nominal closed loop gives the states at which the QPs are posed.
const Sequence& sequence(int N, double delta, double beta) {
  static std::map<std::tuple<int, double, double>, Sequence> cache;
  auto key = std::make_tuple(N, delta, beta);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const FootstepPlan plan = straight_walk();
  const Eigen::Index K = static_cast<Eigen::Index>(std::ceil(plan.duration() / delta)) + 1;
  IsMpcOptions o;
  o.omega = lip_omega(9.81, 0.8);
  o.delta = delta;
  o.horizon = N;
  o.input_weight = 10.0;
  o.zmp_tracking_weight = beta;
  Sequence s;
  s.qp = std::make_unique<IsMpcQp>(o, sample_zmp_bounds(plan, delta, K));
  s.states = simulate_is_mpc_nominal(*s.qp, Eigen::Vector3d::Zero(), K - 1).states;
  s.states.pop_back();
  return cache.emplace(key, std::move(s)).first->second;
}

void report(benchmark::State& state, std::vector<double>& us, int fails) {
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p90_us"] = us[(us.size() * 9) / 10];
  state.counters["qps"] = static_cast<double>(us.size());
  state.counters["not_optimal"] = fails;
}

// kDenseHot: the dense solver started from the optimal working set of the same QP (found by an
// untimed cold solve): the floor of any warm start, i.e. the solve's fixed work and its KKT check.
enum Solver { kDenseCold, kDenseWarm, kStructuredCold, kStructuredWarm, kDenseHot };

void BM_IsMpcSequence(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const double delta = state.range(1) == 1 ? 0.01 : 0.05;
  const double beta = state.range(2) == 1 ? 100.0 : 0.0;
  const Solver solver = static_cast<Solver>(state.range(3));
  const Sequence& seq = sequence(N, delta, beta);
  std::vector<double> us;
  us.reserve(seq.states.size() * 8);
  int fails = 0;
  DenseQpSolver dense;
  QpProblem d = seq.qp->dense_template();
  if (solver == kDenseCold || solver == kDenseWarm || solver == kDenseHot) dense.setup(d);
  TridiagonalQpSolver tri;
  tri.reserve(N);
  TridiagonalQp zq;
  std::vector<ActiveConstraint> warm;
  warm.reserve(size_t(N) + 1);
  std::vector<signed char> warm_states;
  for (auto _ : state) {
    warm.clear();
    warm_states.clear();
    for (size_t k = 0; k < seq.states.size(); ++k) {
      const Eigen::Vector3d& x = seq.states[k];
      if (solver == kDenseCold || solver == kDenseWarm || solver == kDenseHot) {
        seq.qp->fill_dense_vectors(x, Eigen::Index(k), &d);
        if (solver == kDenseHot) {
          dense.update_vectors(d.f, d.e, d.l, d.u);
          warm = dense.solve().active_set;
        }
        const auto t0 = Clock::now();
        dense.update_vectors(d.f, d.e, d.l, d.u);
        const QpResult& r = solver == kDenseCold ? dense.solve() : dense.solve(warm);
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (r.status != QpStatus::kOptimal) ++fails;
        if (solver == kDenseWarm) {
          // Shift: row i of the next QP is row i+1 of this one.
          warm.clear();
          for (const ActiveConstraint& a : r.active_set) {
            if (a.kind != ActiveConstraint::Kind::kEquality && a.index > 0) warm.push_back({a.kind, a.index - 1});
          }
        }
        benchmark::DoNotOptimize(r.objective);
      } else {
        seq.qp->fill_zmp_form(x, Eigen::Index(k), &zq);
        const auto t0 = Clock::now();
        if (solver == kStructuredWarm && warm_states.size() == size_t(N)) {
          std::rotate(warm_states.begin(), warm_states.begin() + 1, warm_states.end());
        }
        const TridiagonalQpResult& r = tri.solve(zq, solver == kStructuredWarm ? warm_states : std::vector<signed char>{});
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (r.status != QpStatus::kOptimal) ++fails;
        if (solver == kStructuredWarm) warm_states = r.bound_state;
        benchmark::DoNotOptimize(r.objective);
      }
    }
  }
  report(state, us, fails);
}

void Configs(benchmark::internal::Benchmark* b) {
  for (int beta : {0, 1})
    for (int dt : {0, 1})
      for (int N : {20, 50, 100, 200})
        for (int s : {kDenseCold, kDenseWarm, kStructuredCold, kStructuredWarm}) b->Args({N, dt, beta, s});
  b->ArgNames({"N", "dt001", "track", "solver"});
}
BENCHMARK(BM_IsMpcSequence)->Apply(Configs)->Unit(benchmark::kMillisecond)->MinTime(0.2);
// Growth in N of the structured solver alone (the dense one is O(N^3)): delta = 0.01, tracking.
void LargeN(benchmark::internal::Benchmark* b) {
  for (int N : {100, 200, 400, 800, 1600})
    for (int s : {kStructuredCold, kStructuredWarm}) b->Args({N, 1, 1, s});
  b->ArgNames({"N", "dt001", "track", "solver"});
}
BENCHMARK(BM_IsMpcSequence)->Name("BM_IsMpcSequenceLargeN")->Apply(LargeN)->Unit(benchmark::kMillisecond)->MinTime(0.2);

// Issue 8 items 2 and 4: the dense and structured solvers on the six sequences of the DAQP comparison (delta 0.05 with
// N = 20, 40, 80, 160; delta 0.01 with N = 100, 200; tracking), cold and shifted warm start.
//   bench_qp --benchmark_filter=IsMpcDense --benchmark_counters_tabular=true
void DaqpConfigs(benchmark::internal::Benchmark* b) {
  for (auto [N, dt] : {std::pair{20, 0}, {40, 0}, {80, 0}, {160, 0}, {100, 1}, {200, 1}})
    for (int s : {kDenseCold, kDenseWarm, kDenseHot, kStructuredWarm}) b->Args({N, dt, 1, s});
  b->ArgNames({"N", "dt001", "track", "solver"});
}
BENCHMARK(BM_IsMpcSequence)->Name("BM_IsMpcDense")->Apply(DaqpConfigs)->Unit(benchmark::kMillisecond)->MinTime(0.2);

// Reference point: a bare Eigen Cholesky of the dense H (tracking variant).
void BM_DenseCholeskyOnly(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const Sequence& seq = sequence(N, 0.01, 100.0);
  const Eigen::MatrixXd H = seq.qp->dense_template().H;
  Eigen::LLT<Eigen::MatrixXd> llt(N);
  for (auto _ : state) {
    llt.compute(H);
    benchmark::DoNotOptimize(llt.matrixLLT().data());
  }
}
BENCHMARK(BM_DenseCholeskyOnly)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);
// The LQR-pre-stabilised restricted MPC of Section 2.3 (dense Goldfarb-Idnani path): one
// closed loop of 200 steps under the adversarial disturbance, each MPC step timed alone.
void BM_RestrictedMpcStep(benchmark::State& state) {
  // solver: 0 condensed dense cold, 1 condensed dense warm, 2 stage (dual active set).
  const int N = static_cast<int>(state.range(0));
  const int solver = static_cast<int>(state.range(1));
  const bool warm = solver == 1;
  if (solver < 2 && N > 200) {
    state.SkipWithError("the dense path is not run above N = 200 (seconds per step)");
    return;
  }
  RestrictedConstraintMpc stage_mpc = examples::section23_mpc(N);
  RestrictedMpcOptions o = stage_mpc.options();
  o.backend = solver == 2 ? MpcBackend::kStage : MpcBackend::kCondensedDense;
  RestrictedConstraintMpc mpc(stage_mpc.system(), stage_mpc.lqr(),
                              {Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 2.0)},
                              {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)}, Bounds{},
                              Box::symmetric(2, 0.2), o);
  const LtiSystem& sys = mpc.system();
  const Eigen::MatrixXd &A = sys.A(), &B = sys.B();
  const Bounds Y{Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 2.0)};
  std::vector<double> us;
  int fails = 0;
  for (auto _ : state) {
    DisturbanceGenerator gen(Box::symmetric(2, 0.2), {DisturbanceKind::kAdversarial, 1, 0});
    Eigen::VectorXd x = Eigen::Vector2d(1.0, -0.5);
    for (int k = 0; k < 200; ++k) {
      const auto t0 = Clock::now();
      const MpcSolution& s = mpc.solve(x, warm);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      if (s.status != MpcStatus::kOptimal) ++fails;
      const Eigen::VectorXd u = s.input;
      x = A * x + B * u + gen.next(k, lti_badness(sys, x, u, Y, Bounds{}));
    }
  }
  report(state, us, fails);
}
BENCHMARK(BM_RestrictedMpcStep)
    ->ArgsProduct({{20, 50, 100, 200, 400, 800}, {0, 1, 2}})
    ->ArgNames({"N", "solver"})
    ->Unit(benchmark::kMillisecond);
// The LQR tube gait (issue 9): the 20-step straight walk (0.2 m steps), delta = 0.01, eq. 19
// disturbance (D = [0; 0.01; 0], |w| <= 0.12, random on both axes). The lateral axis's QPs of
// one closed loop are recorded and re-solved: solver 0 the condensed dense solver (set up once,
// the rows do not change along the gait, warm-started), 1 the stage solver.
struct GaitWalk {
  PlanePlan plan;
  SampledPlan sampled;
  std::unique_ptr<LqrTubeAxis> x, y;
  GaitPlant plant;
};
GaitWalk make_gait_walk(int N) {
  GaitWalk g{straight_plan(20, 0.2), {}, nullptr, nullptr, {}};
  g.sampled = sample_plan(g.plan, 0.01, N);
  const double omega = lip_omega(9.81, g.plan.com_height);
  const Eigen::Vector3d D(0, 0.01, 0);
  LqrTubeOptions o;
  o.horizon = N;
  g.x = std::make_unique<LqrTubeAxis>(g.sampled, 0, omega, AxisDisturbance{D, -0.12, 0.12}, o);
  g.y = std::make_unique<LqrTubeAxis>(g.sampled, 1, omega, AxisDisturbance{D, -0.12, 0.12}, o);
  g.plant.omega = omega;
  g.plant.D = D;
  for (int a = 0; a < 2; ++a) {
    g.plant.w_lower[a] = -0.12;
    g.plant.w_upper[a] = 0.12;
    g.plant.disturbance[a].kind = DisturbanceKind::kRandom;
    g.plant.disturbance[a].seed = 5u + unsigned(a);
  }
  g.plant.dcm_limit[0] = g.plant.dcm_limit[1] = g.plan.sole.half_length;
  return g;
}

void BM_GaitTubeQp(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const bool dense_solver = state.range(1) == 0;
  GaitWalk g = make_gait_walk(N);
  const GaitRunResult run = simulate_gait(g.sampled, *g.x, *g.y, g.plant);
  DenseQpSolver dense;
  if (dense_solver) dense.setup(g.y->condensed_qp(0, run.log[0].x[1]));
  std::vector<ActiveConstraint> warm;
  std::vector<double> us;
  int fails = 0;
  for (auto _ : state) {
    for (size_t k = 0; k < run.log.size(); ++k) {
      const Eigen::Vector3d& x = run.log[k].x[1];
      if (dense_solver) {
        const QpProblem qp = g.y->condensed_qp(int(k), x);  // bounds only; not timed
        dense.update_vectors(qp.f, qp.e, qp.l, qp.u);
        const auto t0 = Clock::now();
        const QpResult& r = dense.solve(warm);
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (r.status != QpStatus::kOptimal) ++fails;
        warm = r.active_set;
      } else {
        const auto t0 = Clock::now();
        const AxisStepResult& r = g.y->step(int(k), x);
        us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        if (r.status != QpStatus::kOptimal) ++fails;
      }
    }
  }
  report(state, us, fails);
}
BENCHMARK(BM_GaitTubeQp)
    ->ArgsProduct({{50, 100, 200, 300}, {0, 1}})
    ->ArgNames({"N", "solver"})
    ->Unit(benchmark::kMillisecond);

// The whole two-axis closed loop of that walk (plant, both controllers, margins, log).
void BM_GaitTubeClosedLoop(benchmark::State& state) {
  GaitWalk g = make_gait_walk(static_cast<int>(state.range(0)));
  int steps = 0;
  for (auto _ : state) {
    const GaitRunResult run = simulate_gait(g.sampled, *g.x, *g.y, g.plant);
    steps = run.summary.steps;
    benchmark::DoNotOptimize(run.summary.min_polygon_margin);
  }
  state.counters["steps"] = steps;
}
BENCHMARK(BM_GaitTubeClosedLoop)->Arg(100)->Arg(200)->ArgNames({"N"})->Unit(benchmark::kMillisecond);

// The worst case (issue 23): the nominal MPC (no restriction) on the 20-step walk under a
// constant push of wbar (eq. 19, the upper vertex) at the longest accepted horizons. Above
// wbar = 0.3 the robot falls and the cold dual active set meets hard, badly scaled QPs at every
// sample; the closed loop's time per step is reported as its median and its maximum (the tail,
// not only the median), and the ratio to the same walk at wbar = 0.12 is read off one run.
void BM_GaitTubeWorstCase(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  const double wbar = double(state.range(1)) / 100.0;
  const PlanePlan plan = straight_plan(20, 0.2);
  const SampledPlan sampled = sample_plan(plan, 0.01, N);
  const double omega = lip_omega(9.81, plan.com_height);
  const Eigen::Vector3d D(0, 0.01, 0);
  LqrTubeOptions o;
  o.horizon = N;
  o.restriction = false;
  GaitPlant plant;
  plant.omega = omega;
  plant.D = D;
  for (int a = 0; a < 2; ++a) {
    plant.w_lower[a] = -wbar;
    plant.w_upper[a] = wbar;
    plant.disturbance[a].kind = DisturbanceKind::kConstantVertex;
    plant.disturbance[a].vertex = 1;
  }
  plant.dcm_limit[0] = plant.dcm_limit[1] = plan.sole.half_length;
  std::vector<double> us;
  int fails = 0, steps = 0;
  for (auto _ : state) {
    LqrTubeAxis x(sampled, 0, omega, AxisDisturbance{D, -wbar, wbar}, o), y(sampled, 1, omega, AxisDisturbance{D, -wbar, wbar}, o);
    const GaitRunResult run = simulate_gait(sampled, x, y, plant);
    steps = run.summary.steps;
    fails = run.summary.infeasible_steps[0] + run.summary.infeasible_steps[1];
    for (const GaitStepLog& l : run.log) us.push_back(l.solve_us[0] + l.solve_us[1]);
  }
  std::sort(us.begin(), us.end());
  state.counters["steps"] = steps;
  state.counters["qps_not_optimal"] = fails;
  state.counters["median_step_us"] = us.empty() ? 0.0 : us[us.size() / 2];
  state.counters["max_step_us"] = us.empty() ? 0.0 : us.back();
}
BENCHMARK(BM_GaitTubeWorstCase)
    ->ArgsProduct({{100, 300}, {12, 35, 50}})
    ->ArgNames({"N", "wbar_pct"})
    ->Unit(benchmark::kMillisecond);
}  // namespace

TUBEMPC_BENCHMARK_MAIN()
