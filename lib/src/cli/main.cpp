// The tubempc program: subcommands only parse their arguments and dispatch to the library.
// Bad input (arguments, files, values, limits): one line "tubempc: error: ..." on stderr and
// exit code 2; an output that cannot be written: exit 1. Outputs appear all together or not at
// all (OutputDirectory).
#include <signal.h>

#include <iostream>
#include <string>
#include <variant>
#include <vector>

#include "command_line.hpp"
#include "commands.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/formulations/formulation.hpp"
#include "tubempc/io/text_limits.hpp"

using namespace tubempc;
using cli::execute;

namespace {

int fail(const std::string& message, int code) {
  std::string line = bounded_message(message, 1000);
  for (char& ch : line) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  std::cerr << "tubempc: error: " << line << "\n";
  return code;
}

int execute(std::monostate) { return fail("no subcommand", 2); }

}  // namespace

int main(int argc, char** argv) {
  // A write beyond a file-size limit fails with EFBIG (an IoError) instead of killing the
  // process, so that the staging folder is removed.
  ::signal(SIGXFSZ, SIG_IGN);
  cli::Command c;
  try {
    std::string help;
    c = cli::parse_command_line(std::vector<std::string>(argv + 1, argv + argc), &help, default_formulations().describe());
    if (std::holds_alternative<std::monostate>(c)) {
      std::cout << help;
      return 0;
    }
  } catch (const cli::ArgumentError& e) {
    return fail(e.message + " (tubempc --help)", 2);
  }
  // The subcommands: each options struct has its overload of execute (the parser chose the struct).
  try {
    return std::visit([](const auto& command) { return execute(command); }, c);
  } catch (const IoError& e) {  // an output that could not be written (an Error: caught first)
    return fail(e.what(), 1);
  } catch (const tubempc::Error& e) {  // bad input, refused limits, unreadable input files
    return fail(e.what(), 2);
  } catch (const std::bad_alloc&) {
    return fail("out of memory (the estimates let this through: please report the input)", 1);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }
}
