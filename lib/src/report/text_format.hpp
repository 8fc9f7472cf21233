// The report tables' text, one spelling for compare, the robot tables and the claim maps:
//   significant(v, d)  v with d significant digits (the stream's default notation);
//   latex_text(t)      t with LaTeX's special characters _ & % # $ { } escaped.
#pragma once

#include <sstream>
#include <string>

namespace tubempc::report_detail {

inline std::string significant(double v, int digits = 4) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

inline std::string latex_text(const std::string& t) {
  std::string out;
  for (char c : t) {
    if (c == '_' || c == '&' || c == '%' || c == '#' || c == '$' || c == '{' || c == '}') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace tubempc::report_detail
