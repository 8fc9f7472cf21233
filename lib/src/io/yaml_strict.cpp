#include "tubempc/io/yaml_strict.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/text_limits.hpp"

namespace tubempc::yaml_strict {


void fail(const std::string& path, const std::string& what) { throw ScenarioError(path + ": " + what); }

// Every mapping is checked for unknown and duplicate keys (yaml-cpp keeps duplicates and
// returns the first, so a repeated key would silently lose its second value).
void only_keys(const YAML::Node& n, const std::string& path, const std::set<std::string>& allowed) {
  if (!n.IsMap()) fail(path.empty() ? "scenario" : path, "expected a mapping");
  std::set<std::string> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) fail(path.empty() ? "scenario" : path, "keys must be plain names");
    const std::string k = kv.first.Scalar();
    const std::string where = path.empty() ? k : path + "." + k;
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(where, "unknown key (allowed here: " + list + ")");
    }
    if (!seen.insert(k).second) fail(where, "duplicate key");
  }
}

// A plain (unquoted, untagged) scalar: yaml-cpp gives plain scalars the tag "?" and quoted
// ones "!"; "20" in quotes or !!binary 20 is not a number.
const std::string& plain_scalar(const YAML::Node& n, const std::string& path, const char* expected) {
  if (!n || !n.IsScalar()) fail(path, std::string("expected ") + expected);
  if (n.Tag() != "?") {
    fail(path, std::string("expected ") + expected + ", got a " + (n.Tag() == "!" ? "quoted string" : "value tagged " + n.Tag()) +
                   " '" + n.Scalar() + "'");
  }
  return n.Scalar();
}

bool is_decimal_number(const std::string& s) {
  static const std::regex re(R"([+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?)");
  return std::regex_match(s, re);
}

double number(const YAML::Node& n, const std::string& path) {
  const std::string& s = plain_scalar(n, path, "a number");
  if (s == "inf" || s == ".inf" || s == "+inf" || s == "+.inf") return INFINITY;
  if (s == "-inf" || s == "-.inf") return -INFINITY;
  if (!is_decimal_number(s)) fail(path, "expected a decimal number, got '" + s + "'");
  errno = 0;
  const double v = std::strtod(s.c_str(), nullptr);
  if (!std::isfinite(v)) fail(path, "'" + s + "' is out of the range of a double");
  return v;
}

long integer(const YAML::Node& n, const std::string& path, long lo, long hi) {
  const std::string& s = plain_scalar(n, path, "an integer");
  static const std::regex re(R"([+-]?[0-9]{1,18})");
  std::ostringstream os;
  os << "expected an integer in [" << lo << ", " << hi << "], got '" << s << "'";
  if (!std::regex_match(s, re)) fail(path, os.str());
  const long v = std::stol(s);
  if (v < lo || v > hi) fail(path, os.str());
  return v;
}

std::string word(const YAML::Node& n, const std::string& path) { return plain_scalar(n, path, "a name"); }

bool boolean(const YAML::Node& n, const std::string& path) {
  const std::string& s = plain_scalar(n, path, "true or false");
  if (s == "true") return true;
  if (s == "false") return false;
  fail(path, "expected true or false, got '" + s + "'");
}

Eigen::VectorXd vec(const YAML::Node& n, const std::string& path, long size, bool finite) {
  if (!n || !n.IsSequence()) fail(path, "expected a list of numbers");
  if (size >= 0 && long(n.size()) != size)
    fail(path, "expected " + std::to_string(size) + " entries, got " + std::to_string(n.size()));
  if (n.size() == 0) fail(path, "expected a non-empty list");
  Eigen::VectorXd v(long(n.size()));
  for (size_t i = 0; i < n.size(); ++i) {
    v(long(i)) = number(n[i], path + "[" + std::to_string(i) + "]");
    if (finite && !std::isfinite(v(long(i)))) fail(path + "[" + std::to_string(i) + "]", "must be finite");
  }
  return v;
}

Eigen::MatrixXd mat(const YAML::Node& n, const std::string& path, long rows, long cols) {
  if (!n || !n.IsSequence() || n.size() == 0) fail(path, "expected a non-empty list of rows");
  if (rows >= 0 && long(n.size()) != rows)
    fail(path, "expected " + std::to_string(rows) + " rows, got " + std::to_string(n.size()));
  const long c = cols >= 0 ? cols : (n[0].IsSequence() ? long(n[0].size()) : -1);
  if (c <= 0) fail(path + "[0]", "expected a non-empty row");
  Eigen::MatrixXd m(long(n.size()), c);
  for (size_t i = 0; i < n.size(); ++i) m.row(long(i)) = vec(n[i], path + "[" + std::to_string(i) + "]", c).transpose();
  return m;
}


// Counts documents up to 2 with an event parser. (yaml-cpp 0.7's LoadAll loops forever on
// some malformed input, e.g. a stray "]]}" -- found by the fuzzer.)
struct IgnoreEvents : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};
int yaml_document_count(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  IgnoreEvents events;
  int docs = 0;
  while (docs < 2 && parser.HandleNextDocument(events)) ++docs;
  return docs;
}


YAML::Node load_one_document(const std::string& text, const std::string& what) {
  check_nesting_depth(text, what);
  YAML::Node root;
  try {
    root = YAML::Load(text);
    if (yaml_document_count(text) > 1) {
      throw ScenarioError(what + ": more than one YAML document, or stray closing brackets; expected one document");
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioError(what + ": not valid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  return root;
}

}  // namespace tubempc::yaml_strict
