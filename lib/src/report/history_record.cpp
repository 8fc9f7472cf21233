#include "tubempc/report/history_record.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "benchmark_json.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/text_limits.hpp"
#include "tubempc/report/bench_compare.hpp"

namespace tubempc {

namespace {

using nlohmann::json;

constexpr const char* kRecordFormat = "tubempc-history-record";
constexpr const char* kNumbersFormat = "tubempc-paper-numbers";

// `what` opens every message: "history record FILE", "verdict FILE", "paper numbers FILE".
[[noreturn]] void bad(const std::string& what, const std::string& why) { throw ScenarioError(what + ": " + why); }

const json& field(const json& j, const char* key, const std::string& source, const std::string& where = "") {
  if (!j.is_object() || !j.contains(key)) bad(source, "no field '" + where + key + "'");
  return j.at(key);
}

std::string string_field(const json& j, const char* key, const std::string& source, const std::string& where = "") {
  const json& v = field(j, key, source, where);
  if (!v.is_string()) bad(source, "'" + where + key + "' is not a string");
  return v.get<std::string>();
}

// A number, or the strings "inf", "-inf", "nan" (JSON has no non-finite numbers).
double number_value(const json& v, const std::string& source, const std::string& what) {
  if (v.is_number()) return v.get<double>();
  if (v.is_string()) {
    const std::string s = v.get<std::string>();
    if (s == "inf") return INFINITY;
    if (s == "-inf") return -INFINITY;
    if (s == "nan") return NAN;
  }
  bad(source, "'" + what + "' is not a number");
}

json number_json(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

std::optional<long long> optional_integer(const json& j, const char* key, const std::string& source) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  if (!j.at(key).is_number_integer()) bad(source, "'" + std::string(key) + "' is not an integer");
  return j.at(key).get<long long>();
}

std::vector<double> number_array(const json& j, const char* key, const std::string& source, const std::string& where) {
  const json& a = field(j, key, source, where);
  if (!a.is_array() || a.empty()) bad(source, "'" + where + key + "' is not a non-empty array");
  std::vector<double> out;
  for (const json& v : a) {
    const double x = number_value(v, source, where + key);
    if (!std::isfinite(x) || x < 0) bad(source, "'" + where + key + "' holds " + format_double(x) + " (times are finite and >= 0)");
    out.push_back(x);
  }
  return out;
}

HistoryRunKind parse_kind(const std::string& s, const std::string& source) {
  if (s == "verify") return HistoryRunKind::kVerify;
  if (s == "bench") return HistoryRunKind::kBench;
  if (s == "reproduce") return HistoryRunKind::kReproduce;
  bad(source, "kind '" + bounded_message(s, 40) + "' is not verify, bench or reproduce");
}

bool is_hex(const std::string& s) {
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

HistoryTest parse_test(const json& t, const std::string& source, size_t i) {
  const std::string where = "tests[" + std::to_string(i) + "].";
  HistoryTest out;
  out.kind = string_field(t, "kind", source, where);
  if (out.kind != "program" && out.kind != "case") bad(source, "'" + where + "kind' is '" + bounded_message(out.kind, 40) + "', not program or case");
  out.suite = string_field(t, "suite", source, where);
  out.name = string_field(t, "name", source, where);
  if (out.name.empty()) bad(source, "'" + where + "name' is empty");
  out.status = string_field(t, "status", source, where);
  if (out.status != "passed" && out.status != "failed" && out.status != "skipped")
    bad(source, "'" + where + "status' is '" + bounded_message(out.status, 40) + "', not passed, failed or skipped");
  out.seconds = number_value(field(t, "seconds", source, where), source, where + "seconds");
  if (!(out.seconds >= 0) || !std::isfinite(out.seconds)) bad(source, "'" + where + "seconds' = " + format_double(out.seconds) + " is not a time");
  return out;
}

}  // namespace

const char* to_string(HistoryRunKind k) {
  switch (k) {
    case HistoryRunKind::kVerify: return "verify";
    case HistoryRunKind::kBench: return "bench";
    case HistoryRunKind::kReproduce: return "reproduce";
  }
  return "?";
}

std::string HistoryTest::id() const { return kind == "case" ? suite + "/" + name : name; }

std::string HistoryRecord::run_id() const { return std::string(to_string(kind)) + " " + date + " " + commit; }

std::string HistoryRecord::file_name() const {
  std::string d;
  for (char c : date)
    if (c != '-' && c != ':') d += c;
  return d + "_" + commit.substr(0, 12) + "_" + to_string(kind) + ".json";
}

std::string HistoryRecord::machine_key() const {
  auto facts = machine;  // in key order: a record read back has its JSON object's order
  std::sort(facts.begin(), facts.end());
  std::string k;
  for (const auto& [key, value] : facts) k += key + ": " + value + "; ";
  return k;
}

bool HistoryRecord::passed() const {
  for (const HistoryTest& t : tests)
    if (t.status == "failed") return false;
  return true;
}

void check_history_date(const std::string& date, const std::string& what) {
  // YYYY-MM-DDThh:mm:ssZ with the fields in range.
  auto digits = [&](size_t at, size_t n) {
    int v = 0;
    for (size_t i = at; i < at + n; ++i) {
      if (date[i] < '0' || date[i] > '9') return -1;
      v = 10 * v + (date[i] - '0');
    }
    return v;
  };
  const bool shape = date.size() == 20 && date[4] == '-' && date[7] == '-' && date[10] == 'T' && date[13] == ':' &&
                     date[16] == ':' && date[19] == 'Z';
  if (!shape || digits(0, 4) < 1970 || digits(5, 2) < 1 || digits(5, 2) > 12 || digits(8, 2) < 1 || digits(8, 2) > 31 ||
      digits(11, 2) < 0 || digits(11, 2) > 23 || digits(14, 2) < 0 || digits(14, 2) > 59 || digits(17, 2) < 0 || digits(17, 2) > 60)
    throw InvalidValueError(what + " = '" + bounded_message(date, 40) + "' is not a UTC date YYYY-MM-DDThh:mm:ssZ");
}

void check_history_commit(const std::string& commit, const std::string& what) {
  if (commit.size() < 7 || commit.size() > 40 || !is_hex(commit))
    throw InvalidValueError(what + " = '" + bounded_message(commit, 60) + "' is not a commit (7 to 40 lower-case hex digits)");
}

std::string to_json(const HistoryRecord& r) {
  nlohmann::ordered_json j;
  j["format"] = kRecordFormat;
  j["version"] = r.version;
  j["kind"] = to_string(r.kind);
  j["date"] = r.date;
  j["commit"] = r.commit;
  nlohmann::ordered_json m = nlohmann::ordered_json::object();
  for (const auto& [k, v] : r.machine) m[k] = v;
  j["machine"] = m;
  j["seed"] = r.seed ? nlohmann::ordered_json(*r.seed) : nlohmann::ordered_json(nullptr);
  j["samples_per_property"] = r.samples_per_property ? nlohmann::ordered_json(*r.samples_per_property) : nlohmann::ordered_json(nullptr);
  nlohmann::ordered_json tests = nlohmann::ordered_json::array();
  for (const HistoryTest& t : r.tests)
    tests.push_back({{"kind", t.kind}, {"suite", t.suite}, {"name", t.name}, {"status", t.status}, {"seconds", t.seconds}});
  j["tests"] = tests;
  nlohmann::ordered_json benches = nlohmann::ordered_json::array();
  for (const HistoryBenchmark& b : r.benchmarks)
    benches.push_back({{"program", b.program}, {"name", b.name}, {"real_time_ns", b.real_ns}, {"cpu_time_ns", b.cpu_ns}});
  j["benchmarks"] = benches;
  nlohmann::ordered_json paper = nlohmann::ordered_json::object();
  for (const auto& [k, v] : r.paper) paper[k] = number_json(v);
  j["paper"] = paper;
  return j.dump(1) + "\n";
}

HistoryRecord read_history_record(const std::string& text, const std::string& source) {
  const std::string what = "history record " + source;
  const json j = report_detail::parse_strict_json(text, what);
  if (!j.is_object()) bad(what, "not a JSON object");
  if (string_field(j, "format", what) != kRecordFormat) bad(what, "'format' is not '" + std::string(kRecordFormat) + "'");
  const json& v = field(j, "version", what);
  if (!v.is_number_integer()) bad(what, "'version' is not an integer");
  HistoryRecord r;
  r.source = source;
  r.version = v.get<int>();
  if (r.version > kHistoryRecordVersion)
    bad(what, "format version " + std::to_string(r.version) + " is newer than this build reads (" + std::to_string(kHistoryRecordVersion) +
                    "): update tubempc");
  if (r.version < 1) bad(what, "format version " + std::to_string(r.version) + " does not exist");
  r.kind = parse_kind(string_field(j, "kind", what), what);
  r.date = string_field(j, "date", what);
  r.commit = string_field(j, "commit", what);
  try {
    check_history_date(r.date, "date");
    check_history_commit(r.commit, "commit");
  } catch (const InvalidValueError& e) {
    bad(what, e.what());
  }
  const json& m = field(j, "machine", what);
  if (!m.is_object()) bad(what, "'machine' is not an object");
  for (const auto& [k, val] : m.items()) {
    if (!val.is_string()) bad(what, "'machine." + k + "' is not a string");
    r.machine.emplace_back(k, val.get<std::string>());
  }
  r.seed = optional_integer(j, "seed", what);
  r.samples_per_property = optional_integer(j, "samples_per_property", what);
  const json& tests = field(j, "tests", what);
  if (!tests.is_array()) bad(what, "'tests' is not an array");
  std::set<std::string> ids;
  for (size_t i = 0; i < tests.size(); ++i) {
    r.tests.push_back(parse_test(tests[i], what, i));
    if (!ids.insert(r.tests.back().suite + "\n" + r.tests.back().id()).second)
      bad(what, "test '" + bounded_message(r.tests.back().id(), 120) + "' is listed twice");
  }
  const json& benches = field(j, "benchmarks", what);
  if (!benches.is_array()) bad(what, "'benchmarks' is not an array");
  ids.clear();
  for (size_t i = 0; i < benches.size(); ++i) {
    const std::string where = "benchmarks[" + std::to_string(i) + "].";
    HistoryBenchmark b;
    b.program = string_field(benches[i], "program", what, where);
    b.name = string_field(benches[i], "name", what, where);
    b.real_ns = number_array(benches[i], "real_time_ns", what, where);
    b.cpu_ns = number_array(benches[i], "cpu_time_ns", what, where);
    if (b.real_ns.size() != b.cpu_ns.size()) bad(what, "'" + where + "real_time_ns' and 'cpu_time_ns' differ in length");
    if (!ids.insert(b.id()).second) bad(what, "benchmark '" + bounded_message(b.id(), 120) + "' is listed twice");
    r.benchmarks.push_back(std::move(b));
  }
  const json& paper = field(j, "paper", what);
  if (!paper.is_object()) bad(what, "'paper' is not an object");
  for (const auto& [k, val] : paper.items()) r.paper.emplace_back(k, number_value(val, what, "paper." + k));
  // A record holds what its kind produces.
  if (r.kind == HistoryRunKind::kVerify && (r.tests.empty() || !r.seed)) bad(what, "a verify record needs 'tests' and a 'seed'");
  if (r.kind == HistoryRunKind::kBench && r.benchmarks.empty()) bad(what, "a bench record needs 'benchmarks'");
  if (r.kind == HistoryRunKind::kReproduce && r.paper.empty()) bad(what, "a reproduce record needs 'paper' numbers");
  return r;
}

std::vector<std::pair<std::string, std::string>> parse_machine_facts(const std::string& text, const std::string& source) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos || colon == 0)
      throw ScenarioError("machine file " + source + ": line " + std::to_string(n) + " is not 'key: value'");
    std::string key = line.substr(0, colon), value = line.substr(colon + 1);
    while (!key.empty() && key.back() == ' ') key.pop_back();
    while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.erase(value.begin());
    while (!value.empty() && (value.back() == ' ' || value.back() == '\r')) value.pop_back();
    if (key == "date" || key == "commit") continue;  // the record's own fields
    for (const auto& [k, v] : out)
      if (k == key) throw ScenarioError("machine file " + source + ": key '" + bounded_message(key, 60) + "' appears twice");
    out.emplace_back(key, value);
  }
  if (out.empty()) throw ScenarioError("machine file " + source + ": no 'key: value' facts");
  return out;
}

void add_verdict(const std::string& text, const std::string& source, HistoryRecord* r) {
  const json j = report_detail::parse_strict_json(text, "verdict " + source);
  auto fail = [&](const std::string& why) { throw ScenarioError("verdict " + source + ": " + why); };
  if (!j.is_object()) fail("not a JSON object");
  if (!j.contains("seed") || !j["seed"].is_number_integer()) fail("no integer 'seed'");
  if (!j.contains("samples_per_property") || !j["samples_per_property"].is_number_integer()) fail("no integer 'samples_per_property'");
  if (!j.contains("tests") || !j["tests"].is_array() || j["tests"].empty()) fail("no 'tests' (an empty run)");
  r->seed = j["seed"].get<long long>();
  r->samples_per_property = j["samples_per_property"].get<long long>();
  for (size_t i = 0; i < j["tests"].size(); ++i) r->tests.push_back(parse_test(j["tests"][i], "verdict " + source, i));
}

void add_benchmark_file(const std::string& text, const std::string& source, HistoryRecord* r) {
  const BenchRuns runs = read_benchmark_runs(text, source);
  std::string program = std::filesystem::path(source).filename().string();
  if (program.size() > 5 && program.substr(program.size() - 5) == ".json") program.resize(program.size() - 5);
  for (const HistoryBenchmark& b : r->benchmarks)
    if (b.program == program) throw ScenarioError("benchmark file " + source + ": a second file of program '" + program + "' in one record");
  if (runs.runs.empty()) throw ScenarioError("benchmark file " + source + ": no benchmark ran");
  for (const auto& [name, samples] : runs.runs) r->benchmarks.push_back({program, name, samples.first, samples.second});
}

void add_paper_numbers(const std::string& text, const std::string& source, HistoryRecord* r) {
  const json j = report_detail::parse_strict_json(text, "paper numbers " + source);
  auto fail = [&](const std::string& why) { throw ScenarioError("paper numbers " + source + ": " + why); };
  if (!j.is_object() || !j.contains("format") || j["format"] != kNumbersFormat) fail("not a tubempc-paper-numbers file");
  if (!j.contains("version") || !j["version"].is_number_integer()) fail("no integer 'version'");
  if (j["version"].get<int>() > 1) fail("format version " + j["version"].dump() + " is newer than this build reads (1)");
  if (!j.contains("numbers") || !j["numbers"].is_object() || j["numbers"].empty()) fail("no 'numbers'");
  for (const auto& [k, val] : j["numbers"].items()) r->paper.emplace_back(k, number_value(val, "paper numbers " + source, "numbers." + k));
}

HistoryRecord make_history_record(HistoryRunKind kind, const std::vector<std::pair<std::string, std::string>>& inputs,
                                  const std::string& machine_text, const std::string& machine_source,
                                  const std::string& commit, const std::string& date) {
  HistoryRecord r;
  r.kind = kind;
  r.commit = commit;
  check_history_commit(r.commit, "--commit");
  if (date.empty()) {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
    r.date = buf;
  } else {
    r.date = date;
  }
  check_history_date(r.date, "--date");
  r.machine = parse_machine_facts(machine_text, machine_source);
  if (kind != HistoryRunKind::kBench && inputs.size() != 1)
    throw InvalidValueError(std::string("--input: a ") + to_string(kind) + " record is made from one file, not " +
                            std::to_string(inputs.size()));
  if (inputs.empty()) throw InvalidValueError("--input: no file");
  for (const auto& [text, source] : inputs) {
    if (kind == HistoryRunKind::kVerify) add_verdict(text, source, &r);
    else if (kind == HistoryRunKind::kBench) add_benchmark_file(text, source, &r);
    else add_paper_numbers(text, source, &r);
  }
  read_history_record(to_json(r), r.file_name());  // the record as it will be read back
  return r;
}

std::string paper_numbers_json(const std::vector<std::pair<std::string, double>>& numbers) {
  nlohmann::ordered_json j;
  j["format"] = kNumbersFormat;
  j["version"] = 1;
  nlohmann::ordered_json n = nlohmann::ordered_json::object();
  for (const auto& [k, v] : numbers) n[k] = number_json(v);
  j["numbers"] = n;
  return j.dump(1) + "\n";
}

}  // namespace tubempc
