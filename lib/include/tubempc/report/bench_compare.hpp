// Two Google Benchmark JSON files side by side (`tubempc bench-compare A.json B.json`), as Google
// Benchmark's tools/compare.py does: per benchmark (run_name) present in both, the repetitions'
// wall (real_time) and CPU times, the change of the median, new / old - 1, and the two-sided
// Mann-Whitney U test of the repetitions (report/mann_whitney.hpp). A change is significant when
// p < alpha AND |change| > threshold; a significant slowdown of the wall time is a regression.
// Both files need >= 5 repetitions per benchmark (--benchmark_repetitions; with fewer the U test
// cannot reach p < 0.01) and the same machine (the context's host, CPUs, MHz and caches) unless
// `any_machine`.
#pragma once

#include <string>
#include <vector>

#include "tubempc/report/mann_whitney.hpp"

namespace tubempc {

struct BenchCompareOptions {
  double threshold = 0.05;  // relative change of the median
  double alpha = 0.01;      // U test
  bool any_machine = false;
  bool IsValid(std::string* why) const;
};

struct BenchChange {
  std::string name;
  std::vector<double> old_time, new_time, old_cpu, new_cpu;  // ns, one per repetition
  double old_median = 0.0, new_median = 0.0, change = 0.0;   // wall, ns
  double cpu_change = 0.0;
  MannWhitneyResult test, cpu_test;
  bool significant = false, regression = false;
};

struct BenchComparison {
  std::string old_source, new_source, old_machine, new_machine;
  BenchCompareOptions options;
  std::vector<BenchChange> rows;
  std::vector<std::string> only_old, only_new;
  int regressions() const;
  std::string to_markdown() const;
};

// The repetition samples of a benchmark file by run_name. Throws ScenarioError naming the file
// (not JSON, a duplicate key, no 'benchmarks', a benchmark with fewer than 5 repetitions, an
// unknown time unit).
struct BenchRuns {
  std::string machine;  // "host, N CPUs at M MHz, caches ..."
  std::vector<std::pair<std::string, std::pair<std::vector<double>, std::vector<double>>>> runs;  // name -> (wall, cpu) ns
};
BenchRuns read_benchmark_runs(const std::string& json_text, const std::string& source);

// The median of a sample (the mean of the middle two for an even size); InvalidValueError if empty.
double sample_median(std::vector<double> v);
// One benchmark's two runs compared (the row of the table): medians, change, U tests, verdict.
// The one computation bench-compare and the history page (report/history_page.hpp) share.
BenchChange compare_benchmark_samples(const std::string& name, std::vector<double> old_time, std::vector<double> old_cpu,
                                      std::vector<double> new_time, std::vector<double> new_cpu,
                                      const BenchCompareOptions& options);

// Throws ScenarioError naming both files when they come from different machines (and not
// options.any_machine), InvalidValueError for bad options.
BenchComparison compare_benchmarks(const std::string& old_text, const std::string& old_source, const std::string& new_text,
                                   const std::string& new_source, const BenchCompareOptions& options = {});

}  // namespace tubempc
