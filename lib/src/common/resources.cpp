#include "tubempc/common/resources.hpp"

#include <cstdio>

#include "tubempc/common/errors.hpp"

namespace tubempc {

std::string format_bytes(double bytes) {
  char buf[64];
  if (bytes >= 1e9) std::snprintf(buf, sizeof buf, "%.3g GB", bytes / 1e9);
  else if (bytes >= 1e6) std::snprintf(buf, sizeof buf, "%.3g MB", bytes / 1e6);
  else if (bytes >= 1e3) std::snprintf(buf, sizeof buf, "%.3g kB", bytes / 1e3);
  else std::snprintf(buf, sizeof buf, "%.0f B", bytes);
  return buf;
}

void check_memory_estimate(const std::string& what, double estimated_bytes, std::uint64_t limit,
                           const std::string& how_to_raise) {
  if (limit == 0 || estimated_bytes <= double(limit)) return;
  throw ResourceLimitError(what + ": needs about " + format_bytes(estimated_bytes) + " of memory, above the limit of " +
                           format_bytes(double(limit)) + " (" + how_to_raise + ")");
}

}  // namespace tubempc
