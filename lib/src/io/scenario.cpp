#include "tubempc/io/scenario.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <set>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw ScenarioError(path + ": " + what); }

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

std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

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

Eigen::VectorXd vec(const YAML::Node& n, const std::string& path, long size = -1, bool finite = true) {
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

Eigen::MatrixXd mat(const YAML::Node& n, const std::string& path, long rows = -1, long cols = -1) {
  if (!n || !n.IsSequence() || n.size() == 0) fail(path, "expected a non-empty list of rows");
  if (rows >= 0 && long(n.size()) != rows)
    fail(path, "expected " + std::to_string(rows) + " rows, got " + std::to_string(n.size()));
  const long c = cols >= 0 ? cols : (n[0].IsSequence() ? long(n[0].size()) : -1);
  if (c <= 0) fail(path + "[0]", "expected a non-empty row");
  Eigen::MatrixXd m(long(n.size()), c);
  for (size_t i = 0; i < n.size(); ++i) m.row(long(i)) = vec(n[i], path + "[" + std::to_string(i) + "]", c).transpose();
  return m;
}

Bounds bounds(const YAML::Node& n, const std::string& path, long size) {
  only_keys(n, path, {"lower", "upper"});
  Bounds b;
  b.lower = n["lower"] ? vec(n["lower"], path + ".lower", size, false) : Eigen::VectorXd::Constant(size, -INFINITY);
  b.upper = n["upper"] ? vec(n["upper"], path + ".upper", size, false) : Eigen::VectorXd::Constant(size, INFINITY);
  for (long i = 0; i < size; ++i) {
    if (b.lower(i) > b.upper(i) || b.lower(i) == INFINITY || b.upper(i) == -INFINITY) {
      std::ostringstream os;
      os << "inverted interval at index " << i << ": lower = " << b.lower(i) << " > upper = " << b.upper(i);
      fail(path, os.str());
    }
  }
  return b;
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

}  // namespace

Scenario parse_scenario(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
    if (yaml_document_count(text) > 1) throw ScenarioError("scenario: more than one YAML document, or stray closing brackets; expected one document");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(std::string("scenario: not valid YAML: ") + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root || !root.IsMap()) throw ScenarioError("scenario: expected a mapping at the top level");
  only_keys(root, "", {"name", "system", "constraints", "disturbance", "lqr", "feedback", "mpc", "simulation"});
  Scenario s;
  if (root["name"]) {
    if (!root["name"].IsScalar()) fail("name", "expected a string");  // quoted or not
    s.name = root["name"].Scalar();
  }
  // system
  const YAML::Node sys = root["system"];
  if (!sys) fail("system", "missing");
  only_keys(sys, "system", {"A", "B", "C", "D", "time", "sample_time", "disturbance_time"});
  const Eigen::MatrixXd A = mat(sys["A"], "system.A");
  const long n = A.rows();
  if (A.cols() != n) fail("system.A", "must be square, got " + std::to_string(n) + "x" + std::to_string(A.cols()));
  const Eigen::MatrixXd B = mat(sys["B"], "system.B", n);
  const Eigen::MatrixXd C = mat(sys["C"], "system.C", -1, n);
  const Eigen::MatrixXd D = sys["D"] ? mat(sys["D"], "system.D", n) : Eigen::MatrixXd::Identity(n, n);
  std::string time = "discrete";
  if (sys["time"]) {
    time = word(sys["time"], "system.time");
    if (time != "discrete" && time != "continuous") fail("system.time", "expected discrete or continuous, got '" + time + "'");
  }
  if (time == "discrete") {
    if (sys["disturbance_time"]) fail("system.disturbance_time", "only for a continuous system");
    const double dt = sys["sample_time"] ? number(sys["sample_time"], "system.sample_time") : 0.0;
    if (!(dt >= 0) || !std::isfinite(dt)) fail("system.sample_time", "must be finite and >= 0");
    s.system = LtiSystem(A, B, C, D, TimeDomain::kDiscrete, dt);
  } else {
    if (!sys["sample_time"]) fail("system.sample_time", "required for a continuous system");
    const double dt = number(sys["sample_time"], "system.sample_time");
    if (!(dt > 0) || !std::isfinite(dt)) fail("system.sample_time", "must be finite and > 0");
    if (!sys["disturbance_time"]) fail("system.disturbance_time", "required for a continuous system: continuous or discrete");
    const std::string dtime = word(sys["disturbance_time"], "system.disturbance_time");
    if (dtime != "continuous" && dtime != "discrete") fail("system.disturbance_time", "expected continuous or discrete, got '" + dtime + "'");
    LtiSystem d = LtiSystem(A, B, C, D, TimeDomain::kContinuous);
    try {
      d = discretize_zoh(d, dt);
    } catch (const Error& e) {
      fail("system.sample_time", "the system cannot be discretised with sample_time = " + format_double(dt) + ": " + e.what());
    }
    for (const auto* M : {&d.A(), &d.B(), &d.D()}) {
      if (!M->allFinite()) {
        fail("system.sample_time", "sample_time = " + format_double(dt) +
                                       " overflows the discretised system (exp(A dt) is not finite); use a smaller sample time");
      }
    }
    // A disturbance "in discrete domain" (paper eq. 19) is used as is.
    s.system = LtiSystem(d.A(), d.B(), d.C(), dtime == "continuous" ? d.D() : D, TimeDomain::kDiscrete, dt);
  }
  const long m = B.cols(), q = C.rows(), p = s.system.disturbance_dim();
  // constraints
  const YAML::Node cons = root["constraints"];
  if (!cons) fail("constraints", "missing");
  only_keys(cons, "constraints", {"output", "input", "state"});
  if (cons["output"]) s.output = bounds(cons["output"], "constraints.output", q);
  if (cons["input"]) s.input = bounds(cons["input"], "constraints.input", m);
  if (cons["state"]) s.state = bounds(cons["state"], "constraints.state", n);
  // disturbance
  const YAML::Node dist = root["disturbance"];
  if (!dist) fail("disturbance", "missing");
  only_keys(dist, "disturbance", {"lower", "upper"});
  const Eigen::VectorXd wl = vec(dist["lower"], "disturbance.lower", p), wu = vec(dist["upper"], "disturbance.upper", p);
  for (long i = 0; i < p; ++i) {
    if (wl(i) > wu(i)) {
      std::ostringstream os;
      os << "inverted interval at index " << i << ": lower = " << wl(i) << " > upper = " << wu(i);
      fail("disturbance", os.str());
    }
  }
  s.disturbance = Box(wl, wu);
  // lqr / feedback
  if (root["lqr"] && root["feedback"]) fail("feedback", "give either lqr or feedback, not both");
  const YAML::Node lq = root["lqr"] ? root["lqr"] : root["feedback"];
  const std::string lqpath = root["lqr"] ? "lqr" : "feedback";
  if (!lq) fail("lqr", "missing (or give feedback: {F: ...})");
  only_keys(lq, lqpath, root["lqr"] ? std::set<std::string>{"Q", "R"} : std::set<std::string>{"F", "Q", "R"});
  s.Q = lq["Q"] ? mat(lq["Q"], lqpath + ".Q", n, n) : Eigen::MatrixXd::Identity(n, n);
  s.R = lq["R"] ? mat(lq["R"], lqpath + ".R", m, m) : Eigen::MatrixXd::Identity(m, m);
  if (root["feedback"]) {
    if (!lq["F"]) fail("feedback.F", "missing");
    s.feedback = mat(lq["F"], "feedback.F", m, n);
  }
  // mpc
  if (root["mpc"]) {
    const YAML::Node mp = root["mpc"];
    only_keys(mp, "mpc", {"horizon", "restriction", "terminal", "rinf_epsilon", "target_output", "max_terminal_index"});
    if (mp["horizon"]) s.mpc.horizon = int(integer(mp["horizon"], "mpc.horizon", 1, 100000));
    if (mp["restriction"]) s.mpc.restriction = boolean(mp["restriction"], "mpc.restriction");
    if (mp["terminal"]) s.mpc.terminal_constraint = boolean(mp["terminal"], "mpc.terminal");
    if (mp["max_terminal_index"]) s.mpc.max_terminal_index = int(integer(mp["max_terminal_index"], "mpc.max_terminal_index", 0, 100000));
    if (mp["rinf_epsilon"]) {
      s.rinf_epsilon = number(mp["rinf_epsilon"], "mpc.rinf_epsilon");
      if (!(s.rinf_epsilon > 0) || !std::isfinite(s.rinf_epsilon)) fail("mpc.rinf_epsilon", "must be finite and > 0");
    }
    if (mp["target_output"]) s.target_output = vec(mp["target_output"], "mpc.target_output", q);
  }
  // simulation
  s.x0 = Eigen::VectorXd::Zero(n);
  if (root["simulation"]) {
    const YAML::Node sim = root["simulation"];
    only_keys(sim, "simulation", {"x0", "steps", "disturbance", "seed", "vertex"});
    if (sim["x0"]) s.x0 = vec(sim["x0"], "simulation.x0", n);
    if (sim["steps"]) s.steps = int(integer(sim["steps"], "simulation.steps", 0, 10000000));
    if (sim["disturbance"]) {
      try {
        s.simulation_disturbance.kind = parse_disturbance_kind(word(sim["disturbance"], "simulation.disturbance"));
      } catch (const InvalidValueError& e) {
        fail("simulation.disturbance", e.what());
      }
    }
    if (sim["seed"]) s.simulation_disturbance.seed = std::uint32_t(integer(sim["seed"], "simulation.seed", 0, 4294967295L));
    if (sim["vertex"]) s.simulation_disturbance.vertex = int(integer(sim["vertex"], "simulation.vertex", 0, (1L << std::min<long>(p, 30)) - 1));
  }
  // The R_inf outer approximation is only useful when epsilon is small against the constraints.
  double narrowest = INFINITY;
  for (const Bounds* b : {&s.output, &s.input, &s.state}) {
    for (Eigen::Index i = 0; i < b->size(); ++i) {
      const double w = b->upper(i) - b->lower(i);
      if (std::isfinite(w)) narrowest = std::min(narrowest, w);
    }
  }
  if (std::isfinite(narrowest) && s.rinf_epsilon > 0.01 * narrowest) {
    fail("mpc.rinf_epsilon", format_double(s.rinf_epsilon) + " is not small against the narrowest constraint interval (" +
                                 format_double(narrowest) + "): at most 1 % of it, or the R_inf limits mean nothing");
  }
  return s;
}

Scenario load_scenario(const std::filesystem::path& path, std::uintmax_t max_input_bytes) {
  std::string text;
  try {
    text = read_file(path, max_input_bytes);
  } catch (const InputFileError& e) {
    throw ScenarioError(std::string("scenario file ") + e.what());
  }
  return parse_scenario(text);
}

LqrSolution scenario_feedback(const Scenario& s) {
  if (s.feedback) return closed_loop_from_gain(s.system.A(), s.system.B(), *s.feedback, s.Q, s.R);
  return solve_lqr(s.system.A(), s.system.B(), s.Q, s.R);
}

std::optional<Equilibrium> scenario_target(const Scenario& s) {
  if (!s.target_output) return std::nullopt;
  Equilibrium eq;
  try {
    eq = equilibrium_for_output(s.system, *s.target_output);
  } catch (const Error& e) {
    fail("mpc.target_output", e.what());
  }
  // The guarantee needs the target strictly inside Y (-) C R_inf and U (-) F R_inf (DESIGN §2):
  // checked with the RKKM outer approximation F of R_inf (a sufficient test).
  const LqrSolution l = scenario_feedback(s);
  const RinfApproximation F = approximate_minimal_rpi(l.Phi, s.system.D(), s.disturbance, {s.rinf_epsilon});
  auto inside = [&](const Bounds& b, const Eigen::MatrixXd& M, const Eigen::VectorXd& v, const char* what) {
    for (Eigen::Index i = 0; i < b.size(); ++i) {
      const Eigen::VectorXd a = M.row(i).transpose();
      const double lo = b.lower(i) + F.set.support(-a), hi = b.upper(i) - F.set.support(a);
      if (!(v(i) > lo && v(i) < hi)) {
        fail("mpc.target_output", std::string("the target's ") + what + "[" + std::to_string(i) + "] = " + format_double(v(i)) +
                                      " is not inside the interval restricted by R_inf, (" + format_double(lo) + ", " +
                                      format_double(hi) + ")");
      }
    }
  };
  inside(s.output, s.system.C(), s.system.C() * eq.state, "output");
  inside(s.input, l.F, eq.input, "input");
  return eq;
}

RestrictedConstraintMpc scenario_mpc(const Scenario& s, std::optional<bool> restriction, std::optional<bool> terminal) {
  RestrictedMpcOptions o = s.mpc;
  if (restriction) o.restriction = *restriction;
  if (terminal) o.terminal_constraint = *terminal;
  const std::optional<Equilibrium> target = scenario_target(s);
  try {
    return RestrictedConstraintMpc(s.system, scenario_feedback(s), s.output, s.input, s.state, s.disturbance, o, target);
  } catch (const ResourceLimitError& e) {
    throw ResourceLimitError(std::string("mpc.horizon: ") + e.what());
  }
}

}  // namespace tubempc
