// bench-compare (report/bench_compare.hpp) and its U test (report/mann_whitney.hpp). The p-values
// are SciPy 1.10.1's scipy.stats.mannwhitneyu(a, b, alternative='two-sided') on the same samples
// (method "auto": exact for the small tie-free cases, the normal approximation with tie and
// continuity corrections otherwise), an independent implementation, to 1e-12.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "tubempc/common/errors.hpp"
#include "tubempc/report/bench_compare.hpp"
#include "tubempc/report/mann_whitney.hpp"

using namespace tubempc;

TEST(MannWhitney, AgreesWithSciPyTo1e12) {
  struct Case {
    const char* name;
    std::vector<double> a, b;
    double u1, p;
    bool exact;
  };
  std::vector<double> a10, b12;
  for (int i = 0; i < 10; ++i) a10.push_back(std::fmod(i * 1.3, 7.0));
  for (int i = 0; i < 12; ++i) b12.push_back(std::fmod(i * 0.9, 8.0) + 0.5);
  const std::vector<Case> cases = {
      {"exact5", {1.0, 2.1, 3.3, 4.2, 5.6}, {2.5, 3.9, 6.1, 7.2, 8.8}, 5.0, 0.15079365079365079, true},
      {"separated5", {10.0, 10.1, 10.2, 10.3, 10.4}, {13.0, 13.1, 13.2, 13.3, 13.4}, 0.0, 0.007936507936507936, true},
      {"ties5", {1, 2, 2, 3, 4}, {2, 3, 3, 5, 6}, 6.0, 0.19882894401644247, false},
      {"asym10x12", a10, b12, 55.0, 0.7666793603687381, false},
      {"exact3x7", {0.5, 3.2, 8.1}, {1.1, 2.2, 3.3, 4.4, 5.5, 6.6, 7.7}, 9.0, 0.8333333333333333, true},
  };
  for (const Case& c : cases) {
    const MannWhitneyResult r = mann_whitney_u(c.a, c.b);
    EXPECT_EQ(r.u1, c.u1) << c.name;
    EXPECT_NEAR(r.p, c.p, 1e-12) << c.name;
    EXPECT_EQ(r.exact, c.exact) << c.name;
  }
  EXPECT_THROW(mann_whitney_u({}, {1.0}), InvalidValueError);
  EXPECT_THROW(mann_whitney_u({1.0, NAN}, {1.0}), InvalidValueError);
}

namespace {

// A Google Benchmark JSON with `reps` repetitions of two benchmarks: BM_Solve at `solve` ns
// (times 1 + 0.01 i for repetition i) and BM_Sets at 500 ns, plus the aggregates. The CPU time
// is the real time, or BM_Solve's `solve_cpu` ns (times the same factors) when that is positive.
std::string bench_json(int reps, double solve, const std::string& host = "vm", double solve_cpu = 0.0) {
  std::ostringstream os;
  os.precision(17);
  os << "{\"context\": {\"host_name\": \"" << host << "\", \"num_cpus\": 2, \"mhz_per_cpu\": 2600, \"caches\": []},\n \"benchmarks\": [";
  bool first = true;
  for (const char* name : {"BM_Solve", "BM_Sets"}) {
    const bool solve_row = std::string(name) == "BM_Solve";
    const double base = solve_row ? solve : 500.0, cpu_base = solve_row && solve_cpu > 0 ? solve_cpu : base;
    for (int i = 0; i < reps; ++i) {
      os << (first ? "" : ",\n") << "{\"name\": \"" << name << "\", \"run_name\": \"" << name
         << "\", \"run_type\": \"iteration\", \"repetitions\": " << reps << ", \"repetition_index\": " << i
         << ", \"real_time\": " << base * (1 + 0.01 * i) << ", \"cpu_time\": " << cpu_base * (1 + 0.01 * i) << ", \"time_unit\": \"ns\"}";
      first = false;
    }
    os << ",\n{\"name\": \"" << name << "_median\", \"run_name\": \"" << name
       << "\", \"run_type\": \"aggregate\", \"aggregate_name\": \"median\", \"real_time\": " << base << ", \"cpu_time\": " << base
       << ", \"time_unit\": \"ns\"}";
  }
  os << "]}\n";
  return os.str();
}

}  // namespace

// A planted regression: BM_Solve 30 % slower over 5 repetitions each (p = 2 / 252 < 0.01) is
// flagged, BM_Sets unchanged is not; the same files the other way round are a speed-up, not a
// regression; a 4.5 % slowdown with p < 0.01 is below the 5 % threshold.
TEST(BenchCompare, APlantedThirtyPercentSlowdownIsFlaggedAndNothingElse) {
  const BenchComparison c = compare_benchmarks(bench_json(5, 1000), "old.json", bench_json(5, 1300), "new.json");
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0].name, "BM_Solve");
  EXPECT_NEAR(c.rows[0].change, 0.3, 1e-12);
  EXPECT_NEAR(c.rows[0].test.p, 2.0 / 252.0, 1e-15);
  EXPECT_TRUE(c.rows[0].regression);
  EXPECT_FALSE(c.rows[1].significant);
  EXPECT_EQ(c.regressions(), 1);
  EXPECT_NE(c.to_markdown().find("**slower**"), std::string::npos);
  const BenchComparison back = compare_benchmarks(bench_json(5, 1300), "new.json", bench_json(5, 1000), "old.json");
  EXPECT_EQ(back.regressions(), 0);
  EXPECT_TRUE(back.rows[0].significant);
  const BenchComparison small = compare_benchmarks(bench_json(5, 1000), "old.json", bench_json(5, 1045), "new.json");
  EXPECT_LT(small.rows[0].test.p, 0.01);
  EXPECT_FALSE(small.rows[0].significant);
}

// The CPU columns are the CPU samples' own: BM_Solve's real time 30 % slower while its CPU time
// is 10 % slower (the rest of the wall time waited), BM_Sets unchanged in both. A CPU change
// taken against the old real time, or the CPU test run on the real times, reads -56 % or the
// real time's p here.
TEST(BenchCompare, TheCpuChangeAndItsTestAreTheCpuSamplesOwn) {
  const BenchComparison c =
      compare_benchmarks(bench_json(5, 1000, "vm", 400), "old.json", bench_json(5, 1300, "vm", 440), "new.json");
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0].name, "BM_Solve");
  EXPECT_NEAR(c.rows[0].change, 0.3, 1e-12);
  EXPECT_NEAR(c.rows[0].cpu_change, 0.1, 1e-12);
  EXPECT_NEAR(c.rows[0].cpu_test.p, 2.0 / 252.0, 1e-15);  // the five new CPU samples all above the old
  EXPECT_NEAR(c.rows[1].cpu_change, 0.0, 1e-15);
  // The CPU samples of BM_Solve overlap when its CPU time is unchanged but for the order: p = 1.
  const BenchComparison same_cpu =
      compare_benchmarks(bench_json(5, 1000, "vm", 400), "old.json", bench_json(5, 1300, "vm", 400), "new.json");
  EXPECT_NEAR(same_cpu.rows[0].cpu_change, 0.0, 1e-15);
  EXPECT_GT(same_cpu.rows[0].cpu_test.p, 0.9);
  EXPECT_LT(same_cpu.rows[0].test.p, 0.01);
}

// Bad input: one error naming the file.
TEST(BenchCompare, BadFilesAreRefusedNamingTheFile) {
  auto refused = [](const std::string& a, const std::string& b, const std::string& needle, bool any = false) {
    BenchCompareOptions o;
    o.any_machine = any;
    try {
      compare_benchmarks(a, "old.json", b, "new.json", o);
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused(bench_json(1, 1000), bench_json(5, 1000), "old.json: BM_Solve has 1 repetition");
  refused(bench_json(5, 1000), bench_json(4, 1000), "new.json: BM_Solve has 4 repetition");
  refused(bench_json(5, 1000), bench_json(5, 1000, "other"), "different machines");
  refused(bench_json(5, 1000), "{\"benchmarks\": [", "new.json: not JSON");
  refused("{\"context\": {}, \"context\": {}, \"benchmarks\": []}", bench_json(5, 1000), "old.json: duplicate key");
  EXPECT_NO_THROW(compare_benchmarks(bench_json(5, 1000), "a", bench_json(5, 1000, "other"), "b", [] {
    BenchCompareOptions o;
    o.any_machine = true;
    return o;
  }()));
}

// Google Benchmark writes a non-finite counter (the cv of identical repetitions) as a bare NaN or
// Infinity, which JSON does not have: such a file is read, the literals as null; the same words
// inside a string (a benchmark's name) are left alone. (A real run of bench_qp with 10
// repetitions wrote "not_optimal": NaN in its cv aggregate, and the file was refused as not JSON.)
TEST(BenchCompare, ReadsGoogleBenchmarksNonFiniteLiterals) {
  std::string text = bench_json(5, 1000.0);
  const std::string aggregate = ",\n{\"name\": \"BM_Solve_cv NaN\", \"run_name\": \"BM_Solve\", \"run_type\": \"aggregate\", "
                                "\"aggregate_name\": \"cv\", \"real_time\": 0.01, \"cpu_time\": 0.01, \"time_unit\": \"ns\", "
                                "\"not_optimal\": NaN, \"big\": Infinity, \"small\": -Infinity, \"neg\": -NaN}";
  text.insert(text.rfind(']'), aggregate);
  const BenchRuns r = read_benchmark_runs(text, "nan.json");
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_EQ(r.runs[0].first, "BM_Solve");
  EXPECT_EQ(r.runs[0].second.first.size(), 5u);  // the aggregate is not a repetition
  // A bare NaN inside an iteration's time is still no number.
  std::string bad = bench_json(5, 1000.0);
  bad.replace(bad.find("\"real_time\": 1000"), 17, "\"real_time\": NaN");
  EXPECT_THROW(read_benchmark_runs(bad, "bad.json"), ScenarioError);
}
