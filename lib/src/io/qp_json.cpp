#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

namespace {
std::string json_number(double v) {
  if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
  if (std::isnan(v)) return "\"nan\"";
  return format_double(v);
}
std::string json_vector(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_number(v(i));
  return s + "]";
}
std::string json_matrix(const Eigen::MatrixXd& m) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) s += std::string(i ? ",\n    " : "") + json_vector(m.row(i).transpose());
  return s + "]";
}

double read_number(const YAML::Node& n, const std::string& where) {
  if (!n.IsScalar()) throw ScenarioError(where + ": expected a number");
  const std::string s = n.Scalar();
  if (s == "inf" || s == "+inf") return INFINITY;
  if (s == "-inf") return -INFINITY;
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
    return v;
  } catch (const std::exception&) {
    throw ScenarioError(where + ": expected a number, got '" + s + "'");
  }
}
Eigen::VectorXd read_vector(const YAML::Node& n, const std::string& where, Eigen::Index size) {
  if (!n || !n.IsSequence()) throw ScenarioError(where + ": expected a list of numbers");
  if (size >= 0 && static_cast<Eigen::Index>(n.size()) != size)
    throw ScenarioError(where + ": expected " + std::to_string(size) + " entries, got " + std::to_string(n.size()));
  Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
  for (size_t i = 0; i < n.size(); ++i) v(Eigen::Index(i)) = read_number(n[i], where + "[" + std::to_string(i) + "]");
  return v;
}
Eigen::MatrixXd read_matrix(const YAML::Node& n, const std::string& where, Eigen::Index cols) {
  if (!n || !n.IsSequence()) throw ScenarioError(where + ": expected a list of rows");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(n.size()), std::max<Eigen::Index>(cols, 0));
  for (size_t i = 0; i < n.size(); ++i) {
    const Eigen::VectorXd r = read_vector(n[i], where + "[" + std::to_string(i) + "]", cols);
    m.row(Eigen::Index(i)) = r.transpose();
  }
  return m;
}
}  // namespace

std::string qp_to_json(const QpProblem& qp) {
  std::ostringstream os;
  os << "{\"format\": \"tubempc-qp\", \"version\": 1, \"n\": " << qp.num_variables() << ",\n"
     << "  \"H\": " << json_matrix(qp.H) << ",\n  \"f\": " << json_vector(qp.f) << ",\n"
     << "  \"E\": " << json_matrix(qp.E) << ",\n  \"e\": " << json_vector(qp.e) << ",\n"
     << "  \"A\": " << json_matrix(qp.A) << ",\n  \"l\": " << json_vector(qp.l) << ",\n"
     << "  \"u\": " << json_vector(qp.u) << "}\n";
  return os.str();
}

QpProblem qp_from_json(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(std::string("qp: not valid JSON/YAML: ") + e.what());
  }
  if (!root.IsMap()) throw ScenarioError("qp: expected an object");
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (k != "format" && k != "version" && k != "n" && k != "H" && k != "f" && k != "E" && k != "e" && k != "A" &&
        k != "l" && k != "u")
      throw ScenarioError("qp." + k + ": unknown key");
  }
  if (!root["format"] || root["format"].as<std::string>() != "tubempc-qp") throw ScenarioError("qp.format: expected \"tubempc-qp\"");
  if (!root["n"]) throw ScenarioError("qp.n: missing");
  const double nd = read_number(root["n"], "qp.n");
  if (!(nd >= 1) || nd != std::floor(nd) || nd > 1e6) throw ScenarioError("qp.n: expected a positive integer, got " + format_double(nd));
  const Eigen::Index n = static_cast<Eigen::Index>(nd);
  QpProblem qp;
  qp.H = read_matrix(root["H"], "qp.H", n);
  if (qp.H.rows() != n) throw ScenarioError("qp.H: expected " + std::to_string(n) + " rows");
  qp.f = read_vector(root["f"], "qp.f", n);
  qp.E = root["E"] ? read_matrix(root["E"], "qp.E", n) : Eigen::MatrixXd(0, n);
  qp.e = root["e"] ? read_vector(root["e"], "qp.e", qp.E.rows()) : Eigen::VectorXd(0);
  qp.A = root["A"] ? read_matrix(root["A"], "qp.A", n) : Eigen::MatrixXd(0, n);
  qp.l = root["l"] ? read_vector(root["l"], "qp.l", qp.A.rows()) : Eigen::VectorXd(0);
  qp.u = root["u"] ? read_vector(root["u"], "qp.u", qp.A.rows()) : Eigen::VectorXd(0);
  if (qp.E.rows() == 0) qp.E.resize(0, n);
  if (qp.A.rows() == 0) qp.A.resize(0, n);
  std::string why;
  if (!qp.IsValid(&why)) throw ScenarioError("qp: " + why);
  return qp;
}

}  // namespace tubempc
