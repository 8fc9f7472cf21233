// libFuzzer target: the command-line parser. The input is split at NUL bytes into arguments;
// every argument vector is accepted or rejected with an ArgumentError, never anything else.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "command_line.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) args.emplace_back();
    else args.back().push_back(char(data[i]));
  }
  try {
    std::string help;
    (void)tubempc::cli::parse_command_line(args, &help);
  } catch (const tubempc::cli::ArgumentError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL(untyped exception): %s\n", e.what());
    std::abort();
  }
  return 0;
}
