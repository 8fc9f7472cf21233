// tubempc fit on a 10 000-sample log (issue 11: under 2 s): a 124-step straight walk of the
// h* = 0.72 m plant (about 100 s at delta = 0.01), 1 mm / 1 cm/s noise; with velocity (one-step
// prediction) and position only (multiple shooting, windows of 25).
#include <benchmark/benchmark.h>

#include "benchmark_main.hpp"

#include <cmath>

#include "tubempc/fit/lip_fit.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/experiment/synthetic_log.hpp"

using namespace tubempc;

namespace {

const GaitRunResult& long_walk() {
  static const GaitRunResult run = [] {
    GaitScenario s;
    s.plan = straight_plan(124, 0.2);
    s.com_height = 0.8;
    s.plant_omega_scale = std::sqrt(0.8 / 0.72);
    GaitExperiment g = build_gait_experiment(s);
    return simulate_gait(g.plan, *g.x, *g.y, g.plant);
  }();
  return run;
}

void BM_FitLog(benchmark::State& state) {
  LogNoise n;
  n.velocity = state.range(0) == 1;
  const GaitLog log = make_gait_log(long_walk(), n);
  LipFitResult r;
  for (auto _ : state) {
    r = fit_lip(log);
    double w = r.omega;  // a copy: DoNotOptimize's register constraint may clobber a member
    benchmark::DoNotOptimize(w);
  }
  if (r.status != LipFitResult::Status::kConverged) state.SkipWithError(r.message.c_str());
  state.counters["samples"] = double(log.size());
  state.counters["omega"] = r.omega;
  state.counters["omega_true"] = std::sqrt(9.81 / 0.72);
}
BENCHMARK(BM_FitLog)->Arg(1)->Arg(0)->ArgNames({"velocity"})->Unit(benchmark::kMillisecond);

}  // namespace

TUBEMPC_BENCHMARK_MAIN()
