// JSON read strictly, and a Google Benchmark JSON file read strictly (private to lib/src/report): nesting bounded, a
// duplicate key an error, a 'benchmarks' array required; every error a ScenarioError naming
// the file (`source`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace tubempc::report_detail {

// Any JSON text read strictly: ScenarioError "<what>: not JSON (...)" / "duplicate key".
nlohmann::json parse_strict_json(const std::string& text, const std::string& what);
// Google Benchmark's JSON with its non-finite literals (NaN, Infinity, -NaN, -Infinity: a counter's
// cv over identical repetitions is NaN) outside strings replaced by null, which JSON has.
std::string benchmark_nonfinite_as_null(const std::string& text);
// A Google Benchmark file: its non-finite literals read as null, then strict; a 'benchmarks' array.
nlohmann::json parse_benchmark_json(const std::string& text, const std::string& source);

}  // namespace tubempc::report_detail
