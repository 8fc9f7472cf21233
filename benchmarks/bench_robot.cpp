// The robot closed loop (robot/humanoid_gait.hpp): JVRC-1 (and the G1, below) in MuJoCo at 1 kHz, the whole-body
// controller every step, the two LQR-tube axis MPCs at 100 Hz, on straight_10 (9.1 s of walk).
// Reported: wall time per walk and the real-time factor (simulated s per wall s, counter
// "realtime_x"). The target: at least 5x real time on one core. Argument 1: the
// stabiliser on (plant.stabiliser.zmp_gain 50) with the MPC on the raw measurement
// (command_correction 1), the walk from rest it needs (a 1.5 s initial double support).
#include <benchmark/benchmark.h>

#include "benchmark_main.hpp"

#include <string>

#include "tubempc/plant/robot_plant.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/io/gait_scenario.hpp"

namespace {

void BM_Jvrc1WalksStraight10(benchmark::State& state) {
  tubempc::GaitScenario s =
      tubempc::load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_straight_10.yaml");
  if (state.range(0) == 1) {
    s.plan.timing.initial_double_support = 1.5;
    s.robot->command_correction = 1.0;
    s.robot->zmp_admittance_gain = 50.0;
  }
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
BENCHMARK(BM_Jvrc1WalksStraight10)->ArgName("stabiliser")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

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
