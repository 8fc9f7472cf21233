#include "tubempc/io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw ScenarioError(path + ": " + what); }

void only_keys(const YAML::Node& n, const std::string& path, const std::set<std::string>& allowed) {
  if (!n.IsMap()) fail(path, "expected a mapping");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) fail(path, "keys must be plain names");
    const std::string k = kv.first.Scalar();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(path.empty() ? k : path + "." + k, "unknown key (allowed here: " + list + ")");
    }
  }
}

std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

double number(const YAML::Node& n, const std::string& path) {
  if (!n || !n.IsScalar()) fail(path, "expected a number");
  const std::string s = n.Scalar();
  if (s == "inf" || s == ".inf" || s == "+inf") return INFINITY;
  if (s == "-inf" || s == "-.inf") return -INFINITY;
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    fail(path, "expected a number, got '" + s + "'");
  }
  if (used != s.size() || std::isnan(v)) fail(path, "expected a number, got '" + s + "'");
  return v;
}

long integer(const YAML::Node& n, const std::string& path, long lo, long hi) {
  const double v = number(n, path);
  if (v != std::floor(v) || v < double(lo) || v > double(hi)) {
    std::ostringstream os;
    os << "expected an integer in [" << lo << ", " << hi << "], got " << n.Scalar();
    fail(path, os.str());
  }
  return static_cast<long>(v);
}

bool boolean(const YAML::Node& n, const std::string& path) {
  if (!n || !n.IsScalar()) fail(path, "expected true or false");
  const std::string s = n.Scalar();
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

}  // namespace

Scenario parse_scenario(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(std::string("scenario: not valid YAML: ") + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root || !root.IsMap()) throw ScenarioError("scenario: expected a mapping at the top level");
  only_keys(root, "", {"name", "system", "constraints", "disturbance", "lqr", "feedback", "mpc", "simulation"});
  Scenario s;
  if (root["name"]) {
    if (!root["name"].IsScalar()) fail("name", "expected a string");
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
    time = sys["time"].Scalar();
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
    const std::string dtime = sys["disturbance_time"].Scalar();
    if (dtime != "continuous" && dtime != "discrete") fail("system.disturbance_time", "expected continuous or discrete, got '" + dtime + "'");
    const LtiSystem d = discretize_zoh(LtiSystem(A, B, C, D, TimeDomain::kContinuous), dt);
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
        s.simulation_disturbance.kind = parse_disturbance_kind(sim["disturbance"].Scalar());
      } catch (const InvalidValueError& e) {
        fail("simulation.disturbance", e.what());
      }
    }
    if (sim["seed"]) s.simulation_disturbance.seed = std::uint32_t(integer(sim["seed"], "simulation.seed", 0, 4294967295L));
    if (sim["vertex"]) s.simulation_disturbance.vertex = int(integer(sim["vertex"], "simulation.vertex", 0, (1L << std::min<long>(p, 30)) - 1));
  }
  return s;
}

Scenario load_scenario(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const IoError& e) {
    throw ScenarioError(std::string("scenario file: ") + e.what());
  }
  return parse_scenario(text);
}

LqrSolution scenario_feedback(const Scenario& s) {
  if (s.feedback) return closed_loop_from_gain(s.system.A(), s.system.B(), *s.feedback, s.Q, s.R);
  return solve_lqr(s.system.A(), s.system.B(), s.Q, s.R);
}

std::optional<Equilibrium> scenario_target(const Scenario& s) {
  if (!s.target_output) return std::nullopt;
  return equilibrium_for_output(s.system, *s.target_output);
}

RestrictedConstraintMpc scenario_mpc(const Scenario& s, std::optional<bool> restriction, std::optional<bool> terminal) {
  RestrictedMpcOptions o = s.mpc;
  if (restriction) o.restriction = *restriction;
  if (terminal) o.terminal_constraint = *terminal;
  return RestrictedConstraintMpc(s.system, scenario_feedback(s), s.output, s.input, s.state, s.disturbance, o,
                                 scenario_target(s));
}

}  // namespace tubempc
