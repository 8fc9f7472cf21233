#include "tubempc/io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <set>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/yaml_strict.hpp"

namespace tubempc {

namespace {

using namespace yaml_strict;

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
  const YAML::Node root = load_one_document(text, "scenario");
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

namespace {
// The target checked against the restriction of the pre-stabiliser `l` (solved once by the caller).
std::optional<Equilibrium> checked_target(const Scenario& s, const LqrSolution& l) {
  if (!s.target_output) return std::nullopt;
  Equilibrium eq;
  try {
    eq = equilibrium_for_output(s.system, *s.target_output);
  } catch (const Error& e) {
    fail("mpc.target_output", e.what());
  }
  // The guarantee needs the target strictly inside Y (-) C R_inf and U (-) F R_inf (DESIGN §2):
  // checked with the RKKM outer approximation F of R_inf (a sufficient test).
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
}  // namespace

std::optional<Equilibrium> scenario_target(const Scenario& s) {
  if (!s.target_output) return std::nullopt;
  return checked_target(s, scenario_feedback(s));
}

RestrictedConstraintMpc scenario_mpc(const Scenario& s, std::optional<bool> restriction, std::optional<bool> terminal) {
  RestrictedMpcOptions o = s.mpc;
  if (restriction) o.restriction = *restriction;
  if (terminal) o.terminal_constraint = *terminal;
  const LqrSolution lqr = scenario_feedback(s);
  const std::optional<Equilibrium> target = checked_target(s, lqr);
  try {
    return RestrictedConstraintMpc(s.system, lqr, s.output, s.input, s.state, s.disturbance, o, target);
  } catch (const ResourceLimitError& e) {
    throw ResourceLimitError(std::string("mpc.horizon: ") + e.what());
  }
}

}  // namespace tubempc
