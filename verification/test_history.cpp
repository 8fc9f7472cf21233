// The history store and page (report/history_record.hpp, history_store.hpp, history_page.hpp):
// records read back as written and refused when truncated, from a later version, duplicated or
// made from a benchmark JSON without repetitions; the verdict timeline names a failing night's
// test, seed and replay command; a planted 30 % slowdown with 10 repetitions a side is flagged
// with the U-test p of two separated samples in closed form, a 3 % one and a
// change of machine are not; a paper number that moved is flagged, an equal one is not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/report/history_page.hpp"
#include "tubempc/report/history_store.hpp"

using namespace tubempc;
namespace fs = std::filesystem;

namespace {

const std::vector<std::pair<std::string, std::string>> kMachineA = {{"Model name", "AMD EPYC"}, {"cores", "2"}};
const std::vector<std::pair<std::string, std::string>> kMachineB = {{"Model name", "Intel Xeon"}, {"cores", "2"}};

HistoryRecord night(const std::string& date, const std::string& commit, long long seed, bool property_fails) {
  HistoryRecord r;
  r.kind = HistoryRunKind::kVerify;
  r.date = date;
  r.commit = commit;
  r.machine = kMachineA;
  r.seed = seed;
  r.samples_per_property = 1500;
  r.tests = {{"program", "junit", "test_sets.nightly", property_fails ? "failed" : "passed", 12.5},
             {"case", "test_sets", "Sets.PontryaginDifferenceIsExact", "passed", 1.0},
             {"case", "test_sets", "Sets.ReachableSetsAreNested", property_fails ? "failed" : "passed", 2.0}};
  return r;
}

// 10 repetitions at base * (1 + 0.001 i): samples of two runs whose bases differ by more than 1 %
// are separated (every sample of one below every sample of the other).
HistoryRecord bench_run(const std::string& date, const std::string& commit, double solve_ns,
                        const std::vector<std::pair<std::string, std::string>>& machine = kMachineA) {
  HistoryRecord r;
  r.kind = HistoryRunKind::kBench;
  r.date = date;
  r.commit = commit;
  r.machine = machine;
  for (const auto& [name, base] : {std::pair<const char*, double>{"BM_Solve", solve_ns}, {"BM_Sets", 500.0}}) {
    HistoryBenchmark b{"bench_qp", name, {}, {}};
    for (int i = 0; i < 10; ++i) {
      b.real_ns.push_back(base * (1 + 0.001 * i));
      b.cpu_ns.push_back(base * (1 + 0.001 * i));
    }
    r.benchmarks.push_back(b);
  }
  return r;
}

HistoryRecord paper_run(const std::string& date, const std::string& commit, double margin) {
  HistoryRecord r;
  r.kind = HistoryRunKind::kReproduce;
  r.date = date;
  r.commit = commit;
  r.machine = kMachineA;
  r.paper = {{"section3.margin.tube_balance_limit", margin}, {"section4.hold_h_at_1s.y", 30.0}, {"section2.nan", NAN}};
  return r;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tubempc_test_history_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const HistoryBenchSeries& series(const HistoryAnalysis& a, const std::string& id) {
  for (const HistoryBenchSeries& s : a.benchmarks)
    if (s.id == id) return s;
  throw std::runtime_error("no series " + id);
}

}  // namespace

TEST(HistoryRecord, ReadsBackWhatItWrote) {
  for (const HistoryRecord& r : {night("2026-11-02T03:00:00Z", "0123456789abcdef0123", 20261102, true),
                                 bench_run("2026-11-02T04:00:00Z", "0123456789abcdef0123", 1000.0),
                                 paper_run("2026-11-02T05:00:00Z", "0123456789abcdef0123", 0.3207)}) {
    const HistoryRecord b = read_history_record(to_json(r), "x.json");
    EXPECT_EQ(b.kind, r.kind);
    EXPECT_EQ(b.date, r.date);
    EXPECT_EQ(b.commit, r.commit);
    auto sorted = [](auto v) {
      std::sort(v.begin(), v.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      return v;
    };
    EXPECT_EQ(sorted(b.machine), sorted(r.machine));
    EXPECT_EQ(b.machine_key(), r.machine_key());
    EXPECT_EQ(b.seed, r.seed);
    ASSERT_EQ(b.tests.size(), r.tests.size());
    for (size_t i = 0; i < r.tests.size(); ++i) {
      EXPECT_EQ(b.tests[i].id(), r.tests[i].id());
      EXPECT_EQ(b.tests[i].status, r.tests[i].status);
      EXPECT_EQ(b.tests[i].seconds, r.tests[i].seconds);
    }
    ASSERT_EQ(b.benchmarks.size(), r.benchmarks.size());
    for (size_t i = 0; i < r.benchmarks.size(); ++i) EXPECT_EQ(b.benchmarks[i].real_ns, r.benchmarks[i].real_ns);  // exact
    const auto bp = sorted(b.paper), rp = sorted(r.paper);  // a JSON object reads back in key order
    ASSERT_EQ(bp.size(), rp.size());
    for (size_t i = 0; i < rp.size(); ++i) {
      EXPECT_EQ(bp[i].first, rp[i].first);
      EXPECT_TRUE(bp[i].second == rp[i].second || (std::isnan(bp[i].second) && std::isnan(rp[i].second)));  // exact
    }
    EXPECT_EQ(b.file_name(), r.file_name());
  }
  EXPECT_EQ(night("2026-11-02T03:00:00Z", "0123456789abcdef0123", 1, false).file_name(), "20261102T030000Z_0123456789ab_verify.json");
}

TEST(HistoryRecord, RefusesTruncatedFutureAndMalformedRecordsNamingTheFile) {
  const std::string text = to_json(night("2026-11-02T03:00:00Z", "0123456789abcdef", 7, false));
  auto message = [](const std::string& t) {
    try {
      read_history_record(t, "reports/history/r.json");
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  for (size_t cut : {size_t(1), text.size() / 3, text.size() / 2, text.size() - 3}) {
    const std::string m = message(text.substr(0, cut));
    EXPECT_NE(m.find("reports/history/r.json"), std::string::npos) << cut << ": " << m;
    EXPECT_NE(m.find("not JSON"), std::string::npos) << cut << ": " << m;
  }
  std::string future = text;
  future.replace(future.find("\"version\": 1"), 12, "\"version\": 2");
  EXPECT_NE(message(future).find("format version 2 is newer"), std::string::npos) << message(future);
  std::string bad_date = text;
  bad_date.replace(bad_date.find("2026-11-02T03"), 13, "2026-13-02T03");
  EXPECT_NE(message(bad_date).find("date"), std::string::npos);
  std::string bad_status = text;
  bad_status.replace(bad_status.find("\"passed\""), 8, "\"green\"");
  EXPECT_NE(message(bad_status).find("status"), std::string::npos) << message(bad_status);
  std::string no_seed = text;
  no_seed.replace(no_seed.find("\"seed\": 7"), 9, "\"seed\": null");
  EXPECT_NE(message(no_seed).find("seed"), std::string::npos) << message(no_seed);
}

TEST(HistoryRecord, ABenchmarkFileWithoutRepetitionsIsRefusedNamingTheFile) {
  auto file = [](int reps) {
    std::ostringstream os;
    os << "{\"context\": {\"host_name\": \"vm\"}, \"benchmarks\": [";
    for (int i = 0; i < reps; ++i)
      os << (i ? "," : "") << "{\"name\": \"BM_A\", \"run_name\": \"BM_A\", \"run_type\": \"iteration\", \"real_time\": " << 100 + i
         << ", \"cpu_time\": 100, \"time_unit\": \"ns\"}";
    return os.str() + "]}";
  };
  HistoryRecord r;
  r.kind = HistoryRunKind::kBench;
  try {
    add_benchmark_file(file(1), "reports/bench/bench_qp.json", &r);
    FAIL() << "one repetition accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("reports/bench/bench_qp.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 repetition"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(r.benchmarks.empty());
  add_benchmark_file(file(5), "reports/bench/bench_qp.json", &r);
  ASSERT_EQ(r.benchmarks.size(), 1u);
  EXPECT_EQ(r.benchmarks[0].program, "bench_qp");
  EXPECT_EQ(r.benchmarks[0].real_ns.size(), 5u);
  EXPECT_THROW(add_benchmark_file(file(5), "other/bench_qp.json", &r), ScenarioError);  // one file per program
}

// read_history's order (history_store.hpp: by date, then kind): records appended out of date
// order read back oldest first.
TEST(HistoryStore, ReadsTheRecordsOldestFirst) {
  const fs::path dir = fresh_dir("order");
  append_history_record(dir, night("2026-11-03T03:00:00Z", "aaaaaaaaaaaaaaaa", 3, false));
  append_history_record(dir, night("2026-11-01T03:00:00Z", "bbbbbbbbbbbbbbbb", 1, false));
  append_history_record(dir, night("2026-11-02T03:00:00Z", "cccccccccccccccc", 2, false));
  const std::vector<HistoryRecord> v = read_history(dir, 1 << 20);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0].date, "2026-11-01T03:00:00Z");
  EXPECT_EQ(v[1].date, "2026-11-02T03:00:00Z");
  EXPECT_EQ(v[2].date, "2026-11-03T03:00:00Z");
  EXPECT_EQ(v[0].commit, "bbbbbbbbbbbbbbbb");
}

TEST(HistoryStore, AppendsNeverRewritesAndRefusesTwoRecordsOfOneRun) {
  const fs::path dir = fresh_dir("store");
  const HistoryRecord a = night("2026-11-02T03:00:00Z", "0123456789abcdef", 1, false);
  const fs::path written = append_history_record(dir, a);
  EXPECT_EQ(written.filename().string(), a.file_name());
  const std::string before = slurp(written);
  HistoryRecord again = a;
  again.tests[0].status = "failed";
  EXPECT_THROW(append_history_record(dir, again), InvalidValueError);
  EXPECT_EQ(slurp(written), before);  // the older record is untouched
  append_history_record(dir, night("2026-11-03T03:00:00Z", "0123456789abcdef", 2, false));
  EXPECT_EQ(read_history(dir, 1 << 20).size(), 2u);
  // A copy under another name claims the same run: refused, naming both files.
  fs::copy_file(written, dir / "copy.json");
  try {
    read_history(dir, 1 << 20);
    FAIL() << "two records of one run accepted";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("copy.json"), std::string::npos) << m;
    EXPECT_NE(m.find(a.file_name()), std::string::npos) << m;
    EXPECT_NE(m.find("same run"), std::string::npos) << m;
  }
  fs::remove(dir / "copy.json");
  // A truncated record in the folder: refused naming it.
  {
    std::ofstream(dir / "20261104T030000Z_0123456789ab_verify.json") << before.substr(0, before.size() / 2);
  }
  try {
    read_history(dir, 1 << 20);
    FAIL() << "a truncated record accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("20261104T030000Z_0123456789ab_verify.json"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(HistoryPage, TheMiddleNightsFailingPropertyIsNamedWithItsSeedAndReplay) {
  const HistoryAnalysis a = analyse_history({night("2026-11-03T03:00:00Z", "2222222222", 20261103, false),
                                             night("2026-11-02T03:00:00Z", "1111111111", 20261102, true),
                                             night("2026-11-01T03:00:00Z", "0000000000", 20261101, false)});
  ASSERT_EQ(a.nights.size(), 3u);
  EXPECT_EQ(a.nights[1].seed, 20261102);  // sorted by date
  ASSERT_EQ(a.failures.size(), 2u);       // the CTest test and its property case
  const HistoryFailure& f = a.failures[1];
  EXPECT_EQ(f.night, 1u);
  EXPECT_EQ(f.test, "test_sets/Sets.ReachableSetsAreNested");
  EXPECT_EQ(f.seed, 20261102);
  EXPECT_EQ(f.replay, "TUBEMPC_NIGHTLY_SEED=20261102 ctest --preset nightly -R '^test_sets\\.nightly$'");
  EXPECT_EQ(a.failures[0].replay, "TUBEMPC_NIGHTLY_SEED=20261102 ctest --preset nightly -R '^test_sets\\.nightly$'");
  for (size_t n = 0; n < 3; ++n) {
    for (size_t t = 0; t < a.tests.size(); ++t) {
      const bool bad = n == 1 && a.tests[t] != "test_sets/Sets.PontryaginDifferenceIsExact";
      EXPECT_EQ(a.status(t, n), bad ? "failed" : "passed") << a.tests[t] << " night " << n;
    }
  }
  const std::string s = a.summary();
  EXPECT_NE(s.find("test_sets/Sets.ReachableSetsAreNested failed on 2026-11-02 03:00 1111111, seed 20261102"), std::string::npos) << s;
  EXPECT_NE(s.find(f.replay), std::string::npos);
  // A sanitizer run's test replays under the sanitizer preset.
  EXPECT_EQ(history_replay_command({"program", "junit_asan", "test_qp", "failed", 1.0}, 5), "ctest --preset debug-asan -R '^test_qp$'");
}

TEST(HistoryPage, APlantedThirtyPercentSlowdownIsFlaggedWithItsUTestP) {
  const HistoryAnalysis a = analyse_history({bench_run("2026-11-01T04:00:00Z", "0000000000", 1000.0),
                                             bench_run("2026-11-02T04:00:00Z", "1111111111", 1030.0),
                                             bench_run("2026-11-03T04:00:00Z", "2222222222", 1339.0),
                                             bench_run("2026-11-04T04:00:00Z", "3333333333", 2000.0, kMachineB)});
  const HistoryBenchSeries& solve = series(a, "bench_qp/BM_Solve");
  ASSERT_EQ(solve.points.size(), 4u);
  EXPECT_FALSE(solve.points[0].compared);
  // +3 %: the samples are separated, so p is tiny, but the median moved less than 5 %.
  EXPECT_TRUE(solve.points[1].compared);
  EXPECT_NEAR(solve.points[1].change.change, 0.03, 1e-12);
  EXPECT_LT(solve.points[1].change.test.p, 0.01);
  EXPECT_FALSE(solve.points[1].flagged());
  // +30 %: flagged a regression. Two separated samples of 10 (both above 8: SciPy's normal
  // approximation): U = 100, s^2 = 10 * 10 * 21 / 12, z = (U - 50 - 1/2) / s, p = erfc(z / sqrt 2).
  const HistoryBenchPoint& slow = solve.points[2];
  ASSERT_TRUE(slow.compared);
  EXPECT_EQ(slow.compared_with, 1u);
  EXPECT_NEAR(slow.change.change, 0.3, 1e-12);
  EXPECT_NEAR(slow.change.test.p, std::erfc((100.0 - 50.0 - 0.5) / std::sqrt(175.0) / std::sqrt(2.0)), 1e-12);
  EXPECT_TRUE(slow.flagged());
  EXPECT_TRUE(slow.change.regression);
  // Another machine: marked, and not compared (no earlier run there).
  EXPECT_TRUE(solve.points[3].machine_changed);
  EXPECT_FALSE(solve.points[3].compared);
  EXPECT_FALSE(solve.points[3].flagged());
  EXPECT_EQ(a.flagged_benchmarks(), 1);
  for (const HistoryBenchPoint& p : series(a, "bench_qp/BM_Sets").points) EXPECT_FALSE(p.flagged());
  // Back on machine A: compared with the latest run on A, not with the one on B.
  std::vector<HistoryRecord> more = {bench_run("2026-11-01T04:00:00Z", "0000000000", 1000.0),
                                     bench_run("2026-11-02T04:00:00Z", "1111111111", 1000.0, kMachineB),
                                     bench_run("2026-11-03T04:00:00Z", "2222222222", 700.0)};
  const HistoryAnalysis b = analyse_history(more);
  const HistoryBenchPoint& back = series(b, "bench_qp/BM_Solve").points[2];
  EXPECT_TRUE(back.machine_changed);
  ASSERT_TRUE(back.compared);
  EXPECT_EQ(back.compared_with, 0u);
  EXPECT_TRUE(back.flagged());
  EXPECT_FALSE(back.change.regression);  // faster
  const std::string s = a.summary();
  EXPECT_NE(s.find("SLOWER bench_qp/BM_Solve: +30.0 %"), std::string::npos) << s;
}

TEST(HistoryPage, AnyChangeOfAPaperNumberIsFlagged) {
  const HistoryAnalysis a = analyse_history({paper_run("2026-11-01T05:00:00Z", "0000000000", 0.3207),
                                             paper_run("2026-11-02T05:00:00Z", "1111111111", 0.3207),
                                             paper_run("2026-11-03T05:00:00Z", "2222222222", 0.32070000000000004)});
  ASSERT_EQ(a.paper.size(), 3u);
  EXPECT_EQ(a.paper[0].key, "section3.margin.tube_balance_limit");
  EXPECT_EQ(a.paper[0].changed, (std::vector<bool>{false, false, true}));  // one ulp is a change
  EXPECT_EQ(a.paper[1].changed, (std::vector<bool>{false, false, false}));
  EXPECT_EQ(a.paper[2].changed, (std::vector<bool>{false, false, false}));  // nan stays nan
  EXPECT_EQ(a.changed_paper_numbers(), 1);
}

TEST(HistoryPage, ThePageMarksTheFlagsAndNothingIsWrittenOnBadOptions) {
  const fs::path dir = fresh_dir("page");
  std::vector<HistoryRecord> records = {night("2026-11-01T03:00:00Z", "0000000000", 20261101, false),
                                        night("2026-11-02T03:00:00Z", "1111111111", 20261102, true),
                                        bench_run("2026-11-01T04:00:00Z", "0000000000", 1000.0),
                                        bench_run("2026-11-02T04:00:00Z", "1111111111", 1300.0),
                                        paper_run("2026-11-01T05:00:00Z", "0000000000", 0.32),
                                        paper_run("2026-11-02T05:00:00Z", "1111111111", 0.33)};
  HistoryOptions bad;
  bad.alpha = 2.0;
  EXPECT_THROW(analyse_history(records, bad), InvalidValueError);
  {
    OutputDirectory out(dir);
    write_history_page(analyse_history(records), out);
    out.commit();
  }
  const std::string html = slurp(dir / "index.html");
  EXPECT_NE(html.find("<td class=\"failed\" data-seed=\"20261102\">failed<br>seed 20261102</td>"), std::string::npos);
  EXPECT_NE(html.find("<li class=\"flag regression\" data-benchmark=\"bench_qp/BM_Solve\">"), std::string::npos);
  EXPECT_NE(html.find("<li class=\"flag paper-change\" data-key=\"section3.margin.tube_balance_limit\">"), std::string::npos);
  EXPECT_NE(html.find("TUBEMPC_NIGHTLY_SEED=20261102 ctest --preset nightly -R &#39;^test_sets\\.nightly$&#39;"), std::string::npos);
  const std::string svg = slurp(dir / "bench_0.svg") + slurp(dir / "bench_1.svg");
  EXPECT_NE(svg.find("class=\"flag regression\""), std::string::npos);
  EXPECT_NE(slurp(dir / "summary.md").find("SLOWER bench_qp/BM_Solve: +30.0 %"), std::string::npos);
  fs::remove_all(dir);
}
