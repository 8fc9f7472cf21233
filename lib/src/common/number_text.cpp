#include "tubempc/common/number_text.hpp"

#include <charconv>
#include <cmath>

namespace tubempc {

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  // Without a format or precision, to_chars writes the shortest text that round-trips, in
  // whichever of fixed and scientific notation is shorter.
  const std::to_chars_result r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

}  // namespace tubempc
