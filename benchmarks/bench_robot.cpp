// The robot closed loop (robot/humanoid_gait.hpp): JVRC-1 in MuJoCo at 1 kHz, the whole-body
// controller every step, the two LQR-tube axis MPCs at 100 Hz, on straight_10 (9.1 s of walk).
// Reported: wall time per walk and the real-time factor (simulated s per wall s, counter
// "realtime_x"). The target: at least 5x real time on one core.
#include <benchmark/benchmark.h>

#include "benchmark_main.hpp"

#include <string>

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/gait_scenario.hpp"

namespace {

void BM_Jvrc1WalksStraight10(benchmark::State& state) {
  const tubempc::GaitScenario s =
      tubempc::load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_straight_10.yaml");
  double simulated = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    tubempc::GaitExperiment g = tubempc::build_gait_experiment(s);  // loads the model
    state.ResumeTiming();
    const tubempc::GaitRunResult r = g.run();
    benchmark::DoNotOptimize(r.summary.min_polygon_margin);
    simulated += r.summary.steps * g.plan.dt + g.walk.settle;
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Jvrc1WalksStraight10)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

TUBEMPC_BENCHMARK_MAIN()
