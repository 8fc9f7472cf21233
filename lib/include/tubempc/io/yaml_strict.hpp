// Strict YAML reading shared by the scenario and plan parsers (private to tubempc::io): every
// error is a ScenarioError whose message starts with the key path.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <set>
#include <string>

namespace tubempc::yaml_strict {

[[noreturn]] void fail(const std::string& path, const std::string& what);
// Unknown and duplicate keys are errors (yaml-cpp keeps duplicates and returns the first).
void only_keys(const YAML::Node& n, const std::string& path, const std::set<std::string>& allowed);
// A plain (unquoted, untagged) scalar.
const std::string& plain_scalar(const YAML::Node& n, const std::string& path, const char* expected);
double number(const YAML::Node& n, const std::string& path);  // plain decimal, inf allowed
long integer(const YAML::Node& n, const std::string& path, long lo, long hi);
std::string word(const YAML::Node& n, const std::string& path);
bool boolean(const YAML::Node& n, const std::string& path);
Eigen::VectorXd vec(const YAML::Node& n, const std::string& path, long size = -1, bool finite = true);
Eigen::MatrixXd mat(const YAML::Node& n, const std::string& path, long rows = -1, long cols = -1);
// Parses exactly one YAML document (ScenarioError naming `what` otherwise).
YAML::Node load_one_document(const std::string& text, const std::string& what);

}  // namespace tubempc::yaml_strict
