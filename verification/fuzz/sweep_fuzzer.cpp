// libFuzzer target: the sweep grid parser (the base scenario resolved in datasets/scenarios) and
// the cell-file check of resume and merge must accept or reject any bytes with a typed error
// (tubempc::Error) or a reason; anything else (another exception, a crash, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tubempc/common/errors.hpp"
#include "tubempc/report/sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tubempc::SweepGrid g = tubempc::parse_sweep_grid(text, std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios");
    (void)g.estimated_work();
  } catch (const tubempc::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL(untyped exception, sweep grid): %s\n", e.what());
    std::abort();
  }
  try {
    for (std::size_t index : {0u, 1u, 7u}) {
      std::string why;
      const std::string row = tubempc::check_sweep_cell(text, "abc123", index, &why);
      if (row.empty() == why.empty()) {
        std::fprintf(stderr, "FAIL(cell check: a row and a reason, or neither)\n");
        std::abort();
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL(exception from the cell check): %s\n", e.what());
    std::abort();
  }
  return 0;
}
