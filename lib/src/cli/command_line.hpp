// The tubempc command line, parsed into a plain struct (and nothing run), so that main() only
// dispatches and the fuzz target can drive the parser alone.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tubempc::cli {

struct Command {
  std::string name;  // sets | run | reproduce | qp-solve | walk-qps; empty: help was printed
  std::string scenario, out_dir, disturbance, dump_dir, qp_file, solver = "dense", section, tail = "anticipative";
  bool nominal = false, terminal = false, no_figures = false, quick = false;
  std::string plans_hrp4;  // robot-report --plans-dir
  std::string formulation;  // run / sets on a gait scenario: a registry key instead of the scenario's
  long steps = -1;  // -1: the scenario's
  long sample = 0;
  int threads = 0, seeds = 20;  // margins
  double precision = 0.01;
  // fit / simulate-log
  std::string log_file, columns, loss = "cauchy";
  int window = 25, push_window = 0;
  double confidence = 0.95, noise = 0.001, velocity_noise = 0.01, outliers = 0.0, outlier_size = 0.1;
  bool no_velocity = false;
  // compare
  std::string plans_dir, bench_json;
  bool with_margins = false;
  // sweep / merge
  std::string shard;
  std::vector<std::string> merge_dirs;
  double max_work = 3.6e10;
  double exact_max_work = 30000;  // qp-solve --solver exact: ExactQpOptions::max_work
  unsigned seed = 1;  // sets on a gait scenario: the sample whose horizon is printed
  int horizon = 100;
  double delta = 0.01, beta = 100.0, com_height = 0.8;
  std::uint64_t max_memory_mb = 2048, max_input_mb = 16;
  long max_steps = 1000000;
};

// Bad arguments: ArgumentError with a one-line message naming the argument.
struct ArgumentError {
  std::string message;
};

// Parses argv; help (-h) prints to `help_out` and returns a Command with an empty name.
// `formulations`: the registry's "key: label - description" lines, for the help texts (the
// parser does not link the library; main passes default_formulations().describe()).
Command parse_command_line(const std::vector<std::string>& args, std::string* help_out,
                           const std::string& formulations = "");

}  // namespace tubempc::cli
