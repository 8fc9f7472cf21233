#include "tubempc/io/gait_scenario.hpp"

#include <algorithm>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/gait/push_timing.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/io/yaml_strict.hpp"

namespace tubempc {


namespace {

using namespace yaml_strict;

double positive(const YAML::Node& n, const std::string& path) {
  const double v = number(n, path);
  if (!(v > 0) || !std::isfinite(v)) fail(path, "expected a positive finite number, got " + format_double(v));
  return v;
}

PlanePlan plan_source(const YAML::Node& n, const std::filesystem::path& base, std::string* source);

// The plan, with an optional `sole` override (a different foot on the same footsteps).
PlanePlan plan_from(const YAML::Node& n0, const std::filesystem::path& base, std::string* source) {
  if (!n0 || !n0.IsMap()) fail("plan", "expected a mapping with file, standard or generator");
  YAML::Node n = YAML::Clone(n0);
  std::optional<Sole> sole;
  if (n["sole"]) {
    const YAML::Node so = n["sole"];
    only_keys(so, "plan.sole", {"half_length", "half_width"});
    if (!so["half_length"] || !so["half_width"]) fail("plan.sole", "needs half_length and half_width");
    sole = Sole{positive(so["half_length"], "plan.sole.half_length"), positive(so["half_width"], "plan.sole.half_width")};
    n.remove("sole");
  }
  PlanePlan p = plan_source(n, base, source);
  if (sole) {
    p.sole = *sole;
    *source += " with sole " + format_double(2 * sole->half_length) + " x " + format_double(2 * sole->half_width) + " m";
    try {
      validate_plan(p);
    } catch (const ScenarioError& e) {
      fail("plan.sole", e.what());
    }
  }
  return p;
}

PlanePlan plan_source(const YAML::Node& n, const std::filesystem::path& base, std::string* source) {
  if (n["file"]) {
    only_keys(n, "plan", {"file"});
    if (!n["file"].IsScalar()) fail("plan.file", "expected a path");
    std::filesystem::path p = n["file"].Scalar();
    if (p.is_relative()) p = base / p;
    *source = "file " + n["file"].Scalar();
    try {
      return load_plan(p);
    } catch (const ScenarioError& e) {
      fail("plan.file", e.what());
    }
  }
  if (n["standard"]) {
    only_keys(n, "plan", {"standard"});
    const std::string name = word(n["standard"], "plan.standard");
    for (const PlanePlan& p : standard_plans()) {
      if (p.name == name) {
        *source = "standard " + name;
        return p;
      }
    }
    fail("plan.standard", "'" + name + "' is not one of straight_10, turning_12, side_step_8, stop_and_go_10");
  }
  if (!n["generator"]) fail("plan", "expected one of file, standard, generator");
  only_keys(n, "plan", {"generator", "steps", "step_length", "step_width", "radius", "yaw_per_step", "lateral_step",
                        "stop_after", "pause"});
  const std::string g = word(n["generator"], "plan.generator");
  const int steps = n["steps"] ? int(integer(n["steps"], "plan.steps", 1, 200)) : 10;
  const double width = n["step_width"] ? positive(n["step_width"], "plan.step_width") : 0.18;
  auto need = [&](const char* key) {
    if (!n[key]) fail(std::string("plan.") + key, "missing (generator " + g + ")");
    return number(n[key], std::string("plan.") + key);
  };
  *source = "generator " + g;
  try {
    if (g == "straight") return straight_plan(steps, need("step_length"), width);
    if (g == "turning") return turning_plan(steps, need("radius"), need("yaw_per_step"), width);
    if (g == "side_step") return side_step_plan(steps, need("lateral_step"), width);
    if (g == "stop_and_go")
      return stop_and_go_plan(steps, need("step_length"), int(integer(n["stop_after"], "plan.stop_after", 0, 200)),
                              need("pause"), width);
  } catch (const ScenarioError& e) {
    fail("plan", e.what());
  } catch (const InvalidValueError& e) {
    fail("plan", e.what());
  }
  fail("plan.generator", "'" + g + "' is not one of straight, turning, side_step, stop_and_go");
}

GaitAxisDisturbance axis_disturbance(const YAML::Node& n, const std::string& path, int axis) {
  GaitAxisDisturbance d;
  d.generator.seed = axis_seed(1, axis);  // the default seeds: 1 and 1001 (sim/disturbance_source.hpp)
  if (!n) return d;
  only_keys(n, path, {"lower", "upper", "generator", "vertex", "seed", "pulse_start", "pulse_samples", "square_period"});
  d.lower = n["lower"] ? number(n["lower"], path + ".lower") : 0.0;
  d.upper = n["upper"] ? number(n["upper"], path + ".upper") : 0.0;
  if (!std::isfinite(d.lower) || !std::isfinite(d.upper) || d.lower > d.upper) {
    fail(path, "[" + format_double(d.lower) + ", " + format_double(d.upper) + "] is not a finite interval");
  }
  d.generator.kind = DisturbanceKind::kZero;
  if (n["generator"]) {
    try {
      d.generator.kind = parse_disturbance_kind(word(n["generator"], path + ".generator"));
    } catch (const InvalidValueError& e) {
      fail(path + ".generator", e.what());
    }
  }
  if (n["vertex"]) d.generator.vertex = int(integer(n["vertex"], path + ".vertex", 0, 1));
  if (n["seed"]) d.generator.seed = std::uint32_t(integer(n["seed"], path + ".seed", 0, 4294967295L));
  // A generator's own keys (the registry's DisturbanceKindSpec::keys) only with that generator.
  const DisturbanceKindSpec& spec = disturbance_registry().at(d.generator.kind.name);
  for (const char* k : {"pulse_start", "pulse_samples", "square_period"}) {
    if (!n[k] || std::find(spec.keys.begin(), spec.keys.end(), k) != spec.keys.end()) continue;
    std::string owners;
    for (const DisturbanceKindSpec& g : disturbance_registry().all())
      if (std::find(g.keys.begin(), g.keys.end(), k) != g.keys.end()) owners += (owners.empty() ? "" : " or ") + g.name;
    fail(path + "." + k, "only for generator: " + owners);
  }
  if (n["pulse_start"]) d.generator.pulse_start = int(integer(n["pulse_start"], path + ".pulse_start", 0, 10000000));
  if (n["pulse_samples"]) d.generator.pulse_samples = int(integer(n["pulse_samples"], path + ".pulse_samples", 0, 10000000));
  if (n["square_period"]) {
    d.generator.square_period = int(integer(n["square_period"], path + ".square_period", 2, 10000000));
    if (d.generator.square_period % 2 != 0)
      fail(path + ".square_period", "expected an even number of samples, got " + std::to_string(d.generator.square_period));
  }
  if (spec.needs_zero_in_W && !(d.lower <= 0 && d.upper >= 0))
    fail(path, "generator: " + spec.name + " needs W to contain 0 (it is 0 at some samples), got [" + format_double(d.lower) + ", " +
                   format_double(d.upper) + "]");
  return d;
}

}  // namespace

double GaitScenario::omega() const { return lip_omega(gravity, com_height); }


bool is_gait_scenario_text(const std::string& text) {
  try {
    const YAML::Node root = YAML::Load(text);
    return root.IsMap() && root["kind"] && root["kind"].IsScalar() && root["kind"].Scalar() == "gait";
  } catch (const YAML::Exception&) {
    return false;
  }
}

GaitScenario parse_gait_scenario(const std::string& text, const std::filesystem::path& base) {
  YAML::Node root = load_one_document(text, "gait scenario");
  if (!root || !root.IsMap()) throw ScenarioError("gait scenario: expected a mapping at the top level");
  only_keys(root, "", {"name", "kind", "model", "sampling", "plan", "formulation", "lqr", "is_mpc", "restriction",
                       "disturbance", "plant", "tube", "observer", "simulation", "include"});
  std::string source_text = text;
  if (const YAML::Node inc = root["include"]) {
    // A fragment (e.g. the bounds.yaml of `tubempc fit`): its top-level keys join the scenario's;
    // a key in both is an error, so nothing is overridden silently.
    if (!inc.IsScalar()) fail("include", "expected a file name");
    std::filesystem::path p = inc.Scalar();
    if (p.is_relative()) p = base / p;
    std::string frag;
    try {
      frag = read_file(p, kDefaultMaxInputBytes);
    } catch (const InputFileError& e) {
      fail("include", e.what());
    }
    source_text += "\n# --- include ";  // piecewise: GCC 12's -Wrestrict misfires on a chain of +
    source_text += inc.Scalar();
    source_text += "\n";
    source_text += frag;
    const YAML::Node f = load_one_document(frag, "include " + inc.Scalar());
    if (!f || !f.IsMap()) fail("include", inc.Scalar() + ": expected a mapping");
    only_keys(f, "include", {"model", "tube", "disturbance", "plant", "simulation"});
    root = YAML::Clone(root);
    root.remove("include");
    for (const auto& kv : f) {
      const std::string key = kv.first.Scalar();
      if (root[key]) fail("include", inc.Scalar() + " sets '" + key + "', which the scenario sets too");
      root[key] = kv.second;
    }
  }
  if (!root["kind"] || word(root["kind"], "kind") != "gait") fail("kind", "expected 'gait'");
  GaitScenario s;
  s.source_text = std::move(source_text);
  for (int a = 0; a < 2; ++a) s.axis[a].generator.seed = axis_seed(1, a);  // 1 and 1001 unless stated
  if (root["name"]) {
    if (!root["name"].IsScalar()) fail("name", "expected a string");
    s.name = root["name"].Scalar();
  }
  s.plan = plan_from(root["plan"], base, &s.plan_source);
  s.com_height = s.plan.com_height;
  if (const YAML::Node m = root["model"]) {
    only_keys(m, "model", {"com_height", "gravity"});
    if (m["com_height"]) {
      s.com_height = positive(m["com_height"], "model.com_height");
      s.com_height_from_plan = false;
    }
    if (m["gravity"]) s.gravity = positive(m["gravity"], "model.gravity");
  }
  if (const YAML::Node m = root["sampling"]) {
    only_keys(m, "sampling", {"delta", "horizon", "zmp_box_y_weight"});
    if (m["delta"]) s.delta = positive(m["delta"], "sampling.delta");
    if (s.delta > 0.5) fail("sampling.delta", "expected at most 0.5 s, got " + format_double(s.delta));
    if (m["horizon"]) s.horizon = int(integer(m["horizon"], "sampling.horizon", 1, 5000));
    if (m["zmp_box_y_weight"]) {
      s.zmp_box_y_weight = positive(m["zmp_box_y_weight"], "sampling.zmp_box_y_weight");
      if (s.zmp_box_y_weight > kMaxZmpBoxYWeight) {
        fail("sampling.zmp_box_y_weight", "expected at most " + format_double(kMaxZmpBoxYWeight) + ", got " + format_double(s.zmp_box_y_weight));
      }
    }
  }
  try {
    check_plan_samples(s.plan, s.delta, s.horizon);
  } catch (const ResourceLimitError& e) {
    throw ScenarioError(e.what());
  }
  if (root["formulation"]) s.formulation = word(root["formulation"], "formulation");
  // The older spelling: lqr-tube | is-mpc with restriction: BOOL (default true).
  const bool legacy = s.formulation == "lqr-tube" || s.formulation == "is-mpc";
  if (root["restriction"] && !legacy)
    fail("restriction", "only with formulation lqr-tube or is-mpc; '" + s.formulation + "' states its restriction itself");
  if (const YAML::Node m = root["is_mpc"]) {
    only_keys(m, "is_mpc", {"input_weight", "zmp_tracking_weight", "tail", "on_infeasible"});
    if (m["on_infeasible"]) {
      const std::string r = word(m["on_infeasible"], "is_mpc.on_infeasible");
      if (r == "previous-plan") s.is_mpc.on_infeasible = IsMpcInfeasibleRule::kPreviousPlan;
      else if (r == "nearest-bounded") s.is_mpc.on_infeasible = IsMpcInfeasibleRule::kNearestBounded;
      else fail("is_mpc.on_infeasible", "expected previous-plan or nearest-bounded, got " + r);
    }
    if (m["input_weight"]) s.is_mpc.input_weight = positive(m["input_weight"], "is_mpc.input_weight");
    if (m["zmp_tracking_weight"]) {
      s.is_mpc.zmp_tracking_weight = number(m["zmp_tracking_weight"], "is_mpc.zmp_tracking_weight");
      if (!(s.is_mpc.zmp_tracking_weight >= 0) || !std::isfinite(s.is_mpc.zmp_tracking_weight))
        fail("is_mpc.zmp_tracking_weight", "expected a finite number >= 0");
    }
    if (m["tail"]) {
      const std::string t = word(m["tail"], "is_mpc.tail");
      if (t == "anticipative") s.is_mpc.tail = IsMpcTail::kAnticipative;
      else if (t == "periodic") s.is_mpc.tail = IsMpcTail::kPeriodic;
      else if (t == "truncated") s.is_mpc.tail = IsMpcTail::kTruncated;
      else fail("is_mpc.tail", "expected anticipative, periodic or truncated, got " + t);
    }
  }
  if (const YAML::Node m = root["lqr"]) {
    only_keys(m, "lqr", {"state_weight", "input_weight", "psi"});
    if (m["state_weight"]) s.lqr.state_weight = positive(m["state_weight"], "lqr.state_weight");
    if (m["input_weight"]) s.lqr.input_weight = positive(m["input_weight"], "lqr.input_weight");
    if (m["psi"]) s.lqr.psi = positive(m["psi"], "lqr.psi");
  }
  const bool restricted = root["restriction"] ? boolean(root["restriction"], "restriction") : true;
  if (s.formulation == "is-mpc" && root["lqr"]) fail("lqr", "the is-mpc formulation has no LQR pre-stabiliser (use is_mpc:)");
  if (s.formulation == "lqr-tube" && !restricted) s.formulation = "nominal-mpc";
  else if (s.formulation == "is-mpc") s.formulation = restricted ? "restricted-is-mpc" : "nominal-is-mpc";
  s.lqr.horizon = s.horizon;
  s.is_mpc.horizon = s.horizon;
  if (const YAML::Node d = root["disturbance"]) {
    only_keys(d, "disturbance", {"D", "time", "x", "y"});
    if (d["D"]) s.D = vec(d["D"], "disturbance.D", 3);
    if (d["time"]) {
      const std::string t = word(d["time"], "disturbance.time");
      if (t != "discrete" && t != "continuous") fail("disturbance.time", "expected discrete or continuous, got " + t);
      s.continuous_disturbance = t == "continuous";
    }
    s.axis[0] = axis_disturbance(d["x"], "disturbance.x", 0);
    s.axis[1] = axis_disturbance(d["y"], "disturbance.y", 1);
  }
  if (const YAML::Node p = root["plant"]) {
    const std::string kind = p["kind"] ? word(p["kind"], "plant.kind") : "lip";
    s.plant_kind = kind;
    s.plant_base_dir = base.string();
    {
      YAML::Emitter e;
      e << p;
      s.plant_yaml = e.c_str();
    }
    const bool builtin_kind = kind == "lip" || kind == "mujoco";  // any other: its registry entry reads plant_yaml
    if (builtin_kind)
      only_keys(p, "plant", {"kind", "omega_scale", "com_height", "robot", "model", "pd_gains", "command_correction", "correction_ramp", "landing_from_stance", "push", "stabiliser", "start_stand"});
    for (const char* k : {"model", "pd_gains"})
      if (p[k] && builtin_kind)
        fail(std::string("plant.") + k, "replaced by plant.robot: a robot description (datasets/robots/<name>/robot.yaml) names the model, its bodies, joints and servo");
    if (kind == "mujoco") {
      if (p["omega_scale"]) fail("plant.omega_scale", "not a key of plant.kind: mujoco (the robot's omega* is its own)");
      if (!p["robot"]) fail("plant.robot", "plant.kind: mujoco needs a robot description (datasets/robots/<name>/robot.yaml)");
      RobotPlantSpec r;
      r.robot = (base / plain_scalar(p["robot"], "plant.robot", "a file path")).lexically_normal().string();
      if (p["com_height"]) r.com_height = positive(p["com_height"], "plant.com_height");
      if (p["command_correction"]) {
        r.command_correction = number(p["command_correction"], "plant.command_correction");
        if (!(r.command_correction >= 0 && r.command_correction <= 1))
          fail("plant.command_correction", "expected a fraction in [0, 1], got " + format_double(r.command_correction));
      }
      if (p["correction_ramp"]) r.correction_ramp = boolean(p["correction_ramp"], "plant.correction_ramp");
      if (p["landing_from_stance"]) r.landing_from_stance = boolean(p["landing_from_stance"], "plant.landing_from_stance");
      if (p["start_stand"]) {
        r.start_stand = number(p["start_stand"], "plant.start_stand");
        if (!(r.start_stand >= 0 && r.start_stand <= 10)) fail("plant.start_stand", "expected s in [0, 10], got " + format_double(r.start_stand));
      }
      if (const YAML::Node q = p["stabiliser"]) {
        only_keys(q, "plant.stabiliser", {"zmp_gain", "bandwidth"});
        if (!q["zmp_gain"]) fail("plant.stabiliser.zmp_gain", "missing: the stabiliser's gain K [1/s^2] (plant.stabiliser without it stabilises nothing)");
        r.zmp_admittance_gain = number(q["zmp_gain"], "plant.stabiliser.zmp_gain");
        if (!(r.zmp_admittance_gain >= 0 && r.zmp_admittance_gain <= 1000))
          fail("plant.stabiliser.zmp_gain", "expected 1/s^2 in [0, 1000], got " + format_double(r.zmp_admittance_gain));
        if (q["bandwidth"]) {
          r.zmp_admittance_bandwidth = number(q["bandwidth"], "plant.stabiliser.bandwidth");
          if (!(r.zmp_admittance_bandwidth > 0 && r.zmp_admittance_bandwidth <= 50))
            fail("plant.stabiliser.bandwidth", "expected rad/s in (0, 50], got " + format_double(r.zmp_admittance_bandwidth));
        }
      }
      if (const YAML::Node q = p["push"]) {
        only_keys(q, "plant.push", {"direction", "phase", "step", "duration", "impulse"});
        RobotPushSpec push;
        if (q["direction"]) push.direction = word(q["direction"], "plant.push.direction");
        if (q["phase"]) push.phase = word(q["phase"], "plant.push.phase");
        try {
          robot_push_unit(push.direction, "plant.push.direction");
          parse_push_phase(push.phase, "plant.push.phase");
        } catch (const InvalidValueError& e) {
          throw ScenarioError(e.what());
        }
        if (q["step"]) push.step = int(integer(q["step"], "plant.push.step", 1, 1000));
        if (q["duration"]) {
          push.duration = positive(q["duration"], "plant.push.duration");
          if (push.duration > 10) fail("plant.push.duration", "expected at most 10 s, got " + format_double(push.duration));
        }
        if (!q["impulse"]) fail("plant.push.impulse", "a push needs its impulse (N s): plant.push without it pushes nothing");
        if (q["impulse"]) {
          push.impulse = number(q["impulse"], "plant.push.impulse");
          if (!(push.impulse >= 0 && push.impulse < 1e4)) fail("plant.push.impulse", "expected N s in [0, 1e4), got " + format_double(push.impulse));
        }
        r.push = push;
      }
      s.robot = r;
    } else if (kind == "lip") {
      for (const char* k : {"robot", "command_correction", "correction_ramp", "landing_from_stance", "push", "stabiliser", "start_stand"})
        if (p[k]) fail(std::string("plant.") + k, "only for plant.kind: mujoco");
      if (p["omega_scale"] && p["com_height"]) fail("plant", "give omega_scale or com_height, not both");
      if (p["omega_scale"]) s.plant_omega_scale = positive(p["omega_scale"], "plant.omega_scale");
      if (p["com_height"]) s.plant_omega_scale = std::sqrt(s.com_height / positive(p["com_height"], "plant.com_height"));
    }
  }
  if (const YAML::Node t = root["tube"]) {
    only_keys(t, "tube", {"omega_error", "deviation"});
    if (t["omega_error"]) {
      const double e = number(t["omega_error"], "tube.omega_error");
      if (!(e >= 0 && e < 1)) fail("tube.omega_error", "expected a relative error in [0, 1), got " + format_double(e));
      s.tube_omega_error = e;
    }
    if (const YAML::Node dv = t["deviation"]) {
      // W~ per axis: {x: {lower, upper}, y: {lower, upper}} (the compensated formulations' tube).
      if (!dv.IsMap()) fail("tube.deviation", "expected {x: {lower, upper}, y: {lower, upper}}");
      only_keys(dv, "tube.deviation", {"x", "y"});
      for (int a = 0; a < 2; ++a) {
        const std::string path = std::string("tube.deviation.") + (a == 0 ? "x" : "y");
        const YAML::Node n = dv[a == 0 ? "x" : "y"];
        if (!n || !n.IsMap()) fail(path, "expected {lower, upper}");
        only_keys(n, path, {"lower", "upper"});
        if (!n["lower"] || !n["upper"]) fail(path, "expected both lower and upper");
        const double lo = number(n["lower"], path + ".lower"), hi = number(n["upper"], path + ".upper");
        if (!(lo <= 0 && 0 <= hi)) fail(path, "expected lower <= 0 <= upper (a deviation from the estimate), got [" + format_double(lo) + ", " + format_double(hi) + "]");
        s.tube_deviation[a] = std::make_pair(lo, hi);
      }
    }
  }
  if (const YAML::Node o = root["observer"]) {
    if (!o.IsMap()) fail("observer", "expected a mapping");
    only_keys(o, "observer", {"disturbance_rate_std", "position_process_std", "velocity_process_std", "zmp_process_std", "position_std",
                              "velocity_std", "zmp_std", "measure_velocity", "initial_estimate", "rate_bound", "measure",
                              "decay_time"});
    ObserverOptions& ob = s.observer;
    struct Field {
      const char* key;
      double* value;
    };
    const Field fields[] = {{"disturbance_rate_std", &ob.disturbance_rate_std}, {"position_process_std", &ob.position_process_std},
                            {"velocity_process_std", &ob.velocity_process_std}, {"zmp_process_std", &ob.zmp_process_std},
                            {"position_std", &ob.position_std}, {"velocity_std", &ob.velocity_std}, {"zmp_std", &ob.zmp_std},
                            {"initial_estimate", &ob.initial_estimate}, {"rate_bound", &ob.rate_bound},
                            {"decay_time", &ob.decay_time}};
    for (const Field& f : fields)
      if (o[f.key]) *f.value = number(o[f.key], std::string("observer.") + f.key);
    if (o["measure_velocity"]) ob.measure_velocity = boolean(o["measure_velocity"], "observer.measure_velocity");
    if (o["measure"]) {
      const std::string m = word(o["measure"], "observer.measure");
      if (m != "controller" && m != "plant") fail("observer.measure", "expected controller or plant, got '" + m + "'");
      ob.measure_plant = m == "plant";
    }
    if (o["rate_bound"] && !(ob.rate_bound >= 0)) fail("observer.rate_bound", "expected a bound >= 0, got " + format_double(ob.rate_bound));
    std::string why;
    if (!ob.IsValid(&why)) fail("observer." + why.substr(0, why.find(' ')), why);
  }
  if (const YAML::Node m = root["simulation"]) {
    only_keys(m, "simulation", {"dcm_limit", "fall_distance", "start"});
    if (m["start"]) {
      const std::string st = word(m["start"], "simulation.start");
      if (st != "reference" && st != "rest") fail("simulation.start", "expected reference or rest, got '" + st + "'");
      s.start_at_rest = st == "rest";
    }
    if (const YAML::Node d = m["dcm_limit"]) {
      // One limit for both axes, or [x, y].
      if (d.IsSequence()) {
        const Eigen::VectorXd v = vec(d, "simulation.dcm_limit", 2);
        for (int a = 0; a < 2; ++a) {
          if (!(v(a) > 0) || !std::isfinite(v(a)))
            fail("simulation.dcm_limit", "expected positive finite numbers, got " + format_double(v(a)));
          s.dcm_limit[a] = v(a);
        }
      } else {
        s.dcm_limit[0] = s.dcm_limit[1] = positive(d, "simulation.dcm_limit");
      }
    }
    if (m["fall_distance"]) s.fall_distance = positive(m["fall_distance"], "simulation.fall_distance");
  }
  return s;
}

PlanePlan robot_walk_plan(const GaitScenario& s) {
  PlanePlan plan = s.plan;
  if (s.robot && s.robot->start_stand > plan.timing.initial_double_support) plan.timing.initial_double_support = s.robot->start_stand;
  return plan;
}

GaitScenario scenario_on_plan(const GaitScenario& base, const PlanePlan& plan, const std::string& source) {
  GaitScenario s = base;
  s.plan = plan;
  s.plan_source = source;
  if (base.com_height_from_plan) s.com_height = plan.com_height;
  return s;
}

GaitScenario load_gait_scenario(const std::filesystem::path& path, std::uintmax_t max_input_bytes) {
  std::string text;
  try {
    text = read_file(path, max_input_bytes);
  } catch (const InputFileError& e) {
    throw ScenarioError(std::string("scenario file ") + e.what());
  }
  return parse_gait_scenario(text, path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
}

}  // namespace tubempc
