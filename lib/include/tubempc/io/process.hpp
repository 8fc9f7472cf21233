// External programs (gnuplot) run without a shell: the argument vector goes to posix_spawnp
// as is, so no path or value is ever parsed by /bin/sh.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace tubempc {

struct ProgramResult {
  int exit_code = -1;   // the program's exit status; -1 if it was killed by a signal
  int signal = 0;       // the signal that ended it, or 0
};

// Runs argv[0] (looked up in PATH) with arguments argv[1..] in the working directory `cwd`,
// with standard input from /dev/null and standard output and error appended to `log`.
// Throws IoError if the program cannot be started (the message names it).
ProgramResult run_program(const std::vector<std::string>& argv, const std::filesystem::path& cwd,
                          const std::filesystem::path& log);

}  // namespace tubempc
