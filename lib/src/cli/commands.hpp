// The tubempc program's subcommands: one `execute` per options struct (command_line.hpp), each
// in the file of its group (gait_and_lti_commands.cpp, report_commands.cpp, fit_commands.cpp,
// history_commands.cpp); main.cpp parses and dispatches. Each returns the exit code and throws
// the library's errors (main maps them: bad input 2, an output that cannot be written 1).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <thread>

#include "command_line.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/formulations/formulation.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/scenario.hpp"

namespace tubempc::cli {

int execute(const SetsCommand& c);
int execute(const RunCommand& c);
int execute(const QpSolveCommand& c);
int execute(const WalkQpsCommand& c);
int execute(const ReproduceCommand& c);
int execute(const MarginsCommand& c);
int execute(const RobotReportCommand& c);
int execute(const CompareCommand& c);
int execute(const SweepCommand& c);
int execute(const MergeCommand& c);
int execute(const StandardPlansCommand& c);
int execute(const FitCommand& c);
int execute(const SimulateLogCommand& c);
int execute(const BenchCompareCommand& c);
int execute(const HistoryCommand& c);
int execute(const HistoryRecordCommand& c);

// What the subcommands share.
inline constexpr std::uint64_t kMiB = std::uint64_t(1) << 20;

// --threads beyond the machine's cores only costs memory (each worker holds a closed loop).
inline void check_threads(int threads) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  if (threads > int(hw)) {
    throw InvalidValueError("--threads " + std::to_string(threads) + ": this machine has " + std::to_string(hw) +
                            " cores; more threads than cores do not run faster");
  }
}

template <class C>
Scenario load(const C& c) {
  Scenario s = load_scenario(c.scenario, c.limits.max_input_mb * kMiB);
  s.mpc.max_memory_bytes = c.limits.max_memory_mb * kMiB;
  return s;
}

// An input file's text within --max-input-mb; one that cannot be read is bad input, named by
// `what` ("scenario file ", "QP file ", "--bench: ") before the file error's own text.
inline std::string read_input(const std::string& path, const Limits& limits, const std::string& what) {
  try {
    return read_file(path, limits.max_input_mb * kMiB);
  } catch (const InputFileError& e) {
    throw ScenarioError(what + e.what());
  }
}

template <class C>
bool is_gait(const C& c) {
  return is_gait_scenario_text(read_input(c.scenario, c.limits, "scenario file "));
}

// The scenario with --formulation applied (a registry key) and, with --nominal, the formulation's
// nominal counterpart.
inline GaitScenario gait_scenario_of(const std::string& scenario, const Limits& limits, const std::string& formulation, bool nominal) {
  GaitScenario s = load_gait_scenario(scenario, limits.max_input_mb * kMiB);
  if (!formulation.empty()) s.formulation = default_formulations().at(formulation, "--formulation").key;
  if (nominal) {
    s.formulation = default_formulations().nominal_of(s.formulation);
  }
  return s;
}

}  // namespace tubempc::cli
