// Output that loses nothing: every file is written to a temporary sibling and renamed into
// place, so a crash or a bad input never leaves a half-written result.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "tubempc/qp/qp_problem.hpp"

namespace tubempc {

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes `content` to path atomically (temporary file + rename). Throws IoError.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
std::string read_file(const std::filesystem::path& path);

// Doubles printed so that they read back exactly (%.17g); inf/nan as "inf", "-inf", "nan".
std::string format_double(double v);

// A CSV table: header and rows of numbers.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::string to_string() const;
};

// The QP exchange format (JSON, documented in datasets/README.md):
//   {"format": "tubempc-qp", "version": 1, "n": n, "H": [[...]], "f": [...],
//    "E": [[...]], "e": [...], "A": [[...]], "l": [...], "u": [...]}
// with infinite bounds written as the strings "inf" / "-inf". Values round-trip exactly.
std::string qp_to_json(const QpProblem& qp);
// Throws ScenarioError naming the key on bad content.
QpProblem qp_from_json(const std::string& text);

}  // namespace tubempc
