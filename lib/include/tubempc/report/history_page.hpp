// The history of a folder of records (report/history_store.hpp) side by side, as a static page:
//   verdict timeline   tests x verify runs; a failed cell names the night's seed and its replay
//                      TUBEMPC_NIGHTLY_SEED=<seed> ctest --preset nightly -R '^<program>\.nightly$'
//                      (for a property case; a CTest test of the nightly run: -R '^<test>$'; of the
//                      sanitizer run: ctest --preset debug-asan -R '^<test>$');
//   benchmark trends   per benchmark, the median and the spread (min..max) of the wall time per
//                      bench run; each run compared with the latest earlier run ON THE SAME MACHINE
//                      (HistoryRecord::machine_key) by compare_benchmark_samples, flagged when
//                      p < alpha and |median change| > threshold (5 % default); a machine change
//                      is marked and starts a new comparison chain;
//   paper numbers      per key, the value per reproduce run; any change from the previous run is
//                      flagged (they are deterministic), a machine change marked.
// write_history_page writes OUT/index.html (no script, no server: open it from the file system),
// one SVG per benchmark beside it (bench_<i>.svg) and OUT/summary.md, the flags in text.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tubempc/report/bench_compare.hpp"
#include "tubempc/report/history_record.hpp"

namespace tubempc {

class OutputDirectory;

struct HistoryOptions {
  double threshold = 0.05;  // relative median change a benchmark flag needs
  double alpha = 0.01;      // the U test's level
  bool IsValid(std::string* why) const;
};

struct HistoryFailure {
  std::string test;    // the timeline row (HistoryTest::id)
  size_t night = 0;    // index into HistoryAnalysis::nights
  long long seed = 0;
  std::string replay;  // the command that re-runs it with the night's seed
};

struct HistoryBenchPoint {
  size_t run = 0;  // index into HistoryAnalysis::bench_runs
  double median = 0.0, min = 0.0, max = 0.0;  // wall, ns
  int repetitions = 0;
  bool machine_changed = false;  // another machine than the previous point's
  bool compared = false;         // an earlier run on the same machine exists
  size_t compared_with = 0;      // its index into bench_runs
  BenchChange change;            // valid when compared
  bool flagged() const { return compared && change.significant; }
};

struct HistoryBenchSeries {
  std::string id;  // program/name
  std::vector<HistoryBenchPoint> points;
};

struct HistoryPaperSeries {
  std::string key;
  std::vector<std::optional<double>> values;  // per reproduce run (absent: the run had no such number)
  std::vector<bool> changed;                  // differs from the previous run's value (or appeared / vanished)
  bool ever_changed() const;
};

struct HistoryAnalysis {
  HistoryOptions options;
  std::vector<HistoryRecord> nights, bench_runs, paper_runs;  // each sorted by date
  std::vector<std::string> tests;                             // the timeline's rows, sorted
  std::vector<HistoryFailure> failures;
  std::vector<HistoryBenchSeries> benchmarks;
  std::vector<HistoryPaperSeries> paper;
  std::vector<bool> paper_machine_changed;  // per reproduce run
  // The status of test `t` in night `n`: "passed", "failed", "skipped" or "" (not run).
  std::string status(size_t t, size_t n) const;
  int flagged_benchmarks() const;
  int changed_paper_numbers() const;
  // The flags as Markdown: failing nights (test, seed, replay), flagged benchmarks, changed numbers.
  std::string summary() const;
};

// The replay command of a failed test of a verify run with `seed`.
std::string history_replay_command(const HistoryTest& t, long long seed);

// InvalidValueError for bad options.
HistoryAnalysis analyse_history(std::vector<HistoryRecord> records, const HistoryOptions& options = {});

// index.html, bench_<i>.svg, summary.md into `out` (not committed: the caller commits).
void write_history_page(const HistoryAnalysis& a, OutputDirectory& out);

}  // namespace tubempc
