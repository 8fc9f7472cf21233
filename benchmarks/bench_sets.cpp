// Set computations: restricted bounds over a horizon, the R_inf approximation, the exact
// certificate. Run: build/release/benchmarks/bench_sets --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true  (medians are the figures to quote)
#include <benchmark/benchmark.h>

#include "benchmark_main.hpp"

#include "random_systems.hpp"
#include "tubempc/exact/certificates.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/examples.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/sets/reachable_sets.hpp"

using namespace tubempc;

namespace {
struct Section23 {
  LtiSystem sys = examples::section23_system();
  const Eigen::MatrixXd& C = sys.C();
  LqrSolution lqr = solve_lqr(sys.A(), sys.B(), Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Constant(1, 1, 0.01));
};
}  // namespace

// Output and input bounds restricted by C R_n and F R_n, n = 0..N, from a fresh sequence (no
// cache carried over): the cost of setting up one horizon.
static void BM_RestrictedBounds(benchmark::State& state) {
  const Section23 ex;
  const int N = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const ReachableSetSequence R(ex.lqr.Phi, Eigen::MatrixXd::Identity(2, 2), Box::symmetric(2, 0.2));
    auto y = restricted_bounds(R, ex.C, Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 2.0), N);
    auto u = restricted_bounds(R, ex.lqr.F, Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0), N);
    benchmark::DoNotOptimize(y.upper.data());
    benchmark::DoNotOptimize(u.upper.data());
  }
  state.SetComplexityN(N);
}
BENCHMARK(BM_RestrictedBounds)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Arg(500)->Arg(1000)->Complexity(benchmark::oN);

// RKKM05 approximation on random stable systems with D = I, rho in [0.5, 0.8], eps = 1e-6.
static void BM_RinfApproximation(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto s = verify::random_stable_system(1234, n, n, 0.5, 0.8, true);
  int s_used = 0;
  for (auto _ : state) {
    const auto F = approximate_minimal_rpi(s.Phi, s.D, s.W, {1e-6});
    s_used = F.s;
    benchmark::DoNotOptimize(F.alpha);
  }
  state.counters["s"] = s_used;
}
BENCHMARK(BM_RinfApproximation)->DenseRange(2, 6)->Unit(benchmark::kMicrosecond);

// Exact certificate of the R_inf approximation of the LQR-closed 3-state LIP (delta = 0.01,
// h = 0.8, D = [0; 0.01; 0], |w| <= 0.12).
static void BM_ExactCertificateLip(benchmark::State& state) {
  const double omega = lip_omega(9.81, 0.8);
  const LtiSystem lip = lip_discrete_closed_form(omega, 0.01, Eigen::Vector3d(0, 0.01, 0));
  const auto lqr = solve_lqr(lip.A(), lip.B(), Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Constant(1, 1, 1.0));
  const auto F = approximate_minimal_rpi(lqr.Phi, lip.D(), Box::symmetric(1, 0.12), {1e-5});
  for (auto _ : state) {
    const Certificate c = certify_rinf_condition(F, lqr.Phi);
    if (!c.holds()) state.SkipWithError("certificate failed");
    benchmark::DoNotOptimize(c.worst_margin);
  }
  state.counters["s"] = F.s;
}
BENCHMARK(BM_ExactCertificateLip)->Unit(benchmark::kMillisecond);

TUBEMPC_BENCHMARK_MAIN()
