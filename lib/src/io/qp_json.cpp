// The QP exchange format read and written with nlohmann::json: strict JSON both ways. Numbers
// are written by nlohmann's shortest round-trip formatting (exact for every finite double),
// infinite bounds as the strings "inf" / "-inf".
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <vector>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/text_limits.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/qp_json.hpp"

namespace tubempc {

namespace {

using Json = nlohmann::json;

Json json_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";  // never valid input: IsValid rejects NaN
  return v;
}
Json json_vector(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(json_number(v(i)));
  return a;
}
Json json_matrix(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(json_vector(m.row(i).transpose()));
  return a;
}

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw ScenarioError(where + ": " + what); }

double read_number(const Json& j, const std::string& where, bool allow_infinite) {
  if (j.is_number()) return j.get<double>();
  if (allow_infinite && j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s == "inf") return INFINITY;
    if (s == "-inf") return -INFINITY;
  }
  fail(where, std::string("expected a number") + (allow_infinite ? " or \"inf\"/\"-inf\"" : "") + ", got " + j.dump());
}
Eigen::VectorXd read_vector(const Json& j, const std::string& where, Eigen::Index size, bool allow_infinite) {
  if (!j.is_array()) fail(where, "expected an array of numbers");
  if (size >= 0 && static_cast<Eigen::Index>(j.size()) != size)
    fail(where, "expected " + std::to_string(size) + " entries, got " + std::to_string(j.size()));
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (size_t i = 0; i < j.size(); ++i) v(Eigen::Index(i)) = read_number(j[i], where + "[" + std::to_string(i) + "]", allow_infinite);
  return v;
}
Eigen::MatrixXd read_matrix(const Json& j, const std::string& where, Eigen::Index cols, Eigen::Index rows = -1) {
  if (!j.is_array()) fail(where, "expected an array of rows");
  if (rows >= 0 && static_cast<Eigen::Index>(j.size()) != rows)
    fail(where, "expected " + std::to_string(rows) + " rows, got " + std::to_string(j.size()));
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), cols);
  for (size_t i = 0; i < j.size(); ++i) m.row(Eigen::Index(i)) = read_vector(j[i], where + "[" + std::to_string(i) + "]", cols, false).transpose();
  return m;
}
long read_integer(const Json& j, const std::string& where, long lo, long hi) {
  if (!j.is_number_integer() || j.get<long>() < lo || j.get<long>() > hi) {
    fail(where, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j.dump());
  }
  return j.get<long>();
}

}  // namespace

std::string qp_to_json(const QpProblem& qp) {
  Json j = Json::object();
  j["format"] = "tubempc-qp";
  j["version"] = 1;
  j["n"] = qp.num_variables();
  j["H"] = json_matrix(qp.H);
  j["f"] = json_vector(qp.f);
  j["E"] = json_matrix(qp.E);
  j["e"] = json_vector(qp.e);
  j["A"] = json_matrix(qp.A);
  j["l"] = json_vector(qp.l);
  j["u"] = json_vector(qp.u);
  return j.dump() + "\n";
}

QpProblem qp_from_json(const std::string& text) {
  // Duplicate keys are an error (nlohmann would keep the last one silently).
  std::vector<std::set<std::string>> keys;
  std::string path_of_duplicate;
  const Json::parser_callback_t check_keys = [&](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) keys.emplace_back();
    else if (event == Json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    else if (event == Json::parse_event_t::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second &&
             path_of_duplicate.empty())
      path_of_duplicate = parsed.get<std::string>();
    return true;
  };
  check_nesting_depth(text, "qp");
  Json root;
  try {
    root = Json::parse(text, check_keys, true, false);
  } catch (const Json::exception& e) {  // syntax errors, numbers out of range
    throw ScenarioError("qp: not valid JSON: " + bounded_message(e.what()));
  }
  if (!path_of_duplicate.empty()) fail("qp." + path_of_duplicate, "duplicate key");
  if (!root.is_object()) fail("qp", "expected an object");
  static const std::set<std::string> allowed{"format", "version", "n", "H", "f", "E", "e", "A", "l", "u"};
  for (const auto& [k, v] : root.items()) {
    if (!allowed.count(k)) fail("qp." + k, "unknown key");
  }
  if (!root.contains("format") || root["format"] != "tubempc-qp") fail("qp.format", "expected \"tubempc-qp\"");
  if (!root.contains("version")) fail("qp.version", "missing");
  const long version = read_integer(root["version"], "qp.version", 0, 1L << 30);
  if (version != 1) fail("qp.version", std::to_string(version) + " is not supported (this program reads version 1)");
  if (!root.contains("n")) fail("qp.n", "missing");
  const Eigen::Index n = read_integer(root["n"], "qp.n", 1, 1000000);
  for (const char* k : {"H", "f"}) {
    if (!root.contains(k)) fail(std::string("qp.") + k, "missing");
  }
  QpProblem qp;
  qp.H = read_matrix(root["H"], "qp.H", n, n);
  qp.f = read_vector(root["f"], "qp.f", n, false);
  qp.E = root.contains("E") ? read_matrix(root["E"], "qp.E", n) : Eigen::MatrixXd(0, n);
  qp.e = root.contains("e") ? read_vector(root["e"], "qp.e", qp.E.rows(), false) : Eigen::VectorXd(0);
  qp.A = root.contains("A") ? read_matrix(root["A"], "qp.A", n) : Eigen::MatrixXd(0, n);
  qp.l = root.contains("l") ? read_vector(root["l"], "qp.l", qp.A.rows(), true) : Eigen::VectorXd::Constant(qp.A.rows(), -INFINITY);
  qp.u = root.contains("u") ? read_vector(root["u"], "qp.u", qp.A.rows(), true) : Eigen::VectorXd::Constant(qp.A.rows(), INFINITY);
  std::string why;
  if (!qp.IsValid(&why)) fail("qp", why);
  return qp;
}

}  // namespace tubempc
