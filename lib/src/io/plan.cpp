#include "tubempc/io/plan.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/yaml_strict.hpp"

namespace tubempc {

namespace {
using namespace yaml_strict;

// The shortest of 15..17 significant digits that reads back to the same double.
std::string num(double v) {
  char buf[40];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// Keys of the HRP-4 files that carry provenance or controller settings this library does not use.
const std::set<std::string> kInformational{"robot", "source", "units", "com_height_source", "omega_note", "defaults_applied",
                                           "other_plan_fields", "mpc_weights", "mpc_weights_source", "template_note"};
}  // namespace

PlanePlan parse_plan(const std::string& text, const PlanLimits& limits) {
  const YAML::Node root = load_one_document(text, "plan");
  if (!root || !root.IsMap()) fail("plan", "expected a mapping at the top level");
  std::set<std::string> allowed{"name", "com_height", "omega", "sole", "timing", "alternating_feet", "template_only", "num_contacts",
                                "num_steps", "total_duration", "footsteps", "phases"};
  allowed.insert(kInformational.begin(), kInformational.end());
  only_keys(root, "", allowed);
  if (root["template_only"] && boolean(root["template_only"], "template_only")) {
    fail("template_only", "this plan stores only the initial stance; its steps are generated online by the controller "
                          "(PlanInterpolator or an external planner), so there is nothing to walk");
  }
  PlanePlan p;
  if (root["name"]) {
    if (!root["name"].IsScalar()) fail("name", "expected a string");
    p.name = root["name"].Scalar();
  }
  if (!root["com_height"]) fail("com_height", "missing");
  p.com_height = number(root["com_height"], "com_height");
  if (!root["sole"]) fail("sole", "missing");
  only_keys(root["sole"], "sole", {"half_length", "half_width", "friction", "source"});
  p.sole.half_length = number(root["sole"]["half_length"], "sole.half_length");
  p.sole.half_width = number(root["sole"]["half_width"], "sole.half_width");
  if (!root["timing"]) fail("timing", "missing");
  const YAML::Node t = root["timing"];
  only_keys(t, "timing", {"init_dsp_duration", "single_support_duration", "double_support_duration", "final_dsp_duration"});
  p.timing.initial_double_support = number(t["init_dsp_duration"], "timing.init_dsp_duration");
  p.timing.single_support = number(t["single_support_duration"], "timing.single_support_duration");
  p.timing.double_support = number(t["double_support_duration"], "timing.double_support_duration");
  p.timing.final_double_support = number(t["final_dsp_duration"], "timing.final_dsp_duration");
  if (root["alternating_feet"] && !boolean(root["alternating_feet"], "alternating_feet")) {
    fail("alternating_feet", "only alternating plans are supported");
  }
  const YAML::Node fs = root["footsteps"];
  if (!fs || !fs.IsSequence()) fail("footsteps", "expected a list of contacts");
  for (size_t i = 0; i < fs.size(); ++i) {
    const std::string at = "footsteps[" + std::to_string(i) + "]";
    only_keys(fs[i], at, {"index", "foot", "x", "y", "z", "yaw", "ref_com_vel", "swing_overrides", "pause_after_swing", "double_support"});
    Contact c;
    if (fs[i]["index"] && integer(fs[i]["index"], at + ".index", 0, 1000000) != long(i)) {
      fail(at + ".index", "contacts must be listed in order: expected " + std::to_string(i));
    }
    const std::string foot = word(fs[i]["foot"], at + ".foot");
    if (foot != "left" && foot != "right") fail(at + ".foot", "expected left or right, got '" + foot + "'");
    c.foot = foot == "left" ? Foot::kLeft : Foot::kRight;
    c.x = number(fs[i]["x"], at + ".x");
    c.y = number(fs[i]["y"], at + ".y");
    c.z = fs[i]["z"] ? number(fs[i]["z"], at + ".z") : 0.0;
    c.yaw = fs[i]["yaw"] ? number(fs[i]["yaw"], at + ".yaw") : 0.0;
    if (fs[i]["double_support"]) c.double_support_after = number(fs[i]["double_support"], at + ".double_support");
    if (fs[i]["pause_after_swing"] && boolean(fs[i]["pause_after_swing"], at + ".pause_after_swing")) {
      fail(at + ".pause_after_swing", "a pause after the swing is not supported (give double_support instead)");
    }
    p.contacts.push_back(c);
  }
  p.name = p.name.empty() ? "plan" : p.name;
  validate_plan(p, limits);
  // The derived fields of the HRP-4 files must agree with this library's state machine.
  if (root["num_contacts"] && integer(root["num_contacts"], "num_contacts", 0, 1000000) != long(p.contacts.size())) {
    fail("num_contacts", "says " + root["num_contacts"].Scalar() + " but the plan has " + std::to_string(p.contacts.size()) + " contacts");
  }
  if (root["num_steps"] && integer(root["num_steps"], "num_steps", 0, 1000000) != p.num_steps()) {
    fail("num_steps", "says " + root["num_steps"].Scalar() + " but the plan has " + std::to_string(p.num_steps()) + " steps");
  }
  const double T = p.duration();
  if (root["total_duration"]) {
    const double given = number(root["total_duration"], "total_duration");
    if (std::abs(given - T) > 1e-9 * std::max(1.0, T)) fail("total_duration", "says " + num(given) + " s but the phases last " + num(T) + " s");
  }
  if (root["omega"]) {
    const double given = number(root["omega"], "omega"), omega = std::sqrt(9.81 / p.com_height);
    if (std::abs(given - omega) > 1e-5) fail("omega", "says " + num(given) + " but sqrt(9.81 / com_height) = " + num(omega));
  }
  if (root["phases"]) {
    const YAML::Node ph = root["phases"];
    if (!ph.IsSequence()) fail("phases", "expected a list");
    const std::vector<PlanePhase> mine = p.phases();
    if (ph.size() != mine.size()) {
      fail("phases", "lists " + std::to_string(ph.size()) + " phases; the state machine gives " + std::to_string(mine.size()));
    }
    for (size_t i = 0; i < ph.size(); ++i) {
      const std::string at = "phases[" + std::to_string(i) + "]";
      only_keys(ph[i], at, {"phase", "kind", "start", "duration", "support", "swing_from", "swing_to", "swing_foot"});
      const PlanePhase& m = mine[i];
      const std::string kind = word(ph[i]["phase"], at + ".phase");
      const bool ssp = m.kind == PlanePhase::Kind::kSingleSupport;
      if (kind != (ssp ? "SSP" : "DSP")) fail(at + ".phase", "is " + kind + "; the state machine gives " + (ssp ? "SSP" : "DSP"));
      if (std::abs(number(ph[i]["start"], at + ".start") - m.t_start) > 1e-9 ||
          std::abs(number(ph[i]["duration"], at + ".duration") - m.duration) > 1e-9) {
        fail(at, "start/duration differ from the state machine's (" + num(m.t_start) + ", " + num(m.duration) + ")");
      }
      const Eigen::VectorXd sup = vec(ph[i]["support"], at + ".support");
      const bool same = ssp ? (sup.size() == 1 && sup(0) == m.support_first)
                            : (sup.size() == 2 && sup(0) == m.support_first && sup(1) == m.support_second);
      if (!same) fail(at + ".support", "differs from the state machine's support contacts");
    }
  }
  return p;
}

PlanePlan load_plan(const std::filesystem::path& path, const PlanLimits& limits, std::uintmax_t max_input_bytes) {
  std::string text;
  try {
    text = read_file(path, max_input_bytes);
  } catch (const InputFileError& e) {
    throw ScenarioError(std::string("plan file ") + e.what());
  }
  return parse_plan(text, limits);
}

std::string plan_to_yaml(const PlanePlan& p) {
  std::ostringstream os;
  os << "# Footstep plan (tubempc format, datasets/README.md)\nname: " << p.name << "\ncom_height: " << num(p.com_height)
     << "\nsole: {half_length: " << num(p.sole.half_length) << ", half_width: " << num(p.sole.half_width) << "}\n"
     << "timing: {init_dsp_duration: " << num(p.timing.initial_double_support) << ", single_support_duration: "
     << num(p.timing.single_support) << ", double_support_duration: " << num(p.timing.double_support)
     << ", final_dsp_duration: " << num(p.timing.final_double_support) << "}\n"
     << "num_steps: " << p.num_steps() << "\ntotal_duration: " << num(p.duration()) << "\nfootsteps:\n";
  for (size_t i = 0; i < p.contacts.size(); ++i) {
    const Contact& c = p.contacts[i];
    os << "- {index: " << i << ", foot: " << to_string(c.foot) << ", x: " << num(c.x) << ", y: " << num(c.y) << ", z: " << num(c.z)
       << ", yaw: " << num(c.yaw);
    if (c.double_support_after > 0) os << ", double_support: " << num(c.double_support_after);
    os << "}\n";
  }
  return os.str();
}

}  // namespace tubempc
