// The tubempc command line, parsed into one options struct per subcommand (and nothing run), so
// that main() only dispatches and the fuzz target can drive the parser alone.
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "tubempc/experiment/synthetic_log.hpp"  // LogNoise: simulate-log's defaults

namespace tubempc::cli {

// --max-memory-mb / --max-input-mb of the subcommands that read or compute at scale.
struct Limits {
  std::uint64_t max_memory_mb = 2048, max_input_mb = 16;
};

struct SetsCommand {
  std::string scenario, formulation;
  long sample = 0;  // gait scenarios: the sample whose horizon is printed
  Limits limits;
};

struct RunCommand {
  std::string scenario, out_dir, formulation, disturbance, dump_dir;
  bool nominal = false, terminal = false;
  long steps = -1;  // -1: the scenario's
  long max_steps = 1000000;
  Limits limits;
};

struct ReproduceCommand {
  std::string out_dir = "reports/paper", section;
  bool no_figures = false;
};

struct QpSolveCommand {
  std::string qp_file, solver = "dense";
  double exact_max_work = 30000;  // ExactQpOptions::max_work
  Limits limits;
};

struct WalkQpsCommand {
  std::string out_dir, tail = "anticipative";
  int horizon = 100;
  double delta = 0.01, beta = 100.0, com_height = 0.8;
  Limits limits;  // not options of walk-qps: the defaults
};

struct MarginsCommand {
  std::string scenario, out_dir;
  int threads = 0, seeds = 20;
  double precision = 0.01;
  Limits limits;
};

struct RobotReportCommand {
  std::string scenario, out_dir, plans_hrp4;
  std::vector<std::string> push_plans, held_out_plans;  // empty: RobotReportOptions' (HRP-4 plan names)
  int threads = 0;
  bool quick = false, no_figures = false;
  Limits limits;
};

struct FitCommand {
  std::string log_file, out_dir, columns, loss = "cauchy";
  int window = 25, push_window = 0;
  double confidence = 0.95;
  int deviation_horizon = 0;  // --deviation N: W~ for the compensated formulations (0: not computed)
  double omega = 0.0;         // --omega: given, not fitted (0: fitted)
  Limits limits;
};

struct SimulateLogCommand {
  std::string scenario, out_dir;
  // The defaults are the library's (experiment/synthetic_log.hpp), as Python's are: before, the
  // CLI drew outliers of 0.1 m and Python of 0.05 m for the same call.
  double noise = LogNoise{}.position_sigma, velocity_noise = LogNoise{}.velocity_sigma, outliers = LogNoise{}.outlier_fraction,
         outlier_size = LogNoise{}.outlier_size;
  bool no_velocity = !LogNoise{}.velocity;
  unsigned seed = LogNoise{}.seed;
  Limits limits;
};

struct CompareCommand {
  std::vector<std::string> scenarios, plans_dirs;  // --plans: none, one for all, or one per scenario
  std::string out_dir, bench_json;
  bool with_margins = false, no_figures = false;
  Limits limits;
};

struct SweepCommand {
  std::string grid, out_dir, shard;
  int threads = 0;
  double max_work = 3.6e10;
  Limits limits;
};

struct MergeCommand {
  std::vector<std::string> merge_dirs;
  std::string out_dir;
};

struct StandardPlansCommand {
  std::string out_dir;
};

struct BenchCompareCommand {
  std::string old_file, new_file;
  double threshold = 0.05, alpha = 0.01;
  bool any_machine = false;
  Limits limits;
};

struct HistoryCommand {
  std::string dir, out_dir;
  double threshold = 0.05, alpha = 0.01;
  Limits limits;
};

struct HistoryRecordCommand {
  std::string kind;                 // verify, bench, reproduce
  std::vector<std::string> inputs;  // verdict.json / the benchmark JSON files / numbers.json
  std::string machine, commit, date, dir = "reports/history";
  Limits limits;
};

// std::monostate: help was printed.
using Command = std::variant<std::monostate, SetsCommand, RunCommand, ReproduceCommand, QpSolveCommand, WalkQpsCommand,
                             MarginsCommand, RobotReportCommand, FitCommand, SimulateLogCommand, CompareCommand, SweepCommand,
                             MergeCommand, StandardPlansCommand, BenchCompareCommand, HistoryCommand,
                             HistoryRecordCommand>;

// Bad arguments: ArgumentError with a one-line message naming the argument.
struct ArgumentError {
  std::string message;
};

// Parses argv; help (-h) prints to `help_out` and returns std::monostate.
// `formulations`: the registry's "key: label - description" lines, for the help texts (the
// parser does not link the library; main passes default_formulations().describe()).
Command parse_command_line(const std::vector<std::string>& args, std::string* help_out,
                           const std::string& formulations = "");

}  // namespace tubempc::cli
