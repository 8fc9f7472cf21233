#include "tubempc/report/bench_compare.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "benchmark_json.hpp"
#include "text_format.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

namespace {

constexpr int kMinRepetitions = 5;

double to_ns(const std::string& unit, const std::string& source, const std::string& name) {
  if (unit == "ns") return 1.0;
  if (unit == "us") return 1e3;
  if (unit == "ms") return 1e6;
  if (unit == "s") return 1e9;
  throw ScenarioError("benchmark file " + source + ": " + name + ": time_unit '" + unit + "' is not ns, us, ms or s");
}

std::string short_number(double x) {
  std::ostringstream os;
  os.precision(4);
  os << x;
  return os.str();
}

}  // namespace

bool BenchCompareOptions::IsValid(std::string* why) const {
  if (!(threshold >= 0) || !std::isfinite(threshold)) {
    if (why) *why = "threshold = " + format_double(threshold) + " must be finite and >= 0";
    return false;
  }
  if (!(alpha > 0 && alpha < 1)) {
    if (why) *why = "alpha = " + format_double(alpha) + " must be in (0, 1)";
    return false;
  }
  return true;
}

BenchRuns read_benchmark_runs(const std::string& text, const std::string& source) {
  const nlohmann::json j = report_detail::parse_benchmark_json(text, source);
  BenchRuns out;
  if (j.contains("context") && j["context"].is_object()) {
    const auto& c = j["context"];
    auto str = [&](const char* k) { return c.contains(k) ? (c[k].is_string() ? c[k].get<std::string>() : c[k].dump()) : std::string("?"); };
    out.machine = str("host_name") + ", " + str("num_cpus") + " CPUs at " + str("mhz_per_cpu") + " MHz, caches " +
                  (c.contains("caches") ? c["caches"].dump() : std::string("?"));
  }
  std::map<std::string, size_t> index;
  for (const auto& b : j["benchmarks"]) {
    if (!b.is_object()) throw ScenarioError("benchmark file " + source + ": a 'benchmarks' entry is not an object");
    if (b.contains("error_occurred") && b["error_occurred"].is_boolean() && b["error_occurred"].get<bool>()) continue;
    const std::string type = b.contains("run_type") && b["run_type"].is_string() ? b["run_type"].get<std::string>() : "iteration";
    if (type != "iteration") continue;  // the aggregates (mean, median, stddev, cv) are recomputed here
    const std::string name = b.contains("run_name") && b["run_name"].is_string() ? b["run_name"].get<std::string>()
                             : b.contains("name") && b["name"].is_string()     ? b["name"].get<std::string>()
                                                                               : std::string();
    if (name.empty()) throw ScenarioError("benchmark file " + source + ": a benchmark without a name");
    for (const char* k : {"real_time", "cpu_time"})
      if (!b.contains(k) || !b[k].is_number())
        throw ScenarioError("benchmark file " + source + ": " + name + ": no number '" + k + "'");
    const double scale = to_ns(b.contains("time_unit") && b["time_unit"].is_string() ? b["time_unit"].get<std::string>() : "ns", source, name);
    auto [it, fresh] = index.emplace(name, out.runs.size());
    if (fresh) out.runs.push_back({name, {}});
    auto& samples = out.runs[it->second].second;
    samples.first.push_back(b["real_time"].get<double>() * scale);
    samples.second.push_back(b["cpu_time"].get<double>() * scale);
  }
  for (const auto& [name, samples] : out.runs) {
    if (int(samples.first.size()) < kMinRepetitions)
      throw ScenarioError("benchmark file " + source + ": " + name + " has " + std::to_string(samples.first.size()) +
                          " repetition(s); a comparison needs >= " + std::to_string(kMinRepetitions) +
                          " (--benchmark_repetitions=5: with fewer the U test cannot reach p < 0.01)");
  }
  return out;
}

double sample_median(std::vector<double> v) {
  if (v.empty()) throw InvalidValueError("sample_median: an empty sample");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

BenchChange compare_benchmark_samples(const std::string& name, std::vector<double> old_time, std::vector<double> old_cpu,
                                      std::vector<double> new_time, std::vector<double> new_cpu, const BenchCompareOptions& options) {
  BenchChange ch;
  ch.name = name;
  ch.old_time = std::move(old_time);
  ch.old_cpu = std::move(old_cpu);
  ch.new_time = std::move(new_time);
  ch.new_cpu = std::move(new_cpu);
  ch.old_median = sample_median(ch.old_time);
  ch.new_median = sample_median(ch.new_time);
  ch.change = ch.new_median / ch.old_median - 1.0;
  ch.cpu_change = sample_median(ch.new_cpu) / sample_median(ch.old_cpu) - 1.0;
  ch.test = mann_whitney_u(ch.old_time, ch.new_time);
  ch.cpu_test = mann_whitney_u(ch.old_cpu, ch.new_cpu);
  ch.significant = ch.test.p < options.alpha && std::abs(ch.change) > options.threshold;
  ch.regression = ch.significant && ch.change > 0;
  return ch;
}

int BenchComparison::regressions() const {
  return int(std::count_if(rows.begin(), rows.end(), [](const BenchChange& c) { return c.regression; }));
}

BenchComparison compare_benchmarks(const std::string& old_text, const std::string& old_source, const std::string& new_text,
                                   const std::string& new_source, const BenchCompareOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("bench-compare: " + why);
  const BenchRuns a = read_benchmark_runs(old_text, old_source), b = read_benchmark_runs(new_text, new_source);
  if (a.machine != b.machine && !options.any_machine)
    throw ScenarioError("bench-compare: " + old_source + " (" + a.machine + ") and " + new_source + " (" + b.machine +
                        ") come from different machines; timings are compared on one machine (--any-machine compares them anyway)");
  BenchComparison c;
  c.old_source = old_source;
  c.new_source = new_source;
  c.old_machine = a.machine;
  c.new_machine = b.machine;
  c.options = options;
  for (const auto& [name, sa] : a.runs) {
    const auto hit = std::find_if(b.runs.begin(), b.runs.end(), [&](const auto& r) { return r.first == name; });
    if (hit == b.runs.end()) {
      c.only_old.push_back(name);
      continue;
    }
    BenchChange ch = compare_benchmark_samples(name, sa.first, sa.second, hit->second.first, hit->second.second, options);
    c.rows.push_back(std::move(ch));
  }
  for (const auto& [name, sb] : b.runs)
    if (std::none_of(a.runs.begin(), a.runs.end(), [&](const auto& r) { return r.first == name; })) c.only_new.push_back(name);
  return c;
}

std::string BenchComparison::to_markdown() const {
  std::ostringstream os;
  os << "Old: `" << old_source << "`; new: `" << new_source << "`" << (old_machine == new_machine ? " (one machine: " + old_machine + ")" : " (machines differ: " + old_machine + " / " + new_machine + ")")
     << ". A change is flagged when the U test's p < " << short_number(options.alpha) << " and the median moved more than "
     << short_number(100 * options.threshold) << " %.\n\n"
     << "| benchmark | old median [ns] | new median [ns] | time change | U-test p (time) | CPU change | U-test p (CPU) | repetitions | verdict |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const BenchChange& r : rows)
    os << "| " << r.name << " | " << short_number(r.old_median) << " | " << short_number(r.new_median) << " | " << report_detail::signed_percent(r.change) << " | "
       << short_number(r.test.p) << " | " << report_detail::signed_percent(r.cpu_change) << " | " << short_number(r.cpu_test.p) << " | " << r.old_time.size()
       << " / " << r.new_time.size() << " | "
       << (r.regression ? "**slower**" : r.significant ? "faster" : "no change") << " |\n";
  for (const std::string& n : only_old) os << "| " << n << " | only in old | | | | | | | |\n";
  for (const std::string& n : only_new) os << "| " << n << " | | only in new | | | | | | |\n";
  os << "\n" << regressions() << " regression(s).\n";
  return os.str();
}

}  // namespace tubempc
