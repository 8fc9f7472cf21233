#include "tubempc/fit/gait_log.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <random>
#include <set>
#include <sstream>

#include "tubempc/common/errors.hpp"

namespace tubempc {

namespace {

[[noreturn]] void fail_line(size_t line, const std::string& what) {
  throw ScenarioError("log line " + std::to_string(line) + ": " + what);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// A decimal number as the log format defines it: [+-]digits[.digits][(e|E)[+-]digits] (or
// .digits), nothing else: no spaces, no hexadecimal, no inf or nan.
bool is_decimal(const std::string& s) {
  size_t i = 0;
  const auto digits = [&]() {
    const size_t b = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i - b;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  size_t n = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    n += digits();
  }
  if (n == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

}  // namespace

GaitLogColumns GaitLogColumns::parse_mapping(const std::string& mapping) {
  GaitLogColumns c;
  std::map<std::string, std::string*> slot{{"t", &c.t},         {"com_x", &c.com_x},   {"com_y", &c.com_y},  {"zmp_x", &c.zmp_x},
                                           {"zmp_y", &c.zmp_y}, {"com_vx", &c.com_vx}, {"com_vy", &c.com_vy}};
  std::stringstream ss(mapping);
  std::string item;
  std::set<std::string> given;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) throw ScenarioError("--columns: '" + item + "' is not quantity=name");
    const std::string q = item.substr(0, eq), name = item.substr(eq + 1);
    auto it = slot.find(q);
    if (it == slot.end()) throw ScenarioError("--columns: unknown quantity '" + q + "' (t, com_x, com_y, zmp_x, zmp_y, com_vx, com_vy)");
    if (name.empty()) throw ScenarioError("--columns: empty column name for " + q);
    if (!given.insert(q).second) throw ScenarioError("--columns: " + q + " is mapped twice");
    *it->second = name;
  }
  return c;
}

GaitLog parse_gait_log(const std::string& text, const GaitLogOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("GaitLogOptions: " + why);
  std::stringstream in(text);
  std::string line;
  size_t lineno = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    header = split(line);
    break;
  }
  if (header.empty()) throw ScenarioError("log: no header line");
  auto find = [&](const std::string& name, bool required) -> int {
    int idx = -1;
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) {
        if (idx >= 0) fail_line(lineno, "column '" + name + "' appears twice in the header");
        idx = int(i);
      }
    }
    if (idx < 0 && required) fail_line(lineno, "the header has no column '" + name + "'");
    return idx;
  };
  const GaitLogColumns& c = o.columns;
  const int it = find(c.t, true), icx = find(c.com_x, true), icy = find(c.com_y, true), izx = find(c.zmp_x, true),
            izy = find(c.zmp_y, true), ivx = find(c.com_vx, false), ivy = find(c.com_vy, false);
  {
    const std::pair<const char*, int> used[7] = {{"t", it},      {"com_x", icx},  {"com_y", icy}, {"zmp_x", izx},
                                                 {"zmp_y", izy}, {"com_vx", ivx}, {"com_vy", ivy}};
    for (int a = 0; a < 7; ++a)
      for (int b = a + 1; b < 7; ++b)
        if (used[a].second >= 0 && used[a].second == used[b].second) {
          fail_line(lineno, "column '" + header[size_t(used[a].second)] + "' is mapped to both " + used[a].first + " and " + used[b].first);
        }
  }
  if ((ivx < 0) != (ivy < 0)) fail_line(lineno, "give both " + c.com_vx + " and " + c.com_vy + " or neither");
  const bool vel = ivx >= 0;
  std::vector<std::array<double, 7>> rows;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r" || line[0] == '#') continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != header.size()) {
      fail_line(lineno, std::to_string(f.size()) + " fields, the header has " + std::to_string(header.size()));
    }
    std::array<double, 7> r{};
    const int idx[7] = {it, icx, icy, izx, izy, ivx, ivy};
    for (int q = 0; q < (vel ? 7 : 5); ++q) {
      const std::string& s = f[size_t(idx[q])];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (!is_decimal(s) || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
        fail_line(lineno, "column '" + header[size_t(idx[q])] + "': '" + s + "' is not a finite number");
      }
      r[size_t(q)] = v;
    }
    if (!rows.empty() && !(r[0] > rows.back()[0])) {
      std::ostringstream os;
      os << "time " << r[0] << " does not increase (previous " << rows.back()[0] << ")";
      fail_line(lineno, os.str());
    }
    rows.push_back(r);
  }
  if (Eigen::Index(rows.size()) < o.min_samples) {
    throw ScenarioError("log: " + std::to_string(rows.size()) + " samples, at least " + std::to_string(o.min_samples) + " needed");
  }
  GaitLog g;
  const Eigen::Index K = Eigen::Index(rows.size());
  g.t.resize(K);
  g.com.resize(K, 2);
  g.zmp.resize(K, 2);
  if (vel) g.com_velocity.resize(K, 2);
  for (Eigen::Index k = 0; k < K; ++k) {
    const auto& r = rows[size_t(k)];
    g.t(k) = r[0];
    g.com.row(k) << r[1], r[2];
    g.zmp.row(k) << r[3], r[4];
    if (vel) g.com_velocity.row(k) << r[5], r[6];
  }
  std::vector<double> dts(size_t(K - 1));
  for (Eigen::Index k = 0; k + 1 < K; ++k) dts[size_t(k)] = g.t(k + 1) - g.t(k);
  std::vector<double> sorted = dts;
  std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
  g.median_interval = sorted[sorted.size() / 2];
  for (Eigen::Index k = 0; k + 1 < K; ++k)
    if (dts[size_t(k)] > o.gap_factor * g.median_interval) g.gaps.push_back(k);
  return g;
}

GaitLog load_gait_log(const std::filesystem::path& path, const GaitLogOptions& o, std::uintmax_t max_bytes) {
  std::string text;
  try {
    text = read_file(path, max_bytes);
  } catch (const InputFileError& e) {
    throw ScenarioError(std::string("log file ") + e.what());
  }
  return parse_gait_log(text, o);
}

std::string GaitLog::to_csv() const {
  CsvTable t;
  t.header = {"t", "com_x", "com_y", "zmp_x", "zmp_y"};
  if (has_velocity()) {
    t.header.push_back("com_vx");
    t.header.push_back("com_vy");
  }
  for (Eigen::Index k = 0; k < size(); ++k) {
    std::vector<double> r{this->t(k), com(k, 0), com(k, 1), zmp(k, 0), zmp(k, 1)};
    if (has_velocity()) {
      r.push_back(com_velocity(k, 0));
      r.push_back(com_velocity(k, 1));
    }
    t.rows.push_back(r);
  }
  return t.to_string();
}

}  // namespace tubempc
