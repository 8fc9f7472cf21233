// The report tables' text, one spelling for compare, the robot tables and the claim maps:
//   significant(v, d)  v with d significant digits (the stream's default notation);
//   latex_text(t)      t with LaTeX's special characters _ & % # $ { } escaped;
//   signed_percent(x)  x as a signed percentage with one decimal ("+30.0 %").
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

inline std::string signed_percent(double x) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(1);
  os << (x >= 0 ? "+" : "") << 100.0 * x << " %";
  return os.str();
}

}  // namespace tubempc::report_detail
