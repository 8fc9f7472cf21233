// The robot closed loop (robot/humanoid_gait.hpp): JVRC-1 (and the G1, below) in MuJoCo at 1 kHz, the whole-body
// controller every step, the two LQR-tube axis MPCs at 100 Hz, on straight_10.
// Reported: wall time per walk and the real-time factor (simulated s per wall s, counter
// "realtime_x"). The target: at least 5x real time on one core. Argument "loop": 1 the
// default robot loop (datasets/scenarios/jvrc1_stabilised.yaml: the stabiliser, the MPC on the
// 0.028 s estimate, the landing correction, a 2.5 s start; 13 s of walk and stand), 0 the open loop before issue 32
// (jvrc1_open_loop.yaml: kappa = 0.005, no stabiliser; 11.1 s).
#include <benchmark/benchmark.h>

#include "benchmark_main.hpp"

#include <string>

#include "tubempc/plant/robot_plant.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/gait_scenario.hpp"

namespace {

void BM_Jvrc1WalksStraight10(benchmark::State& state) {
  const tubempc::GaitScenario s = tubempc::load_gait_scenario(
      std::string(TUBEMPC_SOURCE_DIR) + (state.range(0) == 1 ? "/datasets/scenarios/jvrc1_stabilised.yaml" : "/datasets/scenarios/jvrc1_open_loop.yaml"));
  double simulated = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    tubempc::GaitExperiment g = tubempc::build_gait_experiment(s);  // loads the model
    state.ResumeTiming();
    const tubempc::GaitRunResult r = g.run();
    benchmark::DoNotOptimize(r.summary.min_polygon_margin);
    simulated += r.summary.steps * g.plan.dt + g.plant_as<tubempc::RobotPlantModel>()->walk.settle;
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Jvrc1WalksStraight10)->ArgName("loop")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

// The Unitree G1 (2 ms step, five physics steps per sample) on its straight_10
// (datasets/scenarios/g1_stabilised.yaml: the stabiliser, the MPC on the 0.1 s estimate, the
// ramped correction; 12 s of walk and stand).
void BM_G1WalksStraight10(benchmark::State& state) {
  const tubempc::GaitScenario s =
      tubempc::load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/g1_stabilised.yaml");
  double simulated = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    tubempc::GaitExperiment g = tubempc::build_gait_experiment(s);
    state.ResumeTiming();
    const tubempc::GaitRunResult r = g.run();
    benchmark::DoNotOptimize(r.summary.min_polygon_margin);
    simulated += r.summary.steps * g.plan.dt + g.plant_as<tubempc::RobotPlantModel>()->walk.settle;
  }
  state.counters["realtime_x"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_G1WalksStraight10)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

TUBEMPC_BENCHMARK_MAIN()
