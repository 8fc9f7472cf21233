// The benchmark programs' main: Google Benchmark's, with the build that was measured in the JSON's
// context ("tubempc_build": the build type and whether -march=native was on, TUBEMPC_NATIVE), so
// that two result files say whether they compare like with like.
#pragma once

#include <benchmark/benchmark.h>

#ifndef TUBEMPC_BUILD_DESCRIPTION
#define TUBEMPC_BUILD_DESCRIPTION "unknown"
#endif

#define TUBEMPC_BENCHMARK_MAIN()                                          \
  int main(int argc, char** argv) {                                       \
    benchmark::AddCustomContext("tubempc_build", TUBEMPC_BUILD_DESCRIPTION); \
    benchmark::Initialize(&argc, argv);                                   \
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;     \
    benchmark::RunSpecifiedBenchmarks();                                  \
    benchmark::Shutdown();                                                \
    return 0;                                                             \
  }
