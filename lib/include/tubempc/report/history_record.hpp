// One run in the verification and benchmark history (reports/history/, one JSON file per run):
//   record = (kind, date, commit, machine facts, seed, tests, benchmarks, paper numbers),
//   kind ∈ {verify, bench, reproduce}; its identity (kind, date, commit) names its file:
//   <date as YYYYMMDDThhmmssZ>_<first 12 hex digits of the commit>_<kind>.json.
// A verify record holds each CTest test's and GoogleTest case's (each rapidcheck property's)
// status and time and the night's seed (from verify.sh's verdict.json); a bench record each
// benchmark's repetitions, wall and CPU time in ns (from Google Benchmark JSON with >= 5
// repetitions); a reproduce record the paper's headline numbers (reproduce's numbers.json).
// The format is versioned ("format": "tubempc-history-record", "version": 1); a reader refuses a
// later version, a truncated file, an unknown kind, with one error naming the file.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tubempc {

inline constexpr int kHistoryRecordVersion = 1;

enum class HistoryRunKind { kVerify, kBench, kReproduce };
const char* to_string(HistoryRunKind k);

struct HistoryTest {
  std::string kind;   // "program" (a CTest test) or "case" (a GoogleTest case of a property program)
  std::string suite;  // "junit" / "junit_asan" (the CTest run) or the property program's name
  std::string name;
  std::string status;  // "passed", "failed" or "skipped"
  double seconds = 0.0;
  // The row of the verdict timeline: the CTest test, or program/Suite.Case.
  std::string id() const;
};

struct HistoryBenchmark {
  std::string program;  // bench_qp, ...
  std::string name;     // Google Benchmark's run_name
  std::vector<double> real_ns, cpu_ns;  // one per repetition
  std::string id() const { return program + "/" + name; }
};

struct HistoryRecord {
  int version = kHistoryRecordVersion;
  HistoryRunKind kind = HistoryRunKind::kVerify;
  std::string date;    // UTC, YYYY-MM-DDThh:mm:ssZ
  std::string commit;  // 7 to 40 hex digits
  std::vector<std::pair<std::string, std::string>> machine;  // machine.txt's facts (key: value), date and commit left out
  std::optional<long long> seed;                             // verify: the night's rapidcheck seed
  std::optional<long long> samples_per_property;
  std::vector<HistoryTest> tests;
  std::vector<HistoryBenchmark> benchmarks;
  std::vector<std::pair<std::string, double>> paper;  // reproduce: key -> value (read back in key order)
  std::string source;  // the file it was read from (not stored)

  // kind, date, commit: the run this record claims to be.
  std::string run_id() const;
  std::string file_name() const;  // see above
  // The machine as one string (the facts in key order): timings are compared only between records where this is equal.
  std::string machine_key() const;
  bool passed() const;  // verify: no test failed
};

// The record as JSON (one object, keys in a fixed order, doubles exact: %.17g).
std::string to_json(const HistoryRecord& r);
// Reads a record; ScenarioError naming `source` for anything that is not a well-formed record of
// a version this build knows (truncated JSON, a later "version", a missing or mistyped field,
// a date or commit that does not parse).
HistoryRecord read_history_record(const std::string& text, const std::string& source);

// The parts a record is made from, each read strictly (ScenarioError naming the file):
// machine.txt ("key: value" lines; date and commit dropped, they are the record's own).
std::vector<std::pair<std::string, std::string>> parse_machine_facts(const std::string& text, const std::string& source);
// verify.sh's verdict.json: the seed, the samples, the tests.
void add_verdict(const std::string& text, const std::string& source, HistoryRecord* r);
// One Google Benchmark JSON file (program = its file name without .json): every benchmark's
// repetitions; a benchmark with fewer than 5 repetitions is refused (read_benchmark_runs).
void add_benchmark_file(const std::string& text, const std::string& source, HistoryRecord* r);
// reproduce's numbers.json.
void add_paper_numbers(const std::string& text, const std::string& source, HistoryRecord* r);
// numbers.json for `tubempc reproduce` (format "tubempc-paper-numbers", version 1).
std::string paper_numbers_json(const std::vector<std::pair<std::string, double>>& numbers);

// One run's record from its output files, each (text, source): verify and reproduce from one file
// (verdict.json, numbers.json), bench from one or more Google Benchmark files; the machine's
// facts (machine.sh's text); the commit and date (empty: now, UTC). Checked as a reader checks
// it (read_history_record of its own JSON). InvalidValueError / ScenarioError naming the input.
HistoryRecord make_history_record(HistoryRunKind kind, const std::vector<std::pair<std::string, std::string>>& inputs,
                                  const std::string& machine_text, const std::string& machine_source,
                                  const std::string& commit, const std::string& date);

// Checks a date "YYYY-MM-DDThh:mm:ssZ" (InvalidValueError naming `what` otherwise).
void check_history_date(const std::string& date, const std::string& what);
// Checks a commit: 7 to 40 lower-case hex digits (InvalidValueError naming `what` otherwise).
void check_history_commit(const std::string& commit, const std::string& what);

}  // namespace tubempc
