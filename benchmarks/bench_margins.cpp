// The robustness margins of the standard straight walk (DESIGN §7, issue 10): all four
// formulations x three directions x five generators (random: 20 seeds) and the omega margins,
// parallel over the machine's cores. One iteration: it is the wall time of the whole table.
#include <benchmark/benchmark.h>

#include "benchmark_main.hpp"

#include <thread>

#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/margins.hpp"

using namespace tubempc;

namespace {

void BM_MarginsStraightWalk(benchmark::State& state) {
  GaitScenario s;
  s.plan = standard_plans()[0];  // straight_10, HRP-4 sole, delta = 0.01, N = 100
  s.com_height = 0.8;
  MarginOptions o;
  o.threads = static_cast<int>(state.range(0));
  int cells = 0, runs = 0;
  for (auto _ : state) {
    const MarginTable t = robustness_margins(s, o);
    cells = int(t.cells.size());
    runs = 0;
    for (const auto& c : t.cells) runs += c.runs;
  }
  state.counters["cells"] = cells;
  state.counters["closed_loops"] = runs;
}
BENCHMARK(BM_MarginsStraightWalk)->Arg(1)->Arg(2)->ArgNames({"threads"})->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

TUBEMPC_BENCHMARK_MAIN()
