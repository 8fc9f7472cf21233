// JSON read strictly, and a Google Benchmark JSON file read strictly (private to lib/src/report): nesting bounded, a
// duplicate key an error, a 'benchmarks' array required; every error a ScenarioError naming
// the file (`source`).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace tubempc::report_detail {

// Any JSON text read strictly: ScenarioError "<what>: not JSON (...)" / "duplicate key".
nlohmann::json parse_strict_json(const std::string& text, const std::string& what);
nlohmann::json parse_benchmark_json(const std::string& text, const std::string& source);

}  // namespace tubempc::report_detail
