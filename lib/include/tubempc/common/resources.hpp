// Limits on the memory and work of one computation, checked from an estimate before the work
// starts (so a too-large horizon is refused in milliseconds, not after minutes and gigabytes).
#pragma once

#include <cstdint>
#include <string>

namespace tubempc {

// Default: 2 GiB of estimated peak memory per computation (the machines here have 24 GiB and
// two cores; CLI option --max-memory-mb).
inline constexpr std::uint64_t kDefaultMaxMemoryBytes = std::uint64_t(2) << 30;

// "3.9 GB"-style text of a byte count.
std::string format_bytes(double bytes);

// Throws ResourceLimitError "<what>: needs about <estimate>, above the limit of <limit> (<how>)"
// when estimated_bytes > limit (limit 0: no limit).
void check_memory_estimate(const std::string& what, double estimated_bytes, std::uint64_t limit,
                           const std::string& how_to_raise = "raise max_memory_bytes / --max-memory-mb");

}  // namespace tubempc
